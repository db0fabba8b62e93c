"""A rough English letter-to-sound guess for words the pronouncing dictionary lacks
(names, invented words), good enough to align them: mouth shapes are forgiving."""

from __future__ import annotations

# longest spellings first; each maps to ARPAbet phones
_RULES: list[tuple[str, tuple[str, ...]]] = sorted(
    {
        "tion": ("SH", "AH", "N"), "sion": ("ZH", "AH", "N"), "ough": ("AO",), "augh": ("AO",),
        "igh": ("AY",), "tch": ("CH",), "dge": ("JH",), "sch": ("S", "K"),
        "ch": ("CH",), "sh": ("SH",), "th": ("TH",), "ph": ("F",), "wh": ("W",),
        "ck": ("K",), "ng": ("NG",), "qu": ("K", "W"), "kn": ("N",), "wr": ("R",),
        "gh": ("G",), "ee": ("IY",), "ea": ("IY",), "ie": ("IY",), "oo": ("UW",),
        "ai": ("EY",), "ay": ("EY",), "ei": ("EY",), "ey": ("EY",), "oa": ("OW",),
        "ow": ("OW",), "ou": ("AW",), "oi": ("OY",), "oy": ("OY",), "au": ("AO",),
        "aw": ("AO",), "ew": ("UW",), "ue": ("UW",), "ar": ("AA", "R"), "er": ("ER",),
        "ir": ("ER",), "ur": ("ER",), "or": ("AO", "R"),
        "a": ("AE",), "e": ("EH",), "i": ("IH",), "o": ("AA",), "u": ("AH",),
        "b": ("B",), "c": ("K",), "d": ("D",), "f": ("F",), "g": ("G",), "h": ("HH",),
        "j": ("JH",), "k": ("K",), "l": ("L",), "m": ("M",), "n": ("N",), "p": ("P",),
        "q": ("K",), "r": ("R",), "s": ("S",), "t": ("T",), "v": ("V",), "w": ("W",),
        "x": ("K", "S"), "z": ("Z",),
    }.items(),
    key=lambda kv: -len(kv[0]),
)  # fmt: skip
_VOWELS = set("aeiou")


def guess_phones(word: str) -> list[str]:
    """ARPAbet phones guessed from ``word``'s spelling (letters other than a-z are
    skipped); an empty list when nothing is left."""
    w = "".join(c for c in word.lower() if "a" <= c <= "z")
    if len(w) > 3 and w.endswith("e") and w[-2] not in _VOWELS:
        w = w[:-1]  # silent final e
    phones: list[str] = []
    i = 0
    while i < len(w):
        if w[i] == "y":
            # a vowel at the end or between consonants, else a consonant
            vowel = i == len(w) - 1 or (i > 0 and w[i - 1] not in _VOWELS)
            phones.append("IY" if vowel and i == len(w) - 1 else "IH" if vowel else "Y")
            i += 1
            continue
        if i > 0 and w[i] == w[i - 1] and w[i] not in _VOWELS:
            i += 1  # doubled consonant
            continue
        for spelling, sounds in _RULES:
            if w.startswith(spelling, i):
                phones.extend(sounds)
                i += len(spelling)
                break
        else:  # pragma: no cover - every letter a-z has a rule
            i += 1
    return phones
