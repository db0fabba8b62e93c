"""Hostile text on the command line and in file names never reaches the terminal
raw (issue 10 item 5): argparse's errors, usage errors, failures, ``info``,
``check`` and ``check --json``, run in a subprocess like a user would.  And
``mark add`` asks the one mark rule (``model.text.mark_problem``)."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from soundsync_tui.model.text import shown

DEMO = Path(__file__).resolve().parents[2] / "soundsync_tui" / "demo" / "frog"
CLASSIC_TRACK = Path(__file__).resolve().parents[1] / "editor" / "classic_frog.track"

TITLE = "\x1b]2;X\x07"  # sets the window title
RAW = ("\x1b", "\x07", "\x9b", "\x00", "\u202e")
HOSTILE_NAME = f"a\nb{TITLE}\u202e.track"  # a newline would make a line of its own


def cli(*args, cwd=None):
    return subprocess.run(
        [sys.executable, "-m", "soundsync_tui", *map(str, args)],
        capture_output=True,
        text=True,
        errors="surrogateescape",
        env=dict(os.environ),
        cwd=cwd,
        timeout=60,
    )


def assert_no_raw(*outputs: str) -> None:
    for out in outputs:
        for ch in RAW:
            assert ch not in out, f"raw {ch!r} in {out!r}"


@pytest.fixture
def project(tmp_path):
    """The demo with its classic track renamed to a hostile name, its sound line
    and head keytrack made hostile too; the track's path."""
    root = tmp_path / "frog"
    shutil.copytree(DEMO, root)
    text = CLASSIC_TRACK.read_text()
    text = text.replace("sound frog.wav", f"sound {TITLE}.aiff")
    text = text.replace("keytrack head", f"keytrack h{TITLE}")
    track = root / HOSTILE_NAME
    track.write_text(text)
    return track


def test_an_argument_error_is_escaped():
    r = cli("fmt", "a", f"b{TITLE}")
    assert r.returncode == 2
    assert_no_raw(r.stdout, r.stderr)
    assert f"unrecognized arguments: b{shown(TITLE)}" in r.stderr


def test_the_editors_argument_error_is_escaped():
    r = cli("a.track", f"b{TITLE}")  # one file only: the second is quoted as it is
    assert r.returncode == 2
    assert_no_raw(r.stdout, r.stderr)
    assert f"unrecognized arguments: b{shown(TITLE)}" in r.stderr
    r = cli("--fps", TITLE)  # argparse quotes this one with repr()
    assert r.returncode == 2
    assert_no_raw(r.stdout, r.stderr)


def test_the_editor_names_a_missing_hostile_file_on_one_line(tmp_path):
    missing = tmp_path / HOSTILE_NAME
    r = cli(missing)
    assert r.returncode == 1
    assert_no_raw(r.stdout, r.stderr)
    assert r.stderr.splitlines() == [f"soundsync-tui: {shown(missing)}: no such file"]


def test_a_usage_error_quoting_an_argument_is_escaped(project):
    r = cli("check", "--keyset", f"k{TITLE}", project)
    assert r.returncode == 2
    assert_no_raw(r.stdout, r.stderr)
    assert f"--keyset k{shown(TITLE)}: " in r.stderr


def test_info_shows_a_hostile_name_on_one_line(project):
    r = cli("info", project)
    assert_no_raw(r.stdout, r.stderr)
    lines = r.stdout.splitlines()
    assert lines[0] == f"{shown(project)}: track file"
    assert f"sound {shown(TITLE)}.aiff" in lines
    assert any(line.startswith(f"keytrack h{shown(TITLE)}: 7 events") for line in lines)
    # every line is one of info's own: none starts with the rest of a split name
    assert not any(line.startswith(f"b{shown(TITLE)}") for line in lines)


def test_a_failure_names_a_hostile_file_on_one_line(tmp_path):
    missing = tmp_path / HOSTILE_NAME
    r = cli("info", missing)
    assert r.returncode == 1
    assert_no_raw(r.stdout, r.stderr)
    assert r.stderr.splitlines() == [
        f"soundsync-tui info: error: {shown(missing)}: no such file",
    ]


def test_check_prints_one_escaped_line_per_diagnostic(project):
    r = cli("check", project)
    assert r.returncode == 1  # control characters in the text are errors
    assert_no_raw(r.stdout, r.stderr)
    lines = r.stdout.splitlines()
    assert lines and all(line.startswith(f"{shown(project)}:") for line in lines)
    assert any("control character U+001B" in line for line in lines)


def test_check_json_carries_no_raw_control_character(project):
    r = cli("check", "--json", project)
    assert r.returncode == 1
    # JSON escapes them (\u001b): the output holds no control character but its
    # line breaks, and a tool reading it gets the names back as they are
    assert not any(
        ord(c) < 0x20 and c != "\n" or 0x7F <= ord(c) <= 0x9F or c == "\u202e" for c in r.stdout
    )
    report = json.loads(r.stdout)
    assert report["files"][0]["path"] == str(project)
    messages = [d["message"] for d in report["files"][0]["diagnostics"]]
    assert any("control character U+001B" in m for m in messages)


def test_mark_add_refuses_a_combining_accent_with_the_models_message(project):
    before = project.read_bytes()
    r = cli("mark", "add", project, "3", "\u0301")
    assert r.returncode == 2
    assert "U+0301 is not a printable character" in r.stderr
    assert project.read_bytes() == before
    r = cli("mark", "add", project, "3", "z")
    assert r.returncode == 0, r.stderr
    assert_no_raw(r.stdout, r.stderr)
    assert r.stdout.splitlines()[0].startswith(f"{shown(project)}: ")
