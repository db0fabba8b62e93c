"""Papagayo ``.pgo`` (``lipsync version 1``).

The header gives the sound, the rate (an integer), the length in frames and
the number of voices; each voice holds phrases, each phrase words, each word
its phonemes as ``FRAME NAME``.  Frames are 0-based, as Papagayo(-NG) saves
them (its Moho export adds 1); openfacefx writes them 1-based instead
(``base=1`` reads such files).  Each voice is a keytrack; words are marks
(their first letter, at their first frame).  Export writes one voice per
keytrack; the marks are its words (a word runs to the next mark), with a word
``-`` for events before the first mark.
"""

from __future__ import annotations

from .cues import Cue, Cues, Word, fail
from .sheet import Sheet


class _Lines:
    def __init__(self, text: str, path):
        self.lines = text.splitlines()
        self.n = 0
        self.path = path

    def next(self, what: str) -> str:
        if self.n >= len(self.lines):
            raise fail(self.path, self.n, f"the file ends where {what} was expected")
        self.n += 1
        return self.lines[self.n - 1].strip()

    def int(self, what: str, text: str | None = None) -> int:
        text = self.next(what) if text is None else text
        try:
            value = int(float(text)) if "." in text else int(text)
        except ValueError:
            raise fail(self.path, self.n, f"{what} '{text}' is not a number") from None
        if not (-1 <= value <= 10**8):
            raise fail(self.path, self.n, f"{what} {value} is out of range")
        return value


def read_pgo(text: str, path="<pgo>", base: int = 0) -> Cues:
    r = _Lines(text, path)
    if not r.next("the header").startswith("lipsync version"):
        raise fail(path, 1, "not a Papagayo file (no 'lipsync version' line)")
    r.next("the sound path")
    fps = r.int("the frame rate")
    if fps <= 0:
        raise fail(path, r.n, "the frame rate must be positive")
    duration = r.int("the length in frames")
    tracks: dict[str, list[Cue]] = {}
    words: list[Word] = []
    for _ in range(r.int("the number of voices")):
        name = r.next("a voice name") or f"voice{len(tracks) + 1}"
        r.next("the voice's text")
        cues: list[Cue] = []
        for _ in range(r.int("the number of phrases")):
            r.next("a phrase's text")
            r.int("a phrase's start")
            r.int("a phrase's end")
            for _ in range(r.int("the number of words")):
                parts = r.next("a word line").split()
                if len(parts) != 4:
                    raise fail(path, r.n, "a word line is 'TEXT START END PHONEMES'")
                start = r.int("a word's start", parts[1]) - base
                end = r.int("a word's end", parts[2]) - base
                words.append(Word(start, end, parts[0]))
                for _ in range(r.int("the number of phonemes", parts[3])):
                    ph = r.next("a phoneme line").split()
                    if len(ph) != 2:
                        raise fail(path, r.n, "a phoneme line is 'FRAME NAME'")
                    cues.append(Cue(r.int("a phoneme's frame", ph[0]) - base, None, ph[1]))
        cues.sort(key=lambda c: c.start)
        if name in tracks:
            raise fail(path, r.n, f"two voices are named '{name}'")
        tracks[name] = cues
    return Cues("frames", tracks, words, fps=float(fps), duration=float(duration), named=True)


def write_pgo(sheet: Sheet, keytracks: list[str]) -> str:
    marks = sorted(sheet.words)
    lines = ["lipsync version 1", sheet.sound, str(int(round(sheet.fps))), str(sheet.end)]
    lines.append(str(len(keytracks)))
    for name in keytracks:
        cues = sheet.tracks[name]
        bounds = [f for f, _ in marks]
        words = []  # (text, start, end, phonemes)
        first = marks[0][0] if marks else sheet.end + 1
        early = [c for c in cues if c.start < first]
        if early:
            words.append(["-", early[0].start, max(first - 1, early[0].start), early])
        for i, (f, char) in enumerate(marks):
            stop = bounds[i + 1] - 1 if i + 1 < len(bounds) else max(sheet.end, f)
            inside = [c for c in cues if f <= c.start <= stop]
            words.append([char, f, max(stop, f), inside])
        text = " ".join(w[0] for w in words)
        start = min((w[1] for w in words), default=0)
        end = max((w[2] for w in words), default=0)
        lines += [f"\t{name}", f"\t{text}", "\t1", f"\t\t{text}", f"\t\t{start}", f"\t\t{end}"]
        lines.append(f"\t\t{len(words)}")
        for wtext, ws, we, phonemes in words:
            lines.append(f"\t\t\t{wtext} {ws} {we} {len(phonemes)}")
            lines += [f"\t\t\t\t{c.start} {c.key}" for c in phonemes]
    return "\n".join(lines) + "\n"
