"""The track's text kept up to date edit by edit, for the edit log (keeper.py):
after an edit only the lines it added or rewrote are written out again; the
rest is joined from cached pieces at C speed, so one key does not cost a
whole dump of a long file.  No Textual import.

The text is made of the top-level nodes in order: a line's own text, a
block's ``begin`` and ``end`` lines (written each time: a few per block) and
its children's text, cached per block as one piece a line (:class:`_Body`:
the lines added or removed are found by comparing the children with the list
as it was, the lines rewritten in place are named by the edit's steps).  Which blocks an edit touched is read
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


def _common_start(a: list, b: list, limit: int) -> int:
    """How many first items ``a`` and ``b`` share (at most ``limit``), by halving
    (list comparisons at C speed; lines compare by identity)."""
    lo, hi = 0, limit
    if a[:hi] == b[:hi]:
        return hi
    while lo < hi:  # a[:lo] == b[:lo], and they differ before hi
        mid = (lo + hi + 1) // 2
        if a[lo:mid] == b[lo:mid]:
            lo = mid
        else:
            hi = mid - 1
    return lo


def _common_end(a: list, b: list, limit: int) -> int:
    la, lb = len(a), len(b)
    lo, hi = 0, limit
    if a[la - hi :] == b[lb - hi :]:
        return hi
    while lo < hi:
        mid = (lo + hi + 1) // 2
        if a[la - mid : la - lo] == b[lb - mid : lb - lo]:
            lo = mid
        else:
            hi = mid - 1
    return lo


class _Body:
    """The text of a top-level block's children: one piece a line, so that an
    edit writes again only the lines it added or rewrote (the others are found
    by comparing the children with the list as it was); the whole children's
    dump where a piece would not do (a nested block, a line without a newline
    before another line)."""

    __slots__ = ("kids", "doc", "_snap", "_pieces", "_text", "_rewritten", "_dirty")

    def __init__(self, kids: list, doc, text: str | None = None):
        """``text``: the children's text, known already (the block's text when it
        was not read into lines yet): the pieces are made at its first change."""
        self.kids, self.doc = kids, doc
        self._snap: list = []
        self._pieces: list[str] | None = None
        self._text: str | None = text
        self._rewritten: list = []
        self._dirty = text is None

    def changed(self, rewritten: list) -> None:
        self._dirty = True
        self._rewritten.extend(rewritten)

    def text(self) -> str:
        if not self._dirty:
            return self._text
        kids, old, pieces = self.kids, self._snap, self._pieces
        last = kids[-1] if kids else None
        if pieces is None:
            pieces = _pieces(kids, last)
        else:
            p = _common_start(old, kids, min(len(old), len(kids)))
            e = _common_end(old, kids, min(len(old), len(kids)) - p)
            fresh = _pieces(kids[p : len(kids) - e], last)
            # the line before the new ones may have been the last, without a newline
            if fresh is None or (p and _pieces(kids[p - 1 : p], last) is None):
                pieces = None
            else:
                pieces = pieces[:p] + fresh + pieces[len(old) - e :]
                for line in self._rewritten:
                    try:
                        i = kids.index(line)
                    except ValueError:
                        continue  # no longer in the block
                    if _pieces([line], last) is None:
                        pieces = None
                        break
                    pieces[i] = line.raw + line.eol
        self._pieces = pieces
        self._text = dump(_Part(kids, self.doc)) if pieces is None else "".join(pieces)
        self._snap, self._rewritten, self._dirty = list(kids), [], False
        return self._text


def _pieces(nodes: list, last) -> list[str] | None:
    """``raw + eol`` of each line (None: a nested block, or a line without a
    newline that is not the ``last`` of its block: left to :func:`dump`)."""
    out = []
    for node in nodes:
        if node.__class__ is not Line:
            return None
        eol = node.eol
        if eol != "\n" and eol != "\r\n" and node is not last:
            return None
        out.append(node.raw + eol)
    return out


class _Unsure(Exception):
    """A step whose effect on the text cannot be placed: dump the whole file."""


class TrackText:
    def __init__(self, session):
        self.session = session
        self._key: tuple | None = None  # (history, doc, doc.children) the cache is for
        self._done: list = []  # the history's done edits when last seen
        self._nodes: list = []  # the top-level nodes when last seen
        self._children: dict[int, _Body] = {}  # id(block) -> its children's text
        # id(block) -> its text, for the blocks kept as text (not read into lines)
        # at the last call and not changed since: their children's text when read
        self._seeds: dict[int, str] = {}
        self._text: str | None = None
        self._hot: set[int] | None = None  # the top-level nodes changed (ids)
        self._span = (0, 0)  # characters before the first, after the last of them
        # (the text before, how many first and last characters surely did not
        # change): for the edit log's comparison (EditLog.record)
        self.unchanged: tuple[str, int, int] | None = None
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
        before, self._hot = self._text, set()
        try:
            if not same:
                raise _Unsure
            self._forget(self._touched(doc))
            text = self._join(doc)
        except _Unsure:  # (a first call, another document: joined from fresh parts)
            self._children.clear()
            self._seeds.clear()
            self._hot = None
            text = self._join(doc)
        if text is None:
            self.full_dumps += 1
            text = dump(doc)
            self._children.clear()
            self._seeds.clear()
            self._hot = None
        self.unchanged = None if self._hot is None or before is None else (before, *self._span)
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
                lines.extend(item.line for item, _ in step.changes)  # rewritten in place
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
        """Mark the cached text of the top-level blocks ``touched`` names as
        changed (with the lines rewritten in place); a change that is not in
        one of them (or in its begin/end lines, which are written each time)
        is not placed for sure."""
        blocks, lists, lines = touched
        if not (blocks or lists or lines):
            return
        found_blocks: set[int] = set()
        found_lists: set[int] = set()
        hot = self._hot
        for node in self._nodes:
            if node.__class__ is not Block:
                if any(line is node for line in lines):
                    lines = [x for x in lines if x is not node]
                    hot.add(id(node))
                continue
            kids = node._children
            hit = id(node) in blocks or (kids is not None and id(kids) in lists)
            if id(node) in blocks:
                found_blocks.add(id(node))
            if kids is not None and id(kids) in lists:
                found_lists.add(id(kids))
            rest, inside = [], []
            for line in lines:
                if line is node.begin or line is node.end:
                    hot.add(id(node))
                    continue
                if kids is not None and line in kids:  # identity: lines have no __eq__
                    inside.append(line)
                    continue
                rest.append(line)
            lines = rest
            if hit or inside:
                hot.add(id(node))
                self._seeds.pop(id(node), None)
                body = self._children.get(id(node))
                if body is not None:
                    body.changed(inside)
        if lines or found_blocks != blocks or found_lists != lists:
            raise _Unsure  # in a nested block, another file, or no longer in the file

    # -- the text --------------------------------------------------------------------
    def _join(self, doc) -> str | None:
        """The text from the parts (None: a line ending that :func:`dump` would
        rewrite comes before another line: left to the whole dump).  Sets
        ``_span``: how many first and last characters come before the first and
        after the last node ``_hot`` names."""
        parts = [doc.bom]
        append = parts.append
        open_end = False
        cache, seeds, hot = self._children, self._seeds, self._hot
        size, first, last = len(doc.bom), None, None
        for node in doc.children:
            if hot is not None and first is None and id(node) in hot:
                first = size
            if node.__class__ is Line:
                pieces = (node.raw + node.eol,)
                ends = (node.eol,)
            else:
                begin, end = node.begin, node.end
                kids = node._children
                if kids is None:
                    body = node._lazy[0]
                    seeds[id(node)] = body
                else:
                    got = cache.get(id(node))
                    if got is None or got.kids is not kids:
                        got = cache[id(node)] = _Body(kids, doc, seeds.pop(id(node), None))
                    body = got.text()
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
                size += len(piece)
                open_end = eol == "" or eol == "\r"
            if hot is not None and id(node) in hot:
                last = size
        if first is None:  # nothing placed changed: the same text
            first = last = size
        self._span = (first, size - last if last is not None else 0)
        return "".join(parts)
