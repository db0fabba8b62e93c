"""Edits: exact bytes after each kind, exact undo, identical redo."""

from __future__ import annotations

import pytest

from soundsync_tui.model import (
    ChangeFps,
    Compound,
    DeleteEvents,
    DeleteMarks,
    EditError,
    History,
    InsertEvent,
    InsertMark,
    Link,
    MoveEvents,
    MoveMarks,
    ReplaceRange,
    RetimeEvents,
    SetEvents,
    SetRecognizerConfig,
    ShiftRange,
    dump,
    parse_keyset,
    parse_track,
)

TRACK = (
    "sound frog.wav\r\n"
    "fps 24\r\n"
    "\r\n"
    "begin marktrack\r\n"
    "    mark 2 R\r\n"
    "    mark 14 I\r\n"
    "end marktrack\r\n"
    "\r\n"
    "begin keytrack head\r\n"
    "    event 0 closed flat 1.0\r\n"
    "    # a comment between events\r\n"
    "    event 4  open   flat 1.0\r\n"
    "    event 9 closed linear 1.0\r\n"
    "    event 14 wide smooth 0.8\r\n"
    "end keytrack head\r\n"
)


def lines(text):
    return text.split("\r\n")


def check_undo_redo(track, edit):
    """Apply ``edit`` in a History; undo restores the bytes, redo gives the same
    bytes as the first apply.  Returns the text after the edit."""
    before = dump(track.doc)
    history = History()
    history.do(edit)
    after = dump(track.doc)
    assert history.dirty
    history.undo()
    assert dump(track.doc) == before
    history.redo()
    assert dump(track.doc) == after
    return after


def test_insert_event_adds_one_line_in_the_style_of_its_neighbours():
    tf = parse_track(TRACK)
    after = check_undo_redo(tf, InsertEvent(tf, "head", 6, "wide", "linear", 0.5))
    assert lines(after)[12] == "    event 6 wide linear 0.5"
    assert lines(after)[:12] + lines(after)[13:] == lines(TRACK)
    assert [e.frame for e in tf.keytrack("head").events] == [0, 4, 6, 9, 14]


def test_insert_event_on_an_occupied_frame_rewrites_that_line_only():
    tf = parse_track(TRACK)
    after = check_undo_redo(tf, InsertEvent(tf, "head", 4, "wide"))
    assert lines(after)[11] == "    event 4  wide   flat 1.0"
    assert len(lines(after)) == len(lines(TRACK))


def test_insert_before_first_and_after_last():
    tf = parse_track(TRACK.replace("event 0 closed", "event 1 closed"))
    History().do(InsertEvent(tf, "head", 0, "open"))
    History().do(InsertEvent(tf, "head", 20, "open"))
    out = lines(dump(tf.doc))
    assert out[9] == "    event 0 open flat 1.0"
    assert out[15] == "    event 20 open flat 1.0" and out[16] == "end keytrack head"


def test_insert_creates_the_keytrack_in_the_file_style():
    tf = parse_track(TRACK)
    after = check_undo_redo(tf, InsertEvent(tf, "foot", 3, "stomp"))
    assert after == TRACK + (
        "\r\nbegin keytrack foot\r\n    event 3 stomp flat 1.0\r\nend keytrack foot\r\n"
    )
    assert tf.keytrack("foot").events[0].key == "stomp"


def test_new_keytrack_in_a_file_without_final_newline_keeps_that_style():
    text = "fps 24\nbegin keytrack a\n\tevent 1 k flat 1.0\nend"
    tf = parse_track(text)
    after = check_undo_redo(tf, InsertEvent(tf, "b", 2, "k"))
    assert after == text + "\n\nbegin keytrack b\n\tevent 2 k flat 1.0\nend"


def test_event_into_an_unclosed_block_without_final_newline():
    text = "fps 24\nbegin keytrack a\n\tevent 1 k flat 1.0"
    tf = parse_track(text)
    after = check_undo_redo(tf, InsertEvent(tf, "a", 2, "k"))
    assert after == text + "\n\tevent 2 k flat 1.0\n"


def test_delete_event_removes_its_line_only():
    tf = parse_track(TRACK)
    ev = tf.keytrack("head").event_at(9)
    after = check_undo_redo(tf, DeleteEvents(tf, "head", [ev]))
    assert lines(after) == lines(TRACK)[:12] + lines(TRACK)[13:]


def test_move_event_within_its_neighbours_changes_one_token():
    tf = parse_track(TRACK)
    ev = tf.keytrack("head").event_at(4)
    after = check_undo_redo(tf, MoveEvents(tf, "head", [ev], 2))
    assert lines(after)[11] == "    event 6  open   flat 1.0"
    assert sum(a != b for a, b in zip(lines(after), lines(TRACK), strict=True)) == 1


def test_retime_past_neighbours_moves_its_line_to_the_sorted_place():
    # a move never passes an event (below); an explicit retime may
    tf = parse_track(TRACK)
    ev = tf.keytrack("head").event_at(0)
    after = check_undo_redo(tf, RetimeEvents(tf, "head", [ev], [10]))
    out = lines(after)
    assert out[9:14] == [
        "    # a comment between events",
        "    event 4  open   flat 1.0",
        "    event 9 closed linear 1.0",
        "    event 10 closed flat 1.0",
        "    event 14 wide smooth 0.8",
    ]
    assert [e.frame for e in tf.keytrack("head").events] == [4, 9, 10, 14]


def test_moves_that_cross_each_other():
    tf = parse_track(TRACK)
    kt = tf.keytrack("head")
    a, b = kt.event_at(0), kt.event_at(14)
    after = check_undo_redo(tf, RetimeEvents(tf, "head", [a, b], [15, 1]))
    events = [ln.split()[1] for ln in lines(after) if ln.strip().startswith("event")]
    assert events == ["1", "4", "9", "15"]
    assert [e.frame for e in kt.events] == [1, 4, 9, 15]


def test_move_onto_an_occupied_frame_is_refused_and_changes_nothing():
    tf = parse_track(TRACK)
    ev = tf.keytrack("head").event_at(4)
    with pytest.raises(EditError):
        History().do(MoveEvents(tf, "head", [ev], 5))
    assert dump(tf.doc) == TRACK


def test_a_move_stops_next_to_its_neighbour_and_says_so():
    tf = parse_track(TRACK)
    kt = tf.keytrack("head")
    ev = kt.event_at(4)
    edit = MoveEvents(tf, "head", [ev], 5, clamp=True)  # onto 9: stops at 8
    after = check_undo_redo(tf, edit)
    assert lines(after)[11] == "    event 8  open   flat 1.0"
    assert kt.frames == [0, 8, 9, 14]
    assert edit.moved_by == 4 and edit.stopped == "stopped at 8: event at 9"
    assert edit.label == "move 1 event(s) by 4, stopped at 8: event at 9"
    # far past two neighbours, earlier (the 14 -> 4 of the issue): stops at 10
    ev = kt.event_at(14)
    edit = MoveEvents(tf, "head", [ev], -10, clamp=True)
    check_undo_redo(tf, edit)
    assert kt.frames == [0, 8, 9, 10] and edit.stopped == "stopped at 10: event at 9"
    # a move within the room is not clamped
    edit = MoveEvents(tf, "head", [kt.event_at(0)], 3, clamp=True)
    check_undo_redo(tf, edit)
    assert kt.frames == [3, 8, 9, 10] and edit.stopped is None
    assert edit.label == "move 1 event(s) by 3"


def test_a_fractional_move_may_come_near_its_neighbour_but_not_reach_it():
    tf = parse_track(TRACK.replace("event 9 closed", "event 8.5 closed"))
    kt = tf.keytrack("head")
    edit = MoveEvents(tf, "head", [kt.event_at(4)], 4.25)
    check_undo_redo(tf, edit)
    assert kt.frames == [0, 8.25, 8.5, 14] and edit.stopped is None
    with pytest.raises(EditError, match="cannot move later: the event at 8.5"):
        MoveEvents(tf, "head", [kt.event_at(8.25)], 0.25, clamp=True).apply()
    edit = MoveEvents(tf, "head", [kt.event_at(0)], 20, clamp=True)
    check_undo_redo(tf, edit)
    assert kt.frames == [7.25, 8.25, 8.5, 14] and edit.stopped == "stopped at 7.25: event at 8.25"


def test_a_move_that_cannot_move_at_all_is_refused():
    tf = parse_track(TRACK.replace("event 4  open", "event 8  open"))
    kt = tf.keytrack("head")
    with pytest.raises(EditError, match="the event at 8 cannot move later: the event at 9"):
        History().do(MoveEvents(tf, "head", [kt.event_at(8)], 1))
    with pytest.raises(EditError, match="changes nothing"):
        History().do(MoveEvents(tf, "head", [kt.event_at(8)], 0))
    assert dump(tf.doc) == TRACK.replace("event 4  open", "event 8  open")


def test_a_refused_move_names_the_neighbour_and_how_far_it_could_go():
    tf = parse_track(TRACK)
    ev = tf.keytrack("head").event_at(14)
    with pytest.raises(EditError) as err:
        MoveEvents(tf, "head", [ev], -10).apply()
    assert str(err.value) == (
        "the event at 14 cannot move to 4: the event at 9 (closed linear 1.0) is in the way; "
        "a move never passes another event, so it can go as far as 10 (a move by -4)"
    )
    assert dump(tf.doc) == TRACK


def test_a_selection_moves_as_one_block():
    tf = parse_track(TRACK)
    kt = tf.keytrack("head")
    block = kt.events_between(4, 9)
    edit = MoveEvents(tf, "head", block, 10, clamp=True)  # 9 stops at 13, next to 14: by 4
    check_undo_redo(tf, edit)
    assert kt.frames == [0, 8, 13, 14] and edit.moved_by == 4
    assert edit.stopped == "stopped at 13: event at 14"
    edit = MoveEvents(tf, "head", kt.events_between(8, 13), -20, clamp=True)  # 8 stops at 1
    check_undo_redo(tf, edit)
    assert kt.frames == [0, 1, 6, 14] and edit.moved_by == -7
    # events that are not neighbours keep every gap between them: each is stopped
    # by its own neighbour, the whole move by the nearest
    a, c = kt.event_at(1), kt.event_at(14)
    edit = MoveEvents(tf, "head", [a, c], 10, clamp=True)
    check_undo_redo(tf, edit)
    assert kt.frames == [0, 5, 6, 18] and edit.stopped == "stopped at 5: event at 6"


def test_move_event_keeps_the_order_too():
    from soundsync_tui.model import MoveEvent

    tf = parse_track(TRACK)
    kt = tf.keytrack("head")
    edit = MoveEvent(tf, "head", kt.event_at(0), 12, clamp=True)
    check_undo_redo(tf, edit)
    assert kt.frames == [3, 4, 9, 14]
    with pytest.raises(EditError, match="as far as 13"):
        MoveEvent(tf, "head", kt.event_at(9), 20).apply()  # refused by default


def test_swapping_two_events_is_allowed():
    tf = parse_track(TRACK)
    kt = tf.keytrack("head")
    a, b = kt.event_at(4), kt.event_at(9)
    check_undo_redo(tf, RetimeEvents(tf, "head", [a, b], [9, 4]))
    assert [(e.frame, e.key) for e in kt.events][1:3] == [(4, "closed"), (9, "open")]


def test_existing_duplicate_frames_do_not_block_other_edits():
    tf = parse_track(
        "fps 24\nbegin keytrack a\n\tevent 1 k flat 1\n\tevent 1 j flat 1\n"
        "\tevent 5 k flat 1\nend\n"
    )
    ev = tf.keytrack("a").event_at(5)
    after = check_undo_redo(tf, MoveEvents(tf, "a", [ev], 1))
    assert "\tevent 6 k flat 1\n" in after


def test_set_key_smooth_value():
    tf = parse_track(TRACK)
    ev = tf.keytrack("head").event_at(4)
    after = check_undo_redo(
        tf, SetEvents(tf, "head", [ev], key="wide", smooth="smooth", value=0.25)
    )
    assert lines(after)[11] == "    event 4  wide   smooth 0.25"
    assert (ev.key, ev.smooth, ev.value) == ("wide", "smooth", 0.25)


def test_set_value_on_an_event_without_smooth_and_value_appends_tokens():
    tf = parse_track("fps 24\nbegin keytrack a\n\tevent  3 k\nend\n")
    ev = tf.keytrack("a").events[0]
    after = check_undo_redo(tf, SetEvents(tf, "a", [ev], value=0.5))
    assert after == "fps 24\nbegin keytrack a\n\tevent  3 k flat 0.5\nend\n"


def test_set_value_with_a_function():
    tf = parse_track(TRACK)
    ev = tf.keytrack("head").event_at(14)
    check_undo_redo(tf, SetEvents(tf, "head", [ev], value=lambda v: v + 0.1))
    assert ev.value == 0.9


def test_marks_insert_move_delete():
    tf = parse_track(TRACK)
    after = check_undo_redo(tf, InsertMark(tf, 5, "é"))
    assert lines(after)[5] == "    mark 5 é"
    m = tf.marks_at(2)[0]
    after = check_undo_redo(tf, MoveMarks(tf, [m], 20))
    assert [x.frame for x in tf.marks] == [5, 14, 22]
    assert lines(after)[4:7] == ["    mark 5 é", "    mark 14 I", "    mark 22 R"]
    after = check_undo_redo(tf, DeleteMarks(tf, tf.marks_at(14)))
    assert "mark 14" not in after


def test_marks_on_one_frame_keep_their_order():
    tf = parse_track("fps 24\nbegin marktrack\n\tmark 3 b\n\tmark 3 a\nend\n")
    assert [m.char for m in tf.marks_at(3)] == ["b", "a"]
    History().do(InsertMark(tf, 3, "c"))
    assert [m.char for m in tf.marks_at(3)] == ["b", "a", "c"]
    assert dump(tf.doc).endswith("\tmark 3 a\n\tmark 3 c\nend\n")


def test_insert_mark_creates_the_marktrack_before_the_keytracks():
    tf = parse_track("fps 24\n\nbegin keytrack a\n\tevent 1 k flat 1.0\nend\n")
    after = check_undo_redo(tf, InsertMark(tf, 1, "x"))
    assert after == (
        "fps 24\n\nbegin marktrack\n\tmark 1 x\nend\n\n"
        "begin keytrack a\n\tevent 1 k flat 1.0\nend\n"
    )


@pytest.mark.parametrize("bad", ["", "ab", " ", "\x1b", "\u0301"])
def test_bad_marks_are_refused(bad):
    with pytest.raises(EditError):
        InsertMark(parse_track(TRACK), 1, bad)


def test_shift_range():
    tf = parse_track(TRACK)
    after = check_undo_redo(tf, ShiftRange(tf, 3, 4, 10))
    out = lines(after)
    assert out[11] == "    event 7  open   flat 1.0" and out[12] == "    event 12 closed linear 1.0"
    assert out[5] == "    mark 14 I" and out[4] == "    mark 2 R"
    assert sum(a != b for a, b in zip(out, lines(TRACK), strict=True)) == 2


def test_shift_before_zero_is_refused():
    tf = parse_track(TRACK)
    with pytest.raises(EditError):
        History().do(ShiftRange(tf, -1))
    assert dump(tf.doc) == TRACK


def test_change_fps_keeping_frames_rewrites_one_line():
    tf = parse_track(TRACK)
    after = check_undo_redo(tf, ChangeFps(tf, 30, keep="frames"))
    assert lines(after)[1] == "fps 30"
    assert sum(a != b for a, b in zip(lines(after), lines(TRACK), strict=True)) == 1
    assert tf.fps == 30


def test_change_fps_keeping_time_retimes_events_and_marks():
    tf = parse_track(TRACK)
    check_undo_redo(tf, ChangeFps(tf, 30, keep="time"))
    assert [e.frame for e in tf.keytrack("head").events] == [0, 5, 11, 18]
    assert [m.frame for m in tf.marks] == [2, 18]  # 2.5 rounds to even


def test_change_fps_keeping_time_refuses_collisions():
    tf = parse_track("fps 30\nbegin keytrack a\n\tevent 10 k flat 1\n\tevent 11 k flat 1\nend\n")
    with pytest.raises(EditError, match="fractional"):
        History().do(ChangeFps(tf, 12, keep="time"))
    assert tf.fps == 30 and dump(tf.doc).startswith("fps 30\n")
    History().do(ChangeFps(tf, 12, keep="time", whole_frames=False))
    assert [e.frame for e in tf.keytrack("a").events] == [4, 4.4]


def test_change_fps_adds_the_line_when_missing():
    tf = parse_track("sound a.wav\nbegin keytrack a\nend\n")
    after = check_undo_redo(tf, ChangeFps(tf, 25))
    assert after == "sound a.wav\nfps 25\nbegin keytrack a\nend\n"


def test_replace_range():
    tf = parse_track(TRACK)
    edit = ReplaceRange(
        tf, "head", 3, 10, [(5, "wide", "smooth", 1.0), (8, "open", "flat", 0.5)], marks=[(6, "o")]
    )
    after = check_undo_redo(tf, edit)
    out = lines(after)
    # new lines go right after the previous event that stays
    assert out[10:16] == [
        "    event 0 closed flat 1.0",
        "    event 5 wide smooth 1.0",
        "    event 8 open flat 0.5",
        "    # a comment between events",
        "    event 14 wide smooth 0.8",
        "end keytrack head",
    ]
    assert out[4:7] == ["    mark 2 R", "    mark 6 o", "    mark 14 I"]
    assert [m.char for m in tf.marks] == ["R", "o", "I"]


def test_set_recognizer_config_writes_and_replaces_its_block():
    ks = parse_keyset("wire w 0\n\nbegin keyset head\n\tkey open 0 a\nend\n")
    h = History()
    h.do(SetRecognizerConfig(ks, "volume", {"threshold": "0.4"}, [Link("extreme", "head", "open")]))
    text = dump(ks.doc)
    assert text.endswith(
        "\nbegin recognizer volume\n\tset threshold 0.4\n\tlink extreme head open\nend\n"
    )
    h.do(SetRecognizerConfig(ks, "volume", {"threshold": "0.5"}, []))
    assert dump(ks.doc).endswith("\nbegin recognizer volume\n\tset threshold 0.5\nend\n")
    h.undo()
    assert dump(ks.doc) == text
    assert ks.recognizer("volume").settings == {"threshold": "0.4"}


def test_compound_reverts_as_one():
    tf = parse_track(TRACK)
    kt = tf.keytrack("head")
    edit = Compound(
        [
            InsertEvent(tf, "head", 30, "open"),
            DeleteEvents(tf, "head", [kt.event_at(0)]),
            InsertMark(tf, 1, "z"),
        ]
    )
    after = check_undo_redo(tf, edit)
    # all three parts are applied, as one edit
    assert lines(after) == [
        "sound frog.wav",
        "fps 24",
        "",
        "begin marktrack",
        "    mark 1 z",
        "    mark 2 R",
        "    mark 14 I",
        "end marktrack",
        "",
        "begin keytrack head",
        "    # a comment between events",
        "    event 4  open   flat 1.0",
        "    event 9 closed linear 1.0",
        "    event 14 wide smooth 0.8",
        "    event 30 open flat 1.0",
        "end keytrack head",
        "",
    ]
    history = History()
    history.do(Compound([InsertEvent(tf, "head", 31, "wide"), InsertMark(tf, 3, "y")]))
    assert len(history.done) == 1
    history.undo()
    assert dump(tf.doc) == after  # one undo takes back every part


def test_failed_compound_leaves_nothing_behind():
    tf = parse_track(TRACK)
    kt = tf.keytrack("head")
    edit = Compound(
        [
            InsertEvent(tf, "head", 30, "open"),
            MoveEvents(tf, "head", [kt.event_at(9)], 5),
        ]
    )  # onto 14
    with pytest.raises(EditError):
        History().do(edit)
    assert dump(tf.doc) == TRACK and kt.event_at(30) is None


def test_history_dirty_and_saved():
    tf = parse_track(TRACK)
    h = History()
    assert not h.dirty
    h.do(InsertMark(tf, 1, "a"))
    h.mark_saved()
    assert not h.dirty
    h.undo()
    assert h.dirty
    h.redo()
    assert not h.dirty
    assert h.undo() is not None and h.undo() is None


@pytest.mark.parametrize(
    "args",
    [
        (-1, "k"),
        (float("nan"), "k"),
        (1, "two words"),
        (1, ""),
        (1, "k", "bouncy"),
        (1, "k", "flat", float("inf")),
    ],
)
def test_invalid_inserts_are_refused(args):
    with pytest.raises(EditError):
        InsertEvent(parse_track(TRACK), "head", *args)


def test_one_item_forms_and_retime_marks():
    from soundsync_tui.model import (
        DeleteEvent,
        DeleteMark,
        MoveEvent,
        MoveMark,
        RetimeMarks,
        SetEventKey,
        SetEventSmooth,
        SetEventValue,
    )

    tf = parse_track(TRACK)
    kt = tf.keytrack("head")
    ev = kt.event_at(9)
    check_undo_redo(tf, SetEventKey(tf, "head", ev, "wide"))
    check_undo_redo(tf, SetEventSmooth(tf, "head", ev, "smooth"))
    after = check_undo_redo(tf, SetEventValue(tf, "head", ev, 0.5))
    assert lines(after)[12] == "    event 9 wide smooth 0.5"
    after = check_undo_redo(tf, RetimeEvents(tf, "head", [ev], [20]))
    assert lines(after)[13] == "    event 20 wide smooth 0.5" and kt.frames[-1] == 20
    check_undo_redo(tf, MoveEvent(tf, "head", ev, 16))
    assert kt.frames[-1] == 16
    check_undo_redo(tf, DeleteEvent(tf, "head", ev))
    assert kt.event_at(20) is None
    r, i = tf.marks
    after = check_undo_redo(tf, RetimeMarks(tf, [r, i], [15, 1]))
    assert lines(after)[4:6] == ["    mark 1 I", "    mark 15 R"]
    check_undo_redo(tf, MoveMark(tf, r, 3))
    check_undo_redo(tf, DeleteMark(tf, r))
    assert [m.char for m in tf.marks] == ["I"]
