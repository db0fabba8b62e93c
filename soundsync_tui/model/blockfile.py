"""The lossless concrete tree of a SoundSync block file.

Every line is a :class:`Line` that keeps its raw text and its line ending;
``begin``/``end`` pairs become :class:`Block` nodes.  ``dump(parse(text))``
gives back ``text`` byte for byte, whatever it holds (CRLF, tabs, comments,
no final newline, invalid UTF-8, unbalanced blocks).  An edit replaces only the
nodes it touches; :func:`block_style` gives a new line the style of its
neighbours.  :func:`.blockparse.parse` reads text into this tree.  Nothing
here recurses, so any nesting depth is safe.
"""

from __future__ import annotations

import gc
import re
import threading
from collections import Counter
from contextlib import contextmanager
from itertools import chain

from .diagnostics import Diagnostic

BLANK, COMMENT, STATEMENT, BEGIN, END = range(5)
MAX_DEPTH = 64
_KINDS = {"begin": BEGIN, "end": END}
_MAKING = threading.Lock()

_SEP_RE = re.compile(r"([ \t]+)")
_TOKEN_RE = re.compile(r"[^ \t]+")
# Control characters: C0 except TAB/LF (and CR of CRLF), DEL, C1, and the
# invisible format characters that reorder or hide text in a terminal.
_CONTROL_RE = re.compile(
    "[\x00-\x08\x0b\x0c\x0e-\x1f\x7f-\x9f\u200b-\u200f\u2028-\u202e\u2060-\u2069\ufeff\ufff9-\ufffb]"
    "|\r(?!\n)"
)
_BAD_BYTE_RE = re.compile("[\udc80-\udcff]+")


class Line:
    """One line: ``raw`` text without its ending, ``eol`` (``\\n``, ``\\r\\n``;
    for the last line also ``""`` without newline or ``\\r`` for a lone carriage
    return), its ``tokens`` and ``kind``."""

    __slots__ = ("raw", "eol", "tokens", "kind", "lineno")

    def __init__(self, raw: str, eol: str = "\n", tokens=None, kind=None, lineno: int = 0):
        self.raw = raw
        self.eol = eol
        if tokens is None:
            tokens = split_tokens(raw)
        self.tokens = tokens
        self.kind = classify(tokens) if kind is None else kind
        self.lineno = lineno

    def __repr__(self) -> str:
        return f"Line({self.raw!r}, {self.eol!r})"

    @property
    def indent(self) -> str:
        return self.raw[: len(self.raw) - len(self.raw.lstrip(" \t"))]

    def column(self, index: int) -> int:
        """1-based column of token ``index`` (past the end: one after the text)."""
        for i, m in enumerate(_TOKEN_RE.finditer(self.raw)):
            if i == index:
                return m.start() + 1
        return len(self.raw) + 1

    def separator(self) -> str | None:
        """The whitespace between the first two tokens, if there are two."""
        parts = _SEP_RE.split(self.raw.lstrip(" \t"), maxsplit=2)
        return parts[1] if len(parts) > 2 else None

    def with_token(self, index: int, text: str) -> str:
        """The raw text with token ``index`` replaced, all spacing kept."""
        parts = _SEP_RE.split(self.raw)
        start = 2 if parts and parts[0] == "" else 0
        pos = start + 2 * index
        if pos >= len(parts) or not parts[pos]:
            raise IndexError(index)
        parts[pos] = text
        return "".join(parts)

    def with_tokens_from(self, index: int, texts: list[str], sep: str = " ") -> str:
        """The raw text with tokens from ``index`` on replaced by ``texts``: the
        spacing between kept positions is kept, new positions get ``sep``."""
        body = self.raw.rstrip(" \t")
        trailing = self.raw[len(body) :]
        parts = _SEP_RE.split(body)
        start = 2 if parts and parts[0] == "" else 0
        prefix = "".join(parts[:start])
        tokens = parts[start::2]
        seps = parts[start + 1 :: 2]
        new = tokens[:index] + list(texts)
        out = [prefix]
        for i, tok in enumerate(new):
            if i:
                out.append(seps[i - 1] if i - 1 < len(seps) else sep)
            out.append(tok)
        return "".join(out) + trailing


class Block:
    """``begin`` line, children (lines and blocks) and ``end`` line (``None``
    when the file never closes it).

    A block read from plain text without nested blocks keeps its content as
    text (``_lazy``: the text, its first line number and its number of lines)
    until ``children`` is first read; :func:`dump` writes that text back as it is.
    """

    __slots__ = ("begin", "_children", "end", "_lazy")

    def __init__(self, begin: Line, children=None, end: Line | None = None):
        self.begin = begin
        self._children: list | None = [] if children is None else children
        self.end = end
        # (text, first line number, number of lines) while the content is kept as text
        self._lazy: tuple[str, int, int] | None = None

    @property
    def children(self) -> list:
        c = self._children
        if c is None:
            with _MAKING:  # two threads reading at once make the lines once
                c = self._children
                if c is None:
                    assert self._lazy is not None  # no children: kept as text
                    c = self._children = materialize(*self._lazy[:2])
                    self._lazy = None
        return c

    @children.setter
    def children(self, value: list) -> None:
        self._children = value
        self._lazy = None

    def peek(self, n: int = 50) -> list:
        """Up to ``n`` first children, without turning kept text into lines."""
        if self._children is not None:
            return self._children[:n]
        assert self._lazy is not None  # no children: kept as text
        text, first, _ = self._lazy
        cut = 0
        for _ in range(n):
            cut = text.find("\n", cut) + 1
            if cut == 0:
                cut = len(text)
                break
        return materialize(text[:cut], first)

    @property
    def words(self) -> list[str]:
        return self.begin.tokens[1:]

    @property
    def kind_name(self) -> str:
        return self.begin.tokens[1] if len(self.begin.tokens) > 1 else ""

    def __repr__(self) -> str:
        return f"Block({' '.join(self.words)!r})"


class Document:
    """A whole file: top-level nodes plus what the parse learnt about it."""

    def __init__(
        self,
        children,
        path: str,
        diagnostics: list[Diagnostic],
        bom: str = "",
        *,
        eol: str | None = None,
    ):
        self.children = children
        self.path = path
        self.diagnostics = diagnostics
        self.bom = bom
        self._eol = eol  # the file's line ending, when the parse counted it

    # -- reading ---------------------------------------------------------
    def lines(self):
        return iter_lines(self.children)

    def dump(self) -> str:
        return dump(self)

    def renumber(self) -> None:
        for n, line in enumerate(self.lines(), 1):
            line.lineno = n

    # -- style of the file ---------------------------------------------------
    def eol(self) -> str:
        """The file's line ending (the more frequent of LF and CRLF)."""
        if self._eol is not None:
            return self._eol
        counts: Counter[str] = Counter()
        for i, line in enumerate(self.sample_lines()):
            if line.eol:
                counts[line.eol] += 1
            if i > 200:
                break
        if not counts:
            return "\n"
        return "\r\n" if counts["\r\n"] > counts["\n"] else "\n"

    def sample_lines(self, per_block: int = 50):
        """Lines in file order, at most ``per_block`` children of each block,
        without turning blocks kept as text into lines (for style guesses)."""
        return _walk(self.children, lambda block: block.peek(per_block))

    def indent_unit(self) -> str:
        for node in self.children:
            if isinstance(node, Block):
                base = node.begin.indent
                for child in node.peek():
                    line = child.begin if isinstance(child, Block) else child
                    if line.kind in (STATEMENT, BEGIN):
                        ind = line.indent
                        if len(ind) > len(base) and ind.startswith(base):
                            return ind[len(base) :]
        return "\t"

    def end_style_repeats(self) -> bool:
        """Whether the file's blocks end with ``end <words>`` (else bare ``end``)."""
        for node in self.children:
            if isinstance(node, Block) and node.end is not None:
                return len(node.end.tokens) > 1
        return False

    def last_line(self) -> Line | None:
        node = self.children[-1] if self.children else None
        while isinstance(node, Block):
            if node.end is not None:
                return node.end
            node = node.children[-1] if node.children else node.begin
        return node


def split_tokens(raw: str) -> list[str]:
    """Tokens are separated by runs of spaces or tabs (FORMAT-NOTES §1)."""
    if raw.isascii() and raw.isprintable():
        return raw.split()
    return _TOKEN_RE.findall(raw)


def classify(tokens: list[str]) -> int:
    if not tokens:
        return BLANK
    first = tokens[0]
    if first[0] == "#":
        return COMMENT
    if first == "begin":
        return BEGIN
    if first == "end":
        return END
    return STATEMENT


def iter_lines(children):
    """Every line under ``children`` in file order (iterative: any depth)."""
    return _walk(children, lambda block: block.children)


def _walk(children, kids):
    """The lines under ``children`` in file order, a block's own lines taken from
    ``kids(block)``; a stack instead of recursion, so any depth is safe."""
    stack = [iter(children)]
    while stack:
        node = next(stack[-1], None)
        if node is None:
            stack.pop()
        elif node.__class__ is Line:
            yield node
        else:
            yield node.begin
            tail = (node.end,) if node.end is not None else ()
            stack.append(chain(kids(node), tail))


def dump(doc: Document) -> str:
    """The text of a tree, byte for byte what was parsed plus the edits.

    Parameters
    ----------
    doc : Document

    Returns
    -------
    str
        The text (``dump_bytes`` encodes it, invalid bytes restored).  Only
        the last line may end without a newline (or with a lone ``\\r``): when
        an edit has put lines after such a line, it gets the file's line
        ending, so lines never run together.
    """
    parts = [doc.bom]
    append = parts.append
    open_end = False
    lines: tuple[Line, ...]
    stack = [iter(doc.children)]
    while stack:
        node = next(stack[-1], None)
        if node is None:
            stack.pop()
            continue
        if node.__class__ is Line:
            lines = (node,)
        else:
            lines = (node.begin,)
            if node._children is None:  # content kept as text: write it as it is
                if open_end:
                    parts[-1] = doc.eol()
                append(node.begin.raw)
                append(node.begin.eol)
                append(node._lazy[0])
                open_end = False
                lines = (node.end,) if node.end is not None else ()
            else:
                tail = (node.end,) if node.end is not None else ()
                stack.append(chain(node._children, tail))
        for line in lines:
            if open_end:
                parts[-1] = doc.eol()
            append(line.raw)
            eol = line.eol
            append(eol)
            open_end = eol == "" or eol == "\r"
    return "".join(parts)


def dump_bytes(doc: Document) -> bytes:
    """The bytes of a tree: :func:`dump` encoded, invalid UTF-8 restored."""
    return dump(doc).encode("utf-8", "surrogateescape")


@contextmanager
def gc_paused():
    """Pause the cyclic garbage collector (it would rescan every new object of
    a large file many times over); restore it afterwards."""
    if not gc.isenabled():
        yield
        return
    gc.disable()
    try:
        yield
    finally:
        gc.enable()


def lines_of(raws: list[str], first: int, crlf: bool) -> list[Line]:
    """Lines of plain text ``raws`` (without ``\\n``), numbered from ``first``."""
    out: list[Line] = []
    append = out.append
    new = Line.__new__
    kinds = _KINDS
    for raw in raws:
        line = new(Line)
        if crlf and raw[-1:] == "\r":
            raw = raw[:-1]
            line.eol = "\r\n"
        else:
            line.eol = "\n"
        line.raw = raw
        line.lineno = first
        first += 1
        tokens = line.tokens = raw.split()
        if tokens:
            head = tokens[0]
            kind = kinds.get(head, STATEMENT)
            line.kind = COMMENT if kind == STATEMENT and head[0] == "#" else kind
        else:
            line.kind = BLANK
        append(line)
    return out


def materialize(text: str, first: int) -> list[Line]:
    """The lines of a block's content kept as text (see :class:`~.blockfile.Block`)."""
    raws = text.split("\n")
    raws.pop()  # the content always ends with its last line's newline
    with gc_paused():
        return lines_of(raws, first, "\r" in text)


def block_style(doc: Document, children: list, parent: Block | None) -> tuple[str, str]:
    """(indent, separator) for a new statement among ``children``: copied from a
    sibling statement, else derived from the parent and the file."""
    for child in children:
        line = child if child.__class__ is Line else child.begin
        if line.kind == STATEMENT and len(line.tokens) > 1:
            return line.indent, line.separator() or " "
    base = parent.begin.indent if parent is not None else ""
    indent = base + doc.indent_unit() if parent is not None else ""
    sep = " "
    for line in doc.sample_lines():
        if line.kind == STATEMENT and len(line.tokens) > 1:
            sep = line.separator() or " "
            break
    return indent, sep
