"""Output an animator keeps: one event per change of pose, pauses that close the
mouth, and no bilabial closure lost to the rules (issue #14, deliverable 3)."""

from __future__ import annotations

import numpy as np
import pytest

from soundsync_dev.evaluation.corpus import spoken
from soundsync_dev.evaluation.espeak import espeak_to_arpabet
from soundsync_tui.model import Link
from soundsync_tui.recognizers.apply import plan_events
from soundsync_tui.recognizers.base import Match, Result
from soundsync_tui.recognizers.registry import Registry
from soundsync_tui.recognizers.rules import Rules, apply_rules, frame_shapes
from soundsync_tui.recognizers.speech import shapes_from_frames

HEAD = [
    Link(t, "head", k) for t, k in {"A": "closed", "B": "open", "C": "open", "D": "wide"}.items()
]


# -- one event per change of key ----------------------------------------------------------
def test_consecutive_results_on_one_key_make_one_event():
    # as on the demo: B, C and H all link to head.open
    links = [*HEAD, Link("H", "head", "open")]
    matches = [Match(40, "A"), Match(49, "B"), Match(50, "C"), Match(51, "H"), Match(53, "D")]
    plan = plan_events(Result(matches), links, 0, 60)
    assert [(f, k) for f, k, _, _ in plan["head"]] == [(40, "closed"), (49, "open"), (53, "wide")]


def test_same_key_with_another_value_is_kept_and_the_held_pose_is_not_repeated():
    links = [Link("closed", "head", "closed"), Link("half", "head", "open")]
    matches = [Match(0, "half", 0.5), Match(5, "half", 0.5), Match(8, "half", 0.9)]
    plan = plan_events(Result(matches), links, 0, 20)
    assert [(f, k, v) for f, k, _, v in plan["head"]] == [(0, "open", 0.5), (8, "open", 0.9)]
    # a range starting inside a held pose writes it once at its start, not again
    plan = plan_events(Result([Match(0, "half"), Match(6, "half")]), links, 3, 20)
    assert [(f, k) for f, k, _, _ in plan["head"]] == [(3, "open")]


# -- pauses ---------------------------------------------------------------------------------
def test_a_silence_of_more_than_a_few_frames_closes_the_mouth_by_default():
    r = Rules()
    # the demo's case: 8 quiet frames between words
    assert apply_rules(list("DD" + "X" * 8 + "DD"), r) == list("DD" + "X" * 8 + "DD")
    assert apply_rules(list("DD" + "X" * 6 + "DD"), r) == list("DD" + "X" * 6 + "DD")
    # up to short_pause frames hold the last shape; a little longer relaxes
    assert apply_rules(list("DDXXXDD"), r) == list("DDDDDDD")
    assert apply_rules(list("DDXXXXDD"), r) == list("DDBBBBDD")
    assert Rules.from_settings({}) == r
    # the recognizers' declared defaults are the rules' own
    for name in ("dialog", "phoneme"):
        spec = Registry().spec(name)
        assert (spec.setting("short_pause").default, spec.setting("long_pause").default) == (
            r.short_pause,
            r.long_pause,
        )


# -- bilabial closures ------------------------------------------------------------------------
def test_a_short_bilabial_gets_the_frame_it_covers_most():
    # at 10 fps: M from 0.115 to 0.135 s covers most of no frame (frame 1 is mostly AA)
    segs = [("AA", 0.0, 0.115), ("M", 0.115, 0.135), ("AA", 0.135, 0.3)]
    assert frame_shapes(segs, 10, 3, "rhubarb") == ["D", "A", "D"]
    assert frame_shapes(segs, 10, 3, "preston") == ["AI", "MBP", "AI"]
    # a bilabial that wins a frame of its own is left as it is
    segs = [("AA", 0.0, 0.1), ("M", 0.1, 0.2), ("AA", 0.2, 0.3)]
    assert frame_shapes(segs, 10, 3, "rhubarb") == ["D", "A", "D"]


@pytest.mark.parametrize("hold", [2, 3, 4])
def test_minimum_hold_never_drops_a_closure(hold):
    out = apply_rules(list("DDDDCA" + "D" * 8), Rules(min_hold=hold))
    assert "A" in out
    runs = [(s, len(list(g))) for s, g in __import__("itertools").groupby(out)]
    assert ("A", hold) in runs  # grown to min_hold frames, taken from the shape after it
    assert out.index("A") == 5
    # at the end of a sound the closure takes frames from before it
    out = apply_rules(list("DDDDDA"), Rules(min_hold=hold))
    assert out[-hold:] == ["A"] * hold and out[0] == "D"


def test_a_quiet_closure_is_not_made_a_pause():
    # the lips shut on the P of "map, pump": the sound goes quiet under the closure
    rate, fps = 16000, 25
    per = rate // fps
    loud = np.sin(np.arange(per) * 0.3).astype(np.float32) * 0.5
    quiet = np.zeros(per, np.float32)
    mono = np.concatenate([loud] * 4 + [quiet] * 2 + [loud] * 4)
    frames = list("DDDDAADDDD")
    for settings in ({}, {"min_hold": 3}, {"short_pause": 4, "long_pause": 8}):
        matches = shapes_from_frames(frames, mono, rate, fps, settings)
        assert "A" in [m.target for m in matches], settings
    # a quiet frame of another shape is still a pause (held, at this length)
    matches = shapes_from_frames(list("DDDDCCDDDD"), mono, rate, fps, {})
    assert [m.target for m in matches] == ["D"]


def closures_missed(utt, matches, fps):
    """The espeak-ng bilabials (p, b, m) with no closed shape within one frame."""
    held = {}
    ordered = sorted(matches, key=lambda m: m.frame)
    n = int(np.ceil(utt.duration * fps))
    for i, m in enumerate(ordered):
        end = ordered[i + 1].frame if i + 1 < len(ordered) else n
        for f in range(m.frame, end):
            held[f] = m.target
    missed = []
    for p in utt.phonemes:
        if espeak_to_arpabet(p.name) in ("P", "B", "M"):
            first, last = int(np.floor(p.start * fps)) - 1, int(np.ceil(p.end * fps))
            if not any(held.get(f) == "A" for f in range(first, last + 1)):
                missed.append((p.name, round(p.start, 3)))
    return missed


@pytest.mark.parametrize("text", ["Bob, map, pump.", "Ribbit. I am the frog, and I sing."])
def test_dialog_shows_every_bilabial_of_espeak_speech(text):
    utt = spoken(text, "en", rate_wpm=150, pitch=30)
    bilabials = [p for p in utt.phonemes if espeak_to_arpabet(p.name) in ("P", "B", "M")]
    assert len(bilabials) >= 2
    fps = 24
    matches = Registry().load("dialog").recognize(utt.samples, utt.rate, fps, text=text)
    assert closures_missed(utt, matches, fps) == []


# five benchmark sentences with 14 P, B and M (voices as the benchmark corpus's)
CLOSURE_SENTENCES = (0, 5, 14, 22, 24)


def test_phoneme_closes_the_lips_on_espeak_bilabials_it_does_not_recognise():
    """Regression floor (bench/RESULTS.md has the figures on the corpora): phoneme
    shows 12 of the 14 bilabials (session 11's classifier; 9 before it, 11 in session
    5), 6 with its closure detection off (``closure_rise`` above 1: only where a P, B
    or M is the most probable shape).  The sentences are spoken apart, so the same
    samples whatever ran before."""
    from soundsync_dev.evaluation.corpus import HARVARD, VOICES, speak_apart
    from soundsync_dev.evaluation.scoring import bilabial_closures

    rec = Registry().load("phoneme")
    shown = off = total = 0
    for utt in speak_apart([HARVARD[i] for i in CLOSURE_SENTENCES], VOICES):
        got, here = bilabial_closures(utt, rec.recognize(utt.samples, utt.rate, 24), 24)
        shown, total = shown + got, total + here
        plain = rec.recognize(utt.samples, utt.rate, 24, {"closure_rise": 1.01})
        off += bilabial_closures(utt, plain, 24)[0]
    assert total == 14
    assert shown >= 10
    assert shown >= off + 3


def test_the_demo_run_whole_closes_the_mouth_in_its_silence_with_one_event_per_pose():
    from soundsync_tui.demo import make_frog
    from soundsync_tui.model import new_track
    from soundsync_tui.recognizers.request import Request

    links = [Link(t, "head", k) for t, k in make_frog.LINKS.items()]
    request = Request("dialog", {}, links, make_frog.SOUND, None, 24, make_frog.TEXT)
    track = new_track(24, sound="frog.wav")
    request.edit(request.run(), track).apply()
    events = [(int(e.frame), e.key) for e in track.keytrack("head").events]
    # frames 12-19 are digital silence between "Ribbit." and "I"
    assert (12, "closed") in events
    assert all(a[1] != b[1] for a, b in zip(events, events[1:], strict=False))


def test_change_rates_count_shape_changes_per_second_of_speech():
    from soundsync_dev.evaluation.espeak import PhonemeSegment, Utterance
    from soundsync_dev.evaluation.scoring import change_rates

    # at 10 fps: a pause, "m" (A) 0.2-0.4, "A:" (D) 0.4-0.8, a pause to 1.0
    phones = [("_", 0.0, 0.2), ("m", 0.2, 0.4), ("A:", 0.4, 0.8), ("_", 0.8, 1.0)]
    utt = Utterance(
        "ma", np.zeros(16000, np.float32), 16000, [PhonemeSegment(*p) for p in phones], []
    )
    made, truth, speech = change_rates(utt, [Match(0, "X"), Match(2, "A"), Match(4, "D")], 10)
    assert (made, truth) == (2, 3) and speech == pytest.approx(0.6)
    # repeated matches of one shape are no change
    same = [Match(0, "X"), Match(2, "A"), Match(3, "A"), Match(4, "D"), Match(6, "D")]
    assert change_rates(utt, same, 10)[0] == 2
