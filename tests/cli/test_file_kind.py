"""The commands and the editor tell tracks, keysets, sounds and other files
apart by one rule (``model.sniff``, whose keyset test is ``looks_like_keyset``),
so they agree on every file, ambiguous ones included."""

from __future__ import annotations

import os
import random
import subprocess
import sys
from pathlib import Path

import pytest

from soundsync_tui.commands._files import FileProblem, kind_of, read_any, read_track_file
from soundsync_tui.loading import LoadError, load_session, sniff
from soundsync_tui.model.keyset import KeysetFile
from soundsync_tui.model.track import TrackFile

FILES = {
    "head.keyset": b"wire w 0\n\nbegin keyset head\n    key open 0 open.png\nend\n",
    "frog.track": b"fps 24\n\nbegin keytrack head\n    event 0 open flat 1.0\nend\n",
    # ambiguous: a keyset word and a track block; the old command rule called it a
    # track (a tie, decided by the name), the editor a keyset
    "both.track": b"wire w 0\n\nbegin keytrack head\n    event 0 open flat 1.0\nend\n",
    # ambiguous: nothing of either kind; the old command rule went by the name
    "empty.keyset": b"",
    "comment.ks": b"# nothing here yet\n",
}
EXPECTED = {
    "head.keyset": "keyset",
    "frog.track": "track",
    "both.track": "keyset",
    "empty.keyset": "track",
    "comment.ks": "track",
}


@pytest.mark.parametrize("name", sorted(FILES))
def test_commands_and_editor_agree(tmp_path, name):
    path = tmp_path / name
    path.write_bytes(FILES[name])
    editor = sniff(path)
    assert editor == EXPECTED[name]
    assert kind_of(FILES[name]) == editor
    file = read_any(path)
    assert isinstance(file, KeysetFile if editor == "keyset" else TrackFile)
    if editor == "keyset":
        with pytest.raises(FileProblem, match="is a keyset file"):
            read_track_file(path)
    else:
        assert isinstance(read_track_file(path), TrackFile)


def test_info_command_reads_an_ambiguous_file_as_the_editor_does(tmp_path):
    path = tmp_path / "both.track"
    path.write_bytes(FILES["both.track"])
    r = subprocess.run(
        [sys.executable, "-m", "soundsync_tui", "info", str(path)],
        capture_output=True,
        text=True,
        env=dict(os.environ),
        timeout=60,
    )
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith(f"{path}: keyset file")
    assert sniff(path) == "keyset"


DEMO_WAV = (
    Path(__file__).resolve().parents[2] / "soundsync_tui" / "demo" / "frog" / "sound" / "frog.wav"
)
RANDOM = bytes(random.Random(13).randrange(256) for _ in range(3000))
UTF16_TRACK = FILES["frog.track"].decode().encode("utf-16")


def _run(*args, cwd=None):
    return subprocess.run(
        [sys.executable, "-m", "soundsync_tui", *args],
        capture_output=True,
        text=True,
        env=dict(os.environ),
        timeout=60,
        cwd=cwd,
    )


def test_info_on_a_sound_says_it_is_a_sound_in_one_line():
    r = _run("info", "sound/frog.wav", cwd=DEMO_WAV.parent.parent)
    assert r.returncode == 1
    assert r.stdout == ""
    assert r.stderr == (
        "soundsync-tui info: error: sound/frog.wav: a sound file (WAVE), "
        "not a track or keyset file\n"
    )


@pytest.mark.parametrize(
    "name, data, reason",
    [
        ("noise.track", RANDOM, "not a track, keyset or sound file"),
        ("wide.track", UTF16_TRACK, "UTF-16 text; save it as UTF-8"),
    ],
)
def test_info_and_check_on_a_file_that_is_none_of_them(tmp_path, name, data, reason):
    path = tmp_path / name
    path.write_bytes(data)
    r = _run("info", str(path))
    assert r.returncode == 1
    assert r.stderr == f"soundsync-tui info: error: {path}: {reason}\n"
    r = _run("check", str(path))
    assert r.returncode == 1
    assert f"{path}: {reason}" in r.stdout + r.stderr
    assert len((r.stdout + r.stderr).strip().splitlines()) <= 2  # the problem and the tally


def test_commands_and_editor_agree_on_sounds_and_other_files(tmp_path):
    cases = {"frog.wav": DEMO_WAV.read_bytes(), "noise.bin": RANDOM, "wide.track": UTF16_TRACK}
    for name, data in cases.items():
        (tmp_path / name).write_bytes(data)
    assert kind_of(cases["frog.wav"]) == sniff(tmp_path / "frog.wav") == "sound"
    for name in ("noise.bin", "wide.track"):
        assert kind_of(cases[name]) == "other"
        with pytest.raises(LoadError):
            sniff(tmp_path / name)
    with pytest.raises(FileProblem, match="is a sound file \\(WAVE\\), not a track file"):
        read_track_file(tmp_path / "frog.wav")
    with pytest.raises(FileProblem, match="UTF-16 text; save it as UTF-8"):
        read_track_file(tmp_path / "wide.track")
    with pytest.raises(FileProblem, match="a sound file \\(WAVE\\), not a track or keyset"):
        read_any(tmp_path / "frog.wav")


def test_an_edit_command_refuses_a_sound(tmp_path):
    path = tmp_path / "frog.wav"
    path.write_bytes(DEMO_WAV.read_bytes())
    r = _run("mark", "add", str(path), "3", "a")
    assert r.returncode == 1
    assert "is a sound file (WAVE), not a track file" in r.stderr
    assert path.read_bytes() == DEMO_WAV.read_bytes()


@pytest.mark.parametrize(
    "name, data, reason",
    [
        ("noise.wav", RANDOM, "not a track, keyset or sound file"),
        ("wide.track", UTF16_TRACK, "UTF-16 text; save it as UTF-8"),
        ("nul.track", b"fps 24\n\x00\x00\x00\nbegin keytrack head\nend\n", "not a track, keyset"),
    ],
)
def test_the_editor_refuses_a_file_that_is_not_a_sound(tmp_path, name, data, reason):
    """Before: a NUL in the first 512 bytes made a "sound", opened with a new
    empty track beside it.  Now: a one-line refusal, and no new file."""
    path = tmp_path / name
    path.write_bytes(data)
    with pytest.raises(LoadError) as info:
        load_session([str(path), "--no-audio"])
    assert str(info.value).startswith(f"{path}: {reason}")
    assert "\n" not in str(info.value)
    assert sorted(p.name for p in tmp_path.iterdir()) == [name]


def test_the_editor_opens_a_sound_with_a_new_track_beside_it(tmp_path):
    path = tmp_path / "frog.wav"
    path.write_bytes(DEMO_WAV.read_bytes())
    services = load_session([str(path), "--no-audio"])
    assert services.session.track_is_new
    assert services.session.track.path == str(tmp_path / "frog.track")
    assert services.sound_path == path


def test_fmt_write_never_rewrites_a_sound_or_other_file(tmp_path):
    """Before: ``fmt --write frog.wav`` "reformatted" the sound's bytes."""
    for name, data in (("frog.wav", DEMO_WAV.read_bytes()), ("wide.track", UTF16_TRACK)):
        path = tmp_path / name
        path.write_bytes(data)
        r = _run("fmt", "--write", str(path))
        assert r.returncode == 1
        assert r.stderr.startswith(f"soundsync-tui fmt: error: {path}: ")
        assert len(r.stderr.splitlines()) == 1
        assert path.read_bytes() == data


def test_a_sound_given_as_the_keyset_is_refused(tmp_path):
    track = tmp_path / "frog.track"
    track.write_bytes(FILES["frog.track"])
    (tmp_path / "frog.wav").write_bytes(DEMO_WAV.read_bytes())
    r = _run("info", str(track), "--keyset", str(tmp_path / "frog.wav"))
    assert r.returncode == 1
    assert "frog.wav: a sound file (WAVE), not a track or keyset file" in r.stderr
