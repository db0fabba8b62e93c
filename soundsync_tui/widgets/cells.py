"""Rendered images as Rich segments and Textual strips.

:func:`soundsync_tui.images.render.render_cells` draws an image into plain
cell data (characters and packed colours, no Rich); this module turns that
data into what Textual draws: :func:`to_segments` (one list of Rich segments
per row, adjacent cells of one style merged) and :func:`image_strips` (the
strips of a thumbnail, cached per image, size and mode).
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from functools import lru_cache

from rich.color import Color
from rich.segment import Segment
from rich.style import Style
from textual.strip import Strip

from soundsync_tui.images.load import Thumbnail
from soundsync_tui.images.render import DEFAULT, Cells, render_cells

_STRIP_CACHE: OrderedDict[tuple, tuple[Thumbnail, list[Strip]]] = OrderedDict()
_STRIP_CACHE_SIZE = 2048
_STRIP_LOCK = threading.Lock()  # the palette and the preview render in workers


@lru_cache(maxsize=65536)
def _style(mode: str, fg: int, bg: int) -> Style:
    def color(v: int) -> Color | None:
        if v == DEFAULT:
            return None
        if mode == "256":
            return Color.from_ansi(v)
        return Color.from_rgb(v >> 16, (v >> 8) & 255, v & 255)

    return Style(color=color(fg), bgcolor=color(bg))


def to_segments(cells: Cells) -> list[list[Segment]]:
    """Rich segments, one list per row (adjacent cells of one style merged)."""
    rows: list[list[Segment]] = []
    plain = Style()
    for y in range(cells.height):
        text = cells.chars[y]
        fg, bg = cells.fg[y].tolist(), cells.bg[y].tolist()
        row: list[Segment] = []
        start = 0
        for x in range(1, cells.width + 1):
            if x == cells.width or fg[x] != fg[start] or bg[x] != bg[start]:
                if cells.mode == "ascii":
                    style = plain
                else:
                    style = _style(cells.mode, fg[start], bg[start])
                row.append(Segment(text[start:x], style))
                start = x
        rows.append(row)
    return rows


def cell_strips(cells: Cells) -> list[Strip]:
    """One Textual strip per row of cells."""
    return [Strip(row, cells.width) for row in to_segments(cells)]


def image_strips(thumb: Thumbnail, width: int, height: int, mode: str = "truecolor") -> list[Strip]:
    """Cell strips of a thumbnail drawn in ``width x height`` cells (cached).

    The cache holds the thumbnail object itself, so a key made of its ``id``
    cannot be reused by another object while the entry lives.
    """
    key = (id(thumb), width, height, mode)
    with _STRIP_LOCK:
        hit = _STRIP_CACHE.get(key)
        if hit is not None and hit[0] is thumb:
            _STRIP_CACHE.move_to_end(key)
            return hit[1]
    strips = cell_strips(render_cells(thumb.rgb, width, height, mode))
    with _STRIP_LOCK:
        _STRIP_CACHE[key] = (thumb, strips)
        while len(_STRIP_CACHE) > _STRIP_CACHE_SIZE:
            _STRIP_CACHE.popitem(last=False)
    return strips
