"""Sorted items bound to lines of a block: the events of a keytrack, the marks
of a marktrack.  :class:`LaneChange` adds, removes and rewrites items, keeps
the view sorted and the tree in step, touching only the lines it must, and
reverts exactly (it restores what it saved)."""

from __future__ import annotations

from bisect import bisect_left, bisect_right

from .blockfile import Line, block_style
from .numbers import format_value
from .timing import format_frame
from .track import Event, Keytrack, Mark, TrackFile


def _as_written(name: str, value):
    """``value`` as it reads back from the text a new line writes for it
    (frames to 3 decimals, values to 4), so view and file always agree."""
    if name == "frame":
        return float(format_frame(value))
    if name == "value":
        return float(format_value(value))
    return value


class EditError(ValueError):
    """An edit that cannot be made (the message says why, for a person)."""


class EventLane:
    """Adapter for a keytrack's events."""

    fields = ("frame", "key", "smooth", "value")
    command = "event"

    def __init__(self, kt: Keytrack):
        self.kt = kt
        self.block = kt.block

    def items(self) -> list:
        return self.kt.events

    def frames(self) -> list:
        return self.kt.frames

    def set_items(self, items: list) -> None:
        self.kt.events = items
        self.kt.frames = [e.frame for e in items]

    @staticmethod
    def tokens(e: Event) -> list[str]:
        return ["event", format_frame(e.frame), e.key, e.smooth, format_value(e.value)]

    @staticmethod
    def token_of(e: Event, name: str) -> tuple[int, str]:
        if name == "frame":
            return 1, format_frame(e.frame)
        if name == "key":
            return 2, e.key
        if name == "smooth":
            return 3, e.smooth
        return 4, format_value(e.value)

    unique_frames = True


class MarkLane:
    """Adapter for a track's marks (several marks may share a frame)."""

    fields = ("frame", "char")
    command = "mark"
    unique_frames = False

    def __init__(self, track: TrackFile):
        self.track = track
        self.block = track.marktrack

    def items(self) -> list:
        return self.track.marks

    def frames(self) -> list:
        return self.track.mark_frames

    def set_items(self, items: list) -> None:
        self.track.marks = items
        self.track.mark_frames = [m.frame for m in items]

    @staticmethod
    def tokens(m: Mark) -> list[str]:
        return ["mark", format_frame(m.frame), m.char]

    @staticmethod
    def token_of(m: Mark, name: str) -> tuple[int, str]:
        if name == "frame":
            return 1, format_frame(m.frame)
        return 2, m.char


class LaneChange:
    """One change of a lane: ``removes`` (items), ``changes`` ((item, {field:
    value})), ``adds`` (new items without lines).  Applying it twice after a
    revert gives the same lines (redo)."""

    def __init__(self, doc, lane, *, adds=(), removes=(), changes=(), label: str = ""):
        self.doc = doc
        self.lane = lane
        self.adds = list(adds)
        for item in self.adds:  # the view holds what the line will say
            for name in ("frame", "value"):
                if hasattr(item, name):
                    setattr(item, name, _as_written(name, getattr(item, name)))
        self.removes = list(removes)
        self.changes = [
            (item, {k: _as_written(k, v) for k, v in fields.items()}) for item, fields in changes
        ]
        self.label = label
        # (children, items, changed lines, added lines) before apply, for revert
        self._saved: tuple[list, list, list, list] | None = None

    # -- checks ----------------------------------------------------------
    def _check(self) -> None:
        """Refuse an event landing on a frame another event keeps (two events
        already sharing a frame in the file do not block other edits)."""
        if not self.lane.unique_frames:
            return
        if not self.adds and not any("frame" in f for _, f in self.changes):
            return  # nothing lands on a frame
        if self._small_insert():
            frames, taken = self.lane.frames(), set()
            for item in self.adds:
                i = bisect_left(frames, item.frame)
                if i < len(frames) and frames[i] == item.frame or item.frame in taken:
                    raise EditError(f"frame {format_frame(item.frame)} already has an event")
                taken.add(item.frame)
            return
        removed = {id(x) for x in self.removes}
        changed = {id(x): f for x, f in self.changes}
        kept: set[float] = set()
        landing: list[float] = []
        for item in self.lane.items():
            if id(item) in removed:
                continue
            fields = changed.get(id(item))
            if fields is not None and "frame" in fields:
                landing.append(fields["frame"])
            else:
                kept.add(item.frame)
        landing.extend(item.frame for item in self.adds)
        for frame in landing:
            if frame in kept:
                raise EditError(f"frame {format_frame(frame)} already has an event")
            kept.add(frame)

    def _small_insert(self) -> bool:
        """Only a few new items: the common case (a key press), done by bisection
        instead of passes over the whole lane."""
        return bool(self.adds) and not self.removes and not self.changes and len(self.adds) <= 16

    # -- apply / revert ----------------------------------------------------
    def apply(self) -> None:
        lane, block = self.lane, self.lane.block
        if self._saved is None:
            self._check()
        if self._small_insert():
            self._apply_small_insert()
            return
        children = block.children
        self._saved = (
            list(children),
            list(lane.items()),
            [
                (item, {f: getattr(item, f) for f in lane.fields}, item.line.raw, item.line.tokens)
                for item, _ in self.changes
            ],
            [(item, item.line) for item in self.adds],
        )
        # the style of new lines is that of the lines there before the removal:
        # a lane whose every line is replaced keeps its indent and separator
        style = block_style(self.doc, children, block) if self.adds else None
        removed_lines = {id(x.line) for x in self.removes}
        if removed_lines:
            children[:] = [c for c in children if id(c) not in removed_lines]
        moved = []
        for item, fields in self.changes:
            line = item.line
            raw = line.raw
            for name, value in fields.items():
                setattr(item, name, value)
                index, text = lane.token_of(item, name)
                if index < len(line.tokens):
                    raw = Line(raw, "").with_token(index, text)
                else:
                    full = lane.tokens(item)
                    raw = Line(raw, "").with_tokens_from(
                        len(line.tokens), full[len(line.tokens) : index + 1]
                    )
                line_tokens = Line(raw, "").tokens
                line.tokens = line_tokens
            line.raw = raw
            if "frame" in fields:
                moved.append(item)
        if not moved and not self.adds and not self.removes:
            lane.set_items(list(lane.items()))  # order unchanged; a new list for the view
            return
        removed = {id(x) for x in self.removes}
        items = [x for x in lane.items() if id(x) not in removed]
        for item in self.adds:
            if item.line is None:
                item.line = self._make_line(item, style)
        items.extend(self.adds)
        items.sort(key=lambda x: x.frame)
        lane.set_items(items)
        self._place(moved, self.adds, items)

    def _apply_small_insert(self) -> None:
        lane = self.lane
        children = lane.block.children
        self._saved = (list(children), list(lane.items()), [], [(x, x.line) for x in self.adds])
        items = list(lane.items())
        frames = list(lane.frames())
        for item in sorted(self.adds, key=lambda x: x.frame):
            if item.line is None:
                item.line = self._make_line(item)
            k = bisect_right(frames, item.frame)
            items.insert(k, item)
            frames.insert(k, item.frame)
            # after the line of the previous item, else before the next one's
            index = None
            if k > 0:
                index = _index_or_none(children, items[k - 1].line)
                index = None if index is None else index + 1
            if index is None and k + 1 < len(items):
                index = _index_or_none(children, items[k + 1].line)
            if index is None:
                index = _end_index(children)
            children.insert(index, item.line)
        lane.set_items(items)

    def revert(self) -> None:
        assert self._saved is not None  # applied before
        children, items, changed, added = self._saved
        block = self.lane.block
        block.children[:] = children
        for item, fields, raw, tokens in changed:
            for name, value in fields.items():
                setattr(item, name, value)
            item.line.raw = raw
            item.line.tokens = tokens
        for item, line in added:
            item.line = line
        self.lane.set_items(items)

    # -- lines -------------------------------------------------------------
    def _make_line(self, item, style: tuple[str, str] | None = None) -> Line:
        block = self.lane.block
        indent, sep = style or block_style(self.doc, block.children, block)
        eol = self.doc.eol()
        return Line(indent + sep.join(self.lane.tokens(item)), eol)

    def _place(self, moved: list, added: list, items: list) -> None:
        """Put the lines of ``added`` items, and of ``moved`` ones that no longer
        fit between their neighbours, at their sorted place."""
        children = self.lane.block.children
        line_item = {id(x.line): x for x in items}
        floating = list(added)
        moved_ids = {id(x) for x in moved}
        while moved_ids:
            seq = [
                line_item[id(c)]
                for c in children
                if id(c) in line_item and line_item[id(c)] not in floating
            ]
            bad = set()
            for i, item in enumerate(seq):
                if id(item) not in moved_ids:
                    continue
                if (i > 0 and seq[i - 1].frame > item.frame) or (
                    i + 1 < len(seq) and seq[i + 1].frame < item.frame
                ):
                    bad.add(id(item))
            if not bad:
                break
            for item in seq:
                if id(item) in bad:
                    floating.append(item)
                    moved_ids.discard(id(item))
            float_lines = {id(x.line) for x in floating}
            children[:] = [c for c in children if id(c) not in float_lines]
        if not floating:
            return
        floating.sort(key=lambda x: x.frame)
        present = {id(c) for c in children}
        position = {id(x): i for i, x in enumerate(items)}
        last_line, last_index = None, -1
        for item in floating:
            k = position[id(item)]
            index = None
            for j in range(k - 1, -1, -1):
                prev = items[j]
                if id(prev.line) in present:
                    if prev.line is last_line:
                        index = last_index + 1
                    else:
                        index = _index(children, prev.line) + 1
                    break
            if index is None:
                for j in range(k + 1, len(items)):
                    nxt = items[j]
                    if id(nxt.line) in present:
                        index = _index(children, nxt.line)
                        break
            if index is None:
                index = _end_index(children)
            children.insert(index, item.line)
            present.add(id(item.line))
            last_line, last_index = item.line, index


def _index(children: list, line: Line) -> int:
    for i, c in enumerate(children):
        if c is line:
            return i
    raise ValueError("line not in block")


def _index_or_none(children: list, line) -> int | None:
    for i, c in enumerate(children):
        if c is line:
            return i
    return None


def _end_index(children: list) -> int:
    """Where a first item goes: after the last non-blank line of the block."""
    i = len(children)
    while i > 0 and children[i - 1].__class__ is Line and not children[i - 1].tokens:
        i -= 1
    return i
