"""Reference sequences ``name.N``: loaded forward until the sequence breaks."""

from __future__ import annotations

import pytest

from soundsync_tui.images.demo_art import DEMO_PIX
from soundsync_tui.images.sequence import ReferenceRequest, find_sequence, parse_reference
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


@pytest.mark.parametrize(
    ("text", "name", "first", "start"),
    [
        ("ref", "ref", 1, 42.0),  # FIRST 1, START the playhead
        ("ref 3", "ref", 3, 42.0),
        ("ref 0 10", "ref", 0, 10.0),
        ("  walk\t12   -4.5 ", "walk", 12, -4.5),
        ("ref 1 1e2", "ref", 1, 100.0),
    ],
)
def test_reference_input_good(text, name, first, start):
    assert parse_reference(text, 42) == ReferenceRequest(name, first, start)


def test_reference_input_empty_means_none():
    assert parse_reference("", 5) is None
    assert parse_reference("  \t ", 5) is None


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("ref x", "reference FIRST must be a whole number 0 or more, not 'x'"),
        ("ref -1", "reference FIRST must be a whole number 0 or more, not '-1'"),
        ("ref 1.5", "reference FIRST must be a whole number 0 or more, not '1.5'"),
        ("ref \u0663", "reference FIRST must be a whole number 0 or more, not '\u0663'"),
        ("ref 1 soon", "reference START must be a frame number, not 'soon'"),
        ("ref 1 nan", "reference START must be a frame number, not 'nan'"),
        ("ref 1 inf", "reference START must be a frame number, not 'inf'"),
        ("ref 1 2 3", "reference: 4 words; expected NAME [FIRST [START]]"),
        ("../etc 1", "reference name '../etc' must be a plain file name"),
        ("a/b", "reference name 'a/b' must be a plain file name"),
        ("..", "reference name '..' must be a plain file name"),
        ("a/\x1b[2J 1", "reference name 'a/\\x1b[2J' must be a plain file name"),
        ("ref 1 \x9b2J", "reference START must be a frame number, not '\\x9b2J'"),
    ],
)
def test_reference_input_bad_says_why(text, message):
    with pytest.raises(ValueError) as err:
        parse_reference(text, 0)
    assert str(err.value) == message


def test_reference_request_message():
    assert ReferenceRequest("ref", 1, 10.0).message(12) == "reference ref: 12 images from frame 10"
    assert ReferenceRequest("ref", 4, 2.5).message(0) == "no pix/ref.4"
    assert ReferenceRequest("r\x07", 1, 0.0).message(0) == "no pix/r\\x07.1"
