"""Hypothesis properties: round trips, no crash on any input, exact undo."""

from __future__ import annotations

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from soundsync_tui.model import (
    ChangeFps,
    DeleteEvents,
    DeleteMarks,
    EditError,
    History,
    InsertEvent,
    InsertMark,
    MoveEvents,
    MoveMarks,
    SetEvents,
    ShiftRange,
    dump,
    dump_bytes,
    parse,
    parse_keyset,
    parse_track,
)
from soundsync_tui.model.diagnostics import Diagnostic
from soundsync_tui.model.fmt import format_text
from soundsync_tui.model.validate import check_track_against

FAST = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])

space = st.sampled_from([" ", "  ", "\t", " \t", "\t\t"])
indent = st.sampled_from(["", " ", "  ", "    ", "\t", "\t\t", " \t"])
eol = st.sampled_from(["\n", "\r\n"])
word = st.sampled_from(["event", "mark", "key", "fps", "sound", "wire", "head", "open", "flat",
                        "linear", "smooth", "12", "0.5", "1.0", "x", "é", "#c", "１", "nan"])


@st.composite
def line(draw):
    kind = draw(st.sampled_from(["stmt", "begin", "end", "end_words", "comment", "blank"]))
    ind = draw(indent)
    if kind == "blank":
        return draw(st.sampled_from(["", " ", "\t", "  \t"]))
    if kind == "comment":
        return ind + "#" + draw(st.text(st.characters(blacklist_categories=("Cs", "Cc")),
                                        max_size=10))
    words = draw(st.lists(word, min_size=1, max_size=5))
    if kind == "begin":
        words = ["begin", draw(st.sampled_from(["keytrack", "marktrack", "keyset", "other"]))] \
            + words[:2]
    elif kind == "end":
        words = ["end"]
    elif kind == "end_words":
        words = ["end", draw(st.sampled_from(["keytrack", "keyset"]))] + words[:1]
    out = ind + words[0]
    for w in words[1:]:
        out += draw(space) + w
    return out + draw(st.sampled_from(["", "", " ", "\t"]))


@st.composite
def document(draw):
    lines = draw(st.lists(line(), max_size=30))
    text = "".join(ln + draw(eol) for ln in lines)
    return text + draw(st.sampled_from(["", "tail", "end", "\r"]))


@FAST
@given(document())
def test_generated_documents_round_trip(text):
    assert dump(parse(text)) == text
    data = text.encode("utf-8")
    assert dump_bytes(parse(data)) == data


@FAST
@given(document())
def test_fmt_is_idempotent_and_keeps_tokens(text):
    once = format_text(parse(text))
    assert format_text(parse(once)) == once
    def tokens(t):
        return sorted(tok for ln in parse(t).lines() if ln.kind != 1 for tok in ln.tokens)
    assert tokens(once) == tokens(text) or "\r" in text


def _exercise(data):
    doc = parse(data, "x")
    assert dump_bytes(doc) == (data if isinstance(data, bytes) else data.encode("utf-8", "surrogatepass")) \
        or not isinstance(data, bytes)
    ks = parse_keyset(data)
    tf = parse_track(data)
    found = check_track_against(tf, ks) + ks.diagnostics + tf.diagnostics
    assert all(isinstance(d, Diagnostic) and d.line >= 1 and d.column >= 1 for d in found)
    assert all(d.message.isprintable() for d in found)
    format_text(doc)


@FAST
@given(st.binary(max_size=400))
def test_random_bytes_give_diagnostics_never_exceptions(data):
    _exercise(data)
    assert dump_bytes(parse(data)) == data


@FAST
@given(st.text(max_size=300).filter(lambda t: not any(0xD800 <= ord(c) <= 0xDFFF for c in t)))
def test_random_text_gives_diagnostics_never_exceptions(text):
    _exercise(text)
    assert dump(parse(text)) == text


BASE = ("sound a.wav\r\nfps 24\r\n\r\nbegin marktrack\r\n  mark 2 R\r\n  mark 14 I\r\nend\r\n\r\n"
        "begin keytrack head\r\n  event 0 closed flat 1.0\r\n  # note\r\n  event 4\topen flat 1\r\n"
        "  event 9 closed linear 1.0\r\nend keytrack head\r\n")

frames = st.integers(min_value=0, max_value=40)
keys = st.sampled_from(["open", "closed", "wide"])
action = st.one_of(
    st.tuples(st.just("insert"), st.sampled_from(["head", "foot"]), frames, keys,
              st.sampled_from(["flat", "linear", "smooth"])),
    st.tuples(st.just("delete"), st.integers(0, 10)),
    st.tuples(st.just("move"), st.integers(0, 10), st.integers(-10, 10)),
    st.tuples(st.just("set"), st.integers(0, 10), st.floats(-2, 2, allow_nan=False)),
    st.tuples(st.just("mark"), frames, st.sampled_from("abc!é")),
    st.tuples(st.just("unmark"), st.integers(0, 10)),
    st.tuples(st.just("movemark"), st.integers(0, 10), st.integers(-5, 5)),
    st.tuples(st.just("shift"), st.integers(-5, 5), frames),
    st.tuples(st.just("fps"), st.sampled_from([24, 25, 30, 12]), st.sampled_from(["frames", "time"])),
)


def _make(tf, a):
    kind = a[0]
    kt = tf.keytrack("head")
    if kind == "insert":
        return InsertEvent(tf, a[1], a[2], a[3], a[4])
    if kind in ("delete", "move", "set"):
        if not kt.events:
            return None
        e = kt.events[a[1] % len(kt.events)]
        if kind == "delete":
            return DeleteEvents(tf, "head", [e])
        if kind == "move":
            return MoveEvents(tf, "head", [e], a[2])
        return SetEvents(tf, "head", [e], value=a[2])
    if kind == "mark":
        return InsertMark(tf, a[1], a[2])
    if kind in ("unmark", "movemark"):
        if not tf.marks:
            return None
        m = tf.marks[a[1] % len(tf.marks)]
        return DeleteMarks(tf, [m]) if kind == "unmark" else MoveMarks(tf, [m], a[2])
    if kind == "shift":
        return ShiftRange(tf, a[1], a[2])
    return ChangeFps(tf, a[1], keep=a[2])


def _state(tf):
    return (dump(tf.doc), tf.fps, [(m.frame, m.char) for m in tf.marks],
            [(kt.name, [e.as_tuple() for e in kt.events], list(kt.frames)) for kt in tf.keytracks])


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(action, max_size=12))
def test_edits_then_undos_restore_the_bytes_and_redos_replay_them(actions):
    tf = parse_track(BASE)
    history = History()
    states = [_state(tf)]
    for a in actions:
        try:
            edit = _make(tf, a)
            if edit is None:
                continue
            history.do(edit)
        except EditError:
            assert _state(tf) == states[-1]  # a refused edit leaves no trace
            continue
        states.append(_state(tf))
        # the view stays sorted and in step with the tree
        for kt in tf.keytracks:
            assert kt.frames == sorted(kt.frames) == [e.frame for e in kt.events]
        reread = parse_track(dump(tf.doc))
        assert [(k.name, [e.as_tuple() for e in k.events]) for k in reread.keytracks] == \
            [(k.name, [e.as_tuple() for e in k.events]) for k in tf.keytracks]
        assert [(m.frame, m.char) for m in reread.marks] == [(m.frame, m.char) for m in tf.marks]
    for expected in reversed(states[:-1]):
        history.undo()
        assert _state(tf) == expected
    assert dump(tf.doc) == BASE
    for expected in states[1:]:
        history.redo()
        assert _state(tf) == expected
