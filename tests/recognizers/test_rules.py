import pytest

from soundsync_dev.evaluation.espeak import espeak_to_arpabet
from soundsync_tui.recognizers.rules import Rules, apply_rules, frame_shapes, frames_to_matches
from soundsync_tui.recognizers.shapes import RHUBARB, normalise_phone, phone_shapes


def test_phones_map_to_rhubarb_shapes():
    phones = ["SIL", "HH", "AH", "L", "OW", "M", "F", "AA1", "+NSN+"]
    assert phone_shapes(phones, RHUBARB, "X") == ["X", "C", "C", "H", "F", "A", "G", "D", "X"]
    assert normalise_phone("ae2") == "AE"


def test_espeak_phonemes_have_arpabet_equivalents():
    assert [espeak_to_arpabet(p) for p in ["h", "@", "l", "oU", "_:", "3:", "aI@", "oU;"]] == [
        "HH", "AH", "L", "OW", "SIL", "ER", "AY", "OW",
    ]  # fmt: skip


def test_frame_shapes_take_the_phone_covering_most_of_each_frame():
    # at 10 fps: M 0.00-0.16 (most of frame 1), AA 0.16-0.40, SIL after
    segs = [("M", 0.0, 0.16), ("AA", 0.16, 0.40), ("SIL", 0.40, 0.6)]
    assert frame_shapes(segs, 10, 6, "rhubarb") == ["A", "A", "D", "D", "X", "X"]
    assert frame_shapes(segs, 10, 6, "preston") == ["MBP", "MBP", "AI", "AI", "rest", "rest"]


def rules(**kw):
    return Rules(**kw)


def test_pauses_hold_relax_or_close_by_length():
    short = list("DDXXDD")
    assert apply_rules(short, rules(short_pause=2, long_pause=5)) == list("DDDDDD")
    medium = list("DDXXXXDD")
    assert apply_rules(medium, rules(short_pause=2, long_pause=5)) == list("DDBBBBDD")
    long = list("DDXXXXXXDD")
    assert apply_rules(long, rules(short_pause=2, long_pause=5)) == list("DDXXXXXXDD")
    # a pause at either end is the rest it is
    assert apply_rules(list("XDDX"), rules(short_pause=2)) == list("XDDX")


def test_minimum_hold_absorbs_short_shapes():
    frames = list("AAAFDDDD")
    assert apply_rules(frames, rules(min_hold=2, short_pause=0)) == list("AAAADDDD")
    assert apply_rules(frames, rules(min_hold=1, short_pause=0)) == frames


def test_anticipation_starts_shapes_early():
    frames = list("AAAADDDD")
    assert apply_rules(frames, rules(anticipation=2, short_pause=0)) == list("AADDDDDD")
    # never removes the previous shape entirely
    assert apply_rules(list("ADDD"), rules(anticipation=3, short_pause=0)) == list("ADDD")


def test_tweens_insert_an_in_between_shape():
    frames = list("AAADDDD")
    assert apply_rules(frames, rules(tweens=True, short_pause=0)) == list("AAACDDD")
    assert apply_rules(list("AAADD"), rules(tweens=True, short_pause=0)) == list("AAADD")


def test_matches_are_placed_where_shapes_change():
    ms = frames_to_matches(list("XXAAD"))
    assert [(m.frame, m.target) for m in ms] == [(0, "X"), (2, "A"), (4, "D")]


def test_rules_read_from_settings():
    r = Rules.from_settings({"shapes": "preston", "min_hold": 3, "tweens": "on"})
    assert (r.shape_set, r.min_hold, r.tweens, r.relax_shape) == ("preston", 3, True, "etc")


from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

SHAPES = st.lists(st.sampled_from(list("ABCDX")), min_size=1, max_size=60)


@settings(max_examples=200, deadline=None)
@given(SHAPES, st.integers(1, 6))
def test_minimum_hold_holds_every_shape_but_the_first(frames, hold):
    out = apply_rules(frames, rules(min_hold=hold, short_pause=0, long_pause=0))
    assert len(out) == len(frames)
    runs = [(s, len(list(g))) for s, g in __import__("itertools").groupby(out)]
    # a closure ending a sound too short to hold it after the first shape is kept short
    last_closure = runs[-1][0] == "A" and len(frames) <= hold and len(runs) > 1
    assert all(r >= hold for _, r in runs[1 : len(runs) - last_closure])
    # and a bilabial closure is never dropped
    assert ("A" in out) == ("A" in frames)


@settings(max_examples=200, deadline=None)
@given(SHAPES, st.integers(0, 4), st.integers(0, 4), st.integers(0, 12), st.booleans())
def test_rules_keep_length_and_shape_set(frames, hold, ahead, pause, tweens):
    r = rules(
        min_hold=max(1, hold),
        anticipation=ahead,
        short_pause=pause // 3,
        long_pause=pause,
        tweens=tweens,
    )
    out = apply_rules(frames, r)
    assert len(out) == len(frames)
    assert set(out) <= set("ABCDEFGHX")
    if not frames.count("X"):
        assert out[0] == frames[0]


@pytest.mark.parametrize("name", ["volume", "phoneme", "dialog", "onset"])
def test_empty_odd_and_bad_input(name):
    import numpy as np

    from soundsync_tui.recognizers.base import RecognizerError
    from soundsync_tui.recognizers.registry import Registry

    rec = Registry().load(name)
    assert rec.recognize(np.zeros(0, np.float32), 16000, 24, text="hi") == []
    noise = np.random.default_rng(0).normal(0, 0.3, (16000, 8)).astype(np.float32)
    for m in rec.recognize(noise, 16000, 24, text="hello there"):
        assert 0 <= m.frame <= 24 and m.target in {t.name for t in rec.targets()}
    for rate, fps in [(0, 24), (16000.5, 24), (16000, 0), (16000, float("nan"))]:
        with pytest.raises(RecognizerError):
            rec.recognize(np.zeros(100), rate, fps, text="hi")
