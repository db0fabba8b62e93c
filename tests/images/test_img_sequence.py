"""Reference sequences ``name.N``: loaded forward until the sequence breaks."""

from __future__ import annotations

import pytest

from soundsync_tui.images.demo_art import DEMO_PIX
from soundsync_tui.images.sequence import find_sequence
from soundsync_tui.widgets.graphics import choose_protocol


def test_demo_reference_sequence():
    seq = find_sequence(DEMO_PIX, "ref", 1)
    assert len(seq) == 12 and seq.paths[0].name == "ref.1" and seq.paths[-1].name == "ref.12"


def test_stops_where_the_sequence_breaks(tmp_path):
    for n in (3, 4, 5, 7):
        (tmp_path / f"walk.{n}").write_bytes(b"x")
    seq = find_sequence(tmp_path, "walk", 3, start=100)
    assert [p.name for p in seq.paths] == ["walk.3", "walk.4", "walk.5"]
    assert seq.path_at(99.5) is None
    assert seq.path_at(100).name == "walk.3"
    assert seq.path_at(101.9).name == "walk.4"
    assert seq.path_at(102).name == "walk.5"
    assert seq.path_at(103) is None and seq.end == 103
    assert len(find_sequence(tmp_path, "walk", 6)) == 0
    assert len(find_sequence(tmp_path, "walk", 7)) == 1


def test_start_defaults_to_first_number(tmp_path):
    (tmp_path / "a.5").write_bytes(b"x")
    assert find_sequence(tmp_path, "a", 5).start == 5.0


@pytest.mark.parametrize("name", ["../ref", "/etc/ref", "", ".."])
def test_names_that_leave_the_folder_are_refused(tmp_path, name):
    with pytest.raises(ValueError):
        find_sequence(tmp_path, name, 1)


def test_graphics_protocol_choice():
    assert choose_protocol({}, is_tty=False) == "cells"
    assert (
        choose_protocol({"TERM": "xterm-kitty", "SSH_CONNECTION": "1 2 3 4"}, is_tty=True)
        == "cells"
    )
    assert choose_protocol({"SOUNDSYNC_TUI_GRAPHICS": "sixel"}, is_tty=False) == "sixel"
    assert (
        choose_protocol({"SOUNDSYNC_TUI_GRAPHICS": "cells", "TERM": "xterm"}, is_tty=True)
        == "cells"
    )
    assert choose_protocol({"TERM": "dumb"}, is_tty=True) == "cells"
