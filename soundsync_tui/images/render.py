"""Draw an image into terminal cells.

Three modes, all keeping the image's aspect ratio inside a box of
``width x height`` cells (a cell is taken to be twice as tall as wide, so a
half cell is a square pixel):

``"truecolor"``
    Each cell is an upper half block ``▀`` whose foreground is the top pixel
    and background the bottom pixel (24-bit colour).
``"256"``
    The same with both colours quantised to the xterm 256-colour palette
    (the 6x6x6 cube and the 24 greys).
``"ascii"``
    One printable ASCII character per cell from a luminance ramp, no colour:
    for ``--ascii`` and monochrome terminals.

The image is centred; cells outside it are blank with the terminal's own
colours.  A :class:`Cells` grid is plain data (testable cell by cell, no
Rich): :func:`to_ansi` turns it into text with escape sequences (for the
``image`` command); the widgets turn it into Rich segments and Textual strips
(:mod:`soundsync_tui.widgets.cells`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from soundsync_tui.images.load import resize_to_fit

MODES = ("truecolor", "256", "ascii")
UPPER = "\u2580"  # ▀
LOWER = "\u2584"  # ▄
RAMP = " .:-=+*#%@"
"""ASCII luminance ramp, dark to light."""
DEFAULT = -1
"""Colour value meaning "the terminal's default colour"."""

_CUBE = np.array([0, 95, 135, 175, 215, 255], dtype=np.int32)
_GREYS = 8 + 10 * np.arange(24, dtype=np.int32)


@dataclass(frozen=True)
class Cells:
    """A rendered image: one character and two colours per cell.

    Attributes
    ----------
    mode : str
        One of :data:`MODES`.
    chars : tuple of str
        One string per row, each ``width`` characters long.
    fg, bg : numpy.ndarray
        ``int32`` ``(height, width)``: packed ``0xRRGGBB`` in truecolor mode,
        a palette index 0..255 in 256 mode, :data:`DEFAULT` for none.
    """

    mode: str
    chars: tuple[str, ...]
    fg: np.ndarray
    bg: np.ndarray

    @property
    def width(self) -> int:
        return int(self.fg.shape[1])

    @property
    def height(self) -> int:
        return int(self.fg.shape[0])

    def cell(self, x: int, y: int) -> tuple[str, int, int]:
        """``(character, fg, bg)`` of the cell at column x, row y."""
        return (self.chars[y][x], int(self.fg[y, x]), int(self.bg[y, x]))


def pixel_box(width: int, height: int) -> tuple[int, int]:
    """Pixels addressable in ``width x height`` cells: ``(width, 2 * height)``."""
    return (width, 2 * height)


def image_cells(img_w: int, img_h: int, width: int) -> int:
    """Rows of cells an image needs at ``width`` columns (half-block pixels)."""
    if img_w <= 0 or img_h <= 0 or width <= 0:
        return 0
    return max(1, round(width * img_h / img_w / 2))


def render_cells(rgb: np.ndarray, width: int, height: int, mode: str = "truecolor") -> Cells:
    """Draw an RGB image into ``width x height`` cells.

    Parameters
    ----------
    rgb : numpy.ndarray
        ``uint8`` ``(h, w, 3)``, any size (it is resized to fit, keeping its
        aspect ratio, and centred).
    width, height : int
        The box in cells.
    mode : {"truecolor", "256", "ascii"}

    Returns
    -------
    Cells
    """
    if mode not in MODES:
        raise ValueError(f"mode must be one of {MODES}")
    width, height = max(0, int(width)), max(0, int(height))
    box_w, box_h = pixel_box(width, height)
    canvas = np.zeros((box_h, box_w, 3), dtype=np.uint8)
    mask = np.zeros((box_h, box_w), dtype=bool)
    if width and height and rgb.size:
        img = resize_to_fit(np.asarray(rgb, dtype=np.uint8), box_w, box_h)
        ih, iw = img.shape[:2]
        # start on a cell boundary: a top row of half cells draws badly in some fonts
        y0, x0 = ((box_h - ih) // 2) & ~1, (box_w - iw) // 2
        canvas[y0 : y0 + ih, x0 : x0 + iw] = img
        mask[y0 : y0 + ih, x0 : x0 + iw] = True
    top, bottom = canvas[0::2], canvas[1::2]
    top_on, bottom_on = mask[0::2], mask[1::2]
    if mode == "ascii":
        return _ascii(top, bottom, top_on, bottom_on)
    pack = _pack_rgb if mode == "truecolor" else _to_256
    t, b = pack(top), pack(bottom)
    fg = np.where(top_on, t, np.where(bottom_on, b, DEFAULT)).astype(np.int32)
    bg = np.where(top_on & bottom_on, b, DEFAULT).astype(np.int32)
    glyph = np.where(top_on, UPPER, np.where(bottom_on, LOWER, " "))
    chars = tuple("".join(row) for row in glyph)
    return Cells(mode, chars, fg, bg)


def _ascii(top, bottom, top_on, bottom_on) -> Cells:
    luma_t = _luma(top)
    luma_b = _luma(bottom)
    n = top_on.astype(np.float64) + bottom_on
    total = luma_t * top_on + luma_b * bottom_on
    luma = np.divide(total, n, out=np.zeros_like(total), where=n > 0)
    index = np.clip(np.rint(luma / 255.0 * (len(RAMP) - 1)), 0, len(RAMP) - 1).astype(int)
    index[n == 0] = 0
    ramp = np.array(list(RAMP))
    chars = tuple("".join(row) for row in ramp[index])
    blank = np.full(top_on.shape, DEFAULT, dtype=np.int32)
    return Cells("ascii", chars, blank, blank.copy())


def _luma(rgb: np.ndarray) -> np.ndarray:
    rgb = rgb.astype(np.float64)
    return 0.2126 * rgb[..., 0] + 0.7152 * rgb[..., 1] + 0.0722 * rgb[..., 2]


def _pack_rgb(rgb: np.ndarray) -> np.ndarray:
    rgb = rgb.astype(np.int32)
    return (rgb[..., 0] << 16) | (rgb[..., 1] << 8) | rgb[..., 2]


def _to_256(rgb: np.ndarray) -> np.ndarray:
    """Nearest xterm-256 palette index (16..255) for each RGB pixel."""
    v = rgb.astype(np.int32)
    ci = np.abs(v[..., None] - _CUBE).argmin(axis=-1)  # per channel 0..5
    cube = _CUBE[ci]
    d_cube = ((cube - v) ** 2).sum(axis=-1)
    mean = v.mean(axis=-1)
    gi = np.clip(np.rint((mean - 8) / 10), 0, 23).astype(np.int32)
    grey = _GREYS[gi]
    d_grey = ((grey[..., None] - v) ** 2).sum(axis=-1)
    cube_index = 16 + 36 * ci[..., 0] + 6 * ci[..., 1] + ci[..., 2]
    return np.where(d_grey < d_cube, 232 + gi, cube_index).astype(np.int32)


def palette_rgb(index: int) -> tuple[int, int, int]:
    """RGB of an xterm palette index 16..255 (the cube and greys)."""
    if 232 <= index <= 255:
        g = int(_GREYS[index - 232])
        return (g, g, g)
    if 16 <= index < 232:
        i = index - 16
        return (int(_CUBE[i // 36]), int(_CUBE[(i // 6) % 6]), int(_CUBE[i % 6]))
    raise ValueError("only indexes 16..255 are defined here")


def _sgr(mode: str, fg: int, bg: int) -> str:
    parts = ["0"]
    if fg != DEFAULT:
        parts.append(
            f"38;5;{fg}" if mode == "256" else f"38;2;{fg >> 16};{(fg >> 8) & 255};{fg & 255}"
        )
    if bg != DEFAULT:
        parts.append(
            f"48;5;{bg}" if mode == "256" else f"48;2;{bg >> 16};{(bg >> 8) & 255};{bg & 255}"
        )
    return "\x1b[" + ";".join(parts) + "m"


def to_ansi(cells: Cells) -> str:
    """Text with SGR escape sequences, one line per row, ending in a newline.

    ASCII cells give plain text with no escape sequence at all.
    """
    if cells.mode == "ascii":
        return "".join(row + "\n" for row in cells.chars)
    out: list[str] = []
    for y in range(cells.height):
        fg, bg = cells.fg[y].tolist(), cells.bg[y].tolist()
        text = cells.chars[y]
        line: list[str] = []
        current = None
        for x in range(cells.width):
            style = (fg[x], bg[x])
            if style != current:
                line.append(_sgr(cells.mode, *style))
                current = style
            line.append(text[x])
        line.append("\x1b[0m\n")
        out.append("".join(line))
    return "".join(out)
