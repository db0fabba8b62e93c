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
    read_track,
)
from soundsync_tui.model.diagnostics import Diagnostic
from soundsync_tui.model.fmt import format_text
from soundsync_tui.model.validate import check_track_against

FAST = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])

space = st.sampled_from([" ", "  ", "\t", " \t", "\t\t"])
indent = st.sampled_from(["", " ", "  ", "    ", "\t", "\t\t", " \t"])
eol = st.sampled_from(["\n", "\r\n"])
word = st.sampled_from(
    [
        "event",
        "mark",
        "key",
        "fps",
        "sound",
        "wire",
        "head",
        "open",
        "flat",
        "linear",
        "smooth",
        "12",
        "0.5",
        "1.0",
        "x",
        "é",
        "#c",
        "１",
        "nan",
    ]
)


@st.composite
def line(draw):
    kind = draw(st.sampled_from(["stmt", "begin", "end", "end_words", "comment", "blank"]))
    ind = draw(indent)
    if kind == "blank":
        return draw(st.sampled_from(["", " ", "\t", "  \t"]))
    if kind == "comment":
        return (
            ind + "#" + draw(st.text(st.characters(blacklist_categories=("Cs", "Cc")), max_size=10))
        )
    words = draw(st.lists(word, min_size=1, max_size=5))
    if kind == "begin":
        words = [
            "begin",
            draw(st.sampled_from(["keytrack", "marktrack", "keyset", "other"])),
        ] + words[:2]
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
    assert dump_bytes(doc) == (
        data if isinstance(data, bytes) else data.encode("utf-8", "surrogatepass")
    ) or not isinstance(data, bytes)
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


BASE = (
    "sound a.wav\r\nfps 24\r\n\r\nbegin marktrack\r\n  mark 2 R\r\n  mark 14 I\r\nend\r\n\r\n"
    "begin keytrack head\r\n  event 0 closed flat 1.0\r\n  # note\r\n  event 4\topen flat 1\r\n"
    "  event 9 closed linear 1.0\r\nend keytrack head\r\n"
)

# the same track without the comment: its keytrack is read in bulk, its lines
# and events made on first use (the other path of read_track)
CLEAN = BASE.replace("  # note\r\n", "").replace("4\topen flat 1", "4 open flat 1")

frames = st.integers(min_value=0, max_value=40)
keys = st.sampled_from(["open", "closed", "wide"])
action = st.one_of(
    st.tuples(
        st.just("insert"),
        st.sampled_from(["head", "foot"]),
        frames,
        keys,
        st.sampled_from(["flat", "linear", "smooth"]),
    ),
    st.tuples(st.just("delete"), st.integers(0, 10)),
    st.tuples(st.just("move"), st.integers(0, 10), st.integers(-10, 10)),
    st.tuples(st.just("set"), st.integers(0, 10), st.floats(-2, 2, allow_nan=False)),
    st.tuples(st.just("mark"), frames, st.sampled_from("abc!é")),
    st.tuples(st.just("unmark"), st.integers(0, 10)),
    st.tuples(st.just("movemark"), st.integers(0, 10), st.integers(-5, 5)),
    st.tuples(st.just("shift"), st.integers(-5, 5), frames),
    st.tuples(
        st.just("fps"), st.sampled_from([24, 25, 30, 12]), st.sampled_from(["frames", "time"])
    ),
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


def test_the_clean_base_takes_the_bulk_path():
    assert parse_track(CLEAN).keytrack("head")._columns is not None
    assert parse_track(BASE).keytrack("head")._columns is None


def _state(tf):
    return (
        dump(tf.doc),
        tf.fps,
        [(m.frame, m.char) for m in tf.marks],
        [(kt.name, [e.as_tuple() for e in kt.events], list(kt.frames)) for kt in tf.keytracks],
    )


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.sampled_from([BASE, CLEAN]), st.lists(action, max_size=12))
def test_edits_then_undos_restore_the_bytes_and_redos_replay_them(base, actions):
    tf = parse_track(base)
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
        assert [(k.name, [e.as_tuple() for e in k.events]) for k in reread.keytracks] == [
            (k.name, [e.as_tuple() for e in k.events]) for k in tf.keytracks
        ]
        assert [(m.frame, m.char) for m in reread.marks] == [(m.frame, m.char) for m in tf.marks]
    for expected in reversed(states[:-1]):
        history.undo()
        assert _state(tf) == expected
    assert dump(tf.doc) == base
    for expected in states[1:]:
        history.redo()
        assert _state(tf) == expected


# -- the two parse paths agree ---------------------------------------------------
def _shape(children, out=None, depth=0):
    """Every node as (depth, kind, raw, eol, tokens, lineno), materializing blocks."""
    out = [] if out is None else out
    for node in children:
        if node.__class__.__name__ == "Block":
            b = node.begin
            out.append((depth, "begin", b.raw, b.eol, b.tokens, b.kind, b.lineno))
            _shape(node.children, out, depth + 1)
            if node.end is not None:
                e = node.end
                out.append((depth, "end", e.raw, e.eol, e.tokens, e.kind, e.lineno))
        else:
            out.append((depth, "line", node.raw, node.eol, node.tokens, node.kind, node.lineno))
    return out


plain_word = st.sampled_from(
    [
        "event",
        "mark",
        "key",
        "fps",
        "head",
        "open",
        "flat",
        "linear",
        "12",
        "0.5",
        "1.0",
        "x",
        "#c",
        "end",
        "begin",
        "bend",
        "endx",
    ]
)


@st.composite
def plain_document(draw):
    rows = []
    for _ in range(draw(st.integers(0, 25))):
        kind = draw(st.sampled_from(["stmt", "begin", "end", "blank", "event"]))
        ind = draw(st.sampled_from(["", "\t", "  "]))
        if kind == "blank":
            rows.append(draw(st.sampled_from(["", " ", "\t"])))
        elif kind == "begin":
            rows.append(ind + "begin " + draw(st.sampled_from(["keytrack a", "marktrack", "x y"])))
        elif kind == "end":
            rows.append(ind + draw(st.sampled_from(["end", "end keytrack a", "end x y", "end q"])))
        elif kind == "event":
            rows.append(
                ind + "event " + " ".join(draw(st.lists(plain_word, min_size=0, max_size=5)))
            )
        else:
            rows.append(ind + " ".join(draw(st.lists(plain_word, min_size=1, max_size=4))))
    end = draw(eol)
    return end.join(rows) + draw(st.sampled_from(["", end]))


@FAST
@given(plain_document())
def test_plain_and_line_by_line_parses_give_the_same_tree(text):
    from soundsync_tui.model.blockparse import _parse_lines, _parse_plain, is_plain
    from soundsync_tui.model.diagnostics import Reporter

    assert is_plain(text)
    r1, r2 = Reporter("x"), Reporter("x")
    lazy, eager = _parse_plain(text, r1), _parse_lines(text, r2, False)
    assert dump(parse(text)) == text
    assert _shape(lazy) == _shape(eager)
    assert r1.finish() == r2.finish()


@st.composite
def keytrack_text(draw):
    rows = []
    frame = draw(st.integers(0, 3))
    for _ in range(draw(st.integers(0, 12))):
        frame += draw(st.sampled_from([0, 1, 1, 2, 5, -1]))
        ftext = draw(st.sampled_from([str(frame), f"{frame}.5", f"0{frame}", "x", "1e400", "-1"]))
        key = draw(st.sampled_from(["open", "closed", "event", "wide"]))
        smooth = draw(st.sampled_from(["flat", "linear", "smooth", "bouncy"]))
        value = draw(st.sampled_from(["1.0", "0.5", "1", "nan", "-0.25"]))
        parts = ["event", ftext, key, smooth, value, "extra"]
        parts = parts[: draw(st.sampled_from([5, 5, 5, 5, 3, 4, 6]))]
        sep = draw(st.sampled_from([" ", "\t", "  "]))
        rows.append(draw(st.sampled_from(["\t", "\t", "  "])) + sep.join(parts))
        if draw(st.integers(0, 20)) == 0:
            rows.append(draw(st.sampled_from(["", "\t# note", "\tmark 1 a"])))
    return "fps 24\nbegin keytrack head\n" + "".join(r + "\n" for r in rows) + "end\n"


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(keytrack_text())
def test_bulk_keytrack_reading_agrees_with_line_by_line(text):
    fast = parse_track(text)
    doc = parse(text)
    for node in doc.children:
        if node.__class__.__name__ == "Block":
            assert node.children is not None  # made now: read_track goes line by line
    slow = read_track(doc)
    assert [str(d) for d in fast.diagnostics] == [str(d) for d in slow.diagnostics]
    kf, ks = fast.keytrack("head"), slow.keytrack("head")
    assert kf.frames == ks.frames
    assert kf.key_set() == ks.key_set()
    assert [e.as_tuple() for e in kf.events] == [e.as_tuple() for e in ks.events]
    assert [e.line.lineno for e in kf.events] == [e.line.lineno for e in ks.events]
    assert all(e.line.tokens[0] == "event" for e in kf.events)
