"""The cell renderer, checked cell by cell on small synthetic images."""

from __future__ import annotations

import numpy as np
import pytest

from soundsync_tui.images import render
from soundsync_tui.images.render import DEFAULT, UPPER, render_cells, to_ansi
from soundsync_tui.widgets.cells import to_segments

R, G, B, W = (255, 0, 0), (0, 255, 0), (0, 0, 255), (255, 255, 255)


def _img(rows):
    return np.array(rows, dtype=np.uint8)


def _rgb(v):
    return (v >> 16, (v >> 8) & 255, v & 255)


def test_truecolor_half_blocks_cell_by_cell():
    # 2x4 pixels into 2x2 cells: exact fit, no resize
    img = _img([[R, G], [B, W], [G, R], [W, B]])
    cells = render_cells(img, 2, 2, "truecolor")
    assert cells.chars == (UPPER * 2, UPPER * 2)
    assert [_rgb(cells.fg[0, x]) for x in range(2)] == [R, G]
    assert [_rgb(cells.bg[0, x]) for x in range(2)] == [B, W]
    assert [_rgb(cells.fg[1, x]) for x in range(2)] == [G, R]
    assert [_rgb(cells.bg[1, x]) for x in range(2)] == [W, B]


def test_aspect_kept_and_centred_horizontally():
    # a 2x2 image in 6x1 cells: 2 pixels wide, 2 tall, centred in 6 columns
    img = _img([[R, G], [B, W]])
    cells = render_cells(img, 6, 1)
    assert cells.chars == ("  " + UPPER * 2 + "  ",)
    assert cells.cell(0, 0) == (" ", DEFAULT, DEFAULT)
    assert _rgb(cells.fg[0, 2]) == R and _rgb(cells.bg[0, 2]) == B
    assert cells.cell(5, 0) == (" ", DEFAULT, DEFAULT)


def test_aspect_kept_and_centred_vertically_with_half_cells():
    # a 6x1 strip in 6x3 cells: 6 pixel rows; centred at pixel row 2 -> top half of row 1
    img = _img([[R, G, B, W, R, G]])
    cells = render_cells(img, 6, 3)
    assert cells.chars == (" " * 6, UPPER * 6, " " * 6)
    assert [_rgb(cells.fg[1, x]) for x in range(6)] == [R, G, B, W, R, G]
    assert (cells.bg[1] == DEFAULT).all() and (cells.fg[0] == DEFAULT).all()


def test_odd_pixel_rows_end_in_a_top_half_cell():
    # 2x3 pixels in 2x2 cells: pixel rows 0-2 are image, row 3 padding
    cells = render_cells(_img([[R, G], [B, W], [G, R]]), 2, 2)
    assert cells.chars == (UPPER * 2, UPPER * 2)
    assert [_rgb(cells.fg[1, x]) for x in range(2)] == [G, R]
    assert (cells.bg[1] == DEFAULT).all()


def test_downscale_averages():
    img = np.zeros((4, 4, 3), dtype=np.uint8)
    img[:, :2] = 255  # left half white, right half black
    cells = render_cells(img, 2, 1)
    assert _rgb(cells.fg[0, 0]) == W and _rgb(cells.bg[0, 0]) == W
    assert _rgb(cells.fg[0, 1]) == (0, 0, 0)


def test_256_colour_palette_indexes():
    img = _img([[R, (128, 128, 128)], [(0, 0, 0), (95, 135, 175)]])
    cells = render_cells(img, 2, 1, "256")
    assert cells.cell(0, 0) == (UPPER, 196, 16)  # pure red, black in the cube
    fg, bg = cells.fg[0, 1], cells.bg[0, 1]
    assert 232 <= fg <= 255 and render.palette_rgb(int(fg)) == (128, 128, 128)
    assert render.palette_rgb(int(bg)) == (95, 135, 175)


@pytest.mark.parametrize("seed", [0, 1])
def test_256_is_the_nearest_palette_colour(seed):
    rng = np.random.default_rng(seed)
    pixels = rng.integers(0, 256, (50, 3))
    table = np.array([render.palette_rgb(i) for i in range(16, 256)])
    got = render._to_256(pixels.astype(np.uint8))
    best = ((table[None, :, :] - pixels[:, None, :]) ** 2).sum(axis=2).min(axis=1)
    chosen = ((table[got - 16] - pixels) ** 2).sum(axis=1)
    assert np.array_equal(chosen, best)


def test_ascii_luminance_ramp_cell_by_cell():
    black, grey, white = (0, 0, 0), (128, 128, 128), (255, 255, 255)
    img = _img([[black, grey, white], [black, grey, white]])
    cells = render_cells(img, 3, 1, "ascii")
    assert cells.chars == (" " + render.RAMP[5] + "@",)  # 128/255 * 9 = 4.5 -> 5
    assert (cells.fg == DEFAULT).all() and (cells.bg == DEFAULT).all()
    text = to_ansi(cells)
    assert text == " +@\n" and text.isascii() and "\x1b" not in text


def test_ascii_is_pure_ascii_for_any_image():
    img = np.random.default_rng(2).integers(0, 256, (30, 40, 3), dtype=np.uint8)
    out = to_ansi(render_cells(img, 20, 7, "ascii"))
    assert out.isascii() and all(32 <= ord(c) < 127 for c in out.replace("\n", ""))
    assert out.count("\n") == 7


def test_to_ansi_truecolor_sequences():
    img = _img([[R], [B]])
    out = to_ansi(render_cells(img, 1, 1))
    assert out == "\x1b[0;38;2;255;0;0;48;2;0;0;255m" + UPPER + "\x1b[0m\n"


def test_to_ansi_256_sequences():
    out = to_ansi(render_cells(_img([[R], [B]]), 1, 1, "256"))
    assert out == "\x1b[0;38;5;196;48;5;21m" + UPPER + "\x1b[0m\n"


def test_segments_merge_same_style_and_keep_width():
    img = np.zeros((2, 4, 3), dtype=np.uint8)
    img[:, 2:] = 255
    rows = to_segments(render_cells(img, 4, 1))
    assert len(rows) == 1 and [s.text for s in rows[0]] == [UPPER * 2, UPPER * 2]
    assert rows[0][0].style.color.triplet == (0, 0, 0)
    assert rows[0][1].style.bgcolor.triplet == (255, 255, 255)


def test_empty_box_and_bad_mode():
    cells = render_cells(_img([[R]]), 0, 0)
    assert cells.width == 0 and cells.height == 0 and to_ansi(cells) == ""
    with pytest.raises(ValueError):
        render_cells(_img([[R]]), 1, 1, "sixel")


def test_image_cells_rows_for_width():
    assert render.image_cells(96, 72, 16) == 6
    assert render.image_cells(100, 10, 40) == 2
