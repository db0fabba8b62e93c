"""The pose at every frame as PNG files, from the keyshape images."""

import numpy as np
from PIL import Image

from soundsync_tui.cli import main
from soundsync_tui.images.blend import fit_in_box
from soundsync_tui.images.load import load_image


def _png(path):
    return np.asarray(Image.open(path).convert("RGB"))


def test_keyset_view_shows_each_key_image_on_its_event_frame(frog, tmp_path):
    out = tmp_path / "seq" / "head"
    out.parent.mkdir()
    args = ["export", str(frog / "frog.track"), "--format", "images", "-o", str(out)]
    args += ["--view", "keyset", "--keytrack", "head", "--size", "64x48", "--end", "24"]
    assert main(args) == 0
    files = sorted(out.parent.iterdir())
    assert [f.name for f in files] == [f"head.{n:04d}.png" for n in range(1, 26)]
    # frame 5 is the event 'closed' (frog.10), frame 12 'closed' again, frame 20 'wide'
    closed = fit_in_box(load_image(frog / "pix" / "frog.10", box=(64, 48)).rgb, 64, 48)
    assert np.array_equal(_png(out.parent / "head.0006.png"), closed)
    assert np.array_equal(_png(out.parent / "head.0013.png"), closed)
    # between 'open' (6) and 'closed' (12), linear: a cross-fade, neither image
    mid = _png(out.parent / "head.0010.png")
    assert not np.array_equal(mid, closed)
    assert mid.mean() > 0.5 * closed.mean()  # a picture, not a black frame


def test_mixed_view_is_every_keyset_and_black_before_any_pose(frog, tmp_path):
    track = frog / "late.track"
    text = (frog / "frog.track").read_text().replace("event 0 open", "event 3 open")
    text = text.replace("event 0 stomp", "event 4 stomp").replace("event 0 lift", "event 4 lift")
    track.write_text(text)
    out = tmp_path / "m"
    args = ["export", str(track), "--format", "images", "-o", str(out), "--size", "32x32"]
    assert main(args + ["--end", "6"]) == 0
    first = _png(tmp_path / "m.0001.png")
    assert first.shape == (32, 32, 3) and first.max() == 0  # no pose yet: black
    assert _png(tmp_path / "m.0007.png").max() > 0


def test_a_key_without_a_loadable_image_is_named_and_nothing_is_written(frog, tmp_path):
    (frog / "pix" / "frog.10").write_bytes(b"not an image")
    out = tmp_path / "x"
    args = ["export", str(frog / "frog.track"), "--format", "images", "-o", str(out)]
    assert main(args + ["--end", "3"]) == 1
    assert not list(tmp_path.glob("x.*.png"))
