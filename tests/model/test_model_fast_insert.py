"""Inserting a few events is done by bisection (no pass over the whole lane);
the lines it writes are those the general path writes."""

from hypothesis import given, settings
from hypothesis import strategies as st

from soundsync_tui.model import History, InsertEvent, ReplaceRange, dump, parse_track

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


@settings(max_examples=60, deadline=None)
@given(st.lists(st.integers(0, 40), min_size=1, max_size=5, unique=True))
def test_same_bytes_as_the_general_path(frames):
    fast = parse_track(TEXT)
    general = parse_track(TEXT)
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
    assert fast.keytrack("head").frames == general.keytrack("head").frames
    got = [ln.strip() for ln in dump(fast.doc).splitlines() if ln.strip().startswith("event")]
    want = [ln.strip() for ln in dump(general.doc).splitlines() if ln.strip().startswith("event")]
    assert got == want  # the same events in the same line order
    while h.undo():
        pass
    assert dump(fast.doc) == TEXT
    while h.redo():
        pass
    assert [e.frame for e in fast.keytrack("head").events] == fast.keytrack("head").frames
