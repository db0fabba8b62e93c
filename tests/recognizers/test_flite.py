"""CMU Flite speech with known phone timings: the third, held-out voice family."""

from __future__ import annotations

import os

import numpy as np
import pytest

from soundsync_dev.evaluation import flite
from soundsync_dev.evaluation.corpus import FAMILIES, HARVARD, HELD_OUT, corpus_of, speak, voice_of
from soundsync_dev.evaluation.scoring import Score, bilabial_closures, score_matches
from soundsync_tui.recognizers.base import Match
from soundsync_tui.recognizers.registry import Registry
from soundsync_tui.recognizers.shapes import RHUBARB

TEXT = "Bob sat by the map; a big cup of tea."
MISSING = "flite is required (apt-get install flite libflite1)"
VOWELS = {"AA", "AE", "AH", "AO", "AW", "AY", "EH", "ER", "EY", "IH", "IY", "OW", "OY", "UH", "UW"}
FPS = 24


def require_flite():
    missing = [v for v in flite.VOICES if not flite.available(v)]
    if missing:
        if os.environ.get("CI"):
            pytest.fail(f"{MISSING}; missing: {missing}", pytrace=False)
        pytest.skip(MISSING)


@pytest.fixture(scope="module")
def spoken():
    """voice -> (the raw report, the Utterance) of TEXT."""
    require_flite()
    out = {}
    for voice in flite.VOICES:
        raw = flite.synthesize_raw([TEXT], voice)[0]
        out[voice] = (raw, flite.to_utterance(raw))
    return out


def rms(x) -> float:
    return float(np.sqrt(np.mean(np.asarray(x, np.float64) ** 2)))


def median_f0(utt) -> float:
    """The median pitch at the middle of the vowels (autocorrelation, 60-400 Hz)."""
    r, out = utt.rate, []
    for p in utt.phonemes:
        if p.arpabet in VOWELS and p.end - p.start >= 0.06:
            mid = (p.start + p.end) / 2
            x = utt.samples[int((mid - 0.02) * r) : int((mid + 0.02) * r)].astype(np.float64)
            x -= x.mean()
            ac = np.correlate(x, x, "full")[len(x) - 1 :]
            lo, hi = r // 400, r // 60
            k = lo + int(np.argmax(ac[lo:hi]))
            if ac[k] > 0.4 * ac[0]:
                out.append(r / k)
    assert len(out) >= 4
    return float(np.median(out))


@pytest.mark.parametrize("voice", flite.VOICES)
def test_each_voice_speaks_with_increasing_segments_inside_the_sound(spoken, voice):
    raw, utt = spoken[voice]
    assert utt.rate == 16000
    assert 1.5 < utt.duration < 5.0
    ends = [end for _, end in raw.segments]
    assert ends == sorted(ends) and len(set(ends)) == len(ends)  # strictly increasing
    assert raw.segments[0][0] == raw.segments[-1][0] == "pau"
    # every phone ends inside the wave; only the closing pause may run past its end
    # (the diphone voice's wave stops inside it)
    assert 0 < ends[0] and ends[-2] < utt.duration
    assert utt.duration - 0.02 < ends[-1] < utt.duration + 0.2
    segs = utt.phonemes
    assert segs[0].start == 0.0 and segs[-1].end <= utt.duration
    assert all(a.end == b.start for a, b in zip(segs, segs[1:], strict=False))  # no gaps
    arpabet = [p.arpabet for p in segs]
    assert arpabet.count("B") >= 3 and "M" in arpabet and "P" in arpabet
    assert arpabet.count("SIL") == 3  # before, at the semicolon, after
    # plausible durations: no phone under 10 ms or over 400 ms, typical ones 40-150 ms
    phones = [p.end - p.start for p in segs if p.arpabet != "SIL"]
    assert 0.01 < min(phones) and max(phones) < 0.4
    assert 0.04 < float(np.median(phones)) < 0.15
    # each word starts where a segment ends (the end of the segment before its first phone)
    assert [w for w, _ in utt.words][:3] == ["Bob", "sat", "by"]
    assert all(min(abs(start - e) for e in [0.0, *ends]) < 1e-6 for _, start in utt.words)
    # speech: loud under the vowels, near silent in the pauses (all three, and their insides)
    x, r = utt.samples, utt.rate
    loud = rms(
        np.concatenate([x[int(p.start * r) : int(p.end * r)] for p in segs if p.arpabet in VOWELS])
    )
    assert loud > 0.02
    for p in segs:
        if p.arpabet == "SIL":
            inside = x[int((p.start + 0.02) * r) : int((p.end - 0.02) * r)]
            assert len(inside) > 0.03 * r
            assert loud > 10 * rms(inside), (voice, p)


def test_the_voices_are_different_speakers(spoken):
    pitch = {v: median_f0(spoken[v][1]) for v in flite.VOICES}
    # slt is a woman's voice, the others men's
    assert all(pitch["slt"] > 1.3 * pitch[v] for v in ("kal16", "awb", "rms"))
    assert all(70 < pitch[v] < 160 for v in ("kal16", "awb", "rms")) and 150 < pitch["slt"] < 260
    # each voice times the same phones its own way
    names = [[n for n, _ in spoken[v][0].segments] for v in flite.VOICES]
    assert all(n == names[0] for n in names)
    timing = {v: np.array([e for _, e in spoken[v][0].segments]) for v in flite.VOICES}
    for a in flite.VOICES:
        for b in flite.VOICES:
            if a < b:
                assert np.abs(timing[a] - timing[b]).max() > 0.05, (a, b)


def test_the_arpabet_mapping_covers_flites_phoneset_and_every_phone_it_emitted(spoken):
    name, phones, silence = flite.phoneset()
    assert name == "us" and silence == "pau" and len(phones) == 50
    assert set(phones) == set(flite.FLITE_TO_ARPABET)
    emitted = {n for raw, _ in spoken.values() for n, _ in raw.segments}
    assert emitted <= set(phones)
    assert set(flite.FLITE_TO_ARPABET.values()) <= set(RHUBARB)
    assert flite.flite_to_arpabet("pau") == "SIL" and flite.flite_to_arpabet("axr") == "ER"


def test_an_unmapped_phone_is_refused_by_name():
    raw = flite.RawUtterance(
        "x", np.zeros(1600, np.float32), 16000, [("pau", 0.05), ("qq", 0.1)], []
    )
    with pytest.raises(ValueError, match="Flite phones .*qq"):
        flite.to_utterance(raw)


def test_a_voice_that_is_not_installed_is_reported():
    require_flite()
    assert not flite.available("nosuchvoice")
    with pytest.raises(flite.FliteUnavailable, match="apt-get install flite"):
        flite.synthesize("Hello.", voice="nosuchvoice")


def test_the_flite_family_is_held_out_of_tuning():
    assert HELD_OUT == ("flite",)
    assert set(FAMILIES["flite"]) == {"benchmark"}
    assert all("tuning" in FAMILIES[f] for f in FAMILIES if f not in HELD_OUT)
    with pytest.raises(ValueError, match="held out"):
        corpus_of("flite", "tuning")
    with pytest.raises(ValueError, match="held out"):
        speak("flite", "tuning", sentences=1)
    # no flite voice speaks in another family's corpus
    others = {v for f in FAMILIES if f != "flite" for _, vs in FAMILIES[f].values() for v in vs}
    assert not others & set(flite.VOICES)


def test_the_flite_family_speaks_the_benchmark_sentences():
    require_flite()
    texts, voices = FAMILIES["flite"]["benchmark"]
    assert texts == HARVARD and voices == flite.VOICES
    utts = speak("flite", "benchmark", sentences=5)
    assert [u.text for u in utts] == list(texts[:5])
    assert [voice_of("flite", "benchmark", i) for i in range(5)] == [*flite.VOICES, "kal16"]
    # sentence i in voice i mod 4, spoken the same way alone as within the corpus
    for i in (1, 4):
        again = flite.synthesize(texts[i], voice=voice_of("flite", "benchmark", i))
        assert np.array_equal(utts[i].samples, again.samples)
        assert utts[i].phonemes == again.phonemes


@pytest.mark.parametrize("voice", flite.VOICES)
def test_a_sentence_sounds_the_same_whatever_was_spoken_before(spoken, voice):
    """The clustergen voices draw noise from rand(); each synthesis seeds it."""
    raw, _ = spoken[voice]
    flite.synthesize_raw(["Something else first.", "And more."], voice)
    again = flite.synthesize_raw([TEXT], voice)[0]
    assert np.array_equal(raw.samples, again.samples)
    assert raw.segments == again.segments and raw.words == again.words


@pytest.fixture(scope="module")
def corpus():
    """The first four benchmark sentences, one in each Flite voice."""
    require_flite()
    return speak("flite", "benchmark", sentences=4)


def run(name, utts):
    rec, total, closed = Registry().load(name), Score(), [0, 0]
    for u in utts:
        matches = rec.recognize(u.samples, u.rate, FPS, text=u.text)
        total.add(score_matches(u, matches, FPS))
        shown, count = bilabial_closures(u, matches, FPS)
        closed = [closed[0] + shown, closed[1] + count]
    return total, closed


# Regression floors on held-out Flite speech, a few points below what the code
# reaches (bench/RESULTS.md, "Third voice family": on these four sentences phoneme
# 88.2% (exact 78.1%), dialog 99.2% (87.3%), the plain allphone pass 79.7%).


def test_phoneme_accuracy_floor_on_flite_speech(corpus):
    # session 5, with the lips-closed classifier: 85.2% (exact 76.0%), 5 of 6 bilabials;
    # session 6 (spread, neighbours): 87.3% (exact 73.4%), 4 of 6
    s, (shown, total) = run("phoneme", corpus)
    assert s.accuracy >= 0.86
    assert s.exact_accuracy >= 0.73
    assert total == 6 and shown >= 4
    # the floor is not reached by a mouth that only rests
    rest = Score()
    for u in corpus:
        rest.add(score_matches(u, [Match(0, "X")], FPS))
    assert rest.accuracy < 0.5


def test_dialog_accuracy_floor_on_flite_speech(corpus):
    s, (shown, total) = run("dialog", corpus)
    assert s.accuracy >= 0.93
    assert s.exact_accuracy >= 0.80
    assert total >= 5 and shown >= total - 1  # the lips close for (nearly) every P, B, M
