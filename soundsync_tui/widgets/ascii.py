"""--ascii for what Textual draws itself: a line filter that puts only ASCII
in every cell of the screen (borders, scrollbars, the footer, the command
palette, buttons), one character a cell, so nothing moves.

The editor's own widgets draw ASCII already in this mode (the timeline's and
the information bar's glyph tables); this filter is the rule for the rest:
box drawing becomes ``+ - | =``, blocks and bars ``# - _ |``, anything else
``?`` in each cell it takes (a wide character: two ``?``)."""

from __future__ import annotations

from functools import lru_cache

from rich.cells import cell_len
from rich.segment import Segment
from textual.filter import LineFilter

_MAP = {
    # lines
    "─": "-",
    "━": "=",
    "│": "|",
    "┃": "|",
    "╌": "-",
    "╍": "=",
    "┄": "-",
    "┅": "=",
    "┈": "-",
    "┉": "=",
    "╎": "|",
    "╏": "|",
    "┆": "|",
    "┇": "|",
    "┊": "|",
    "┋": "|",
    "═": "=",
    "║": "|",
    "╴": "-",
    "╶": "-",
    "╸": "=",
    "╺": "=",
    "╵": "|",
    "╷": "|",
    # corners and joints
    **{ch: "+" for ch in "┌┐└┘├┤┬┴┼╭╮╰╯┏┓┗┛┣┫┳┻╋╔╗╚╝╠╣╦╩╬┡┩╇╈╀╁╂╃╄╅╆╉╊┢┪┍┑┕┙┎┒┖┚"},
    # blocks: tall and thick borders, scrollbar thumbs, ends
    "█": "#",
    "▀": "-",
    "▄": "_",
    "▔": "-",
    "▁": "_",
    "▂": "_",
    "▃": "_",
    "▅": "#",
    "▆": "#",
    "▇": "#",
    "▉": "#",
    "▊": "|",
    "▋": "|",
    "▌": "|",
    "▍": "|",
    "▎": "|",
    "▏": "|",
    "▐": "|",
    "▕": "|",
    "░": ":",
    "▒": "%",
    "▓": "#",
    # punctuation Textual and the editor's texts use
    "…": ".",
    "•": "*",
    "·": ".",
    "▶": ">",
    "◀": "<",
    "▼": "v",
    "▲": "^",
    "►": ">",
    "◄": "<",
    "▸": ">",
    "◂": "<",
    "▾": "v",
    "▴": "^",
    "→": ">",
    "←": "<",
    "↑": "^",
    "↓": "v",
    "×": "x",
    "✓": "v",
    "✔": "v",
    "✕": "x",
    "✖": "x",
    "⏎": "<",
    "⌫": "<",
    "\u00a0": " ",
    "‘": "'",
    "’": "'",
    "“": '"',
    "”": '"',
    "–": "-",
    "—": "-",
}


@lru_cache(maxsize=4096)
def to_ascii_cells(text: str) -> str:
    """``text`` with each character as ASCII in as many cells as it took."""
    if text.isascii():
        return text
    out = []
    for ch in text:
        if ch.isascii():
            out.append(ch)
            continue
        mapped = _MAP.get(ch)
        if mapped is not None:
            out.append(mapped)
            continue
        out.append("?" * cell_len(ch))  # zero-width marks leave nothing
    return "".join(out)


class AsciiOnly(LineFilter):
    """Every segment's text as ASCII, its cells and style kept."""

    def apply(self, segments: list[Segment], background) -> list[Segment]:
        if all(seg.text.isascii() for seg in segments):
            return segments
        return [
            seg if seg.text.isascii() else Segment(to_ascii_cells(seg.text), seg.style, seg.control)
            for seg in segments
        ]
