"""Festival speech with known phone timings: the second voice family of the evaluation."""

from __future__ import annotations

import os

import numpy as np
import pytest

from soundsync_dev.evaluation import festival
from soundsync_dev.evaluation.corpus import FAMILIES, speak
from soundsync_dev.evaluation.scoring import bilabial_closures, false_closures, reference_frames
from soundsync_tui.recognizers.base import Match
from soundsync_tui.recognizers.shapes import RHUBARB

TEXT = "Bob sat by the map; a big cup of tea."
MISSING = (
    "festival is required "
    "(apt-get install festival festvox-kallpc16k festvox-kdlpc16k festvox-us-slt-hts)"
)


@pytest.fixture(scope="module")
def spoken():
    """voice -> (the raw report, the Utterance) of TEXT."""
    missing = [v for v in festival.VOICES if not festival.available(v)]
    if missing:
        if os.environ.get("CI"):
            pytest.fail(f"{MISSING}; missing: {missing}", pytrace=False)
        pytest.skip(MISSING)
    out = {}
    for voice in festival.VOICES:
        raw = festival.synthesize_raw([TEXT], voice)[0]
        out[voice] = (raw, festival.to_utterance(raw))
    return out


@pytest.mark.parametrize("voice", festival.VOICES)
def test_each_voice_speaks_with_increasing_segments_that_cover_the_sound(spoken, voice):
    raw, utt = spoken[voice]
    assert utt.rate >= 16000
    assert 1.0 < utt.duration < 6.0
    ends = [end for _, end in raw.segments]
    assert ends == sorted(ends) and len(set(ends)) == len(ends)  # strictly increasing
    assert 0 < ends[0] and ends[-1] <= utt.duration + 1e-6
    assert ends[-1] > utt.duration - 0.05  # the last segment reaches the end of the sound
    segs = utt.phonemes
    assert segs[0].start == 0.0
    assert all(a.end == b.start for a, b in zip(segs, segs[1:], strict=False))  # no gaps
    assert [p.name for p in segs][0] == "pau" and segs[-1].arpabet == "SIL"
    # the bilabials of the text are there, as ARPAbet
    arpabet = [p.arpabet for p in segs]
    assert arpabet.count("B") >= 3 and "M" in arpabet and "P" in arpabet
    assert [w for w, _ in utt.words][:3] == ["Bob", "sat", "by"]
    # speech: loud under the vowels, near silent in the leading pause
    x, r = utt.samples, utt.rate
    vowels = [p for p in segs if p.arpabet in ("AA", "AE", "IH", "IY", "AH", "AY")]
    loud = np.sqrt(
        np.mean(np.concatenate([x[int(p.start * r) : int(p.end * r)] for p in vowels]) ** 2)
    )
    quiet = np.sqrt(np.mean(x[: int(segs[0].end * r) - 400] ** 2))
    assert loud > 0.02
    assert loud > 10 * quiet


def test_the_arpabet_mapping_covers_every_phone_festival_emitted(spoken):
    emitted = {name for raw, _ in spoken.values() for name, _ in raw.segments}
    unmapped = sorted(emitted - set(festival.FESTIVAL_TO_ARPABET))
    assert unmapped == []
    # and the whole radio phoneset maps to phones the shape table knows
    assert set(festival.FESTIVAL_TO_ARPABET.values()) <= set(RHUBARB)


def test_an_unmapped_phone_is_refused_by_name():
    raw = festival.RawUtterance(
        "x", np.zeros(1600, np.float32), 16000, [("pau", 0.05), ("qq", 0.1)], []
    )
    with pytest.raises(ValueError, match="qq"):
        festival.to_utterance(raw)


def test_festival_speech_scores_like_espeak_speech(spoken):
    _, utt = spoken["kal_diphone"]
    truth = reference_frames(utt, 24)
    assert truth[0] == "X" and "A" in truth  # rest in the pause, closed for the B of Bob
    # the truth itself shows every closure; a mouth that never closes shows none
    perfect = [Match(f, s) for f, s in enumerate(truth)]
    shown, total = bilabial_closures(utt, perfect, 24)
    assert total >= 5 and shown == total
    assert bilabial_closures(utt, [Match(0, "C")], 24) == (0, total)
    # the truth's closed runs all show a bilabial; one closed frame far from any is false
    false, runs = false_closures(utt, perfect, 24)
    assert false == 0 and runs >= 1
    rest = [f for f, s in enumerate(truth) if s != "A"]
    lone = next(f for f in rest if all(truth[k] != "A" for k in range(max(0, f - 2), f + 3)))
    extra = [Match(f, "A" if f == lone else s) for f, s in enumerate(truth)]
    assert false_closures(utt, extra, 24) == (1, runs + 1)
    assert bilabial_closures(utt, extra, 24) == (total, total)


def test_the_festival_family_speaks_the_benchmark_sentences(spoken):
    texts, voices = FAMILIES["festival"]["benchmark"]
    assert texts == FAMILIES["espeak"]["benchmark"][0]
    utts = speak("festival", "benchmark", sentences=3)
    assert [u.text for u in utts] == list(texts[:3])
    # sentence i in voice i mod 3: the HTS voice runs at its own rate
    assert utts[0].rate == utts[1].rate == 16000 != utts[2].rate


def test_phoneme_closes_the_lips_on_most_festival_bilabials(spoken):
    """Regression floor (bench/RESULTS.md has the figures on the corpora): of the 21
    P, B and M of TEXT in the three voices, phoneme shows 17 (as many with its
    lips-closed classifier off, 14 with its closure detection off, ``closure_rise``
    above 1; on the corpora the classifier shows more: bench/RESULTS.md)."""
    from soundsync_tui.recognizers.registry import Registry

    rec = Registry().load("phoneme")
    shown = off = total = 0
    for _raw, utt in spoken.values():
        matches = rec.recognize(utt.samples, utt.rate, 24)
        n, total_here = bilabial_closures(utt, matches, 24)
        shown, total = shown + n, total + total_here
        plain = rec.recognize(utt.samples, utt.rate, 24, {"closure_rise": 1.01})
        off += bilabial_closures(utt, plain, 24)[0]
    assert total == 21
    assert shown >= 16
    assert shown > off
