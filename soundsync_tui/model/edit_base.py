"""The machinery of undoable edits: primitives that change the tree and views
and revert exactly, :class:`Edit` (records its steps, replays them on redo),
:class:`Compound`, :class:`History`, and the checks edits share."""

from __future__ import annotations

import math
from bisect import bisect_left, bisect_right

from . import timing
from .blockfile import BLANK, Block, Line
from .lanes import EditError, LaneChange, MarkLane
from .numbers import format_value, value_problem
from .track import SMOOTH_TYPES, Keytrack, TrackFile

__all__ = ["Edit", "EditError", "Compound", "History", "ensure_keytrack", "ensure_marktrack"]


# -- primitives ---------------------------------------------------------------
class _Insert:
    """Insert ``nodes`` into ``children`` at ``index``."""

    def __init__(self, children: list, index: int, nodes: list):
        self.children, self.index, self.nodes = children, index, nodes

    def apply(self):
        self.children[self.index : self.index] = self.nodes

    def revert(self):
        del self.children[self.index : self.index + len(self.nodes)]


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


# -- reading back ----------------------------------------------------------------
def _swallowing(children: list, index: int) -> Block | None:
    """The block without an ``end`` that a line at ``index`` of ``children``
    would be read into (it takes every line after it), or ``None``."""
    if index > 0:
        prev = children[index - 1]
        if prev.__class__ is Block and prev.end is None:
            return prev
    return None


def _refuse_swallowed(block: Block) -> None:
    raise EditError(
        f"'begin {' '.join(block.words)}' (line {block.begin.lineno}) has no end, so a line "
        "written after it would be read back as part of it; add its 'end' line first"
    )


def _check_reads_back(primitive) -> None:
    """Refuse a step whose new or moved lines would not read back where the
    edit put them: after a block that is never closed (a file with errors)."""
    if primitive.__class__ is _Insert:
        block = _swallowing(primitive.children, primitive.index)
        if block is not None:
            _refuse_swallowed(block)
    elif primitive.__class__ is LaneChange:
        if not any(d.code == "unclosed-block" for d in primitive.doc.diagnostics):
            return  # the usual file: every block is closed
        placed = {id(item.line) for item in primitive.adds}
        placed.update(id(item.line) for item, fields in primitive.changes if "frame" in fields)
        if not placed:
            return
        children = primitive.lane.block.children
        for i, child in enumerate(children):
            if id(child) in placed:
                block = _swallowing(children, i)
                if block is not None:
                    _refuse_swallowed(block)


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
        _check_reads_back(primitive)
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
def _check_frame(frame: float, fps: float | None = None) -> float:
    """``frame`` as a float, refused when not finite, before 0, or (with the
    track's ``fps``) past the accepted range (:func:`~.timing.frame_problem`)."""
    frame = float(frame)
    if not math.isfinite(frame):
        raise EditError("a frame must be a finite number")
    if frame < 0:
        raise EditError("frames before 0 are outside the sound")
    if fps is not None:
        problem = timing.frame_problem(frame, fps)
        if problem:
            raise EditError(problem)
    return frame


def _check_value(value: float) -> float:
    value = float(value)
    if not math.isfinite(value):
        raise EditError("a value must be a finite number")
    problem = value_problem(value)
    if problem:
        raise EditError(problem)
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
                assert block.end is not None  # a new block has its end line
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
    block = _add_block(
        edit, track.doc, ["keytrack", name], _top_index_after_last(track.doc, "keytrack")
    )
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


def describe(event) -> str:
    """An event's content as the file says it (``closed linear 1.0``)."""
    return f"{event.key} {event.smooth} {format_value(event.value)}"


def keep_order(kt: Keytrack, events: list, delta: float, *, clamp: bool = False):
    """How far ``events`` of ``kt`` can move together by ``delta`` without one
    of them passing or landing on an event that stays: ``(moved_by, stop)``,
    where ``stop`` says why a clamped move stopped short (``"stopped at 13:
    event at 12"``), else ``None``.  :class:`EditError` when they cannot move
    at all, or (``clamp`` false) not the whole way."""
    if delta == 0:
        raise EditError("a move by 0 frames changes nothing")
    frames, items = kt.frames, kt.events
    moved = {id(e) for e in events}
    room, mover, blocker = abs(delta), None, None
    for e in events:
        if delta > 0:
            i = bisect_right(frames, e.frame)
            if i == len(items) or id(items[i]) in moved:
                continue  # the last event, or the next one moves too (its room is less)
            if e.frame + delta < items[i].frame:
                continue  # stays before it (a fractional move may come near)
            gap = items[i].frame - 1 - e.frame
        else:
            i = bisect_left(frames, e.frame) - 1
            if i < 0 or id(items[i]) in moved:
                continue
            if e.frame + delta > items[i].frame:
                continue
            gap = e.frame - (items[i].frame + 1)
        if gap < room:
            room, mover, blocker = gap, e, items[i]
    if blocker is None:
        return delta, None
    assert mover is not None  # set with the blocker
    direction = "later" if delta > 0 else "earlier"
    stop = blocker.frame - 1 if delta > 0 else blocker.frame + 1
    if room <= 0:
        raise EditError(
            f"the event at {_fmt(mover.frame)} cannot move {direction}: the event at "
            f"{_fmt(blocker.frame)} ({describe(blocker)}) is next to it, and a move never "
            "passes another event"
        )
    moved_by = room if delta > 0 else -room
    if not clamp:
        raise EditError(
            f"the event at {_fmt(mover.frame)} cannot move to {_fmt(mover.frame + delta)}: "
            f"the event at {_fmt(blocker.frame)} ({describe(blocker)}) is in the way; a move "
            f"never passes another event, so it can go as far as {_fmt(stop)} "
            f"(a move by {_fmt(moved_by)})"
        )
    return moved_by, f"stopped at {_fmt(stop)}: event at {_fmt(blocker.frame)}"
