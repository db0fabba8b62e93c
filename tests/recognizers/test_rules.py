from soundsync_tui.recognizers.rules import Rules, apply_rules, frame_shapes, frames_to_matches
from soundsync_tui.recognizers.shapes import (
    RHUBARB,
    espeak_to_arpabet,
    normalise_phone,
    phone_shapes,
)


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
