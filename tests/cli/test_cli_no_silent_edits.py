"""No quick edit destroys silently: ``event add`` on an occupied frame names
what is there (``--replace`` replaces it); ``event move`` and ``shift`` never
land on or pass an event (refused, naming how far they could go); a command
that would change nothing says so and exits 1.  Nothing is written when refused."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from tests.cli.test_cli_quick_edits import CLASSIC_TRACK, DEMO, changed_lines, cli

SHIFT_TRACK = (
    "fps 24\n"
    "begin keytrack head\n"
    "\tevent 5 closed linear 1.0\n"
    "\tevent 70 open flat 1.0\n"
    "\tevent 79 wide smooth 0.8\n"
    "\tevent 83 closed flat 1.0\n"
    "end\n"
)


@pytest.fixture
def project(tmp_path):
    root = tmp_path / "frog"
    shutil.copytree(DEMO, root)
    shutil.copyfile(CLASSIC_TRACK, root / "frog.track")
    return root


def refused(r, track: Path, before: str, message: str):
    assert r.returncode == 1, (r.stdout, r.stderr)
    assert r.stdout == ""
    assert message in r.stderr, r.stderr
    assert track.read_text() == before


def test_event_add_on_an_occupied_frame_names_what_is_there(project):
    track = project / "frog.track"
    before = track.read_text()
    r = cli("event", "add", track, "head", 9, "open")
    refused(r, track, before, "frame 9 already holds closed linear 1.0; --replace to replace it")
    r = cli("event", "add", track, "head", 9, "open", "--replace")
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip().endswith("replaced closed at 9 with open")
    assert changed_lines(before, track.read_text()) == [
        ("        event 9 closed linear 1.0", "        event 9 open flat 1.0")
    ]
    after = track.read_text()
    r = cli("event", "add", track, "head", 9, "open", "flat", "1", "--replace")
    refused(r, track, after, "frame 9 already holds open flat 1.0: nothing to change")


def test_event_move_never_lands_on_or_passes_an_event(project):
    track = project / "frog.track"  # head: 0 4 9 14 20 30 40
    before = track.read_text()
    r = cli("event", "move", track, "head", 4, 9)
    refused(
        r,
        track,
        before,
        "the event at 4 cannot move to 9: the event at 9 (closed linear 1.0) is in the way; "
        "a move never passes another event, so it can go as far as 8 (a move by 4)",
    )
    # the alt+left from 14 to 4, past 9 and onto 4
    r = cli("event", "move", track, "head", 14, 4)
    refused(r, track, before, "so it can go as far as 10 (a move by -4)")
    r = cli("event", "move", track, "head", 9, 10)
    assert r.returncode == 0, r.stderr
    assert changed_lines(before, track.read_text()) == [
        ("        event 9 closed linear 1.0", "        event 10 closed linear 1.0")
    ]
    after = track.read_text()
    r = cli("event", "move", track, "head", 10, 10)
    refused(r, track, after, "the event is already on frame 10")
    r = cli("event", "move", track, "head", 10, "00:00:00:10")  # the same frame, spelt otherwise
    refused(r, track, after, "the event is already on frame 00:00:00:10")


def test_shift_never_moves_an_event_past_one_outside_the_range(tmp_path):
    track = tmp_path / "t.track"
    track.write_text(SHIFT_TRACK)
    # the case: 79 would pass the event at 83
    r = cli("shift", track, 5, "--from", 70, "--to", 80)
    refused(
        r,
        track,
        SHIFT_TRACK,
        "the event at 79 cannot move to 84: the event at 83 (closed flat 1.0) is in the way; "
        "a move never passes another event, so it can go as far as 82 (a move by 3)",
    )
    r = cli("shift", track, -70, "--from", 70, "--to", 80)
    refused(r, track, SHIFT_TRACK, "so it can go as far as 6 (a move by -64)")
    r = cli("shift", track, 3, "--from", 70, "--to", 80)
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip().endswith("shift by 3")
    assert track.read_text() == SHIFT_TRACK.replace("event 79", "event 82").replace(
        "event 70", "event 73"
    )


def test_commands_that_change_nothing_say_so(project):
    track = project / "frog.track"
    before = track.read_text()
    r = cli("shift", track, 5, "--from", 41, "--to", 60)
    refused(r, track, before, "no event or mark between frames 41 and 60: nothing to shift")
    r = cli("shift", track, 0)
    refused(r, track, before, "a shift by 0 frames changes nothing")
    r = cli("fps", track, 24, "--keep-time")
    refused(r, track, before, "the track is already at 24 fps: nothing to change")
    r = cli("fps", track, 24, "--keep-frames")
    refused(r, track, before, "the track is already at 24 fps: nothing to change")
    r = cli("mark", "rm", track, 3)
    refused(r, track, before, "no mark on frame 3")
    r = cli("event", "rm", track, "head", 3)
    refused(r, track, before, "keytrack 'head' has no event on frame 3")


def test_fps_keep_time_collision_names_an_option_that_exists(tmp_path):
    track = tmp_path / "t.track"
    text = "fps 30\nbegin keytrack a\n\tevent 10 k flat 1\n\tevent 11 k flat 1\nend\n"
    track.write_text(text)
    r = cli("fps", track, 12, "--keep-time")
    refused(r, track, text, "at fractional frames they stay apart); --fractional keeps")
    r = cli("fps", track, 12, "--keep-time", "--fractional")
    assert r.returncode == 0, r.stderr
    assert "\tevent 4 k flat 1\n\tevent 4.4 k flat 1\n" in track.read_text()
    assert cli("fps", track, 24, "--keep-frames", "--fractional").returncode == 2
