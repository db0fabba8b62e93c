"""Phones to mouth shapes.

Phones are the CMU/ARPAbet set that PocketSphinx's en-us model uses (``AA``,
``AE`` ... ``ZH``, ``SIL`` for silence).  Two shape sets are built in:

- ``rhubarb``: Rhubarb Lip Sync's nine shapes ``A``-``H`` and ``X`` (rest).
- ``preston``: Preston Blair's set as Papagayo names it (``AI``, ``E``, ``O``,
  ``U``, ``etc``, ``FV``, ``L``, ``MBP``, ``WQ``, ``rest``).

A table maps a phone to a shape, or to ``NEXT`` when the mouth takes the shape
of the following phone (``HH``: the lips are already shaped for the vowel).
"""

from __future__ import annotations

NEXT = "<next>"
SILENCE = "SIL"

RHUBARB_SHAPES = ("A", "B", "C", "D", "E", "F", "G", "H", "X")
PRESTON_SHAPES = ("AI", "E", "O", "U", "etc", "FV", "L", "MBP", "WQ", "rest")

RHUBARB: dict[str, str] = {
    # vowels
    "AA": "D", "AE": "C", "AH": "C", "AO": "E", "AW": "D", "AY": "D",
    "EH": "C", "ER": "E", "EY": "C", "IH": "B", "IY": "B", "OW": "F",
    "OY": "E", "UH": "E", "UW": "F",
    # consonants
    "B": "A", "M": "A", "P": "A", "F": "G", "V": "G", "L": "H", "W": "F",
    "CH": "B", "JH": "B", "SH": "B", "ZH": "B", "D": "B", "T": "B", "N": "B",
    "S": "B", "Z": "B", "K": "B", "G": "B", "NG": "B", "TH": "B", "DH": "B",
    "R": "B", "Y": "B", "HH": NEXT,
    SILENCE: "X",
}  # fmt: skip

PRESTON: dict[str, str] = {
    "AA": "AI", "AE": "AI", "AH": "AI", "AO": "O", "AW": "AI", "AY": "AI",
    "EH": "E", "ER": "E", "EY": "E", "IH": "E", "IY": "E", "OW": "O",
    "OY": "O", "UH": "U", "UW": "U",
    "B": "MBP", "M": "MBP", "P": "MBP", "F": "FV", "V": "FV", "L": "L",
    "W": "WQ", "CH": "etc", "JH": "etc", "SH": "etc", "ZH": "etc", "D": "etc",
    "T": "etc", "N": "etc", "S": "etc", "Z": "etc", "K": "etc", "G": "etc",
    "NG": "etc", "TH": "etc", "DH": "etc", "R": "etc", "Y": "etc", "HH": NEXT,
    SILENCE: "rest",
}  # fmt: skip

SHAPE_SETS: dict[str, tuple[dict[str, str], tuple[str, ...]]] = {
    "rhubarb": (RHUBARB, RHUBARB_SHAPES),
    "preston": (PRESTON, PRESTON_SHAPES),
}

# The shape a mouth rests in.
REST = {"rhubarb": "X", "preston": "rest"}
# Tweens: going from the first shape to the second passes through the third.
TWEENS = {
    "rhubarb": {
        ("A", "D"): "C",
        ("B", "D"): "C",
        ("X", "D"): "C",
        ("D", "F"): "E",
        ("C", "F"): "E",
    },
    "preston": {("MBP", "AI"): "E", ("rest", "AI"): "E", ("AI", "U"): "O"},
}

_FILLERS = {"SIL", "+NSN+", "+SPN+", "+BREATH+", "+COUGH+", "+LAUGH+", "+UM+", "+UH+", "NSN"}


def normalise_phone(phone: str) -> str:
    """An ARPAbet phone without stress digits, upper case; noise and fillers are ``SIL``."""
    p = phone.strip().upper().rstrip("012")
    if p in _FILLERS or p.startswith("+") or p in ("", "<SIL>", "<S>", "</S>"):
        return SILENCE
    return p


def phone_shapes(phones: list[str], table: dict[str, str], default: str) -> list[str]:
    """The shape of each phone in sequence, resolving ``NEXT`` to the next phone's
    shape (or ``default`` at the end or before a silence)."""
    out = [table.get(normalise_phone(p), default) for p in phones]
    following = default
    for i in range(len(out) - 1, -1, -1):
        if out[i] == NEXT:
            out[i] = following
        p = normalise_phone(phones[i])
        following = out[i] if p != SILENCE else default
    return out
