"""Edits of a whole track or file: shift a range, change fps, replace a range
(what recognizers apply), write a recognizer's configuration."""

from __future__ import annotations

import math

from . import timing
from .blockfile import Line, block_style
from .edit_base import (
    Edit,
    EditError,
    _add_block,
    _check_frame,
    _check_key,
    _check_smooth,
    _check_value,
    _fmt,
    _Insert,
    _Remove,
    _Rewrite,
    _SetAttr,
    ensure_keytrack,
    ensure_marktrack,
    keep_order,
)
from .lanes import EventLane, LaneChange, MarkLane
from .recognizer_links import Link, RecognizerConfig
from .text import mark_problem
from .track import Event, Mark, TrackFile

__all__ = [
    "ShiftRange",
    "ChangeFps",
    "FramesCollide",
    "ReplaceRange",
    "ReplaceMarks",
    "SetRecognizerConfig",
]


# -- whole-track edits -----------------------------------------------------------------
class ShiftRange(Edit):
    """Shift every event and mark with ``start <= frame <= end`` by ``delta``,
    as one block: every keytrack's events keep their order (none passes or
    lands on an event outside the range).  A shift that would is refused (the
    default: the message says how far it could go) or, with ``clamp``,
    clamped: the block stops next to the first event outside it, by the same
    amount in every keytrack and for the marks, and :attr:`stopped` says so.
    A shift that moves nothing (an empty range, a delta of 0) is refused.
    Marks may share frames, so they do not stop the block.  :attr:`moved_by`
    is the delta applied."""

    def __init__(
        self,
        track: TrackFile,
        delta: float,
        start: float | None = None,
        end: float | None = None,
        *,
        keytracks: list[str] | None = None,
        marks: bool = True,
        clamp: bool = False,
    ):
        super().__init__()
        self.track, self.delta = track, delta
        self.start = -math.inf if start is None else start
        self.end = math.inf if end is None else end
        self.keytracks, self.marks, self.clamp = keytracks, marks, clamp
        self.moved_by: float = delta
        self.stopped: str | None = None
        self.label = f"shift by {_fmt(delta)}"

    def _where(self) -> str:
        if self.start == -math.inf and self.end == math.inf:
            return "in the track"
        if self.end == math.inf:
            return f"from frame {_fmt(self.start)} on"
        if self.start == -math.inf:
            return f"up to frame {_fmt(self.end)}"
        return f"between frames {_fmt(self.start)} and {_fmt(self.end)}"

    def build(self):
        fps = self.track.fps
        lanes = []
        for kt in self.track.keytracks:
            if self.keytracks is not None and kt.name not in self.keytracks:
                continue
            evs = kt.events_between(self.start, self.end)
            if evs:
                lanes.append((kt, evs))
        ms = []
        if self.marks and self.track.marktrack is not None:
            ms = self.track.marks_between(self.start, self.end)
        if not lanes and not ms:
            what = "event or mark" if self.marks else "event"
            raise EditError(f"no {what} {self._where()}: nothing to shift")
        if self.delta == 0:
            raise EditError("a shift by 0 frames changes nothing")
        delta, stopped = self.delta, None
        for kt, evs in lanes:  # the block moves by the least room of any keytrack
            room, stop = keep_order(kt, evs, self.delta, clamp=self.clamp)
            if abs(room) < abs(delta):
                delta, stopped = room, f"{stop} in keytrack '{kt.name}'"
        self.moved_by, self.stopped = delta, stopped
        if stopped is not None:
            self.label = f"shift by {_fmt(delta)}, not {_fmt(self.delta)}: {stopped}"
        for kt, evs in lanes:
            changes = [(e, {"frame": _check_frame(e.frame + delta, fps)}) for e in evs]
            self.step(LaneChange(self.track.doc, EventLane(kt), changes=changes))
        if ms:
            changes = [(m, {"frame": _check_frame(m.frame + delta, fps)}) for m in ms]
            self.step(LaneChange(self.track.doc, MarkLane(self.track), changes=changes))


class FramesCollide(EditError):
    """A retime that would put two events of a keytrack on one frame."""


class ChangeFps(Edit):
    """Change the frame rate, keeping the frame numbers (``keep="frames"``: the
    sync moves) or the moments in the sound (``keep="time"``: every frame is
    retimed; rounded to whole frames unless ``whole_frames`` is false)."""

    def __init__(
        self, track: TrackFile, fps: float, keep: str = "frames", *, whole_frames: bool = True
    ):
        super().__init__()
        if keep not in ("frames", "time"):
            raise EditError("keep must be 'frames' or 'time'")
        try:
            self.fps = timing.check_fps(fps)
        except ValueError as exc:
            raise EditError(str(exc)) from None
        self.track, self.keep, self.whole = track, keep, whole_frames
        self.label = f"fps {_fmt(self.fps)} ({'keeping ' + keep})"

    def _retime(self, frame: float, ratio: float) -> float:
        f = frame * ratio
        if self.whole:
            return float(round(f))
        f = round(f, 3)
        return float(round(f)) if abs(f - round(f)) < 1e-6 else f

    def build(self):
        track, old = self.track, self.track.fps
        if track.fps_line is not None and old == self.fps:
            raise EditError(f"the track is already at {_fmt(old)} fps: nothing to change")
        text = timing.format_frame(self.fps)
        if track.fps_line is not None:
            self.step(_Rewrite(track.fps_line, track.fps_line.with_token(1, text)))
        elif track.bad_fps_line is not None:  # an unusable fps line: it gets the new rate
            line = track.bad_fps_line
            self.step(_Rewrite(line, line.with_tokens_from(1, [text])))
            self.step(_SetAttr(track, "fps_line", line))
            self.step(_SetAttr(track, "bad_fps_line", None))
        else:
            doc = track.doc
            index = 0
            if track.sound_line is not None:
                index = next(i for i, c in enumerate(doc.children) if c is track.sound_line) + 1
            indent, sep = block_style(doc, doc.children, None)
            line = Line(f"fps{sep}{text}", doc.eol())
            self.step(_Insert(doc.children, index, [line]))
            self.step(_SetAttr(track, "fps_line", line))
        self.step(_SetAttr(track, "fps", self.fps))
        if self.keep == "frames":
            _check_frames_fit(track, self.fps)
        if self.keep == "frames" or self.fps == old:
            return
        ratio = self.fps / old
        for kt in track.keytracks:
            changes = [(e, {"frame": self._retime(e.frame, ratio)}) for e in kt.events]
            changes = [(e, f) for e, f in changes if f["frame"] != e.frame]
            if changes:
                try:
                    self.step(LaneChange(track.doc, EventLane(kt), changes=changes))
                except EditError as exc:
                    raise FramesCollide(
                        f"keytrack '{kt.name}': two events would land on one frame ({exc}) "
                        "when rounded to whole frames (at fractional frames they stay apart)"
                    ) from None
        if track.marks:
            changes = [(m, {"frame": self._retime(m.frame, ratio)}) for m in track.marks]
            changes = [(m, f) for m, f in changes if f["frame"] != m.frame]
            if changes:
                self.step(LaneChange(track.doc, MarkLane(track), changes=changes))


def _check_frames_fit(track: TrackFile, fps: float) -> None:
    """Refuse a frame rate at which the track's frames would pass the accepted
    range (they would not read back)."""
    ends = [kt.frames[-1] for kt in track.keytracks if kt.frames]
    if track.mark_frames:
        ends.append(track.mark_frames[-1])
    if ends:
        problem = timing.frame_problem(max(ends), fps)
        if problem:
            raise EditError(f"at {fps:g} fps the last frame would be out of range: {problem}")


class ReplaceRange(Edit):
    """Replace every event of ``keytrack`` with ``start <= frame <= end`` by
    ``events`` ((frame, key, smooth, value) tuples), and, when ``marks`` is given,
    every mark there by ``marks`` ((frame, char)).  What recognizers apply."""

    def __init__(
        self,
        track: TrackFile,
        keytrack: str,
        start: float,
        end: float,
        events,
        marks=None,
        label: str = "replace range",
    ):
        super().__init__()
        self.track, self.keytrack, self.start, self.end = track, keytrack, start, end
        self.new_events = [
            Event(_check_frame(f, track.fps), _check_key(k), _check_smooth(s), _check_value(v))
            for f, k, s, v in events
        ]
        self.new_marks = (
            None if marks is None else [(_check_frame(f, track.fps), c) for f, c in marks]
        )
        for _, c in self.new_marks or ():
            if mark_problem(c):
                raise EditError(mark_problem(c))
        self.label = label

    def build(self):
        kt = ensure_keytrack(self, self.track, self.keytrack)
        old = kt.events_between(self.start, self.end)
        self.step(LaneChange(self.track.doc, EventLane(kt), removes=old, adds=self.new_events))
        if self.new_marks is not None:
            lane = ensure_marktrack(self, self.track)
            old_marks = self.track.marks_between(self.start, self.end)
            adds = [Mark(f, c) for f, c in self.new_marks]
            self.step(LaneChange(self.track.doc, lane, removes=old_marks, adds=adds))


class SetRecognizerConfig(Edit):
    """Write a ``begin recognizer <name>`` block with these settings and links
    (replacing its ``set`` and ``link`` lines, keeping the rest)."""

    def __init__(self, file, name: str, settings: dict[str, str], links: list[Link]):
        super().__init__()
        self.file, self.name = file, _check_key(name)
        self.settings = {str(k): str(v) for k, v in settings.items()}
        self.links = list(links)
        for k, v in self.settings.items():
            _check_key(k)
            if not v.strip() or not v.isprintable():
                raise EditError(f"setting '{k}' needs a printable value")
        self.label = f"configure recognizer {name}"

    def build(self):
        doc = self.file.doc
        old = next((r for r in self.file.recognizers if r.name == self.name), None)
        block = old.block if old is not None else None
        if block is None:
            block = _add_block(self, doc, ["recognizer", self.name])
        wanted = [["set", k, v] for k, v in self.settings.items()]
        wanted += [["link", lk.target, lk.keyset, lk.key] for lk in self.links]
        existing = {}
        for child in block.children:
            t = getattr(child, "tokens", None)
            if t and t[0] in ("set", "link") and len(t) >= 2:
                existing.setdefault((t[0], t[1]), child)
        indent, sep = block_style(doc, block.children, block)
        keep = set()
        for tokens in wanted:
            line = existing.get((tokens[0], tokens[1]))
            if line is not None and id(line) not in keep:
                keep.add(id(line))
                if line.tokens != tokens:
                    self.step(_Rewrite(line, line.with_tokens_from(2, tokens[2:], sep)))
                continue
            new = Line(indent + sep.join(tokens), doc.eol())
            self.step(_Insert(block.children, _place(block.children, tokens[0]), [new]))
        for line in existing.values():
            if id(line) not in keep:
                self.step(_Remove(block.children, line))
        config = RecognizerConfig(self.name, dict(self.settings), list(self.links), block)
        configs = [r for r in self.file.recognizers if r.name != self.name] + [config]
        self.step(_SetAttr(self.file, "recognizers", configs))


def _place(children: list, word: str) -> int:
    """Where a new ``set`` or ``link`` line goes in a recognizer block: a ``set`` after
    the last ``set`` (else before the first ``link``), a ``link`` after the last
    ``link`` (else after the last ``set``); else at the end of the block."""

    def lines_of(kind):
        return [
            i for i, c in enumerate(children) if (getattr(c, "tokens", None) or [None])[0] == kind
        ]

    sets, links = lines_of("set"), lines_of("link")
    if word == "set":
        if sets:
            return sets[-1] + 1
        return links[0] if links else len(children)
    if links:
        return links[-1] + 1
    return sets[-1] + 1 if sets else len(children)


class ReplaceMarks(Edit):
    """Replace every mark with ``start <= frame <= end`` by ``marks`` ((frame,
    char)); the marktrack is created when absent.  What an import of words or
    labels alone applies."""

    def __init__(self, track: TrackFile, start: float, end: float, marks, label="replace marks"):
        super().__init__()
        self.track, self.start, self.end = track, start, end
        self.new_marks = [(_check_frame(f), c) for f, c in marks]
        for _, c in self.new_marks:
            if mark_problem(c):
                raise EditError(mark_problem(c))
        self.label = label

    def build(self):
        lane = ensure_marktrack(self, self.track)
        old = self.track.marks_between(self.start, self.end)
        adds = [Mark(f, c) for f, c in self.new_marks]
        self.step(LaneChange(self.track.doc, lane, removes=old, adds=adds))
