"""TrackFile.keytrack(): a dict lookup kept in step with reading and edits."""

from soundsync_tui.model.edits import History, InsertEvent
from soundsync_tui.model.keytrack import Keytrack
from soundsync_tui.model.track import parse_track


def test_lookup_follows_edits_and_undo():
    track = parse_track("fps 24\nbegin keytrack a\n\tevent 1 x flat 1.0\nend\n")
    assert track.keytrack("a") is track.keytracks[0]
    assert track.keytrack("b") is None
    history = History()
    history.do(InsertEvent(track, "b", 5, "y"))
    kt = track.keytrack("b")
    assert kt is not None and kt.frames == [5.0]
    history.undo()
    assert track.keytrack("b") is None
    history.redo()
    assert track.keytrack("b") is kt


def test_lookup_follows_appends_and_new_lists():
    track = parse_track("fps 24\n")
    track.keytracks.append(Keytrack("c"))
    assert track.keytrack("c") is track.keytracks[0]
    track.keytracks = [Keytrack("d")]
    assert track.keytrack("c") is None
    assert track.keytrack("d") is track.keytracks[0]


def test_duplicate_keytrack_reports_the_first():
    text = "fps 24\nbegin keytrack a\nend\nbegin keytrack a\nend\n"
    track = parse_track(text)
    assert len(track.keytracks) == 1
    dup = [d for d in track.diagnostics if d.code == "duplicate-keytrack"]
    assert dup and "line 2" in dup[0].message and dup[0].line == 4


def test_edits_refuse_numbers_outside_the_ranges():
    import pytest

    from soundsync_tui.model.edits import ChangeFps, EditError, InsertMark, MoveEvents, SetEvents

    track = parse_track("fps 24\nbegin keytrack a\n\tevent 2000000 x flat 1.0\nend\n")
    with pytest.raises(EditError, match="24 hours"):
        InsertEvent(track, "a", 1e15, "x").apply()
    with pytest.raises(EditError, match="24 hours"):
        InsertMark(track, 3e6, "m").apply()
    with pytest.raises(EditError, match="accepted range"):
        InsertEvent(track, "a", 5, "x", value=1e300)
    kt = track.keytrack("a")
    with pytest.raises(EditError, match="24 hours"):
        MoveEvents(track, "a", kt.events, 1e6).apply()
    with pytest.raises(EditError, match="accepted range"):
        SetEvents(track, "a", kt.events, value=lambda v: v * 1e10).apply()
    # at 1 fps frame 2000000 would be past 24 hours: keeping frames is refused
    with pytest.raises(EditError, match="out of range"):
        ChangeFps(track, 1).apply()
    assert track.fps == 24 and kt.frames == [2000000.0]
    with pytest.raises(EditError):
        ChangeFps(track, 1e-300)
