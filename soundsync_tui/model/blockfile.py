"""The lossless concrete tree of a SoundSync block file.

Every line is a :class:`Line` that keeps its raw text and its line ending;
``begin``/``end`` pairs become :class:`Block` nodes.  ``dump(parse(text))``
gives back ``text`` byte for byte, whatever it holds (CRLF, tabs, comments,
no final newline, invalid UTF-8, unbalanced blocks).  An edit replaces only the
nodes it touches; :func:`new_line` formats a new line in the style of its
neighbours.  Nothing here recurses, so any nesting depth is safe.
"""

from __future__ import annotations

import re
from collections import Counter
from itertools import chain

from .diagnostics import Diagnostic, Reporter

BLANK, COMMENT, STATEMENT, BEGIN, END = range(5)
MAX_DEPTH = 64
_KINDS = {"begin": BEGIN, "end": END}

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
        trailing = self.raw[len(body):]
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
    when the file never closes it)."""

    __slots__ = ("begin", "children", "end")

    def __init__(self, begin: Line, children=None, end: Line | None = None):
        self.begin = begin
        self.children = [] if children is None else children
        self.end = end

    @property
    def words(self) -> list[str]:
        return self.begin.tokens[1:]

    @property
    def kind_name(self) -> str:
        return self.begin.tokens[1] if len(self.begin.tokens) > 1 else ""

    def __repr__(self) -> str:
        return f"Block({' '.join(self.words)!r}, {len(self.children)} children)"


class Document:
    """A whole file: top-level nodes plus what the parse learnt about it."""

    def __init__(self, children, path: str, diagnostics: list[Diagnostic], bom: str = ""):
        self.children = children
        self.path = path
        self.diagnostics = diagnostics
        self.bom = bom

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
        counts = Counter()
        for i, line in enumerate(self.lines()):
            if line.eol:
                counts[line.eol] += 1
            if i > 200:
                break
        if not counts:
            return "\n"
        return "\r\n" if counts["\r\n"] > counts["\n"] else "\n"

    def indent_unit(self) -> str:
        for node in self.children:
            if isinstance(node, Block):
                base = node.begin.indent
                for child in node.children:
                    line = child.begin if isinstance(child, Block) else child
                    if line.kind in (STATEMENT, BEGIN):
                        ind = line.indent
                        if len(ind) > len(base) and ind.startswith(base):
                            return ind[len(base):]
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
            stack.append(chain(node.children, tail))


def dump(doc: Document) -> str:
    """The text of ``doc``.  Only the last line may end without a newline (or
    with a lone ``\\r``): when an edit has put lines after such a line, it
    gets the file's line ending, so lines never run together."""
    parts = [doc.bom]
    append = parts.append
    open_end = False
    for line in iter_lines(doc.children):
        if open_end:
            parts[-1] = doc.eol()
        append(line.raw)
        eol = line.eol
        append(eol)
        open_end = eol == "" or eol == "\r"
    return "".join(parts)


def dump_bytes(doc: Document) -> bytes:
    return dump(doc).encode("utf-8", "surrogateescape")


def decode(data: bytes | str) -> tuple[str, bool]:
    """Text of ``data`` and whether it held bytes that are not UTF-8 (kept)."""
    if isinstance(data, str):
        return data, False
    try:
        return data.decode("utf-8"), False
    except UnicodeDecodeError:
        return data.decode("utf-8", "surrogateescape"), True


def parse(data: bytes | str, path: str = "<text>") -> Document:
    """Parse ``data`` into a lossless :class:`Document`.  Never raises on content:
    problems become the document's diagnostics."""
    text, bad_utf8 = decode(data)
    rep = Reporter(path)
    bom = ""
    if text.startswith("\ufeff"):
        bom, text = "\ufeff", text[1:]
    raws = text.split("\n")
    last = raws.pop()
    if last:
        raws.append(last)
    builder = _Builder(rep)
    place = builder.place
    kinds = _KINDS
    crlf = "\r" in text
    new = Line.__new__
    slow: list[Line] = []
    lineno = 0
    children = builder.children
    for raw in raws:
        lineno += 1
        line = new(Line)
        if crlf and raw[-1:] == "\r":
            raw = raw[:-1]
            line.eol = "\r\n"
        else:
            line.eol = "\n"
        line.raw = raw
        line.lineno = lineno
        body = raw.lstrip("\t")
        if body.isprintable():
            tokens = body.split()
        else:
            tokens = _TOKEN_RE.findall(raw)
            slow.append(line)
        line.tokens = tokens
        if tokens:
            first = tokens[0]
            kind = kinds.get(first, STATEMENT)
            if kind == STATEMENT:
                if first[0] == "#":
                    line.kind = COMMENT
                else:
                    line.kind = STATEMENT
                children.append(line)
                continue
            line.kind = kind
            if kind == COMMENT:
                children.append(line)
                continue
            place(line)
            children = builder.children
        else:
            line.kind = BLANK
            children.append(line)
    if last:
        if line.raw != last:
            # a last line ending in a lone "\r" (a CRLF file cut short): the
            # "\r" is its line ending, kept on save, and worth a warning
            line.eol = "\r"
            rep.warning(lineno, len(line.raw) + 1, "lone-carriage-return",
                        "the last line ends with a carriage return without a line feed; "
                        "it is kept as it is")
        else:
            line.eol = ""
    for block, _ in builder.stack[1:]:
        rep.error(
            block.begin.lineno, 1, "unclosed-block",
            f"'begin {' '.join(block.words)}' (line {block.begin.lineno}) has no end "
            f"before the end of the file (line {max(lineno, 1)})",
        )
    root = builder.root
    _scan_lines(slow, rep, bad_utf8)
    return Document(root, path, rep.finish(), bom)


class _Builder:
    """Places begin and end lines; other lines go to ``children`` directly."""

    def __init__(self, rep: Reporter):
        self.rep = rep
        self.root: list = []
        self.stack: list[tuple[Block | None, list]] = [(None, self.root)]
        self.children = self.root
        self.overflow = 0  # begins nested past MAX_DEPTH, kept as plain lines

    def place(self, line: Line) -> None:
        rep, stack = self.rep, self.stack
        if line.kind == BEGIN:
            if self.overflow or len(stack) > MAX_DEPTH:
                if self.overflow == 0:
                    rep.error(
                        line.lineno, 1, "nesting-too-deep",
                        f"blocks are nested deeper than {MAX_DEPTH} levels; "
                        "the inner blocks are kept as they are but not read",
                    )
                self.overflow += 1
                self.children.append(line)
                return
            if len(line.tokens) < 2:
                rep.error(line.lineno, 1, "block-without-name", "'begin' without a block name")
            block = Block(line)
            self.children.append(block)
            stack.append((block, block.children))
            self.children = block.children
            return
        # END
        if self.overflow:
            self.overflow -= 1
            self.children.append(line)
            return
        if len(stack) == 1:
            rep.error(line.lineno, 1, "unmatched-end", "'end' without a 'begin' before it")
            self.children.append(line)
            return
        words = line.tokens[1:]
        block = stack[-1][0]
        if words and words != block.words:
            # does it close an outer block?  Then the inner ones were never closed.
            for depth in range(len(stack) - 2, 0, -1):
                outer = stack[depth][0]
                if words == outer.words:
                    while len(stack) - 1 > depth:
                        inner = stack.pop()[0]
                        rep.error(
                            inner.begin.lineno, 1, "unclosed-block",
                            f"'begin {' '.join(inner.words)}' (line {inner.begin.lineno}) has "
                            f"no end before 'end {' '.join(words)}' (line {line.lineno})",
                        )
                    block = outer
                    break
            else:
                rep.error(
                    line.lineno, line.column(1), "end-mismatch",
                    f"'end {' '.join(words)}' (line {line.lineno}) does not match "
                    f"'begin {' '.join(block.words)}' (line {block.begin.lineno})",
                )
        block.end = line
        stack.pop()
        self.children = stack[-1][1]


def _scan_lines(lines: list[Line], rep: Reporter, bad_utf8: bool) -> None:
    """Report control characters and invalid bytes in the lines that are not
    plainly printable, with their line and column."""
    for line in lines:
        raw = line.raw
        for m in _CONTROL_RE.finditer(raw):
            rep.error(line.lineno, m.start() + 1, "control-character",
                      f"control character U+{ord(m.group()):04X} in the text")
        if bad_utf8:
            for m in _BAD_BYTE_RE.finditer(raw):
                shown = " ".join(f"{ord(c) - 0xDC00:02x}" for c in m.group()[:8])
                rep.warning(line.lineno, m.start() + 1, "invalid-utf8",
                            f"bytes that are not UTF-8 ({shown}); they are kept as they are")


def new_line(tokens: list[str], *, indent: str = "", sep: str = " ", eol: str = "\n") -> Line:
    return Line(indent + sep.join(tokens), eol)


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
    for line in doc.lines():
        if line.kind == STATEMENT and len(line.tokens) > 1:
            sep = line.separator() or " "
            break
    return indent, sep
