"""Alias PIX: the project's decoder against its encoder, ImageMagick, and bad files."""

from __future__ import annotations

import io
import struct
import subprocess

import numpy as np
import pytest
from PIL import Image

from soundsync_tui.images import pix
from soundsync_tui.images.load import ImageLoadError, load_image
from tests.tools import require_tool


def _random_image(h, w, seed=0, runs=True):
    rng = np.random.default_rng(seed)
    img = rng.integers(0, 256, (h, w, 3), dtype=np.uint8)
    if runs:  # long runs too, including one longer than 255 pixels when wide enough
        img[h // 2, :] = (10, 200, 30)
        img[0, : w // 2] = img[0, 0]
    return img


def _header(w, h, bpp=24):
    return struct.pack(">5H", w, h, 0, 0, bpp)


@pytest.mark.parametrize("shape", [(1, 1), (3, 5), (17, 300), (40, 64)])
def test_roundtrip_24bit(shape):
    img = _random_image(*shape)
    data = pix.encode_pix(img)
    assert data[:10] == _header(shape[1], shape[0])
    assert np.array_equal(pix.decode_pix(data), img)


def test_roundtrip_8bit_is_grey():
    grey = np.arange(60, dtype=np.uint8).reshape(6, 10) * 4
    data = pix.encode_pix(grey, bits=8)
    out = pix.decode_pix(data)
    assert out.shape == (6, 10, 3)
    assert np.array_equal(out[:, :, 0], grey) and np.array_equal(out[:, :, 2], grey)


def test_byte_order_is_blue_green_red():
    data = _header(2, 1) + bytes([1, 10, 20, 30, 1, 200, 100, 50])
    out = pix.decode_pix(data)
    assert out[0, 0].tolist() == [30, 20, 10]
    assert out[0, 1].tolist() == [50, 100, 200]


def test_runs_longer_than_255_are_split_and_never_cross_lines():
    img = np.zeros((2, 600, 3), dtype=np.uint8)
    data = pix.encode_pix(img)
    # 600 = 255 + 255 + 90 per line, one 4-byte record each
    assert len(data) == 10 + 2 * 3 * 4
    assert list(data[10::4]) == [255, 255, 90, 255, 255, 90]


def _imagemagick_decode(path):
    exe = require_tool("ImageMagick")  # fails under CI when it is missing
    # "[0]": ImageMagick 6.9's PIX reader drops a single-image file unless
    # asked for a fixed number of scenes (it fails looking for a next one).
    cmd = [exe, f"pix:{path}[0]", "png:-"]
    out = subprocess.run(cmd, capture_output=True, check=True, timeout=30).stdout
    return np.asarray(Image.open(io.BytesIO(out)).convert("RGB"))


@pytest.mark.parametrize("shape,seed", [((7, 9), 1), ((32, 48), 2), ((5, 700), 3)])
def test_agrees_with_imagemagick(tmp_path, shape, seed):
    img = _random_image(*shape, seed=seed)
    path = tmp_path / "frog.10"
    path.write_bytes(pix.encode_pix(img))
    ours = load_image(path)
    assert ours.format == "PIX"
    theirs = _imagemagick_decode(path)
    assert theirs.shape == ours.rgb.shape
    assert np.array_equal(theirs, ours.rgb)


def test_demo_pix_files_agree_with_imagemagick():
    """Only the 24-bit files: ImageMagick 6.9 (Q16) scales an 8-bit PIX value as a
    quantum before using it as a colour-map index ("InvalidColormapIndex") and
    reads every nonzero grey as black, so it is no reference for 8-bit files."""
    from soundsync_tui.images.demo_art import DEMO_PIX

    pix_files = [
        p
        for p in sorted(DEMO_PIX.iterdir())
        if load_image(p).format == "PIX" and pix.parse_header(p.read_bytes())[4] == 24
    ]
    assert len(pix_files) >= 3, "the demo project should hold some 24-bit Alias PIX images"
    for path in pix_files:
        assert np.array_equal(_imagemagick_decode(path), load_image(path).rgb), path.name


@pytest.mark.parametrize(
    "data,needle",
    [
        (_header(4, 1) + bytes([0, 1, 2, 3, 4, 1, 2, 3]), "run count 0"),
        (
            _header(4, 2) + bytes([3, 1, 2, 3, 3, 1, 2, 3, 2, 0, 0, 0]),
            "crosses the end of scanline 0",
        ),
        (_header(4, 1) + bytes([9, 1, 2, 3]), "crosses the end of scanline 0"),
        (_header(4, 3) + bytes([4, 1, 2, 3, 4, 1, 2]), "truncated"),
        (_header(4, 3), "truncated"),
        (_header(4, 3)[:7], "truncated header"),
        (_header(20000, 2) + bytes([1, 1, 2, 3]), "too large"),
        (_header(16000, 16000) + bytes([1, 1, 2, 3]), "too large"),
        (_header(0, 5) + bytes([1, 1, 2, 3]), "empty"),
        (_header(4, 1, bpp=16) + bytes([4, 1, 2, 3]), "bits per pixel"),
        (_header(2, 1, bpp=8) + bytes([1, 7, 0, 9]), "run count 0"),
    ],
)
def test_malformed_pix_is_an_error(data, needle):
    with pytest.raises(pix.PixError, match=needle):
        pix.decode_pix(data)


def test_malformed_pix_file_gives_load_error_naming_file(tmp_path):
    path = tmp_path / "frog.20"
    path.write_bytes(_header(8, 8) + bytes([8, 1, 2, 3]) * 3)  # 3 of 8 scanlines
    with pytest.raises(ImageLoadError) as err:
        load_image(path)
    assert str(path) in str(err.value)
    assert "Alias PIX: truncated: 3 of 8 scanlines" in str(err.value)


def test_huge_dimensions_refused_before_allocating(monkeypatch):
    called = []
    real_repeat = np.repeat

    def spy(*a, **k):
        called.append(a)
        return real_repeat(*a, **k)

    monkeypatch.setattr(pix.np, "repeat", spy)
    with pytest.raises(pix.PixError, match="too large"):
        pix.decode_pix(_header(16384, 16384) + bytes([255, 0, 0, 0]) * 10)
    assert called == []


def test_trailing_bytes_after_the_image_are_ignored():
    img = _random_image(3, 4, runs=False)
    out = pix.decode_pix(pix.encode_pix(img) + b"\x00\x00garbage")
    assert np.array_equal(out, img)
