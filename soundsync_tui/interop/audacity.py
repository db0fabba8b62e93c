"""Audacity label tracks: ``START<TAB>END<TAB>LABEL`` per line, seconds.

Point labels (start == end) are marks; region labels are cues (a shape from
start to end).  Audacity's spectral-selection lines (``\\<TAB>f0<TAB>f1``
after a label) are skipped.  Export writes six decimals, as Audacity does:
the marks as point labels, then one keytrack's cues as region labels.
"""

from __future__ import annotations

from .cues import Cue, Cues, Word, fail
from .sheet import Sheet


def read_labels(text: str, path="<labels>") -> Cues:
    cues, words = [], []
    for n, raw in enumerate(text.splitlines(), 1):
        line = raw.rstrip("\r\n")
        if not line.strip() or line.startswith("\\"):
            continue
        parts = line.split("\t")
        if len(parts) < 2:
            raise fail(path, n, "a label line is 'START<TAB>END<TAB>LABEL'")
        try:
            start, end = float(parts[0]), float(parts[1])
        except ValueError:
            raise fail(path, n, "START and END must be seconds") from None
        if not (0 <= start <= end < 1e7):
            raise fail(path, n, f"a label from {parts[0]} to {parts[1]} is out of range")
        label = "\t".join(parts[2:]).strip()
        if end == start:
            words.append(Word(start, None, label))
        else:
            if not label:
                raise fail(path, n, "a region label needs a name (the shape)")
            cues.append(Cue(start, end, label))
    cues.sort(key=lambda c: c.start)
    return Cues("seconds", {"labels": cues} if cues else {}, words)


def write_labels(sheet: Sheet, keytrack: str | None) -> str:
    lines = [f"{sheet.seconds(f):.6f}\t{sheet.seconds(f):.6f}\t{c}" for f, c in sheet.words]
    if keytrack is not None:
        for c in sheet.tracks[keytrack]:
            lines.append(f"{sheet.seconds(c.start):.6f}\t{sheet.seconds(c.end):.6f}\t{c.key}")
    return "".join(line + "\n" for line in lines)
