"""Undoable edits of keyset and track files, and the history that holds them.

Every user action is an :class:`Edit`: applying it changes the typed view and
the lossless tree together, touching only the lines it must; reverting it
restores exactly what was there, so after any sequence of edits and undos the
file dumps byte-identical to the original.
"""

from __future__ import annotations

import math

from . import timing
from .blockfile import BLANK, Block, Line, block_style
from .lanes import EditError, EventLane, LaneChange, MarkLane
from .recognizer_links import Link, RecognizerConfig
from .track import SMOOTH_TYPES, Event, Keytrack, Mark, TrackFile, mark_problem

__all__ = [
    "Edit", "EditError", "History", "InsertEvent", "DeleteEvents", "MoveEvents", "SetEvents",
    "RetimeEvents", "InsertMark", "DeleteMarks", "MoveMarks", "ShiftRange", "ChangeFps",
    "ReplaceRange", "SetRecognizerConfig", "Compound",
]


# -- primitives ---------------------------------------------------------------
class _Insert:
    """Insert ``nodes`` into ``children`` at ``index``."""

    def __init__(self, children: list, index: int, nodes: list):
        self.children, self.index, self.nodes = children, index, nodes

    def apply(self):
        self.children[self.index:self.index] = self.nodes

    def revert(self):
        del self.children[self.index:self.index + len(self.nodes)]


class _Remove:
    def __init__(self, children: list, node):
        self.children, self.node, self.index = children, node, None

    def apply(self):
        self.index = next(i for i, c in enumerate(self.children) if c is self.node)
        del self.children[self.index]

    def revert(self):
        self.children.insert(self.index, self.node)


class _Rewrite:
    def __init__(self, line: Line, raw: str):
        self.line, self.raw, self.old = line, raw, None

    def apply(self):
        self.old = (self.line.raw, self.line.tokens, self.line.kind)
        fresh = Line(self.raw, "")
        self.line.raw, self.line.tokens, self.line.kind = fresh.raw, fresh.tokens, fresh.kind

    def revert(self):
        self.line.raw, self.line.tokens, self.line.kind = self.old


class _SetEol:
    def __init__(self, line: Line, eol: str):
        self.line, self.eol, self.old = line, eol, None

    def apply(self):
        self.old, self.line.eol = self.line.eol, self.eol

    def revert(self):
        self.line.eol = self.old


class _SetAttr:
    def __init__(self, obj, name: str, value):
        self.obj, self.name, self.value, self.old = obj, name, value, None

    def apply(self):
        self.old = getattr(self.obj, self.name)
        setattr(self.obj, self.name, self.value)

    def revert(self):
        setattr(self.obj, self.name, self.old)


# -- edits --------------------------------------------------------------------
class Edit:
    """An action that applies and reverts itself.  Subclasses implement
    :meth:`build`, calling :meth:`step` for each primitive; the recorded steps
    are replayed on redo."""

    label = "edit"

    def __init__(self):
        self._steps: list | None = None

    def build(self) -> None:  # pragma: no cover - abstract
        raise NotImplementedError

    def step(self, primitive):
        primitive.apply()
        self._steps.append(primitive)
        return primitive

    def apply(self) -> None:
        if self._steps is None:
            self._steps = []
            try:
                self.build()
            except Exception:
                self.revert()
                self._steps = None
                raise
        else:
            for s in self._steps:
                s.apply()

    def revert(self) -> None:
        for s in reversed(self._steps or ()):
            s.revert()


class Compound(Edit):
    def __init__(self, edits: list[Edit], label: str = "edits"):
        super().__init__()
        self.edits = list(edits)
        self.label = label

    def build(self):
        for e in self.edits:
            self.step(e)


class History:
    """Unlimited undo and redo, and whether the files differ from the last save."""

    def __init__(self):
        self.done: list[Edit] = []
        self.undone: list[Edit] = []
        self._saved: Edit | None = None

    def do(self, edit: Edit) -> Edit:
        edit.apply()
        self.done.append(edit)
        self.undone.clear()
        return edit

    def undo(self) -> Edit | None:
        if not self.done:
            return None
        edit = self.done.pop()
        edit.revert()
        self.undone.append(edit)
        return edit

    def redo(self) -> Edit | None:
        if not self.undone:
            return None
        edit = self.undone.pop()
        edit.apply()
        self.done.append(edit)
        return edit

    @property
    def dirty(self) -> bool:
        return (self.done[-1] if self.done else None) is not self._saved

    def mark_saved(self) -> None:
        self._saved = self.done[-1] if self.done else None


# -- helpers --------------------------------------------------------------------
def _check_frame(frame: float) -> float:
    frame = float(frame)
    if not math.isfinite(frame):
        raise EditError("a frame must be a finite number")
    if frame < 0:
        raise EditError("frames before 0 are outside the sound")
    return frame


def _check_value(value: float) -> float:
    value = float(value)
    if not math.isfinite(value):
        raise EditError("a value must be a finite number")
    return value


def _check_key(key: str) -> str:
    if not key or any(c.isspace() for c in key) or not key.isprintable():
        raise EditError(f"'{key}' is not a key name (one word of printable characters)")
    return key


def _check_smooth(smooth: str) -> str:
    if smooth not in SMOOTH_TYPES:
        raise EditError(f"smooth type must be one of {', '.join(SMOOTH_TYPES)}, not '{smooth}'")
    return smooth


def _add_block(edit: Edit, doc, words: list[str], index: int | None = None) -> Block:
    """Insert a new top-level block (``begin <words>`` .. ``end``), in the file's style."""
    eol = doc.eol()
    end = "end " + " ".join(words) if doc.end_style_repeats() else "end"
    block = Block(Line("begin " + " ".join(words), eol), [], Line(end, eol))
    top = doc.children
    if index is None:
        index = len(top)
    nodes: list = [block]
    prev = top[index - 1] if index > 0 else None
    nxt = top[index] if index < len(top) else None
    if prev is not None and not (prev.__class__ is Line and prev.kind == BLANK):
        nodes.insert(0, Line("", eol))
    if nxt is not None and not (nxt.__class__ is Line and nxt.kind == BLANK):
        nodes.append(Line("", eol))
    if nxt is None:
        last = doc.last_line()
        if last is not None and last.eol in ("", "\r"):
            if last.eol == "":  # keep the file without a final newline
                block.end.eol = ""
            edit.step(_SetEol(last, eol))
    edit.step(_Insert(top, index, nodes))
    return block


def _top_index_after_last(doc, kind: str) -> int | None:
    found = None
    for i, node in enumerate(doc.children):
        if isinstance(node, Block) and node.kind_name == kind:
            found = i + 1
    return found


def ensure_keytrack(edit: Edit, track: TrackFile, name: str) -> Keytrack:
    kt = track.keytrack(name)
    if kt is not None:
        return kt
    _check_key(name)
    block = _add_block(edit, track.doc, ["keytrack", name], _top_index_after_last(track.doc, "keytrack"))
    kt = Keytrack(name, block)
    edit.step(_SetAttr(track, "keytracks", track.keytracks + [kt]))
    return kt


def ensure_marktrack(edit: Edit, track: TrackFile) -> MarkLane:
    if track.marktrack is None:
        index = None
        for i, node in enumerate(track.doc.children):
            if isinstance(node, Block) and node.kind_name == "keytrack":
                index = i
                break
        block = _add_block(edit, track.doc, ["marktrack"], index)
        edit.step(_SetAttr(track, "marktrack", block))
    return MarkLane(track)


def _fmt(frame: float) -> str:
    return timing.format_frame(frame)


# -- event edits ------------------------------------------------------------------
class InsertEvent(Edit):
    """Insert an event; an event already on that frame is replaced (its line is
    rewritten) unless ``replace`` is false.  Creates the keytrack when absent."""

    def __init__(self, track: TrackFile, keytrack: str, frame: float, key: str,
                 smooth: str = "flat", value: float = 1.0, *, replace: bool = True):
        super().__init__()
        self.track, self.keytrack = track, keytrack
        self.frame = _check_frame(frame)
        self.key = _check_key(key)
        self.smooth = _check_smooth(smooth)
        self.value = _check_value(value)
        self.replace = replace
        self.label = f"insert {key} at {_fmt(self.frame)}"

    def build(self):
        kt = ensure_keytrack(self, self.track, self.keytrack)
        old = kt.event_at(self.frame)
        lane = EventLane(kt)
        if old is not None:
            if not self.replace:
                raise EditError(f"frame {_fmt(self.frame)} already has an event")
            self.step(LaneChange(self.track.doc, lane, changes=[
                (old, {"key": self.key, "smooth": self.smooth, "value": self.value})]))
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
    """Move events by ``delta`` frames (refused onto an occupied frame)."""

    def __init__(self, track, keytrack, events, delta: float):
        super().__init__(track, keytrack, events)
        self.delta = delta
        self.label = f"move {len(self.events)} event(s) by {_fmt(delta)}"

    def build(self):
        changes = [(e, {"frame": _check_frame(e.frame + self.delta)}) for e in self.events]
        self.step(LaneChange(self.track.doc, self.lane(), changes=changes))


class RetimeEvents(_KeytrackEdit):
    """Give each of ``events`` the frame at the same place in ``frames``."""

    def __init__(self, track, keytrack, events, frames):
        super().__init__(track, keytrack, events)
        self.frames = [_check_frame(f) for f in frames]
        if len(self.frames) != len(self.events):
            raise EditError("one new frame is needed per event")
        self.label = f"retime {len(self.events)} event(s)"

    def build(self):
        changes = [(e, {"frame": f}) for e, f in zip(self.events, self.frames, strict=True)
                   if f != e.frame]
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
        self.track, self.frame, self.char = track, _check_frame(frame), char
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
        changes = [(m, {"frame": _check_frame(m.frame + self.delta)}) for m in self.marks]
        self.step(LaneChange(self.track.doc, MarkLane(self.track), changes=changes))


# -- whole-track edits -----------------------------------------------------------------
class ShiftRange(Edit):
    """Shift every event and mark with ``start <= frame <= end`` by ``delta``."""

    def __init__(self, track: TrackFile, delta: float, start: float | None = None,
                 end: float | None = None, *, keytracks: list[str] | None = None,
                 marks: bool = True):
        super().__init__()
        self.track, self.delta = track, delta
        self.start = -math.inf if start is None else start
        self.end = math.inf if end is None else end
        self.keytracks, self.marks = keytracks, marks
        self.label = f"shift by {_fmt(delta)}"

    def build(self):
        for kt in self.track.keytracks:
            if self.keytracks is not None and kt.name not in self.keytracks:
                continue
            evs = kt.events_between(self.start, self.end)
            if evs:
                changes = [(e, {"frame": _check_frame(e.frame + self.delta)}) for e in evs]
                self.step(LaneChange(self.track.doc, EventLane(kt), changes=changes))
        if self.marks and self.track.marktrack is not None:
            ms = self.track.marks_between(self.start, self.end)
            if ms:
                changes = [(m, {"frame": _check_frame(m.frame + self.delta)}) for m in ms]
                self.step(LaneChange(self.track.doc, MarkLane(self.track), changes=changes))


class ChangeFps(Edit):
    """Change the frame rate, keeping the frame numbers (``keep="frames"``: the
    sync moves) or the moments in the sound (``keep="time"``: every frame is
    retimed; rounded to whole frames unless ``whole_frames`` is false)."""

    def __init__(self, track: TrackFile, fps: float, keep: str = "frames", *,
                 whole_frames: bool = True):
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
        text = timing.format_frame(self.fps)
        if track.fps_line is not None:
            self.step(_Rewrite(track.fps_line, track.fps_line.with_token(1, text)))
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
                    raise EditError(
                        f"keytrack '{kt.name}': two events would land on one frame ({exc}); "
                        "keep fractional frames instead to keep every event") from None
        if track.marks:
            changes = [(m, {"frame": self._retime(m.frame, ratio)}) for m in track.marks]
            changes = [(m, f) for m, f in changes if f["frame"] != m.frame]
            if changes:
                self.step(LaneChange(track.doc, MarkLane(track), changes=changes))


class ReplaceRange(Edit):
    """Replace every event of ``keytrack`` with ``start <= frame <= end`` by
    ``events`` ((frame, key, smooth, value) tuples), and, when ``marks`` is given,
    every mark there by ``marks`` ((frame, char)).  What recognizers apply."""

    def __init__(self, track: TrackFile, keytrack: str, start: float, end: float,
                 events, marks=None, label: str = "replace range"):
        super().__init__()
        self.track, self.keytrack, self.start, self.end = track, keytrack, start, end
        self.new_events = [Event(_check_frame(f), _check_key(k), _check_smooth(s), _check_value(v))
                           for f, k, s, v in events]
        self.new_marks = None if marks is None else [(_check_frame(f), c) for f, c in marks]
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
        last = None
        for tokens in wanted:
            line = existing.get((tokens[0], tokens[1]))
            if line is not None and id(line) not in keep:
                keep.add(id(line))
                if line.tokens != tokens:
                    self.step(_Rewrite(line, line.with_tokens_from(2, tokens[2:], sep)))
                last = line
                continue
            new = Line(indent + sep.join(tokens), doc.eol())
            if last is not None:
                index = next(i for i, c in enumerate(block.children) if c is last) + 1
            else:
                index = len(block.children)
            self.step(_Insert(block.children, index, [new]))
            last = new
        for line in existing.values():
            if id(line) not in keep:
                self.step(_Remove(block.children, line))
        config = RecognizerConfig(self.name, dict(self.settings), list(self.links), block)
        configs = [r for r in self.file.recognizers if r.name != self.name] + [config]
        self.step(_SetAttr(self.file, "recognizers", configs))

