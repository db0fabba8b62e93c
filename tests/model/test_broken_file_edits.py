"""Edits on files that already have errors read back as made, or are refused
with an EditError that says why; ``fmt`` is idempotent on such files too,
stray carriage returns included.  Hypothesis properties over generated broken
tracks: unclosed blocks, stray ``end`` lines, bad lines, stray CRs."""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from soundsync_tui.model import (
    DeleteEvents,
    DeleteMarks,
    EditError,
    InsertEvent,
    InsertMark,
    MoveEvents,
    MoveMarks,
    dump,
    parse,
    parse_track,
)
from soundsync_tui.model.fmt import format_text

PROPERTY = settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])

GOOD = [
    "sound a.wav",
    "fps 24",
    "",
    "begin marktrack",
    "  mark 2 R",
    "  mark 14 I",
    "end",
    "",
    "begin keytrack head",
    "  event 0 closed flat 1.0",
    "  event 4 open flat 1",
    "  event 9 closed linear 1.0",
    "end keytrack head",
    "",
    "begin keytrack foot",
    "\tevent 3 up smooth 0.5",
    "\tevent 12 down flat 1.0",
    "end",
]

BAD_LINES = [
    "end",
    "end keytrack",
    "end keytrack head",
    "end marktrack",
    "begin",
    "begin other",
    "begin keytrack",
    "begin keytrack jaw",
    "begin marktrack",
    "  event",
    "  event 7",
    "  event x open flat 1",
    "  event 5 open wobbly 1",
    "  event 6 open flat nan",
    "  mark 3",
    "  mark 1e300 z",
    "fps",
    "garbage here",
    "\r",
    "  event 8 open flat 1.0\r",
    "  event 10\ropen flat 1.0",
    "\x1b[31m",
]


@st.composite
def broken_track(draw):
    lines = list(GOOD)
    for _ in range(draw(st.integers(1, 4))):
        kind = draw(st.sampled_from(["drop", "insert", "cr"]))
        if kind == "drop" and lines:
            del lines[draw(st.integers(0, len(lines) - 1))]
        elif kind == "insert":
            lines.insert(draw(st.integers(0, len(lines))), draw(st.sampled_from(BAD_LINES)))
        elif lines:  # a stray carriage return inside or at the end of a line
            i = draw(st.integers(0, len(lines) - 1))
            at = draw(st.integers(0, len(lines[i])))
            lines[i] = lines[i][:at] + "\r" + lines[i][at:]
    eol = draw(st.sampled_from(["\n", "\r\n"]))
    tail = draw(st.sampled_from([eol, "", "\r"]))
    return eol.join(lines) + tail


def _state(tf) -> tuple:
    events = {kt.name: sorted(e.as_tuple() for e in kt.events) for kt in tf.keytracks}
    marks = sorted((m.frame, m.char) for m in tf.marks)
    return events, marks


action = st.one_of(
    st.tuples(st.just("insert"), st.sampled_from(["head", "foot", "jaw"]), st.integers(0, 30)),
    st.tuples(
        st.just("move"), st.sampled_from(["head", "foot"]), st.integers(0, 9), st.integers(-6, 6)
    ),
    st.tuples(st.just("delete"), st.sampled_from(["head", "foot"]), st.integers(0, 9)),
    st.tuples(st.just("mark"), st.integers(0, 30)),
    st.tuples(st.just("movemark"), st.integers(0, 9), st.integers(-6, 6)),
    st.tuples(st.just("unmark"), st.integers(0, 9)),
)


def _edit(tf, a):
    kind = a[0]
    if kind == "insert":
        return InsertEvent(tf, a[1], a[2], "open")
    if kind == "mark":
        return InsertMark(tf, a[1], "m")
    if kind in ("movemark", "unmark"):
        if not tf.marks:
            return None
        m = tf.marks[a[1] % len(tf.marks)]
        return MoveMarks(tf, [m], a[2]) if kind == "movemark" else DeleteMarks(tf, [m])
    kt = tf.keytrack(a[1])
    if kt is None or not kt.events:
        return None
    e = kt.events[a[2] % len(kt.events)]
    return MoveEvents(tf, kt.name, [e], a[3]) if kind == "move" else DeleteEvents(tf, kt.name, [e])


@PROPERTY
@given(broken_track(), st.lists(action, min_size=1, max_size=4))
@example(GOOD_TEXT := "\n".join(GOOD[:-1]) + "\n", [("insert", "jaw", 5)])  # foot left open
def test_edits_on_broken_files_read_back_as_made(text, actions):
    tf = parse_track(text)
    before = dump(tf.doc)
    for a in actions:
        try:
            edit = _edit(tf, a)
            if edit is None:
                continue
            edit.apply()
        except EditError as exc:
            assert str(exc)  # refused, and says why; the file is as it was
            assert dump(tf.doc) == before
            continue
        before = dump(tf.doc)
        again = parse_track(before)
        assert _state(again) == _state(tf), (a, before)


def test_a_new_keytrack_after_an_unclosed_block_is_refused_naming_it():
    text = "fps 24\n\nbegin keytrack head\n  event 0 closed flat 1.0\n"  # no end
    tf = parse_track(text)
    with pytest.raises(EditError, match=r"line 3") as info:
        InsertEvent(tf, "jaw", 5, "open").apply()
    assert "begin keytrack head" in str(info.value)
    assert dump(tf.doc) == text and tf.keytrack("jaw") is None
    # the unclosed keytrack itself can still be edited: its lines stay inside it
    InsertEvent(tf, "head", 5, "open").apply()
    assert _state(parse_track(dump(tf.doc))) == _state(tf)


def test_an_event_after_an_unclosed_inner_block_is_refused():
    text = (
        "fps 24\nbegin keytrack head\n  event 0 closed flat 1.0\n  begin other\n"
        "  event 9 a flat 1\nend keytrack head\n"
    )
    tf = parse_track(text)
    assert [e.frame for e in tf.keytrack("head").events] == [0.0]
    InsertEvent(tf, "head", 5, "open").apply()  # after event 0, before the block: fine
    assert _state(parse_track(dump(tf.doc))) == _state(tf)
    # a keytrack whose only lines are in an unclosed inner block: a new line would
    # go after that block, so into it
    tf = parse_track(
        "fps 24\nbegin keytrack head\n  begin other\n  event 9 a flat 1\nend keytrack head\n"
    )
    with pytest.raises(EditError, match=r"'begin other' \(line 3\)"):
        InsertEvent(tf, "head", 5, "open").apply()


@settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(broken_track())
@example("fps 24\r\nbegin keytrack a\r\n\tevent 1 x flat 1.0\r\r\nend\r\n")
@example("fps 24\n\r\nbegin keytrack a\n\r\n\r")
@example("fps 24\nbegin keytrack a\n\t\r \n\tevent 1 x flat 1\nend\n")  # CR, then a space
@example("begin mark\r \ntrack\nend\n")
@example("# a comment\r\t\nfps 24\n")
def test_fmt_is_idempotent_on_broken_files(text):
    once = format_text(parse(text))
    assert format_text(parse(once)) == once
