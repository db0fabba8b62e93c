"""Undoable edits of keyset and track files, and the history that holds them.

Every user action is an :class:`Edit`: applying it changes the typed view and
the lossless tree together, touching only the lines it must; reverting it
restores exactly what was there, so after any sequence of edits and undos the
file dumps byte-identical to the original.  This module holds the event and
mark edits and re-exports the rest (:mod:`.edit_base`, :mod:`.range_edits`).
"""

from __future__ import annotations

from .edit_base import (
    Compound,
    Edit,
    EditError,
    History,
    _check_frame,
    _check_key,
    _check_smooth,
    _check_value,
    _fmt,
    describe,
    ensure_keytrack,
    ensure_marktrack,
    keep_order,
)
from .lanes import EventLane, LaneChange, MarkLane
from .range_edits import ChangeFps, FramesCollide, ReplaceRange, SetRecognizerConfig, ShiftRange
from .text import mark_problem
from .track import Event, Mark, TrackFile

__all__ = [
    "Edit",
    "EditError",
    "History",
    "InsertEvent",
    "DeleteEvents",
    "MoveEvents",
    "SetEvents",
    "RetimeEvents",
    "InsertMark",
    "DeleteMarks",
    "MoveMarks",
    "RetimeMarks",
    "ShiftRange",
    "ChangeFps",
    "FramesCollide",
    "ReplaceRange",
    "SetRecognizerConfig",
    "Compound",
    "ensure_keytrack",
    "ensure_marktrack",
    "DeleteEvent",
    "MoveEvent",
    "SetEventKey",
    "SetEventSmooth",
    "SetEventValue",
    "DeleteMark",
    "MoveMark",
]


# -- event edits ------------------------------------------------------------------
class InsertEvent(Edit):
    """Insert an event; the keytrack is created when absent.  An event already
    on that frame is replaced (its line is rewritten, and :attr:`replaced`
    holds a copy of it as it was, for the caller to say what it replaced: the
    label stays "insert KEY at FRAME") when ``replace`` is true, the default
    (the editor's insert keys); refused when it is false (``event add``
    without ``--replace``)."""

    def __init__(
        self,
        track: TrackFile,
        keytrack: str,
        frame: float,
        key: str,
        smooth: str = "flat",
        value: float = 1.0,
        *,
        replace: bool = True,
    ):
        super().__init__()
        self.track, self.keytrack = track, keytrack
        self.frame = _check_frame(frame, track.fps)
        self.key = _check_key(key)
        self.smooth = _check_smooth(smooth)
        self.value = _check_value(value)
        self.replace = replace
        self.replaced: Event | None = None
        self.label = f"insert {key} at {_fmt(self.frame)}"

    def build(self):
        kt = ensure_keytrack(self, self.track, self.keytrack)
        old = kt.event_at(self.frame)
        lane = EventLane(kt)
        if old is not None:
            if not self.replace:
                raise EditError(f"frame {_fmt(self.frame)} already holds {describe(old)}")
            self.replaced = Event(old.frame, old.key, old.smooth, old.value)
            self.step(
                LaneChange(
                    self.track.doc,
                    lane,
                    changes=[(old, {"key": self.key, "smooth": self.smooth, "value": self.value})],
                )
            )
        else:
            ev = Event(self.frame, self.key, self.smooth, self.value)
            self.step(LaneChange(self.track.doc, lane, adds=[ev]))


class _KeytrackEdit(Edit):
    def __init__(self, track: TrackFile, keytrack: str, events):
        super().__init__()
        self.track, self.keytrack = track, keytrack
        self.events = list(events)
        if not self.events:
            raise EditError("no event there")

    def lane(self) -> EventLane:
        kt = self.track.keytrack(self.keytrack)
        if kt is None:
            raise EditError(f"no keytrack '{self.keytrack}'")
        return EventLane(kt)


class DeleteEvents(_KeytrackEdit):
    def build(self):
        n = len(self.events)
        self.label = f"delete {n} event{'s' if n != 1 else ''}"
        self.step(LaneChange(self.track.doc, self.lane(), removes=self.events))


class MoveEvents(_KeytrackEdit):
    """Move events together by ``delta`` frames, keeping the keytrack's order:
    no event passes or lands on one that stays.  A move that would is refused
    (the default: the message names the event in the way and how far the move
    could go) or, with ``clamp``, clamped: the events stop next to the
    neighbour and :attr:`stopped` says so (``"stopped at 13: event at 12"``).
    A move that cannot move at all, or by 0, is refused.  :attr:`moved_by` is
    the delta applied: a caller that moves the playhead or a selection with
    the events moves it by that, not by ``delta``."""

    def __init__(self, track, keytrack, events, delta: float, *, clamp: bool = False):
        super().__init__(track, keytrack, events)
        self.delta, self.clamp = delta, clamp
        self.moved_by: float = delta
        self.stopped: str | None = None
        self.label = self._label()

    def _label(self) -> str:
        text = f"move {len(self.events)} event(s) by {_fmt(self.moved_by)}"
        return text if self.stopped is None else f"{text}, {self.stopped}"

    def build(self):
        fps = self.track.fps
        lane = self.lane()
        self.moved_by, self.stopped = keep_order(lane.kt, self.events, self.delta, clamp=self.clamp)
        self.label = self._label()
        delta = self.moved_by
        changes = [(e, {"frame": _check_frame(e.frame + delta, fps)}) for e in self.events]
        self.step(LaneChange(self.track.doc, lane, changes=changes))


class RetimeEvents(_KeytrackEdit):
    """Give each of ``events`` the frame at the same place in ``frames`` (an
    explicit retime, e.g. a stretch: it may change the events' order, but
    never lands one on a frame another event keeps)."""

    def __init__(self, track, keytrack, events, frames):
        super().__init__(track, keytrack, events)
        self.frames = [_check_frame(f, track.fps) for f in frames]
        if len(self.frames) != len(self.events):
            raise EditError("one new frame is needed per event")
        self.label = f"retime {len(self.events)} event(s)"

    def build(self):
        changes = [
            (e, {"frame": f}) for e, f in zip(self.events, self.frames, strict=True) if f != e.frame
        ]
        self.step(LaneChange(self.track.doc, self.lane(), changes=changes))


class SetEvents(_KeytrackEdit):
    """Set ``key``, ``smooth`` and/or ``value`` of events (``value`` may be a
    function of the old value, for nudges)."""

    def __init__(self, track, keytrack, events, *, key=None, smooth=None, value=None):
        super().__init__(track, keytrack, events)
        self.fields = {}
        if key is not None:
            self.fields["key"] = _check_key(key)
        if smooth is not None:
            self.fields["smooth"] = _check_smooth(smooth)
        self.value = value
        what = ", ".join(list(self.fields) + (["value"] if value is not None else []))
        self.label = f"set {what}"

    def build(self):
        changes = []
        for e in self.events:
            fields = dict(self.fields)
            if self.value is not None:
                v = self.value(e.value) if callable(self.value) else self.value
                fields["value"] = _check_value(round(v, 6))
            changes.append((e, fields))
        self.step(LaneChange(self.track.doc, self.lane(), changes=changes))


# -- mark edits ---------------------------------------------------------------------
class InsertMark(Edit):
    def __init__(self, track: TrackFile, frame: float, char: str):
        super().__init__()
        problem = mark_problem(char)
        if problem:
            raise EditError(problem)
        self.track, self.frame, self.char = track, _check_frame(frame, track.fps), char
        self.label = f"mark {char} at {_fmt(self.frame)}"

    def build(self):
        lane = ensure_marktrack(self, self.track)
        self.step(LaneChange(self.track.doc, lane, adds=[Mark(self.frame, self.char)]))


class DeleteMarks(Edit):
    def __init__(self, track: TrackFile, marks):
        super().__init__()
        self.track, self.marks = track, list(marks)
        if not self.marks:
            raise EditError("no mark there")
        self.label = f"delete {len(self.marks)} mark(s)"

    def build(self):
        self.step(LaneChange(self.track.doc, MarkLane(self.track), removes=self.marks))


class MoveMarks(Edit):
    def __init__(self, track: TrackFile, marks, delta: float):
        super().__init__()
        self.track, self.marks, self.delta = track, list(marks), delta
        if not self.marks:
            raise EditError("no mark there")
        self.label = f"move {len(self.marks)} mark(s) by {_fmt(delta)}"

    def build(self):
        fps = self.track.fps
        changes = [(m, {"frame": _check_frame(m.frame + self.delta, fps)}) for m in self.marks]
        self.step(LaneChange(self.track.doc, MarkLane(self.track), changes=changes))


class RetimeMarks(Edit):
    """Give each of ``marks`` the frame at the same place in ``frames``."""

    def __init__(self, track: TrackFile, marks, frames):
        super().__init__()
        self.track, self.marks = track, list(marks)
        self.frames = [_check_frame(f, track.fps) for f in frames]
        if not self.marks:
            raise EditError("no mark there")
        if len(self.frames) != len(self.marks):
            raise EditError("one new frame is needed per mark")
        self.label = f"retime {len(self.marks)} mark(s)"

    def build(self):
        changes = [
            (m, {"frame": f}) for m, f in zip(self.marks, self.frames, strict=True) if f != m.frame
        ]
        self.step(LaneChange(self.track.doc, MarkLane(self.track), changes=changes))


# -- one-item forms (the names of docs/model-api.md) --------------------------------
def DeleteEvent(track: TrackFile, keytrack: str, event: Event) -> DeleteEvents:
    """Delete one event."""
    return DeleteEvents(track, keytrack, [event])


def MoveEvent(
    track: TrackFile, keytrack: str, event: Event, frame: float, *, clamp: bool = False
) -> MoveEvents:
    """Move one event to ``frame``, keeping the keytrack's order (see :class:`MoveEvents`)."""
    return MoveEvents(track, keytrack, [event], frame - event.frame, clamp=clamp)


def SetEventKey(track: TrackFile, keytrack: str, event: Event, key: str) -> SetEvents:
    """Give one event another key."""
    return SetEvents(track, keytrack, [event], key=key)


def SetEventSmooth(track: TrackFile, keytrack: str, event: Event, smooth: str) -> SetEvents:
    """Give one event another smooth type (of its incoming transition)."""
    return SetEvents(track, keytrack, [event], smooth=smooth)


def SetEventValue(track: TrackFile, keytrack: str, event: Event, value: float) -> SetEvents:
    """Give one event another value."""
    return SetEvents(track, keytrack, [event], value=value)


def DeleteMark(track: TrackFile, mark: Mark) -> DeleteMarks:
    """Delete one mark."""
    return DeleteMarks(track, [mark])


def MoveMark(track: TrackFile, mark: Mark, frame: float) -> RetimeMarks:
    """Move one mark to ``frame``."""
    return RetimeMarks(track, [mark], [frame])
