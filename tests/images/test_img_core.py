"""images/ stays free of Textual and Rich; the demo images match their generator;
random bytes never crash the decoders."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from soundsync_tui.images import demo_art, pix
from soundsync_tui.images.load import ImageLoadError, decode, load_image


def test_images_package_does_not_import_textual_or_rich():
    code = (
        "import sys, pkgutil, importlib, soundsync_tui.images as p\n"
        "names = [m.name for m in pkgutil.iter_modules(p.__path__)]\n"
        "for n in names: importlib.import_module('soundsync_tui.images.' + n)\n"
        "from soundsync_tui.commands import image\n"
        "bad = [m for m in sys.modules if m.split('.')[0] in ('textual', 'rich')]\n"
        "print(len(names), bad)\n"
        "sys.exit(1 if bad or len(names) < 6 else 0)\n"
    )
    result = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=60
    )
    assert result.returncode == 0, result.stdout + result.stderr


def test_committed_demo_images_match_the_generator(tmp_path):
    written = demo_art.generate(tmp_path)
    assert sorted(p.name for p in written) == sorted(p.name for p in demo_art.DEMO_PIX.iterdir())
    formats = {}
    for path in written:
        committed = load_image(demo_art.DEMO_PIX / path.name)
        assert np.array_equal(committed.rgb, load_image(path).rgb), path.name
        formats[path.name] = committed.format
    names = ["frog.0", "frog.10", "frog.20", "frog.30", "frog.40", "stomp.60", "stomp.70"]
    assert {formats[n] for n in names} == {"PNG", "PIX"}
    assert all(formats[f"ref.{i}"] == "PIX" for i in range(1, 13))


def test_demo_keyshapes_are_distinct():
    shapes = ["open", "closed", "wide", "open2", "croak", "stomp", "lift"]
    images = [demo_art.draw_keyshape(s).astype(int) for s in shapes]
    for i in range(len(images)):
        for j in range(i + 1, len(images)):
            assert np.abs(images[i] - images[j]).sum(axis=2).astype(bool).sum() > 50, (
                shapes[i],
                shapes[j],
            )


@settings(max_examples=300, deadline=None)
@given(st.binary(min_size=0, max_size=300))
def test_random_bytes_never_crash(data):
    try:
        decode(data, "fuzz")
    except ImageLoadError as exc:
        assert str(exc).startswith("fuzz: ")


@settings(max_examples=300, deadline=None)
@given(
    st.integers(1, 40),
    st.integers(1, 12),
    st.sampled_from([8, 24]),
    st.binary(min_size=0, max_size=400),
)
def test_random_pix_bodies_decode_or_fail_cleanly(w, h, bpp, body):
    data = pix.HEADER.pack(w, h, 0, 0, bpp) + body
    try:
        out = pix.decode_pix(data)
    except pix.PixError:
        return
    assert out.shape == (h, w, 3) and out.dtype == np.uint8


@settings(max_examples=100, deadline=None)
@given(st.integers(1, 30), st.integers(1, 10), st.integers(0, 2**32 - 1))
def test_encode_decode_roundtrip_property(w, h, seed):
    rng = np.random.default_rng(seed)
    img = rng.integers(0, 4, (h, w, 3), dtype=np.uint8) * 60  # few colours: long runs
    assert np.array_equal(pix.decode_pix(pix.encode_pix(img)), img)
