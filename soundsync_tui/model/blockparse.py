"""Parsing text into the lossless tree of :mod:`.blockfile`.

Two paths give the same tree:

- *plain* text (ASCII printable, tabs, LF or CRLF: what the tools write) is
  cut at its ``begin``/``end`` lines only, found by one regular-expression
  scan; the content of a block without nested blocks is kept as its exact
  text and turned into :class:`~.blockfile.Line` objects (by
  :func:`~.blockfile.materialize`) only when someone reads ``block.children``
  (``dump`` writes it back without doing so);
- any other text goes line by line, reporting control characters, invalid
  UTF-8 and lone carriage returns with their line and column.

Nothing recurses, so any nesting depth is safe; the garbage collector is
paused while the many small objects of a large file are made.
"""

from __future__ import annotations

import re

from .blockfile import (
    _BAD_BYTE_RE,
    _CONTROL_RE,
    _KINDS,
    _TOKEN_RE,
    BEGIN,
    BLANK,
    COMMENT,
    END,
    MAX_DEPTH,
    STATEMENT,
    Block,
    Document,
    Line,
    gc_paused,
    lines_of,
)
from .diagnostics import Reporter

_PRINTABLE_ASCII = bytes(range(0x20, 0x7F)) + b"\t\n"
# a line (after a newline) whose first token is begin or end
_STRUCT_RE = re.compile(r"\n[ \t]*(?:begin|end)(?=[ \t\r\n]|\Z)")
_FIRST_STRUCT_RE = re.compile(r"[ \t]*(?:begin|end)(?=[ \t\r\n]|\Z)")


def is_plain(text: str, data: bytes | None = None) -> bool:
    """Whether ``text`` (decoded from ``data`` when given) holds only printable
    ASCII, tabs and LF or CRLF line endings."""
    if data is not None:
        if not data.isascii():
            return False
        raw = data
    elif not text.isascii():
        return False
    else:
        raw = text.encode("ascii")
    rest = raw.translate(None, _PRINTABLE_ASCII)
    if not rest:
        return True
    return rest.count(b"\r") == len(rest) and text.count("\r") == text.count("\r\n")


def decode(data: bytes | str) -> tuple[str, bool]:
    """Text of ``data`` and whether it held bytes that are not UTF-8 (kept)."""
    if isinstance(data, str):
        return data, False
    try:
        return data.decode("utf-8"), False
    except UnicodeDecodeError:
        return data.decode("utf-8", "surrogateescape"), True


def parse(data: bytes | str, path: str = "<text>") -> Document:
    """Parse ``data`` into a lossless :class:`~.blockfile.Document`.  Never
    raises on content: problems become the document's diagnostics."""
    text, bad_utf8 = decode(data)
    rep = Reporter(path)
    bom = ""
    raw = data if isinstance(data, bytes) else None  # checked for plainness when given
    if text.startswith("\ufeff"):
        bom, text = "\ufeff", text[1:]
        raw = None
    eol = "\n"
    if "\r" in text:
        crlf_n = text.count("\r\n")
        if crlf_n > text.count("\n") - crlf_n:
            eol = "\r\n"
    with gc_paused():
        if not bad_utf8 and is_plain(text, raw):
            root = _parse_plain(text, rep)
        else:
            root = _parse_lines(text, rep, bad_utf8)
    return Document(root, path, rep.finish(), bom, eol=eol)


def structural_starts(text: str) -> list[int]:
    """Offsets of the lines whose first token is ``begin`` or ``end``: found
    with ``str.find`` (fast when the words are rare), else one regex scan."""
    starts = []
    size = len(text)
    find = text.find
    hits = 0
    for word in ("begin", "end"):
        n = len(word)
        i = find(word)
        while i >= 0:
            hits += 1
            if hits > 5000:  # the words are everywhere (inside names): scan once
                starts = [m.start() + 1 for m in _STRUCT_RE.finditer(text)]
                if _FIRST_STRUCT_RE.match(text):
                    starts.insert(0, 0)
                return starts
            after = i + n
            if after == size or text[after] in " \t\r\n":
                start = text.rfind("\n", 0, i) + 1
                if start == i or not text[start:i].strip(" \t"):
                    starts.append(start)
            i = find(word, after)
    starts.sort()
    return starts


def _structural_line(text: str, start: int, lineno: int, crlf: bool) -> tuple[Line, int]:
    """The begin/end line at ``start`` and where the next line starts."""
    nl = text.find("\n", start)
    if nl < 0:
        raw, eol, after = text[start:], "", len(text)
    else:
        raw, eol, after = text[start:nl], "\n", nl + 1
        if crlf and raw[-1:] == "\r":
            raw, eol = raw[:-1], "\r\n"
    tokens = raw.split()
    return Line(raw, eol, tokens, _KINDS[tokens[0]], lineno), after


def _parse_plain(text: str, rep: Reporter) -> list:
    crlf = "\r" in text
    builder = _Builder(rep)
    starts = structural_starts(text)
    pos, lineno = 0, 1
    opened: Block | None = None  # the block whose begin line came last
    for start in starts:
        gap_lines = text.count("\n", pos, start)
        line, after = _structural_line(text, start, lineno + gap_lines, crlf)
        if gap_lines:
            words = line.tokens[1:]
            if (
                opened is not None
                and line.kind == END
                and not builder.overflow
                and builder.stack[-1][0] is opened
                and (not words or words == opened.words)
            ):
                opened._children = None
                opened._lazy = (text[pos:start], lineno, gap_lines)
            else:
                raws = text[pos:start].split("\n")
                raws.pop()
                builder.children.extend(lines_of(raws, lineno, crlf))
        builder.place(line)
        opened = None
        top = builder.stack[-1][0]
        if line.kind == BEGIN and not builder.overflow and top is not None and top.begin is line:
            opened = top
        pos, lineno = after, lineno + gap_lines + 1
    if pos < len(text):
        raws = text[pos:].split("\n")
        last = raws.pop()
        lines = lines_of(raws, lineno, crlf)
        if last:
            tail = lines_of([last], lineno + len(raws), crlf)[0]
            tail.eol = ""
            lines.append(tail)
        builder.children.extend(lines)
        lineno += len(lines)
    builder.finish(lineno - 1)
    return builder.root


def _parse_lines(text: str, rep: Reporter, bad_utf8: bool) -> list:
    """Line by line, for text that is not plain."""
    raws = text.split("\n")
    last = raws.pop()
    if last:
        raws.append(last)
    builder = _Builder(rep)
    place = builder.place
    crlf = "\r" in text
    new = Line.__new__
    kinds = _KINDS
    slow: list[Line] = []
    lineno = 0
    line = None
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
        if body.isprintable():  # only spaces among the whitespace: split() is exact
            tokens = body.split()
        else:
            tokens = _TOKEN_RE.findall(raw)
            slow.append(line)
        line.tokens = tokens
        if tokens:
            first = tokens[0]
            kind = kinds.get(first, STATEMENT)
            if kind == STATEMENT:
                line.kind = COMMENT if first[0] == "#" else STATEMENT
                builder.children.append(line)
                continue
            line.kind = kind
            place(line)
        else:
            line.kind = BLANK
            builder.children.append(line)
    if last:
        assert line is not None  # the last line is in raws
        if line.raw != last:
            # a last line ending in a lone "\r" (a CRLF file cut short): the
            # "\r" is its line ending, kept on save, and worth a warning
            line.eol = "\r"
            rep.warning(
                lineno,
                len(line.raw) + 1,
                "lone-carriage-return",
                "the last line ends with a carriage return without a line feed; "
                "it is kept as it is",
            )
        else:
            line.eol = ""
    builder.finish(lineno)
    _scan_lines(slow, rep, bad_utf8)
    return builder.root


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
                        line.lineno,
                        1,
                        "nesting-too-deep",
                        f"blocks are nested deeper than {MAX_DEPTH} levels; "
                        "the inner blocks are kept as they are but not read",
                    )
                self.overflow += 1
                self.children.append(line)
                return
            if len(line.tokens) < 2:
                rep.error(line.lineno, 1, "block-without-name", "'begin' without a block name")
            children: list = []
            self.children.append(Block(line, children))
            stack.append((self.children[-1], children))
            self.children = children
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
        assert block is not None  # only the root's entry has none, and len(stack) > 1
        if words and words != block.words:
            # does it close an outer block?  Then the inner ones were never closed.
            for depth in range(len(stack) - 2, 0, -1):
                outer = stack[depth][0]
                assert outer is not None  # depth >= 1
                if words == outer.words:
                    while len(stack) - 1 > depth:
                        inner = stack.pop()[0]
                        assert inner is not None
                        rep.error(
                            inner.begin.lineno,
                            1,
                            "unclosed-block",
                            f"'begin {' '.join(inner.words)}' (line {inner.begin.lineno}) has "
                            f"no end before 'end {' '.join(words)}' (line {line.lineno})",
                        )
                    block = outer
                    break
            else:
                rep.error(
                    line.lineno,
                    line.column(1),
                    "end-mismatch",
                    f"'end {' '.join(words)}' (line {line.lineno}) does not match "
                    f"'begin {' '.join(block.words)}' (line {block.begin.lineno})",
                )
        block.end = line
        stack.pop()
        self.children = stack[-1][1]

    def finish(self, last_lineno: int) -> None:
        for block, _ in self.stack[1:]:
            assert block is not None  # past the root's entry
            self.rep.error(
                block.begin.lineno,
                1,
                "unclosed-block",
                f"'begin {' '.join(block.words)}' (line {block.begin.lineno}) has no end "
                f"before the end of the file (line {max(last_lineno, 1)})",
            )


def _scan_lines(lines: list[Line], rep: Reporter, bad_utf8: bool) -> None:
    """Report control characters and invalid bytes in the lines that are not
    plainly printable, with their line and column."""
    for line in lines:
        raw = line.raw
        for m in _CONTROL_RE.finditer(raw):
            rep.error(
                line.lineno,
                m.start() + 1,
                "control-character",
                f"control character U+{ord(m.group()):04X} in the text",
            )
        if bad_utf8:
            for m in _BAD_BYTE_RE.finditer(raw):
                shown = " ".join(f"{ord(c) - 0xDC00:02x}" for c in m.group()[:8])
                rep.warning(
                    line.lineno,
                    m.start() + 1,
                    "invalid-utf8",
                    f"bytes that are not UTF-8 ({shown}); they are kept as they are",
                )
