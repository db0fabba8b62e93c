"""The demo is laid out as a user's formatted project: ``fmt`` changes none of
its files, ``make_frog`` writes that layout itself, and the transcript beside
the sound lets the dialog recognizer run without typing the text."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from soundsync_tui.demo import make_frog
from soundsync_tui.model import load_track
from soundsync_tui.model.blockparse import parse
from soundsync_tui.model.fmt import format_text

DEMO = Path(__file__).resolve().parents[2] / "soundsync_tui" / "demo" / "frog"


def cli(*args, cwd=None):
    return subprocess.run(
        [sys.executable, "-m", "soundsync_tui", *map(str, args)],
        capture_output=True,
        text=True,
        cwd=cwd,
        timeout=120,
    )


@pytest.fixture
def copy(tmp_path):
    root = tmp_path / "frog"
    shutil.copytree(DEMO, root)
    return root


@pytest.mark.parametrize("name", ["frog.keyset", "frog.track"])
def test_fmt_changes_nothing_in_the_demo(copy, name):
    path = copy / name
    before = path.read_bytes()
    r = subprocess.run(
        [sys.executable, "-m", "soundsync_tui", "fmt", str(path)], capture_output=True, timeout=60
    )
    assert r.returncode == 0, r.stderr
    assert r.stdout == before
    r = cli("fmt", path, "--write")
    assert r.returncode == 0, r.stderr
    assert r.stdout == f"{path} is already formatted\n"
    assert path.read_bytes() == before


def test_make_frog_writes_the_fmt_layout(copy):
    # a track laid out otherwise (spaces) comes back in fmt's layout, with the
    # same content as the shipped demo's
    track = copy / "frog.track"
    track.write_text(track.read_text().replace("\t", "    "))
    data = make_frog.make(track, copy / "frog.keyset", copy / "sound" / "frog.wav")
    assert format_text(parse(data, str(track))).encode() == data
    assert b"\n\tevent " in data and b"\n    " not in data
    track.write_bytes(data)
    made, shipped = load_track(track), load_track(DEMO / "frog.track")
    assert [(m.frame, m.char) for m in made.marks] == [(m.frame, m.char) for m in shipped.marks]
    assert [e.as_tuple() for e in made.keytrack("foot").events] == [
        e.as_tuple() for e in shipped.keytrack("foot").events
    ]


def test_the_transcript_beside_the_sound_is_the_generators_text():
    transcript = DEMO / "sound" / "frog.txt"
    assert transcript.read_text(encoding="utf-8") == make_frog.TEXT + "\n"
    assert make_frog.TEXT == "Ribbit. I am the frog, and I sing all night long."


def _links():
    out = []
    for target, key in make_frog.LINKS.items():
        out += ["--link", f"{target}=head.{key}"]
    return out


def test_recognize_dialog_finds_the_transcript_beside_the_sound(copy):
    args = ["recognize", "sound/frog.wav", "-r", "dialog", "-k", "frog.keyset", *_links()]
    r = cli(*args, cwd=copy)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "sound/frog.wav -> sound/frog.track" in r.stdout
    assert "could not be aligned" not in r.stdout
    made = load_track(copy / "sound" / "frog.track")
    # one mark per word of the transcript: the text was read and aligned
    assert [m.char for m in made.marks] == [w[0] for w in make_frog.TEXT.split()]
    (copy / "sound" / "frog.txt").unlink()
    r = cli(*args, "--force", cwd=copy)
    assert r.returncode == 1
    assert "needs the spoken text" in r.stdout + r.stderr
