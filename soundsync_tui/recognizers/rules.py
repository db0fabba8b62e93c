"""Animation rules: timed phones to held mouth shapes, per frame.

The rules are settings, not code paths: minimum hold, anticipation, pause
handling (short pauses hold the last shape, medium ones relax, long ones
close) and tween shapes between far-apart shapes.

A bilabial closure (P, B, M: the closed shape, Rhubarb's ``A``, Preston Blair's
``MBP``) is the most visible lip-sync error when it is missing, so no rule drops
it: a bilabial phone too short to cover most of any frame still gets the frame it
covers most (:func:`frame_shapes`), and neither the minimum hold nor the pause
rules take a closed run away (:func:`apply_rules`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from .base import Match
from .shapes import REST, SHAPE_SETS, SILENCE, TWEENS, phone_shapes

CLOSED = {"rhubarb": "A", "preston": "MBP"}  # the lips shut: P, B, M
SHORT_PAUSE = 3  # frames: pauses up to this hold the last shape
LONG_PAUSE = 5  # frames: pauses up to this relax the mouth; longer ones close it


@dataclass(frozen=True)
class Rules:
    """Rule settings (frames at the track's rate)."""

    shape_set: str = "rhubarb"
    min_hold: int = 1
    anticipation: int = 0
    short_pause: int = SHORT_PAUSE
    long_pause: int = LONG_PAUSE
    relax_shape: str = "B"
    tweens: bool = False

    @classmethod
    def from_settings(cls, s: Mapping[str, object]) -> Rules:
        shape_set = str(s.get("shapes", "rhubarb"))
        relax = {"rhubarb": "B", "preston": "etc"}[shape_set]
        return cls(
            shape_set=shape_set,
            min_hold=int(s.get("min_hold", 1)),
            anticipation=int(s.get("anticipation", 0)),
            short_pause=int(s.get("short_pause", SHORT_PAUSE)),
            long_pause=int(s.get("long_pause", LONG_PAUSE)),
            relax_shape=relax,
            tweens=str(s.get("tweens", "off")) == "on",
        )


def frame_shapes(
    segments: Sequence[tuple[str, float, float]], fps: float, n: int, shape_set: str
) -> list[str]:
    """The shape of each of ``n`` frames: of the timed phones ``(phone, start, end)``
    overlapping the frame, the shape covering most of it.  A bilabial phone (the
    closed shape) that covers most of no frame takes the frame it covers most."""
    table, shapes = SHAPE_SETS[shape_set]
    rest = REST[shape_set]
    closed = CLOSED[shape_set]
    closures = []
    names = phone_shapes([p for p, _, _ in segments], table, rest)
    index = {s: i for i, s in enumerate(shapes)}
    cover = np.zeros((n, len(shapes)))
    for (phone, start, end), shape in zip(segments, names, strict=True):
        if phone == SILENCE:
            shape = rest
        a, b = start * fps, end * fps
        f0, f1 = max(0, int(np.floor(a))), min(n, int(np.ceil(b)))
        col = index.get(shape, index[rest])
        for f in range(f0, f1):
            cover[f, col] += max(0.0, min(b, f + 1) - max(a, f))
        if shape == closed and f1 > f0:
            closures.append((f0, f1, a, b))
    out = [rest] * n
    best = cover.argmax(axis=1) if n else []
    for f in range(n):
        if cover[f].max() > 0:
            out[f] = shapes[best[f]]
    for f0, f1, a, b in closures:
        if closed not in out[f0:f1]:
            overlap = [min(b, f + 1) - max(a, f) for f in range(f0, f1)]
            out[f0 + int(np.argmax(overlap))] = closed
    return out


def _runs(frames: list[str]) -> list[list]:
    runs: list[list] = []
    for f, s in enumerate(frames):
        if runs and runs[-1][0] == s:
            runs[-1][2] = f + 1
        else:
            runs.append([s, f, f + 1])
    return runs


def _flatten(runs: list[list], n: int) -> list[str]:
    out = [""] * n
    for s, a, b in runs:
        for f in range(a, b):
            out[f] = s
    return out


def _hold(runs: list[list], hold: int, closed: str) -> list[list]:
    """Runs after the first made at least ``hold`` frames long: a short run joins the
    run before it, except a closed run, which takes frames from the runs after it
    (from those before it at the end of the sound; the first run keeps a frame, so a
    closure ending a sound of ``hold`` frames or fewer stays shorter)."""
    runs = [list(r) for r in runs]
    out: list[list] = []
    for k, run in enumerate(runs):
        if run[2] <= run[1]:  # taken by a closure before it
            continue
        if out and (out[-1][0] == run[0] or (run[0] != closed and run[2] - run[1] < hold)):
            out[-1][2] = run[2]
            continue
        out.append(run)
        if run[0] != closed or len(out) == 1:
            continue
        j = k + 1
        while run[2] - run[1] < hold and j < len(runs):
            take = min(hold - (run[2] - run[1]), runs[j][2] - runs[j][1])
            run[2] += take
            runs[j][1] += take
            if runs[j][2] <= runs[j][1]:
                j += 1
        while run[2] - run[1] < hold and len(out) > 1:
            prev, need = out[-2], hold - (run[2] - run[1])
            left = prev[2] - prev[1] - need
            if left >= hold or (len(out) == 2 and left >= 1):
                prev[2] -= need
                run[1] -= need
            elif len(out) == 2:  # the first run keeps one frame: the closure stays short
                prev[2] = run[1] = prev[1] + 1
                break
            else:
                run[1] = prev[1]
                out.pop(-2)
    return out


def apply_rules(frames: list[str], rules: Rules) -> list[str]:
    """Apply pause handling, minimum hold, anticipation and tweens to per-frame shapes.
    A closed run (a bilabial) is never absorbed by the minimum hold nor given a tween."""
    n = len(frames)
    if n == 0:
        return []
    rest = REST[rules.shape_set]
    closed = CLOSED[rules.shape_set]
    runs = _runs(frames)
    # pauses inside speech: short ones hold the previous shape, medium ones relax
    for i, run in enumerate(runs):
        if run[0] == rest and 0 < i < len(runs) - 1:
            length = run[2] - run[1]
            if length <= rules.short_pause:
                run[0] = runs[i - 1][0]
            elif length <= rules.long_pause:
                run[0] = rules.relax_shape
    runs = _runs(_flatten(runs, n))
    # minimum hold: a run shorter than min_hold joins the previous run; a closure
    # instead grows to min_hold frames
    if rules.min_hold > 1:
        runs = _runs(_flatten(_hold(runs, rules.min_hold, closed), n))
    # anticipation: each shape starts a little early, leaving its predecessor >= 1 frame
    if rules.anticipation > 0:
        for i in range(1, len(runs)):
            take = min(rules.anticipation, runs[i - 1][2] - runs[i - 1][1] - 1)
            if take > 0:
                runs[i - 1][2] -= take
                runs[i][1] -= take
    # tweens: the first frame of a long enough shape becomes the in-between shape
    if rules.tweens:
        table = TWEENS[rules.shape_set]
        out: list[list] = []
        for i, run in enumerate(runs):
            tween = table.get((runs[i - 1][0], run[0])) if i and run[0] != closed else None
            if tween and run[2] - run[1] >= 3:
                out.append([tween, run[1], run[1] + 1])
                run = [run[0], run[1] + 1, run[2]]
            out.append(run)
        runs = out
    return _flatten(sorted(runs, key=lambda r: r[1]), n)


def frames_to_matches(frames: list[str], strength: float = 1.0) -> list[Match]:
    """One match where the shape changes (and at frame 0)."""
    out = []
    prev = None
    for f, s in enumerate(frames):
        if s != prev:
            out.append(Match(f, s, strength))
            prev = s
    return out
