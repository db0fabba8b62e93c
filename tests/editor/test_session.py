"""The session without a terminal: Session.apply (one step of the history,
undone and redone whole; keyset changes saved with the track), track_is_new as
the session's own state, a restored copy unsaved until saved."""

from soundsync_tui.loading import load_session
from soundsync_tui.model import edits as E
from soundsync_tui.model.blockfile import dump_bytes
from soundsync_tui.model.project import Project
from soundsync_tui.model.track import new_track, parse_track
from soundsync_tui.session import Session


def _events(track, name="head"):
    kt = track.keytrack(name)
    return [(e.frame, e.key, e.smooth, e.value) for e in kt.events] if kt else []


def _session(demo, *extra):
    return load_session([str(demo), "--no-audio", *extra]).session


def test_apply_is_one_step_undone_and_redone(demo):
    s = _session(demo)
    before, version = _events(s.track), s.version
    edit = E.Compound(
        [
            E.InsertEvent(s.track, "head", 2, "wide", "linear", 0.5),
            E.InsertMark(s.track, 5, "x"),
        ],
        "two things",
    )
    assert s.apply(edit)
    assert (2.0, "wide", "linear", 0.5) in _events(s.track) and 5 in s.track.mark_frames
    assert s.dirty and s.version == version + 1 and s.message == "two things"
    assert s.undo()
    assert _events(s.track) == before and 5 not in s.track.mark_frames
    assert not s.dirty and s.message == "undo two things" and s.version == version + 2
    assert s.redo()
    assert (2.0, "wide", "linear", 0.5) in _events(s.track) and 5 in s.track.mark_frames
    assert s.dirty and s.message == "redo two things"
    assert not s.redo() and s.message == "nothing to redo"


def test_a_refused_edit_changes_nothing(demo):
    s = _session(demo)
    text, version = dump_bytes(s.track.doc), s.version
    kt = s.track.keytrack("head")
    refused = E.MoveEvents(s.track, "head", kt.events[:1], -5)  # before frame 0
    assert not s.apply(refused)
    assert s.message and "frame" in s.message
    assert dump_bytes(s.track.doc) == text and s.version == version
    assert not s.dirty and not s.undo()


def test_keysets_changed_marks_the_keysets_dirty_and_the_save_writes_them(demo):
    s = _session(demo)
    keyset_path = demo.parent / "frog.keyset"
    on_disk = keyset_path.read_bytes()
    assert s.apply(E.InsertEvent(s.track, "head", 3, "wide", "flat", 1.0))
    assert not s.keysets_dirty
    s.save()
    assert keyset_path.read_bytes() == on_disk  # the keyset did not change: not written
    config = E.SetRecognizerConfig(s.keysets, "energy", {"threshold": "0.3"}, [])
    assert s.apply(config, keysets_changed=True)
    assert s.keysets_dirty and s.dirty
    s.save()
    assert not s.keysets_dirty
    assert b"begin recognizer energy" in keyset_path.read_bytes()
    # undoing it after the save changes the keyset again: the next save writes it
    assert s.undo()
    assert s.keysets_dirty and s.dirty
    s.save()
    assert keyset_path.read_bytes() == on_disk
    assert s.redo() and s.keysets_dirty
    s.save()
    assert b"begin recognizer energy" in keyset_path.read_bytes()


def test_bell_counts_inserts_only_when_asked(demo):
    quiet, ringing = _session(demo), _session(demo, "-a")
    for s in (quiet, ringing):
        s.apply(E.InsertEvent(s.track, "head", 3, "wide", "flat", 1.0), bell=True)
        s.apply(E.InsertMark(s.track, 6, "y"))
    assert quiet.bells == 0 and ringing.bells == 1


def test_track_is_new_is_the_sessions_own_state(tmp_path):
    project = Project.find(tmp_path)
    assert "track_is_new" not in vars(Session)  # no class attribute shared by all
    new = Session(new_track(path=str(tmp_path / "new.track")), None, project, track_is_new=True)
    opened = Session(new_track(path=str(tmp_path / "old.track")), None, project)
    assert new.track_is_new and new.dirty
    assert not opened.track_is_new and not opened.dirty
    new.save()
    assert not new.track_is_new and not new.dirty
    assert (tmp_path / "new.track").read_text() == "fps 30\n"


def test_a_restored_copy_is_unsaved_until_saved(demo):
    s = _session(demo)
    copy = parse_track(demo.read_bytes().replace(b"mark 2 R", b"mark 3 R"), s.track.path)
    s.replace_track(copy)
    assert s.dirty and not s.track_is_new  # it has a file: saved over it
    assert not s.undo()  # a new history
    s.save(None)
    assert not s.dirty and b"mark 3 R" in demo.read_bytes()
