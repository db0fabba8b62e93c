"""``soundsync-tui image FILE``: prints any keyshape image as terminal cells."""

from __future__ import annotations

import numpy as np
from PIL import Image

from soundsync_tui.cli import main
from soundsync_tui.images import pix
from soundsync_tui.images.demo_art import DEMO_PIX


def test_prints_a_demo_pix_as_truecolor_half_blocks(capsys):
    assert main(["image", str(DEMO_PIX / "frog.10"), "--width", "24"]) == 0
    out = capsys.readouterr().out
    lines = out.splitlines()
    assert len(lines) == 9  # 96x72 at 24 columns: 18 pixel rows = 9 cells
    assert all(line.endswith("\x1b[0m") for line in lines)
    assert "\x1b[0;38;2;168;200;224;48;2;168;200;224m\u2580" in lines[0]  # the sky colour
    assert all(line.count("\u2580") == 24 for line in lines)


def test_ascii_is_plain_and_shaped(capsys, tmp_path):
    img = np.zeros((4, 8, 3), dtype=np.uint8)
    img[:, 4:] = 255
    path = tmp_path / "half"
    path.write_bytes(pix.encode_pix(img))
    assert main(["image", str(path), "--width", "8", "--ascii"]) == 0
    assert capsys.readouterr().out == "    @@@@\n    @@@@\n"


def test_256_colours(capsys, tmp_path):
    path = tmp_path / "red.png"
    Image.new("RGB", (2, 2), (255, 0, 0)).save(path)
    assert main(["image", str(path), "--width", "2", "--colors", "256"]) == 0
    assert capsys.readouterr().out == "\x1b[0;38;5;196;48;5;196m\u2580\u2580\x1b[0m\n"


def test_no_color_environment_gives_ascii(capsys, monkeypatch):
    monkeypatch.setenv("NO_COLOR", "1")
    assert main(["image", str(DEMO_PIX / "frog.0"), "--width", "10"]) == 0
    out = capsys.readouterr().out
    assert out.isascii() and "\x1b" not in out


def test_bad_file_is_exit_1_with_a_clean_message(capsys, tmp_path):
    path = tmp_path / "evil\x1b[31mname"
    path.write_bytes(b"\x89PNG\r\n\x1a\nbroken")
    assert main(["image", str(path)]) == 1
    err = capsys.readouterr().err
    assert "error:" in err and "PNG: corrupt or truncated" in err
    assert "\x1b" not in err


def test_bad_width_is_usage_error(capsys):
    assert main(["image", str(DEMO_PIX / "frog.0"), "--width", "0"]) == 2
