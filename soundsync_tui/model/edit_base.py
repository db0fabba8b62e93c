"""The machinery of undoable edits: primitives that change the tree and views
and revert exactly, :class:`Edit` (records its steps, replays them on redo),
:class:`Compound`, :class:`History`, and the checks edits share."""

from __future__ import annotations

import math

from . import timing
from .blockfile import BLANK, Block, Line
from .lanes import EditError, MarkLane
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
