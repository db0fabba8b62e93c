"""No edit destroys silently: an insert on an occupied frame is refused or
says what it replaced; a shift keeps every keytrack's order (the block stops
next to the first event outside it with ``clamp``, else is refused); an edit that changes
nothing is refused."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from soundsync_tui.model import (
    ChangeFps,
    EditError,
    History,
    InsertEvent,
    MoveEvents,
    ShiftRange,
    dump,
    parse_track,
)

TRACK = (
    "fps 24\n"
    "begin marktrack\n"
    "\tmark 72 a\n"
    "\tmark 84 b\n"
    "end\n"
    "begin keytrack head\n"
    "\tevent 5 closed linear 1.0\n"
    "\tevent 70 open flat 1.0\n"
    "\tevent 79 wide smooth 0.8\n"
    "\tevent 83 closed flat 1.0\n"
    "end\n"
    "begin keytrack foot\n"
    "\tevent 75 lift flat 1.0\n"
    "\tevent 90 stomp flat 1.0\n"
    "end\n"
)


def undo_restores(tf, edit):
    before = dump(tf.doc)
    h = History()
    h.do(edit)
    after = dump(tf.doc)
    h.undo()
    assert dump(tf.doc) == before
    h.redo()
    assert dump(tf.doc) == after
    return after


def frames(tf, name="head"):
    return tf.keytrack(name).frames


def test_insert_on_an_occupied_frame_is_refused_without_replace():
    tf = parse_track(TRACK)
    with pytest.raises(EditError) as err:
        History().do(InsertEvent(tf, "head", 5, "open", replace=False))
    assert str(err.value) == "frame 5 already holds closed linear 1.0"
    assert dump(tf.doc) == TRACK


def test_insert_replacing_says_what_it_replaced():
    tf = parse_track(TRACK)
    edit = InsertEvent(tf, "head", 5, "open")  # the editor's default: replace
    after = undo_restores(tf, edit)
    assert "\tevent 5 open flat 1.0\n" in after
    assert edit.replaced is not None
    assert edit.replaced.as_tuple() == (5, "closed", "linear", 1.0)
    assert edit.label == "insert open at 5"  # the caller says what was replaced
    fresh = InsertEvent(tf, "head", 6, "open", replace=False)
    undo_restores(tf, fresh)
    assert fresh.replaced is None and fresh.label == "insert open at 6"


def test_shift_stops_the_block_next_to_the_first_event_outside_it():
    # the case: shift 5 --from 70 --to 80 moved 79 past the event at 83
    tf = parse_track(TRACK)
    edit = ShiftRange(tf, 5, 70, 80, clamp=True)
    after = undo_restores(tf, edit)
    assert frames(tf) == [5, 73, 82, 83]  # by 3: 79 stops at 82
    assert frames(tf, "foot") == [78, 90]  # the same 3 in every keytrack
    assert [m.frame for m in tf.marks] == [75, 84]  # and for the marks
    assert edit.moved_by == 3
    assert edit.stopped == "stopped at 82: event at 83 in keytrack 'head'"
    assert edit.label == "shift by 3, not 5: stopped at 82: event at 83 in keytrack 'head'"
    assert "\tevent 82 wide smooth 0.8\n\tevent 83 closed flat 1.0\n" in after


def test_shift_earlier_stops_after_the_event_before_the_range():
    tf = parse_track(TRACK)
    edit = ShiftRange(tf, -100, 70, 80, clamp=True)
    undo_restores(tf, edit)
    assert frames(tf) == [5, 6, 15, 83] and frames(tf, "foot") == [11, 90]
    assert edit.moved_by == -64 and edit.stopped.startswith("stopped at 6: event at 5")


def test_shift_is_refused_by_default_and_names_the_room():
    tf = parse_track(TRACK)
    with pytest.raises(EditError, match=r"the event at 79 cannot move to 84: the event at 83 "):
        History().do(ShiftRange(tf, 5, 70, 80))  # refused by default
    assert dump(tf.doc) == TRACK
    undo_restores(tf, ShiftRange(tf, 3, 70, 80))  # within the room: done


def test_shift_that_cannot_move_or_moves_nothing_is_refused():
    tf = parse_track(TRACK.replace("event 83", "event 80"))
    with pytest.raises(EditError, match="cannot move later"):
        ShiftRange(tf, 5, 70, 79, clamp=True).apply()
    tf = parse_track(TRACK)
    with pytest.raises(EditError, match="no event or mark between frames 10 and 60"):
        ShiftRange(tf, 5, 10, 60).apply()
    with pytest.raises(EditError, match="no event from frame 100 on"):
        ShiftRange(tf, 5, 100, marks=False).apply()
    with pytest.raises(EditError, match="changes nothing"):
        ShiftRange(tf, 0).apply()
    assert dump(tf.doc) == TRACK


def test_shift_of_the_whole_track_is_never_stopped_by_an_event():
    tf = parse_track(TRACK)
    edit = ShiftRange(tf, 100)
    undo_restores(tf, edit)
    assert frames(tf) == [105, 170, 179, 183] and edit.stopped is None


def test_change_fps_to_the_same_rate_is_refused():
    tf = parse_track(TRACK)
    for keep in ("frames", "time"):
        with pytest.raises(EditError, match="already at 24 fps"):
            ChangeFps(tf, 24, keep).apply()
    assert dump(tf.doc) == TRACK
    # without an fps line, writing one is a change
    bare = parse_track("begin keytrack a\nend\n")
    ChangeFps(bare, bare.fps).apply()
    assert dump(bare.doc).startswith("fps ")


# -- any move keeps the order ---------------------------------------------------------


@settings(max_examples=150, deadline=None)
@given(
    st.lists(st.integers(0, 60), min_size=1, max_size=12, unique=True),
    st.integers(0, 11),
    st.integers(0, 4),
    st.integers(-30, 30),
    st.booleans(),
    st.booleans(),
)
def test_a_block_move_or_shift_never_reorders_or_stacks_events(
    frames, first, size, delta, clamp, shift
):
    frames = sorted(frames)
    text = "fps 24\nbegin keytrack a\n" + "".join(f"\tevent {f} k flat 1.0\n" for f in frames)
    text += "end\n"
    tf = parse_track(text)
    kt = tf.keytrack("a")
    block = kt.events[first % len(frames) :][: size + 1]
    order = [id(e) for e in kt.events]
    before = [e.frame for e in block]
    if shift:
        edit = ShiftRange(tf, delta, block[0].frame, block[-1].frame, clamp=clamp)
    else:
        edit = MoveEvents(tf, "a", block, delta, clamp=clamp)
    h = History()
    try:
        h.do(edit)
    except EditError:
        assert dump(tf.doc) == text  # refused: nothing changed
        return
    assert [id(e) for e in kt.events] == order  # the same events in the same order
    assert kt.frames == sorted(set(kt.frames)) == [e.frame for e in kt.events]
    assert edit.moved_by != 0 and abs(edit.moved_by) <= abs(delta)
    assert (edit.moved_by == delta) == (edit.stopped is None)
    if not clamp:
        assert edit.moved_by == delta
    assert [e.frame for e in block] == [f + edit.moved_by for f in before]
    others = [e for e in kt.events if all(e is not b for b in block)]
    assert [e.frame for e in others] == [f for f in frames if f not in before]
    h.undo()
    assert dump(tf.doc) == text
