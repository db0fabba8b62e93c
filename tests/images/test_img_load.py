"""Loading by content: the allowed formats, refused ones, bombs, corrupt files, the cache."""

from __future__ import annotations

import io
import os

import numpy as np
import pytest
from PIL import Image

from soundsync_tui.images import load, pix
from soundsync_tui.images.load import ImageLoadError, ThumbnailCache, identify, load_image

IMG = np.zeros((6, 8, 3), dtype=np.uint8)
IMG[:3] = (255, 0, 0)
IMG[3:] = (0, 0, 255)


def _pillow_bytes(fmt, img=IMG, **kw):
    buf = io.BytesIO()
    mode = kw.pop("mode", "RGB")
    Image.fromarray(img).convert(mode).save(buf, format=fmt, **kw)
    return buf.getvalue()


@pytest.mark.parametrize(
    "fmt,expect,mode",
    [
        ("PNG", "PNG", "RGB"),
        ("TIFF", "TIFF", "RGB"),
        ("BMP", "BMP", "RGB"),
        ("PPM", "PPM", "RGB"),
        ("SGI", "SGI", "RGB"),
        ("JPEG", "JPEG", "RGB"),
        ("PPM", "PPM", "L"),
    ],
)
def test_each_allowed_format_loads_without_extension(tmp_path, fmt, expect, mode):
    path = tmp_path / "frog.10"  # no extension, as Alias names images
    path.write_bytes(_pillow_bytes(fmt, mode=mode, **({"quality": 95} if fmt == "JPEG" else {})))
    pic = load_image(path)
    assert pic.format == expect
    assert pic.rgb.shape == (6, 8, 3)
    if fmt != "JPEG" and mode == "RGB":
        assert np.array_equal(pic.rgb, IMG)
    elif mode == "RGB":  # lossy
        assert np.abs(pic.rgb[[0, 5]].astype(int) - IMG[[0, 5]]).max() < 40
    else:  # grey: red top is lighter than blue bottom
        assert abs(int(pic.rgb[0, 0].mean()) - int(pic.rgb[5, 0].mean())) > 20


def test_extension_is_ignored(tmp_path):
    path = tmp_path / "mouth.png"
    path.write_bytes(pix.encode_pix(IMG))  # PIX content under a .png name
    assert load_image(path).format == "PIX"


def test_png_alpha_is_composited_over_black(tmp_path):
    rgba = np.zeros((2, 2, 4), dtype=np.uint8)
    rgba[..., 0] = 200
    rgba[..., 3] = [[255, 0], [128, 255]]
    buf = io.BytesIO()
    Image.fromarray(rgba, "RGBA").save(buf, format="PNG")
    (tmp_path / "a").write_bytes(buf.getvalue())
    rgb = load_image(tmp_path / "a").rgb
    assert rgb[0, 0].tolist() == [200, 0, 0]
    assert rgb[0, 1].tolist() == [0, 0, 0]
    assert rgb[1, 0].tolist() == [100, 0, 0]


@pytest.mark.parametrize(
    "fmt,name", [("EPS", "EPS"), ("GIF", "GIF"), ("WEBP", "WebP"), ("PDF", "PDF")]
)
def test_pillow_readable_format_outside_the_list_is_refused(tmp_path, fmt, name):
    try:
        data = _pillow_bytes(fmt)
    except (OSError, KeyError) as exc:  # e.g. EPS needs Ghostscript to *write*
        if fmt != "EPS":
            raise
        data = b"%!PS-Adobe-3.0 EPSF-3.0\n%%BoundingBox: 0 0 8 6\n" + str(exc).encode()
    path = tmp_path / "frog.png"
    path.write_bytes(data)
    with pytest.raises(ImageLoadError, match=f"{name}.*not supported"):
        load_image(path)


def test_unknown_content_is_refused(tmp_path):
    path = tmp_path / "notes.txt"
    path.write_bytes(b"hello, this is not an image at all\n")
    with pytest.raises(ImageLoadError, match="not an image in a supported format"):
        load_image(path)


def test_empty_and_missing_files(tmp_path):
    (tmp_path / "empty").write_bytes(b"")
    with pytest.raises(ImageLoadError, match="empty file"):
        load_image(tmp_path / "empty")
    with pytest.raises(ImageLoadError, match="no such file"):
        load_image(tmp_path / "missing")
    with pytest.raises(ImageLoadError, match="directory"):
        load_image(tmp_path)


@pytest.mark.parametrize("fmt", ["PNG", "JPEG", "TIFF", "BMP", "SGI"])
def test_truncated_pillow_files_are_errors(tmp_path, fmt):
    big = np.random.default_rng(0).integers(0, 255, (64, 64, 3), dtype=np.uint8)
    data = _pillow_bytes(fmt, big)
    path = tmp_path / "cut"
    path.write_bytes(data[: len(data) // 2])
    with pytest.raises(ImageLoadError, match=f"{fmt}: corrupt or truncated"):
        load_image(path)


def test_png_decompression_bomb_is_an_error(tmp_path):
    # A PNG header claiming 20000x20000 pixels (tiny file, huge image).
    im = Image.new("1", (20000, 20000))
    buf = io.BytesIO()
    im.save(buf, format="PNG")
    path = tmp_path / "bomb"
    path.write_bytes(buf.getvalue())
    assert os.path.getsize(path) < 200_000
    with pytest.raises(ImageLoadError, match="too large"):
        load_image(path)


def test_file_size_limit(tmp_path, monkeypatch):
    monkeypatch.setattr(load, "MAX_FILE_BYTES", 100)
    path = tmp_path / "big"
    path.write_bytes(b"\x89PNG\r\n\x1a\n" + bytes(200))
    with pytest.raises(ImageLoadError, match="file too large"):
        load_image(path)


def test_identify_by_magic():
    assert identify(b"\x89PNG\r\n\x1a\n....") == "PNG"
    assert identify(b"\xff\xd8\xff\xe0") == "JPEG"
    assert identify(b"P6\n8 6\n255\n") == "PPM"
    assert identify(b"P5\n8 6\n255\n") == "PPM"
    assert identify(pix.encode_pix(IMG)[:32]) == "PIX"
    assert identify(b"GIF89a") == "refused:GIF"
    assert identify(b"\x00\x00\x00\x00") is None


def test_pix_474_wide_is_not_mistaken_for_sgi(tmp_path):
    img = np.zeros((2, 474, 3), dtype=np.uint8)
    img[:, 100:] = (9, 8, 7)
    path = tmp_path / "wide"
    path.write_bytes(pix.encode_pix(img))
    pic = load_image(path)
    assert pic.format == "PIX" and np.array_equal(pic.rgb, img)


def test_fit_size_keeps_aspect():
    assert load.fit_size(96, 72, 16, 16) == (16, 12)
    assert load.fit_size(10, 100, 16, 16) == (2, 16)
    assert load.fit_size(1, 1, 5, 3) == (3, 3)


def test_thumbnail_cache_hits_and_reloads_on_change(tmp_path):
    path = tmp_path / "frog.0"
    path.write_bytes(pix.encode_pix(IMG))
    cache = ThumbnailCache()
    a = cache.thumbnail(path, 16, 16)
    assert a.error is None and a.format == "PIX" and a.rgb.shape == (12, 16, 3)
    b = cache.thumbnail(path, 16, 16)
    assert b is a and cache.hits == 1 and cache.misses == 1
    green = np.full((6, 8, 3), (0, 255, 0), dtype=np.uint8)
    path.write_bytes(_pillow_bytes("PNG", green))
    st = path.stat()
    os.utime(path, ns=(st.st_atime_ns, st.st_mtime_ns + 10**9))
    c = cache.thumbnail(path, 16, 16)
    assert c.format == "PNG" and c.rgb[0, 0].tolist() == [0, 255, 0]


def test_thumbnail_of_a_bad_file_is_a_placeholder_with_the_error(tmp_path):
    path = tmp_path / "frog.40"
    path.write_bytes(b"\x89PNG\r\n\x1a\n\x00\x00")
    thumb = ThumbnailCache().thumbnail(path, 16, 8)
    assert thumb.error is not None and str(path) in thumb.error and "PNG" in thumb.error
    assert thumb.rgb.shape == (8, 8, 3)
    assert np.array_equal(thumb.rgb, load.placeholder(8))


def test_thumbnail_of_a_missing_file(tmp_path):
    thumb = ThumbnailCache().thumbnail(tmp_path / "nope", 10, 10)
    assert "no such file" in thumb.error
