"""The track's text kept up to date edit by edit, for the edit log (keeper.py):
after an edit only the top-level blocks it touched are written out again, so
the cost of one edit follows the size of the edited block, not of the file.
No Textual import.

The text is made of the top-level nodes in order: a line's own text, a
block's ``begin`` and ``end`` lines (written each time: a few per block) and
its children's text, cached per block.  Which blocks an edit touched is read
from its steps (:mod:`soundsync_tui.model.edit_base`, ``LaneChange``): the
edits applied or undone since the last call are those by which the history's
list of done edits changed.  Whatever cannot be attributed for sure to one
top-level block -- a step of an unknown kind, a change of the top-level list,
a line of a nested block, another document, the history or document
replaced, a line ending that the whole-file dump would rewrite -- falls back
to the whole dump (:func:`~soundsync_tui.model.blockfile.dump`), which this
must always equal (tests/editor/test_tracktext.py checks it edit by edit).
"""

from __future__ import annotations

from .model import edit_base as EB
from .model.blockfile import Block, Line, dump
from .model.lanes import LaneChange


class _Part:
    """The children of a top-level block as a document, for :func:`dump`."""

    __slots__ = ("bom", "children", "_doc")

    def __init__(self, children: list, doc):
        self.bom, self.children, self._doc = "", children, doc

    def eol(self) -> str:
        return self._doc.eol()


def _same(a: list, b: list) -> bool:
    """The same objects in the same order (identity, whatever ``__eq__`` says)."""
    return len(a) == len(b) and all(x is y for x, y in zip(a, b, strict=True))


class _Unsure(Exception):
    """A step whose effect on the text cannot be placed: dump the whole file."""


class TrackText:
    def __init__(self, session):
        self.session = session
        self._key: tuple | None = None  # (history, doc, doc.children) the cache is for
        self._done: list = []  # the history's done edits when last seen
        self._nodes: list = []  # the top-level nodes when last seen
        self._children: dict[int, tuple[list, str]] = {}  # id(block) -> (children, text)
        self._text: str | None = None
        self.full_dumps = 0  # how often the whole file was dumped (for the tests)

    def text(self) -> str:
        """The track's text now (as :func:`dump` of its document)."""
        s = self.session
        doc, history = s.track.doc, s.history
        key = (history, doc, doc.children)
        done = history.done
        same = self._key is not None and all(a is b for a, b in zip(key, self._key, strict=True))
        same = same and _same(doc.children, self._nodes)
        if same and self._text is not None and _same(done, self._done):
            return self._text  # nothing was done or undone since
        try:
            if not same:
                raise _Unsure
            self._forget(self._touched(doc))
            text = self._join(doc)
        except _Unsure:
            self._children.clear()
            text = None
        if text is None:
            self.full_dumps += 1
            text = dump(doc)
            self._children.clear()
        self._key, self._done, self._nodes = key, list(done), list(doc.children)
        self._text = text
        return text

    # -- which blocks changed ------------------------------------------------------------
    def _touched(self, doc) -> tuple[set[int], set[int], list]:
        """The blocks, children lists and lines the edits done or undone since
        the last call changed (ids of blocks and lists; lines)."""
        old, new = self._done, self.session.history.done
        k = min(len(old), len(new))
        while k and old[k - 1] is not new[k - 1]:
            k -= 1
        if not _same(old[:k], new[:k]):
            raise _Unsure
        blocks: set[int] = set()
        lists: set[int] = set()
        lines: list = []
        stack = [*old[k:], *new[k:]]
        while stack:
            step = stack.pop()
            cls = step.__class__
            if isinstance(step, EB.Edit):
                stack.extend(step._steps or ())
            elif cls is LaneChange:
                if step.doc is not doc:
                    raise _Unsure
                blocks.add(id(step.lane.block))
            elif cls is EB._Insert or cls is EB._Remove:
                if step.children is doc.children:
                    raise _Unsure
                lists.add(id(step.children))
            elif cls is EB._Rewrite or cls is EB._SetEol:
                lines.append(step.line)
            elif cls is EB._SetAttr:
                obj = step.obj
                if obj is doc or isinstance(obj, Block):
                    raise _Unsure
                if isinstance(obj, Line):
                    lines.append(obj)
                # else a view's attribute (TrackFile, Keytrack): not the text
            else:
                raise _Unsure
        return blocks, lists, lines

    def _forget(self, touched) -> None:
        """Drop the cached text of the top-level blocks ``touched`` names; a
        change that is not in one of them (or in its begin/end lines, which are
        written each time) is not placed for sure."""
        blocks, lists, lines = touched
        if not (blocks or lists or lines):
            return
        found_blocks: set[int] = set()
        found_lists: set[int] = set()
        for node in self._nodes:
            if node.__class__ is not Block:
                if any(line is node for line in lines):
                    lines = [x for x in lines if x is not node]
                continue
            kids = node._children
            hit = id(node) in blocks or (kids is not None and id(kids) in lists)
            if id(node) in blocks:
                found_blocks.add(id(node))
            if kids is not None and id(kids) in lists:
                found_lists.add(id(kids))
            rest = []
            for line in lines:
                if line is node.begin or line is node.end:
                    continue
                if kids is not None and line in kids:  # identity: lines have no __eq__
                    hit = True
                    continue
                rest.append(line)
            lines = rest
            if hit:
                self._children.pop(id(node), None)
        if lines or found_blocks != blocks or found_lists != lists:
            raise _Unsure  # in a nested block, another file, or no longer in the file

    # -- the text --------------------------------------------------------------------
    def _join(self, doc) -> str | None:
        """The text from the parts (None: a line ending that :func:`dump` would
        rewrite comes before another line: left to the whole dump)."""
        parts = [doc.bom]
        append = parts.append
        open_end = False
        cache = self._children
        for node in doc.children:
            if node.__class__ is Line:
                pieces = (node.raw + node.eol,)
                ends = (node.eol,)
            else:
                begin, end = node.begin, node.end
                kids = node._children
                if kids is None:
                    body = node._lazy[0]
                else:
                    got = cache.get(id(node))
                    if got is None or got[0] is not kids:
                        got = (kids, dump(_Part(kids, doc)))
                        cache[id(node)] = got
                    body = got[1]
                pieces = (begin.raw + begin.eol, body)
                ends = (begin.eol, "\n" if body.endswith("\n") else "")
                if end is not None:
                    pieces += (end.raw + end.eol,)
                    ends += (end.eol,)
            for piece, eol in zip(pieces, ends, strict=True):
                if not piece:
                    continue
                if open_end:
                    return None
                append(piece)
                open_end = eol == "" or eol == "\r"
        return "".join(parts)
