"""Moho / OpenToonz switch data (``.dat``).

``MohoSwitch1`` on the first line (OpenToonz also reads the header-less
form), then ``FRAME NAME`` lines.  Frames are 1-based: our frame ``f`` is
written ``f + 1`` -- the same as Rhubarb's ``1 + floor(fps * t)`` for a cue at
``t = f / fps``.  The file stores no frame rate: reading needs one (the
target track's).  A closing rest row follows the last cue when that is not the
rest shape.  ``opentoonz=True`` writes the lowercase Preston Blair names
OpenToonz's "Apply Lip Sync Data" requires and refuses any other name.
"""

from __future__ import annotations

from .cues import Cue, Cues, fail
from .maps import VOCABULARIES
from .sheet import Sheet

HEADER = "MohoSwitch1"
OPENTOONZ_NAMES = frozenset(n.lower() for n in VOCABULARIES["preston"])


def read_dat(text: str, path="<dat>") -> Cues:
    rows = []
    for n, raw in enumerate(text.splitlines(), 1):
        line = raw.strip()
        if not line or (n == 1 and line == HEADER):
            continue
        parts = line.split()
        if len(parts) != 2:
            raise fail(path, n, "a switch line is 'FRAME NAME'")
        try:
            frame = int(parts[0])
        except ValueError:
            raise fail(path, n, f"'{parts[0]}' is not a frame number") from None
        if frame < 1 or frame > 10**8:
            raise fail(path, n, f"frame {frame} is out of range (frames start at 1)")
        if rows and frame < rows[-1][0]:
            raise fail(path, n, "frames are not in order")
        rows.append((frame - 1, parts[1]))
    cues = [
        Cue(f, rows[i + 1][0] if i + 1 < len(rows) else None, name)
        for i, (f, name) in enumerate(rows)
    ]
    return Cues("frames", {"mouth": cues})


def write_dat(sheet: Sheet, keytrack: str, *, rest: str = "rest", opentoonz: bool = False) -> str:
    cues = sheet.tracks[keytrack]
    rows = [(c.start + 1, c.key) for c in cues]
    if not cues or cues[-1].key != rest:
        rows.append((sheet.end + 1, rest))
    if opentoonz:
        rows = [(f, k.lower()) for f, k in rows]
        bad = sorted({k for _, k in rows if k not in OPENTOONZ_NAMES})
        if bad:
            raise fail(
                keytrack,
                None,
                "OpenToonz reads only the Preston Blair names "
                f"({', '.join(sorted(OPENTOONZ_NAMES))}); these are not: {', '.join(bad)}"
                " (map them with --map, e.g. --map rhubarb:preston)",
            )
    return "\n".join([HEADER] + [f"{f} {k}" for f, k in rows]) + "\n"
