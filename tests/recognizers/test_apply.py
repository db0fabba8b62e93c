import pytest

from soundsync_tui.model import History, Link, dump, parse_track
from soundsync_tui.recognizers.apply import options_from, plan_events, result_edit
from soundsync_tui.recognizers.base import MarkMatch, Match, RecognizerError, Result

LINKS = [
    Link("closed", "head", "closed"),
    Link("half", "head", "open"),
    Link("extreme", "head", "wide"),
    Link("stomp", "foot", "stomp"),
]

TRACK = """fps 24

begin keytrack head
    event 0 closed flat 1.0
    event 10 wide flat 1.0
    event 20 open flat 1.0
    event 40 closed flat 1.0
end
"""


def apply_result(track, result, links, start, end, history=None, **options):
    """Build :func:`result_edit` and apply it (through ``history`` when given)."""
    edit = result_edit(track, result, links, start, end, **options)
    if history is not None:
        history.do(edit)
    else:
        edit.apply()
    return edit


def events(track, name="head"):
    return [(e.frame, e.key, e.smooth, e.value) for e in track.keytrack(name).events]


def result():
    return Result(
        [
            Match(0, "closed"),
            Match(12, "half", 0.5),
            Match(16, "extreme", 0.8),
            Match(25, "closed"),
            Match(14, "stomp", 0.9),
        ],
        [MarkMatch(12, "h")],
    )


def test_replace_is_one_undoable_edit():
    track = parse_track(TRACK)
    history = History()
    apply_result(track, result(), LINKS, 10, 30, history=history, smooth="linear", value=1.0)
    assert events(track) == [
        (0, "closed", "flat", 1.0),
        (10, "closed", "linear", 1.0),
        (12, "open", "linear", 0.5),
        (16, "wide", "linear", 0.8),
        (25, "closed", "linear", 1.0),
        (40, "closed", "flat", 1.0),
    ]
    assert events(track, "foot") == [(14, "stomp", "linear", 0.9)]
    assert [(m.frame, m.char) for m in track.marks] == [(12, "h")]
    assert len(history.done) == 1
    history.undo()
    assert dump(track.doc) == TRACK
    history.redo()
    assert events(track)[2] == (12, "open", "linear", 0.5)


def test_merge_keeps_events_between():
    track = parse_track(TRACK)
    apply_result(
        track,
        Result([Match(12, "half"), Match(20, "extreme")]),
        LINKS,
        10,
        30,
        mode="merge",
        smooth="smooth",
        value=0.5,
    )
    assert events(track) == [
        (0, "closed", "flat", 1.0),
        (10, "wide", "flat", 1.0),
        (12, "open", "smooth", 0.5),
        (20, "wide", "smooth", 0.5),
        (40, "closed", "flat", 1.0),
    ]


def test_offset_moves_results_and_the_held_pose_starts_the_range():
    plan = plan_events(Result([Match(0, "half"), Match(8, "closed")]), LINKS, 100, 200, offset=95)
    assert plan["head"] == [(100, "open", "linear", 1.0), (103, "closed", "linear", 1.0)]


def test_unlinked_targets_and_bad_options_are_refused():
    track = parse_track(TRACK)
    with pytest.raises(RecognizerError):
        apply_result(track, Result([Match(0, "mystery")]), LINKS, 0, 10)
    with pytest.raises(RecognizerError):
        apply_result(track, result(), LINKS, 0, 10, smooth="bumpy")
    with pytest.raises(RecognizerError):
        apply_result(track, result(), LINKS, 0, 10, mode="overwrite")
    assert dump(track.doc) == TRACK


def test_options_come_from_settings():
    assert options_from({"smooth": "flat", "value": 0.7}) == {"smooth": "flat", "value": 0.7}


def test_a_request_checks_links_runs_and_applies(tmp_path, hello, keyset_text):
    import soundfile as sf

    from soundsync_tui.model import SetRecognizerConfig, parse_keyset
    from soundsync_tui.recognizers.registry import Registry
    from soundsync_tui.recognizers.request import Request, RequestError

    keyset = parse_keyset(keyset_text, "m.keyset")
    track = parse_track(
        "fps 24\n\nbegin keytrack head\n    event 2 wide flat 1.0\n"
        "    event 60 wide flat 1.0\nend\n"
    )
    sound = tmp_path / "hello.wav"
    sf.write(sound, hello.samples, hello.rate, subtype="FLOAT")  # the very samples
    volume = Registry().load("volume")
    with pytest.raises(RequestError) as info:
        Request(volume, {}, [], sound, (10, 40), 24).plan(keyset)
    assert "closed, half, extreme" in str(info.value)
    with pytest.raises(RequestError, match="not linked: closed, half, extreme"):
        Request(volume, {}, [], sound, (10, 40), 24).run()
    SetRecognizerConfig(keyset, "volume", {"smooth": "flat", "value": "0.5"}, LINKS[:3]).apply()
    stored = keyset.recognizer("volume")
    request = Request(volume, stored.settings, stored.links, sound, (10, 40), 24)
    plan = request.plan(keyset)
    assert (plan.start, plan.end, plan.links, plan.whole) == (10, 40, tuple(LINKS[:3]), False)
    history = History()
    result = request.run()
    history.do(request.edit(result, track, keyset))
    frames = [e.frame for e in track.keytrack("head").events]
    assert frames[0] == 2 and frames[-1] == 60 and 10 in frames
    inside = [e for e in track.keytrack("head").events if 10 <= e.frame <= 40]
    assert len(inside) >= 4
    assert {e.smooth for e in inside} == {"flat"}
    assert max(e.value for e in inside) <= 0.5
    # the sound under frames 10..40 was analysed (loudness against the whole sound's
    # loudest frame), and its matches moved to frame 10
    from soundsync_tui.model.timing import frame_to_sample
    from soundsync_tui.recognizers.apply import reference_level

    piece = hello.samples[frame_to_sample(10, 24, hello.rate) : frame_to_sample(41, 24, hello.rate)]
    ref = reference_level(hello.samples, hello.rate, 24)
    expected = [
        (10 + m.frame, m.strength * 0.5)
        for m in volume.recognize(piece, hello.rate, 24, reference=ref)
    ]
    assert [(e.frame, e.value) for e in inside] == [
        (f, pytest.approx(v, abs=1e-3)) for f, v in expected if f <= 40
    ]
    history.undo()
    assert [e.frame for e in track.keytrack("head").events] == [2, 60]
