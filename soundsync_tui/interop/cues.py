"""The intermediate every format is read into and written from.

A :class:`Cues` holds what a lip-sync file says, in the file's own time base:
*tracks* (a name -> a list of :class:`Cue`: a shape held from ``start`` to
``end``) and *marks* (a word or label at a moment).  Times are seconds when
``unit == "seconds"`` and frames (0-based, ours) when ``unit == "frames"``.

Times become frames by one rule (:func:`to_frame`): the nearest frame, halves
up, after a 1e-6 s nudge against float error -- so a time written as
``frame / fps`` to two decimals (Rhubarb) or six (Audacity) comes back as the
same frame at any rate up to 50 fps (two decimals) or far beyond (six).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

EPS = 1e-6


class InteropError(ValueError):
    """A file that cannot be read or written: the message names the file, and
    the line when there is one (``FILE:LINE: message``)."""


@dataclass(frozen=True)
class Cue:
    """A shape ``name`` held from ``start`` to ``end`` (``end`` None: until the next)."""

    start: float
    end: float | None
    name: str


@dataclass(frozen=True)
class Word:
    """A mark: ``text`` at ``start`` (to ``end`` when the source has one)."""

    start: float
    end: float | None
    text: str


@dataclass
class Cues:
    """What a file holds: cue tracks by name, words/labels, its time base."""

    unit: str = "seconds"  # or "frames"
    tracks: dict[str, list[Cue]] = field(default_factory=dict)
    words: list[Word] = field(default_factory=list)
    fps: float | None = None  # the rate the file states, when it states one
    duration: float | None = None  # in ``unit``
    named: bool = False  # the tracks carry names of their own (voices, tiers)

    def names(self) -> set[str]:
        return {c.name for cues in self.tracks.values() for c in cues}


def to_frame(seconds: float, fps: float) -> int:
    """The frame (0-based) nearest to ``seconds`` at ``fps``; halves go up."""
    return int(math.floor(seconds * fps + 0.5 + EPS))


def to_seconds(frame: float, fps: float) -> float:
    return frame / fps


def fail(path, line: int | None, message: str) -> InteropError:
    where = f"{path}:{line}" if line is not None else f"{path}"
    return InteropError(f"{where}: {message}")


def in_seconds(cues: Cues, fps: float) -> Cues:
    """``cues`` with frame times (at ``fps``, the file's rate) turned into seconds."""
    if cues.unit == "seconds":
        return cues

    def s(t):
        return None if t is None else t / fps

    tracks = {n: [Cue(s(c.start), s(c.end), c.name) for c in cs] for n, cs in cues.tracks.items()}
    words = [Word(s(w.start), s(w.end), w.text) for w in cues.words]
    return Cues("seconds", tracks, words, fps, s(cues.duration), cues.named)
