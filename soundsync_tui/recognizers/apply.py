"""Recognition results as edits on a track: one undoable edit per application.

Matches become events of the keytracks their targets are linked to; marks go to
the marktrack.  ``replace`` clears the range first (the model's ReplaceRange);
``merge`` inserts the new events among the old ones (a Compound of InsertEvent).

A run over a frame range gets only that range's samples, and with them the whole
sound's loudest frame RMS (:func:`peak_frame_rms`, ``job.reference`` in the
recognizer), so loudness is judged against the sound, not the selection.  The run
itself, from request to edit, is :class:`soundsync_tui.recognizers.request.Request`.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable

from soundsync_tui.model import Compound, InsertEvent, InsertMark, Link, ReplaceRange, TrackFile
from soundsync_tui.model.timing import frame_to_sample, frames_in

from .base import Cancelled, RecognizerError, Result
from .signal import as_mono, frame_rms

SMOOTH_TYPES = ("flat", "linear", "smooth")


def plan_events(
    result: Result,
    links: Iterable[Link],
    start: int,
    end: int,
    *,
    smooth: str = "linear",
    value: float = 1.0,
    offset: int = 0,
) -> dict[str, list[tuple[int, str, str, float]]]:
    """The events to write, per keytrack, for matches in ``start..end`` (frames of the
    track; a match at frame ``f`` of the sound lands at ``f + offset``).

    The pose held at ``start`` (from an earlier match) is written at ``start``, so the
    range looks as recognized from its first frame.  Consecutive matches that come
    to the same key with the same value (targets linked to one key: ``B``, ``C`` and
    ``H`` all to ``head.open``) make one event, the first: the pose does not change,
    so an animator would not keep the others.
    """
    if smooth not in SMOOTH_TYPES:
        raise RecognizerError(f"smooth must be one of {', '.join(SMOOTH_TYPES)}, not {smooth!r}")
    by_target = {lk.target: lk for lk in links}
    plan: dict[str, list[tuple[int, str, str, float]]] = {
        lk.keyset: [] for lk in by_target.values()
    }
    held: dict[str, tuple] = {}
    for m in sorted(result.matches, key=lambda m: m.frame):
        lk = by_target.get(m.target)
        if lk is None:
            raise RecognizerError(f"target {m.target!r} is not linked")
        frame = m.frame + offset
        event = (frame, lk.key, smooth, round(max(0.0, m.strength * value), 4))
        if frame < start:
            held[lk.keyset] = event
        elif frame <= end:
            events = plan[lk.keyset]
            if events and events[-1][0] == frame:
                events[-1] = event
            else:
                events.append(event)
    for keyset, event in held.items():
        events = plan[keyset]
        if not events or events[0][0] != start:
            events.insert(0, (start, *event[1:]))
    return {keyset: _changes(events) for keyset, events in plan.items()}


def _changes(events: list[tuple[int, str, str, float]]) -> list[tuple[int, str, str, float]]:
    """``events`` (in frame order) without those repeating the previous one's key and
    value."""
    out: list[tuple[int, str, str, float]] = []
    for event in events:
        if not out or (out[-1][1], out[-1][3]) != (event[1], event[3]):
            out.append(event)
    return out


def result_edit(
    track: TrackFile,
    result: Result,
    links: Iterable[Link],
    start: int,
    end: int,
    *,
    mode: str = "replace",
    smooth: str = "linear",
    value: float = 1.0,
    offset: int = 0,
    marks: bool = True,
    label: str = "recognize",
):
    """One edit (not yet applied) writing ``result`` into ``track`` over ``start..end``.

    Parameters
    ----------
    mode : {"replace", "merge"}
        ``replace`` removes the events (and, when the result has marks, the marks)
        of the linked keytracks in the range first; ``merge`` keeps them, replacing
        only events on the same frames.
    smooth, value
        The smoothing type of the new events and the factor on their strengths.
    """
    if mode not in ("replace", "merge"):
        raise RecognizerError(f"mode must be replace or merge, not {mode!r}")
    if end < start:
        raise RecognizerError(f"the range {start}..{end} is empty")
    plan = plan_events(result, links, start, end, smooth=smooth, value=value, offset=offset)
    new_marks = [
        (mk.frame + offset, mk.char) for mk in result.marks if start <= mk.frame + offset <= end
    ]
    with_marks = marks and bool(result.marks)
    edits = []
    if mode == "replace":
        for i, (keyset, events) in enumerate(plan.items()):
            edits.append(
                ReplaceRange(
                    track,
                    keyset,
                    start,
                    end,
                    events,
                    new_marks if (with_marks and i == 0) else None,
                    label=label,
                )
            )
    else:
        for keyset, events in plan.items():
            edits += [InsertEvent(track, keyset, f, k, s, v) for f, k, s, v in events]
        if with_marks:
            taken = {(m.frame, m.char) for m in track.marks}
            edits += [InsertMark(track, f, c) for f, c in new_marks if (f, c) not in taken]
    return Compound(edits, label=label)


def options_from(settings) -> dict:
    """``smooth`` and ``value`` apply options from a recognizer's resolved settings."""
    return {
        "smooth": str(settings.get("smooth", "linear")),
        "value": float(settings.get("value", 1.0)),
    }


def peak_frame_rms(
    read: Callable[[int, int], object],
    total: int,
    rate: int,
    fps: float,
    cancel: Callable[[], bool] | None = None,
    *,
    block: int = 1 << 20,
) -> float:
    """The RMS of the loudest frame (at ``fps``, channels mixed) of a sound of ``total``
    samples, read a block at a time with ``read(start, end)``; what a run over part of
    the sound passes as its ``reference``.

    Raises
    ------
    Cancelled
        When ``cancel()`` turns true between blocks.
    """
    n = frames_in(total, fps, rate)
    step = max(1, int(block * fps / rate))
    peak = 0.0
    for first in range(0, n, step):
        if cancel is not None and cancel():
            raise Cancelled("recognition cancelled")
        count = min(step, n - first)
        a = min(total, frame_to_sample(first, fps, rate))
        b = min(total, frame_to_sample(first + count, fps, rate))
        rms = frame_rms(as_mono(read(a, b)), rate, fps, first, count, a)
        peak = max(peak, float(rms.max()) if len(rms) else 0.0)
    return peak


def reference_level(samples, rate: int, fps: float) -> float:
    """:func:`peak_frame_rms` of samples in memory (the whole sound)."""
    return peak_frame_rms(lambda a, b: samples[a:b], len(samples), rate, fps)
