"""Canonical layout of a block file (``soundsync-tui fmt``): the only place
that reformats.

The canon: one tab of indent per block depth, single spaces between tokens,
the file's own line ending everywhere, runs of blank lines collapsed to one
(none at the start or the end of the file), no trailing whitespace, a final
newline, the events of each keytrack sorted by frame (stable), comments kept
as written (re-indented), ``end`` keeping its words when it had them.  Only
layout changes: the tokens, and their order outside keytracks, stay the same.
"""

from __future__ import annotations

from collections.abc import Iterator

from .blockfile import BLANK, COMMENT, Block, Document, Line
from .blockparse import parse
from .numbers import parse_number

STRUCTURE_CODES = frozenset({"unclosed-block", "unmatched-end", "end-mismatch", "nesting-too-deep"})


def _sorted_events(children: list) -> list:
    """``children`` of a keytrack with its event lines sorted by frame, each
    taking the place of an event line (other lines stay where they are)."""
    slots: list[int] = []
    events: list[tuple[float, int, Line]] = []
    for i, child in enumerate(children):
        if (
            child.__class__ is Line
            and child.tokens
            and child.tokens[0] == "event"
            and len(child.tokens) > 1
        ):
            frame = parse_number(child.tokens[1])
            if frame is not None:
                slots.append(i)
                events.append((frame, len(events), child))
    if not events:
        return children
    events.sort(key=lambda e: (e[0], e[1]))
    out = list(children)
    for i, (_, _, line) in zip(slots, events, strict=True):
        out[i] = line
    return out


def _text(line: Line) -> str:
    if line.kind == COMMENT:
        return line.raw.strip(" \t")
    return " ".join(line.tokens)


def format_text(doc: Document) -> str:
    """The canonical layout of a tree (see the module's docstring).

    Parameters
    ----------
    doc : Document
        Left unchanged.

    Returns
    -------
    str
        The text; formatting it again gives the same text.
    """
    eol = doc.eol()
    out: list[str] = []
    blank_pending = False

    def emit(depth: int, text: str) -> None:
        nonlocal blank_pending
        if blank_pending and out:
            out.append(eol)
        blank_pending = False
        out.append("\t" * depth + text + eol)

    stack: list[tuple[Iterator, int, Block | None]] = [(iter(doc.children), 0, None)]
    while stack:
        it, depth, block = stack[-1]
        node = next(it, None)
        if node is None:
            stack.pop()
            if block is not None and block.end is not None:
                emit(depth - 1, _text(block.end))
            continue
        if node.__class__ is Block:
            emit(depth, _text(node.begin))
            children = node.children
            if node.kind_name == "keytrack":
                children = _sorted_events(children)
            stack.append((iter(children), depth + 1, node))
        elif node.kind == BLANK:
            blank_pending = True
        else:
            emit(depth, _text(node))
    return doc.bom + "".join(out)


def format_bytes(data: bytes | str, path: str = "<text>") -> bytes:
    """Canonical bytes of a file's content."""
    return format_text(parse(data, path)).encode("utf-8", "surrogateescape")
