"""The editor's services without a terminal: the save policy (a new track never
overwrites a file; saves are atomic, the keyset file with the track), opening
another file with this run's options, jumping to a problem's line; and the
editor's core imports no Textual."""

import importlib
import os
import subprocess
import sys

import pytest

from soundsync_tui.loading import load_session
from soundsync_tui.model import edits as E
from soundsync_tui.model.diagnostics import Diagnostic
from soundsync_tui.model.project import Project
from soundsync_tui.model.track import new_track
from soundsync_tui.recovery import Recovery
from soundsync_tui.services import Services, claim_free_track_path, free_track_path
from soundsync_tui.session import Session

# the module (the package's ``save`` is the function of the same name)
model_save = importlib.import_module("soundsync_tui.model.save")
PRECIOUS = b"begin keytrack head\n\tevent 0 closed flat 1.0\nend\n# someone else's\n"


@pytest.fixture
def writes(monkeypatch):
    """The paths written through model/save.py's atomic_write (still written)."""
    done = []
    real = model_save.atomic_write

    def spy(path, data, **kw):
        done.append(os.path.realpath(path))
        return real(path, data, **kw)

    monkeypatch.setattr(model_save, "atomic_write", spy)
    return done


def _unnamed(folder) -> Services:
    return Services(Session(new_track(), None, Project.find(folder), track_is_new=True))


# -- free names ----------------------------------------------------------------------
def test_free_names_skip_files_and_links(tmp_path):
    assert free_track_path(tmp_path) == tmp_path / "new.track"
    (tmp_path / "new.track").write_bytes(b"")
    (tmp_path / "new-2.track").symlink_to(tmp_path / "gone")  # a dangling link is taken too
    assert free_track_path(tmp_path) == tmp_path / "new-3.track"
    assert free_track_path(tmp_path, "take") == tmp_path / "take.track"
    claimed = claim_free_track_path(tmp_path)
    assert claimed == tmp_path / "new-3.track" and claimed.read_bytes() == b""
    assert free_track_path(tmp_path) == tmp_path / "new-4.track"
    assert claim_free_track_path(tmp_path, first=tmp_path / "x.track") == tmp_path / "x.track"


# -- the save policy ---------------------------------------------------------------------
def test_an_unnamed_track_never_overwrites_new_track(tmp_path, monkeypatch, writes):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "new.track").write_bytes(PRECIOUS)
    services = _unnamed(tmp_path)
    s = services.session
    assert s.apply(E.InsertMark(s.track, 4, "a"))
    assert services.save()
    assert (tmp_path / "new.track").read_bytes() == PRECIOUS  # left byte for byte
    saved = tmp_path / "new-2.track"
    assert saved.read_text() == "fps 30\n\nbegin marktrack\n\tmark 4 a\nend\n"
    assert "new-2.track" in s.message and "new.track exists" in s.message
    assert s.track.path == str(saved) and not s.dirty
    assert writes == [str(saved)]
    # the next save goes to the same file (it is the track's own now)
    assert s.apply(E.InsertMark(s.track, 6, "b"))
    assert services.save()
    assert s.message == "saved new-2.track" and b"mark 6 b" in saved.read_bytes()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["new-2.track", "new.track"]


def test_an_unnamed_track_in_an_empty_folder_is_new_track(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    services = _unnamed(tmp_path)
    assert services.save()
    assert services.session.message == "saved new.track"
    assert (tmp_path / "new.track").read_text() == "fps 30\n"


def test_a_proposed_name_taken_before_the_save_is_left_alone(demo):
    """A keyset opened alone proposes frog-2.track (frog.track exists); another
    program writes frog-2.track before the save: the save goes to frog-3.track."""
    folder = demo.parent
    services = load_session([str(folder / "frog.keyset"), "--no-audio"])
    s = services.session
    assert s.track.path == str(folder / "frog-2.track") and s.track_is_new
    (folder / "frog-2.track").write_bytes(PRECIOUS)
    assert s.insert_key(2)
    assert services.save()
    assert (folder / "frog-2.track").read_bytes() == PRECIOUS
    assert "frog-3.track" in s.message and "frog-2.track exists" in s.message
    assert "event 0 closed" in (folder / "frog-3.track").read_text()
    assert s.track.path == str(folder / "frog-3.track") and not s.dirty


def test_nothing_opened_proposes_new_track_and_keeps_a_later_one(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "new.track").write_bytes(PRECIOUS)
    services = load_session(["--no-audio"])
    assert services.session.track.path == str(tmp_path / "new-2.track")  # loading's choice
    (tmp_path / "new-2.track").write_bytes(PRECIOUS)
    assert services.save()
    assert (tmp_path / "new.track").read_bytes() == PRECIOUS
    assert (tmp_path / "new-2.track").read_bytes() == PRECIOUS
    assert (tmp_path / "new-3.track").read_text() == "fps 30\n"


def test_an_opened_track_is_saved_over_its_file(demo, writes):
    services = load_session([str(demo), "--no-audio"])
    s = services.session
    assert s.insert_mark("z")
    assert services.save()
    assert s.track.path == str(demo) and b"mark 0 z" in demo.read_bytes()
    assert writes == [str(demo)]
    assert sorted(p.name for p in demo.parent.glob("*.track")) == ["frog.track"]


def test_save_writes_track_and_keysets_atomically(demo, writes):
    """Both go through model/save.py's atomic_write: a file with another hard
    link is written in place (after a verified backup), so both names see the
    new text (issue #10), and no temporary or backup is left."""
    folder = demo.parent
    keyset = folder / "frog.keyset"
    old_track, old_keyset = demo.read_bytes(), keyset.read_bytes()
    os.link(demo, folder / "track.old")
    os.link(keyset, folder / "keyset.old")
    services = load_session([str(demo), "--no-audio"])
    s = services.session
    s.lane = 0
    assert s.insert_key(3)
    config = E.SetRecognizerConfig(s.keysets, "energy", {"threshold": "0.3"}, [])
    assert s.apply(config, keysets_changed=True)
    assert services.save()
    assert writes == [str(demo), str(keyset)]
    assert demo.read_bytes() != old_track and b"begin recognizer energy" in keyset.read_bytes()
    assert (folder / "track.old").read_bytes() == demo.read_bytes()  # one file, two names
    assert (folder / "keyset.old").read_bytes() == keyset.read_bytes() != old_keyset
    assert not [p.name for p in folder.iterdir() if p.name.endswith((".tmp", ".bak"))]


def test_a_failed_save_says_why_and_removes_its_claim(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "new.track").write_bytes(PRECIOUS)

    def fail(path, data, **kw):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(model_save, "atomic_write", fail)
    services = _unnamed(tmp_path)
    assert not services.save()
    assert services.session.message.startswith("cannot save:")
    assert "No space left" in services.session.message
    assert services.session.dirty
    assert sorted(p.name for p in tmp_path.iterdir()) == ["new.track"]
    assert (tmp_path / "new.track").read_bytes() == PRECIOUS


def test_a_save_ends_the_recovery_copy(demo):
    services = load_session([str(demo), "--no-audio"])
    s = services.session
    services.recovery = Recovery.for_session(s)
    assert s.insert_mark("q")
    assert services.on_change() is not None  # a copy is due
    assert services.recovery.write(s) is not None and services.recovery.pending()
    assert services.save()
    assert services.recovery.pending() is None
    assert services.on_change() is None  # nothing unsaved: none is due


# -- open another file -----------------------------------------------------------------
def test_open_path_keeps_this_runs_options(demo):
    other = demo.parent / "-other.track"  # a name that looks like an option
    other.write_bytes(demo.read_bytes())
    services = load_session([str(demo), "--no-audio", "--ascii", "--no-images", "-a"])
    services.graphics = "sixel"
    services.recovery = Recovery.for_session(services.session)
    opened = services.open_path(str(other))
    assert opened is not None and opened.session.track.path == str(other)
    assert opened.ascii_only and not opened.images and opened.session.bell
    assert opened.graphics == "sixel"
    assert opened.player_factory().reason == "--no-audio"  # not a real device
    assert opened.recovery is services.recovery and services.recovery.session is opened.session
    # and the opened one opens again the same way
    again = opened.open_path(str(demo))
    assert again.ascii_only and again.session.track.path == str(demo)


def test_open_path_refuses_a_missing_file_and_unsaved_changes(demo):
    services = load_session([str(demo), "--no-audio"])
    s = services.session
    assert services.open_path(str(demo.parent / "missing.track")) is None
    assert "no such file" in s.message
    assert s.insert_mark("q")
    assert services.open_path(str(demo)) is None
    assert "save first" in s.message and s.dirty


# -- problems ----------------------------------------------------------------------------
def test_jump_to_puts_the_playhead_on_the_line(demo):
    services = load_session([str(demo), "--no-audio"])
    s = services.session
    lines = demo.read_text().splitlines()
    stomp = lines.index("        event 12 stomp linear 1.0") + 1
    mark = lines.index("        mark 30 f") + 1
    services.jump_to(Diagnostic(str(demo), stomp, 9, "warning", "unknown-key", "odd\x1b]2;x\x07"))
    assert s.lane == s.lane_names.index("foot") and s.playhead == 12
    assert "\x1b" not in s.message and "\\x1b" in s.message and "unknown-key" in s.message
    services.jump_to(Diagnostic(str(demo), mark, 1, "warning", "bad-mark", "m"))
    assert s.lane == -1 and s.playhead == 30
    other = Diagnostic(str(demo.parent / "frog.keyset"), stomp, 1, "error", "bad-number", "n")
    services.jump_to(other)  # another file: the playhead stays
    assert s.lane == -1 and s.playhead == 30 and "bad-number" in s.message


# -- layers --------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "module",
    [
        "soundsync_tui.services",
        "soundsync_tui.session",
        "soundsync_tui.loading",
        "soundsync_tui.navigation",
        "soundsync_tui.editing",
        "soundsync_tui.recovery",
    ],
)
def test_the_editors_core_imports_no_textual(module):
    code = (
        f"import sys, {module}\n"
        "bad = sorted(m for m in sys.modules if m.split('.')[0] in ('textual', 'rich'))\n"
        "assert not bad, bad\n"
        f"assert {module!r} in sys.modules\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True, timeout=60)
