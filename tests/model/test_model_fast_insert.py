"""Inserting a few events is done by bisection (no pass over the whole lane);
the lines it writes are those the general path writes."""

from hypothesis import given, settings
from hypothesis import strategies as st

from soundsync_tui.model import History, InsertEvent, ReplaceRange, dump, parse_track
from soundsync_tui.model.lanes import EventLane, LaneChange
from soundsync_tui.model.track import Event

TEXT = (
    "fps 24\n\nbegin keytrack head\n\tevent 0 a flat 1.0\n\t# a comment\n"
    "\tevent 10 b linear 0.5\n\n\tevent 20 c smooth 1.0\nend\n"
)


def test_after_the_previous_event_line():
    tr = parse_track(TEXT)
    InsertEvent(tr, "head", 15, "x").apply()
    lines = dump(tr.doc).splitlines()
    assert lines[lines.index("\tevent 10 b linear 0.5") + 1] == "\tevent 15 x flat 1.0"
    InsertEvent(tr, "head", 25, "y").apply()
    assert dump(tr.doc).splitlines()[-2] == "\tevent 25 y flat 1.0"
    tr = parse_track(TEXT.replace("\tevent 0 a flat 1.0\n", ""))
    InsertEvent(tr, "head", 1, "z").apply()  # a new first event: before the next one's line
    lines = dump(tr.doc).splitlines()
    assert lines[lines.index("\tevent 1 z flat 1.0") - 1] == "\t# a comment"
    assert lines[lines.index("\tevent 1 z flat 1.0") + 1] == "\tevent 10 b linear 0.5"


def _styled(indent: str, sep: str, eol: str) -> str:
    """TEXT with another indent and separator in its lane's lines, and another
    line ending."""
    return "".join(
        (indent + ln[1:].replace(" ", sep) if ln.startswith("\t") else ln) + eol
        for ln in TEXT.splitlines()
    )


def _expected(frames, indent: str, sep: str, eol: str) -> str:
    """What inserting ``frames`` (key k) into TEXT must give, written out by hand:
    each new line right after the line of the event before it, in the style of
    the lane's lines (a new first event would go before the next one's line;
    frame 0 is taken, so there is none)."""

    def new(lo, hi):
        return [f"event {f} k flat 1.0" for f in sorted(frames) if lo < f < hi]

    body = [
        "event 0 a flat 1.0",
        *new(0, 10),
        "# a comment",
        "event 10 b linear 0.5",
        *new(10, 20),
        None,  # the blank line
        "event 20 c smooth 1.0",
        *new(20, 10**9),
    ]
    lines = ["fps 24", "", "begin keytrack head"]
    lines += ["" if b is None else indent + b.replace(" ", sep) for b in body]
    return eol.join(lines + ["end"]) + eol


STYLES = st.tuples(
    st.sampled_from(["\t", "    ", "  ", "\t  "]),
    st.sampled_from([" ", "\t", "  "]),
    st.sampled_from(["\n", "\r\n"]),
)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.integers(0, 40), min_size=1, max_size=5, unique=True), STYLES)
def test_same_bytes_as_the_general_path(frames, style):
    indent, sep, eol = style
    text = _styled(indent, sep, eol)
    fast = parse_track(text)
    general = parse_track(text)
    placed = parse_track(text)
    taken = {0, 10, 20}
    frames = [f for f in frames if f not in taken]
    h = History()
    for f in frames:
        h.do(InsertEvent(fast, "head", f, "k"))
    # ReplaceRange with events to remove takes the general path
    kt = general.keytrack("head")
    keep = [(e.frame, e.key, e.smooth, e.value) for e in kt.events]
    ReplaceRange(
        general, "head", 0, 20, keep + [(f, "k", "flat", 1.0) for f in frames if f <= 20]
    ).apply()
    for f in frames:
        if f > 20:
            InsertEvent(general, "head", f, "k").apply()
    # the general path that keeps the old lines where they are: the adds with a
    # change (here one that rewrites a value as it is) are placed by _place
    lane = EventLane(placed.keytrack("head"))
    first = placed.keytrack("head").events[0]
    adds = [Event(f, "k", "flat", 1.0) for f in frames]
    change = LaneChange(placed.doc, lane, adds=adds, changes=[(first, {"value": first.value})])
    assert not change._small_insert()
    change.apply()
    assert fast.keytrack("head").frames == general.keytrack("head").frames
    got = [ln for ln in dump(fast.doc).splitlines(True) if ln.strip().startswith("event")]
    want = [ln for ln in dump(general.doc).splitlines(True) if ln.strip().startswith("event")]
    assert got == want  # the same event lines, byte for byte, in the same order
    assert dump(fast.doc) == dump(placed.doc) == _expected(frames, indent, sep, eol)
    while h.undo():
        pass
    assert dump(fast.doc) == text
    while h.redo():
        pass
    assert dump(fast.doc) == _expected(frames, indent, sep, eol)
    assert [e.frame for e in fast.keytrack("head").events] == fast.keytrack("head").frames


def test_a_lane_replaced_whole_keeps_its_style():
    """Replacing every event of a lane (as a recognizer does) writes the new
    lines in the style of the lines replaced, not the file's default."""
    text = "fps 24\n\nbegin keytrack head\n    event  0  a  flat  1.0\n    # note\nend\n"
    tr = parse_track(text)
    ReplaceRange(tr, "head", 0, 40, [(3, "b", "flat", 1.0), (7, "c", "linear", 0.5)]).apply()
    assert dump(tr.doc) == (
        "fps 24\n\nbegin keytrack head\n    # note\n"
        "    event  3  b  flat  1.0\n    event  7  c  linear  0.5\nend\n"
    )
