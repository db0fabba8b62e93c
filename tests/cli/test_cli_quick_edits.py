"""The quick-edit command line, run in a subprocess like a user would."""

from __future__ import annotations

import json
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

DEMO = Path(__file__).resolve().parents[2] / "soundsync_tui" / "demo" / "frog"
CLASSIC_TRACK = Path(__file__).resolve().parents[1] / "editor" / "classic_frog.track"


def cli(*args, env=None, cwd=None):
    full_env = dict(os.environ)
    full_env.update(env or {})
    return subprocess.run(
        [sys.executable, "-m", "soundsync_tui", *map(str, args)],
        capture_output=True,
        text=True,
        env=full_env,
        cwd=cwd,
        timeout=60,
    )


@pytest.fixture
def project(tmp_path):
    root = tmp_path / "frog"
    shutil.copytree(DEMO, root)
    # the demo's earlier hand-made track: the frames and keys these tests edit
    shutil.copyfile(CLASSIC_TRACK, root / "frog.track")
    return root


def changed_lines(before: str, after: str) -> list[tuple[str, str]]:
    a, b = before.splitlines(), after.splitlines()
    assert len(a) == len(b)
    return [(x, y) for x, y in zip(a, b, strict=True) if x != y]


WARNING_LINE = re.compile(
    r"^(?P<file>.+):(?P<line>[0-9]+):(?P<col>[0-9]+): warning: .+ \[[a-z-]+\]$"
)


def test_check_clean_demo_has_only_warnings(project):
    track, keyset = project / "frog.track", project / "frog.keyset"
    r = cli("check", track, keyset, "-nogeom")
    assert r.returncode == 0, r.stderr
    for line in r.stdout.splitlines():
        assert ": warning: " in line
        assert WARNING_LINE.match(line), line
    assert r.stdout == "" and r.stderr == ""  # the demo is clean: not even a warning
    # both files were read and checked, as what they are
    r = cli("check", track, keyset, "-nogeom", "--json")
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout) == {
        "files": [
            {"path": str(track), "kind": "track", "diagnostics": []},
            {"path": str(keyset), "kind": "keyset", "diagnostics": []},
        ],
        "errors": 0,
        "warnings": 0,
    }
    # a warning is printed in that form and leaves the exit status at 0
    track.write_text(track.read_text().replace("fps 24\n", "") + "begin notes\nend\n")
    r = cli("check", track, keyset, "-nogeom")
    assert r.returncode == 0, r.stderr
    lines = r.stdout.splitlines()
    assert all(WARNING_LINE.match(line) for line in lines), lines
    assert [line.split(": warning: ")[0] for line in lines] == [f"{track}:1:1", f"{track}:24:7"]
    assert lines[0].endswith("[missing-fps]") and lines[1].endswith("[unknown-block]")


def test_check_reports_errors_with_place_and_code(project):
    track = project / "frog.track"
    track.write_text(
        track.read_text()
        .replace("event 4 open flat", "event 4 nope flat")
        .replace("event 9 closed linear", "event 9 closed bouncy")
    )
    r = cli("check", track)
    assert r.returncode == 1
    lines = r.stdout.splitlines()
    assert (
        f"{track}:13:24: error: smooth type 'bouncy' is not one of flat, linear, smooth "
        "[bad-smooth]" in lines
    )
    assert any(
        line.startswith(f"{track}:12:17: error: key 'nope' is not in keyset 'head'")
        and line.endswith("[unknown-key]")
        for line in lines
    )


def test_check_json(project):
    bad = project / "bad.keyset"
    bad.write_text("wire w 0\nbegin keyset x\n\tkey a 1\nend\n")
    r = cli("check", "--json", bad, project / "frog.track")
    assert r.returncode == 1
    doc = json.loads(r.stdout)
    assert doc["errors"] == 1 and [f["kind"] for f in doc["files"]] == ["keyset", "track"]
    [d] = doc["files"][0]["diagnostics"]
    assert (d["code"], d["line"], d["severity"]) == ("key-without-image", 3, "error")


def test_check_uses_the_given_keyset_and_recognises_files_by_content(project, tmp_path):
    odd = tmp_path / "shot_without_extension"
    odd.write_text("fps 24\nbegin keytrack head\n\tevent 1 stomp flat 1.0\nend\n")
    r = cli("check", "--keyset", project / "frog.keyset", odd)
    assert r.returncode == 1 and "[unknown-key]" in r.stdout
    ks = tmp_path / "keys.txt"
    ks.write_text("wire w 0\nbegin keyset a\n\tkey k 0\nend\n")
    r = cli("check", ks)
    assert r.returncode == 1 and "[key-without-image]" in r.stdout


def test_check_missing_image_is_a_warning(project):
    (project / "pix" / "frog.40").unlink()
    r = cli("check", project / "frog.keyset")
    assert r.returncode == 0 and "[image-not-found]" in r.stdout and ":8:" in r.stdout


def test_check_unreadable_file_and_bad_usage(tmp_path):
    r = cli("check", tmp_path / "nope.track")
    assert r.returncode == 1 and "no such file" in r.stdout
    assert cli("check").returncode == 2
    assert cli("check", "--keyset", tmp_path / "nope", tmp_path).returncode == 2


def test_check_never_prints_control_characters(tmp_path):
    f = tmp_path / "evil.track"
    f.write_bytes(b"fps 24\nbegin keytrack \x1b]0;pwned\x07\n\tevent 1 \x1b[31mk flat 1\nend\n")
    r = cli("check", f)
    assert r.returncode == 1
    assert "\x1b" not in r.stdout and "\x07" not in r.stdout and "U+001B" in r.stdout


def test_info_track_and_keyset(project):
    r = cli("info", project / "frog.track")
    assert r.returncode == 0
    assert "fps 24" in r.stdout and "length 41 frames (00:00:01:16" in r.stdout
    import soundfile

    seconds = soundfile.info(str(project / "sound" / "frog.wav")).duration
    assert f"sound length {-(-int(seconds * 24 * 1000) // 1000)} frames" in r.stdout
    assert "keytrack head: 7 events" in r.stdout and "keytrack foot: 3 events" in r.stdout
    assert f"keyset file {project / 'frog.keyset'}" in r.stdout
    assert "  keyset foot: 2 keys\n" in r.stdout  # both keys used
    r = cli("info", project / "frog.keyset")
    assert r.returncode == 0 and "keyset head: 5 keys" in r.stdout and "stomp.60" in r.stdout


def test_fmt_prints_and_writes(tmp_path):
    f = tmp_path / "a.track"
    f.write_bytes(
        b"fps  24   \r\n\r\n\r\nbegin keytrack a\r\n event 5 k flat 1\r\n"
        b"      event 2 k flat 1\r\nend"
    )
    canon = b"fps 24\r\n\r\nbegin keytrack a\r\n\tevent 2 k flat 1\r\n\tevent 5 k flat 1\r\nend\r\n"
    r = subprocess.run([sys.executable, "-m", "soundsync_tui", "fmt", str(f)], capture_output=True)
    assert r.returncode == 0 and r.stdout == canon
    assert f.read_bytes() != canon
    assert cli("fmt", f, "--write").returncode == 0 and f.read_bytes() == canon
    r = cli("fmt", f, "--write")
    assert r.returncode == 0 and "already formatted" in r.stdout


def test_fmt_refuses_to_rewrite_unbalanced_files(tmp_path):
    f = tmp_path / "a.track"
    f.write_text("begin keytrack a\n event 1 k flat 1\n")
    r = cli("fmt", f, "--write")
    assert r.returncode == 1 and "[unclosed-block]" in r.stderr
    assert f.read_text() == "begin keytrack a\n event 1 k flat 1\n"


def test_event_add_rm_move_change_only_their_lines(project):
    track = project / "frog.track"
    original = track.read_text()
    r = cli("event", "add", track, "head", 24, "closed", "linear", 0.8)
    assert r.returncode == 0, r.stderr
    after = track.read_text()
    assert after.splitlines()[15] == "        event 24 closed linear 0.8"
    assert after.replace("        event 24 closed linear 0.8\n", "") == original
    r = cli("event", "move", track, "head", 24, 26)
    assert r.returncode == 0
    assert changed_lines(after, track.read_text()) == [
        ("        event 24 closed linear 0.8", "        event 26 closed linear 0.8")
    ]
    assert cli("event", "rm", track, "head", 26).returncode == 0
    assert track.read_text() == original


def test_event_add_checks_the_key_against_the_keyset(project):
    track = project / "frog.track"
    original = track.read_text()
    r = cli("event", "add", track, "head", 24, "stomp")
    assert r.returncode == 1 and "not in keyset 'head'" in r.stderr
    r = cli("event", "add", track, "mouth", 24, "open")
    assert r.returncode == 1 and "no keyset 'mouth'" in r.stderr
    assert track.read_text() == original


def test_event_add_creates_the_keytrack(tmp_path):
    track = tmp_path / "t.track"
    track.write_text("fps 30\n")
    r = cli("event", "add", track, "head", "00:00:01:00", "open")
    assert r.returncode == 0
    assert track.read_text() == "fps 30\n\nbegin keytrack head\n\tevent 30 open flat 1.0\nend\n"


def test_event_errors_and_usage(project):
    track = project / "frog.track"
    original = track.read_text()
    assert cli("event", "rm", track, "head", 5).returncode == 1
    assert cli("event", "move", track, "head", 4, 9).returncode == 1  # occupied
    assert cli("event", "rm", track, "nope", 4).returncode == 1
    assert cli("event", "add", track, "head", "x", "open").returncode == 2
    assert cli("event", "add", track, "head", 5, "open", "bouncy").returncode == 2
    assert cli("event", "add", track, "head", 5, "open", "flat", "nan").returncode == 2
    assert cli("event", "add", track, "head", -5, "open").returncode == 1
    assert cli("event").returncode == 2
    assert cli("event", "add", project / "frog.keyset", "head", 5, "open").returncode == 1
    assert track.read_text() == original


def test_mark_add_and_rm(project):
    track = project / "frog.track"
    original = track.read_text()
    assert cli("mark", "add", track, 10, "a").returncode == 0
    assert "        mark 10 a\n        mark 14 I\n" in track.read_text()
    assert cli("mark", "rm", track, 10).returncode == 0
    assert track.read_text() == original
    assert cli("mark", "add", track, 10, "ab").returncode == 2
    assert cli("mark", "rm", track, 11).returncode == 1


def test_shift(project):
    track = project / "frog.track"
    before = track.read_text()
    r = cli("shift", track, 5, "--from", 20, "--to", 30)
    assert r.returncode == 0, r.stderr
    assert changed_lines(before, track.read_text()) == [
        ("        mark 30 f", "        mark 35 f"),
        ("        event 20 open2 smooth 1.0", "        event 25 open2 smooth 1.0"),
        ("        event 30 croak flat 1.2", "        event 35 croak flat 1.2"),
        ("        event 24 lift smooth 0.5", "        event 29 lift smooth 0.5"),
    ]
    assert cli("shift", track, -5).returncode == 1  # events at 0 would go before 0
    assert cli("shift", track, "1x").returncode == 2


def test_fps_keep_frames_and_keep_time(project):
    track = project / "frog.track"
    before = track.read_text()
    assert cli("fps", track, 30, "--keep-frames").returncode == 0
    assert changed_lines(before, track.read_text()) == [("fps 24", "fps 30")]
    assert cli("fps", track, 24, "--keep-time").returncode == 0
    text = track.read_text()
    assert "fps 24" in text and "event 32 closed flat 1.0" in text  # 40 / 30 * 24
    assert cli("fps", track, 24).returncode == 2
    assert cli("fps", track, 0, "--keep-time").returncode == 2


def test_demo_copies_the_project_once(tmp_path):
    env = {"XDG_DATA_HOME": str(tmp_path)}
    r = cli("demo", "--no-edit", env=env)
    assert r.returncode == 0, r.stderr
    folder = tmp_path / "soundsync-tui" / "demo"
    assert (folder / "frog.track").read_bytes() == (DEMO / "frog.track").read_bytes()
    assert (folder / "pix" / "frog.10").is_file()
    assert str(folder) in r.stdout
    (folder / "frog.track").write_text("changed\n")
    cli("demo", "--no-edit", env=env)
    assert (folder / "frog.track").read_text() == "changed\n"
    cli("demo", "--fresh", "--no-edit", env=env)
    assert (folder / "frog.track").read_bytes() == (DEMO / "frog.track").read_bytes()


def test_demo_opens_its_track_in_the_editor(tmp_path, monkeypatch):
    from soundsync_tui.commands import demo, edit_session

    monkeypatch.setenv("XDG_DATA_HOME", str(tmp_path))
    opened = []
    monkeypatch.setattr(edit_session, "main", lambda argv: opened.append(argv) or 0)
    args = type("Args", (), {"fresh": False, "no_edit": False})()
    assert demo.run(args) == 0
    assert opened == [[str(tmp_path / "soundsync-tui" / "demo" / "frog.track")]]


@pytest.mark.parametrize(
    "content",
    [
        b"begin a\n" * 100_000,  # nested past the limit, never closed
        b"fps 24\nsound " + b"x" * 10_000_000 + b"\n",  # a 10 MB name no system accepts
        bytes(range(256)) * 200,  # binary
    ],
    ids=["nested", "long-name", "binary"],
)
def test_hostile_files_give_diagnostics_not_tracebacks(tmp_path, content):
    f = tmp_path / "hostile.track"
    f.write_bytes(content)
    for args in (("check", f), ("info", f), ("fmt", f)):
        r = subprocess.run(
            [sys.executable, "-m", "soundsync_tui", *map(str, args)],
            capture_output=True,
            timeout=120,
        )
        assert r.returncode in (0, 1), r.stderr[-2000:]
        assert b"Traceback" not in r.stderr


def test_demo_passes_the_editors_options_on(tmp_path, monkeypatch):
    """``soundsync-tui demo --no-audio --ascii`` opens the demo with them (over
    SSH with no sound device, on a plain terminal); before, demo refused them."""
    from soundsync_tui import cli
    from soundsync_tui.commands import edit_session

    monkeypatch.setenv("XDG_DATA_HOME", str(tmp_path))
    opened = []
    monkeypatch.setattr(edit_session, "main", lambda argv: opened.append(argv) or 0)
    assert cli.main(["demo", "--no-audio", "--ascii"]) == 0
    track = str(tmp_path / "soundsync-tui" / "demo" / "frog.track")
    assert opened == [[track, "--no-audio", "--ascii"]]


def test_demo_refuses_an_option_the_editor_lacks_before_copying(tmp_path):
    env = {"XDG_DATA_HOME": str(tmp_path)}
    r = cli("demo", "--no-such-option", env=env)
    assert r.returncode == 2
    assert "unrecognized arguments: --no-such-option" in r.stderr
    assert not (tmp_path / "soundsync-tui").exists()  # nothing was copied
