"""Frame accuracy of proposed mouth shapes against known phoneme timings."""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field

import numpy as np

from soundsync_tui.model.timing import frames_in
from soundsync_tui.recognizers.base import Match
from soundsync_tui.recognizers.shapes import REST, SHAPE_SETS, phone_shapes

from .espeak import Utterance, segment_arpabet


def reference_frames(utt: Utterance, fps: float, shape_set: str = "rhubarb") -> list[str]:
    """The true shape of each frame: the shape of the phoneme under the frame's middle
    (rest where the synthesiser reports nothing or a pause)."""
    table, _ = SHAPE_SETS[shape_set]
    rest = REST[shape_set]
    phones = [segment_arpabet(p) for p in utt.phonemes]
    shapes = phone_shapes(phones, table, rest)
    n = frames_in(len(utt.samples), fps, utt.rate)
    out = [rest] * n
    j = 0
    segs = utt.phonemes
    for f in range(n):
        t = (f + 0.5) / fps
        while j < len(segs) and segs[j].end <= t:
            j += 1
        if j < len(segs) and segs[j].start <= t:
            out[f] = shapes[j]
    return out


def matches_to_frames(matches: list[Match], n: int, rest: str) -> list[str]:
    """The shape held at each of ``n`` frames: each match holds until the next one."""
    out = [rest] * n
    ordered = sorted(matches, key=lambda m: m.frame)
    for i, m in enumerate(ordered):
        end = ordered[i + 1].frame if i + 1 < len(ordered) else n
        for f in range(max(0, m.frame), min(n, end)):
            out[f] = m.target
    return out


@dataclass
class Score:
    """Frame counts: ``exact`` hits, ``tolerant`` hits (the prediction matches the
    truth at the frame or a neighbouring frame), and ``confusion[(truth, predicted)]``."""

    frames: int = 0
    exact: int = 0
    tolerant: int = 0
    confusion: Counter = field(default_factory=Counter)

    @property
    def exact_accuracy(self) -> float:
        return self.exact / self.frames if self.frames else 0.0

    @property
    def accuracy(self) -> float:
        """Accuracy with one frame of tolerance at boundaries."""
        return self.tolerant / self.frames if self.frames else 0.0

    def add(self, other: Score) -> Score:
        self.frames += other.frames
        self.exact += other.exact
        self.tolerant += other.tolerant
        self.confusion.update(other.confusion)
        return self

    def confusion_table(self) -> str:
        """The confusion matrix as text, rows true shapes, columns predicted."""
        labels = sorted({a for a, _ in self.confusion} | {b for _, b in self.confusion})
        width = max([4] + [len(x) + 1 for x in labels])
        lines = ["true\\pred".ljust(10) + "".join(x.rjust(width) for x in labels)]
        for a in labels:
            row = "".join(str(self.confusion.get((a, b), 0)).rjust(width) for b in labels)
            lines.append(a.ljust(10) + row)
        return "\n".join(lines)


def score(truth: list[str], predicted: list[str]) -> Score:
    """Compare per-frame shapes (``predicted`` is cut or padded to ``truth``'s length)."""
    n = len(truth)
    pred = (list(predicted) + [predicted[-1] if predicted else ""] * n)[:n]
    s = Score(frames=n)
    for f in range(n):
        s.confusion[(truth[f], pred[f])] += 1
        if pred[f] == truth[f]:
            s.exact += 1
            s.tolerant += 1
        elif (f > 0 and pred[f] == truth[f - 1]) or (f + 1 < n and pred[f] == truth[f + 1]):
            s.tolerant += 1
    return s


def score_matches(utt: Utterance, matches: list[Match], fps: float, shape_set="rhubarb") -> Score:
    """Score a recognizer's matches for ``utt`` at ``fps``."""
    truth = reference_frames(utt, fps, shape_set)
    return score(truth, matches_to_frames(matches, len(truth), REST[shape_set]))


def change_rates(
    utt: Utterance, matches: list[Match], fps: float, shape_set="rhubarb"
) -> tuple[int, int, float]:
    """``(shape changes proposed, shape changes in the truth, seconds of speech)`` of
    ``utt``: how busy a recognizer's mouth is beside the truth's (changes from one
    frame to the next, at ``fps``; speech: the phonemes that are not pauses).
    Divide by the seconds for events per second of speech."""
    truth = reference_frames(utt, fps, shape_set)
    pred = matches_to_frames(matches, len(truth), REST[shape_set])

    def changes(frames: list[str]) -> int:
        return sum(a != b for a, b in zip(frames, frames[1:], strict=False))

    speech = sum(p.end - p.start for p in utt.phonemes if segment_arpabet(p) != "SIL")
    return changes(pred), changes(truth), speech


BILABIALS = ("P", "B", "M")


def _closures(utt: Utterance, matches: list[Match], fps: float, shape_set: str):
    """``(held, closed, spans)``: the shape ``matches`` hold at each frame, the set's
    closed shape (its shape for ``M``: ``A``, ``MBP``) and, for each of the truth's
    bilabials (P, B, M), the frames in which a closure shows it: from one before the
    phone's first frame to one after its last."""
    table, _ = SHAPE_SETS[shape_set]
    n = frames_in(len(utt.samples), fps, utt.rate)
    spans = [
        (int(np.floor(p.start * fps)) - 1, int(np.ceil(p.end * fps)))
        for p in utt.phonemes
        if segment_arpabet(p) in BILABIALS
    ]
    return matches_to_frames(matches, n, REST[shape_set]), table["M"], spans


def bilabial_closures(
    utt: Utterance, matches: list[Match], fps: float, shape_set="rhubarb"
) -> tuple[int, int]:
    """``(shown, total)``: of the truth's bilabials (P, B, M), how many have the closed
    shape held at some frame from one before the phone's first frame to one after
    its last."""
    held, closed, spans = _closures(utt, matches, fps, shape_set)
    n = len(held)
    shown = sum(
        any(held[f] == closed for f in range(max(0, first), min(n, last + 1)))
        for first, last in spans
    )
    return shown, len(spans)


def false_closures(
    utt: Utterance, matches: list[Match], fps: float, shape_set="rhubarb"
) -> tuple[int, int]:
    """``(false, runs)``: of the runs of the closed shape that ``matches`` hold, how many
    show none of the truth's bilabials (none within the frames
    :func:`bilabial_closures` allows each: from one before the phone to one after).
    A closed mouth where no P, B or M is, is the other visible closure error: a
    rule that shows more bilabials by closing more often pays in these."""
    held, closed, spans = _closures(utt, matches, fps, shape_set)
    n = len(held)
    false = runs = 0
    f = 0
    while f < n:
        if held[f] != closed:
            f += 1
            continue
        g = f
        while g + 1 < n and held[g + 1] == closed:
            g += 1
        runs += 1
        false += not any(first <= g and f <= last for first, last in spans)
        f = g + 1
    return false, runs
