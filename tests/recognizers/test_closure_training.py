"""The lips-closed classifier's training data (issue #14, closures): the espeak
family's training corpus is kept apart from the benchmark and the tuning set, and
the frames are weighted so no family, voice or bilabial-rich sentence outweighs."""

from __future__ import annotations

import re

import numpy as np
import pytest

from soundsync_dev.evaluation.corpus import FAMILIES, HARVARD, HARVARD_TUNING, family_of, voice_of
from soundsync_dev.evaluation.train_closures import COPY_WEIGHT, combine, fit, frame_weights


def _words(sentence: str) -> str:
    return re.sub(r"[^a-z ]", "", sentence.lower())


def test_the_training_corpus_shares_no_sentence_or_voice_with_the_scored_sets():
    texts, voices = FAMILIES["espeak"]["training"]
    scored = {_words(t) for t in HARVARD + HARVARD_TUNING}
    assert not {_words(t) for t in texts} & scored
    used = {
        v for f in FAMILIES for c, (_, vs) in FAMILIES[f].items() if c != "training" for v in vs
    }
    assert not set(voices) & used
    assert set(FAMILIES["espeak"]) == {"benchmark", "tuning", "training"}
    assert {family_of(v) for v in voices} == {"espeak"} and family_of("awb") == "flite"
    with pytest.raises(ValueError, match="no corpus"):
        family_of("en-us+nosuchvoice")
    # every sentence is spoken by every voice
    assert len(texts) == 60 * len(voices) and len(set(texts)) == 60
    said = {(texts[i], voice_of("espeak", "training", i)) for i in range(len(texts))}
    assert len(said) == len(texts)


def test_families_voices_and_the_closed_share_are_weighted_even():
    voices = ["en-us+m1", "en-us+f1", "en-us+f4", "kal_diphone", "ked_diphone"]
    rng = np.random.default_rng(1)
    voice = np.repeat([0, 1, 2, 3, 4], [100, 300, 500, 200, 50])
    closed = np.concatenate(
        [rng.random(100) < 0.05, rng.random(300) < 0.2, rng.random(500) < 0.3]
        + [rng.random(200) < 0.04, rng.random(50) < 0.1]
    ).astype(float)
    tuning = np.isin(voice, [0, 3, 4])  # the espeak f voices are training frames
    w = frame_weights(voice, closed, tuning, voices)
    espeak, festival = voice <= 2, voice >= 3
    assert np.isclose(w[espeak].sum(), w[festival].sum())
    assert np.isclose(w.sum(), len(w))
    for v, family in ((0, espeak), (1, espeak), (2, espeak), (3, festival), (4, festival)):
        m = voice == v
        assert np.isclose(w[m].sum(), w[family].sum() / (3 if v <= 2 else 2))
        share = closed[family & tuning].mean()  # the family's tuning frames' share
        assert np.isclose((w[m] * closed[m]).sum() / w[m].sum(), share)


def test_an_espeak_corpus_does_not_depend_on_what_the_process_spoke_before():
    from soundsync_dev.evaluation.corpus import speak
    from soundsync_dev.evaluation.espeak import synthesize

    first = speak("espeak", "benchmark", sentences=3)
    # libespeak-ng's output in this process drifts with what it has spoken, but a
    # corpus is spoken apart, so it is the same whatever came first
    synthesize(first[2].text, voice="en-us+f4")
    second = speak("espeak", "benchmark", sentences=3)
    for a, b in zip(first, second, strict=True):
        assert a.samples.tobytes() == b.samples.tobytes() and a.phonemes == b.phonemes


def test_a_reverberant_copys_frames_weigh_half_its_dry_frames():
    voices = ["en-us+m1", "en-us+f1", "kal_diphone"]
    rng = np.random.default_rng(2)
    dry_voice = np.repeat([0, 1, 2], [120, 300, 80])
    dry_closed = (rng.random(len(dry_voice)) < 0.2).astype(float)
    # each utterance once more, heard in a room: the same voices and labels
    voice = np.concatenate([dry_voice, dry_voice])
    closed = np.concatenate([dry_closed, dry_closed])
    copy = np.arange(len(voice)) >= len(dry_voice)
    tuning = np.isin(voice, [0, 2]) & ~copy
    w = frame_weights(voice, closed, tuning, voices, copy)
    plain = frame_weights(voice, closed, tuning, voices)
    assert np.isclose(w.sum(), len(w)) and np.isclose(plain.sum(), len(w))
    for v in range(3):
        m = voice == v
        assert np.isclose(w[m & copy].sum(), COPY_WEIGHT * w[m & ~copy].sum())
        # within each voice, the dry frames keep their proportions and closed share
        assert np.allclose(
            w[m & ~copy] / w[m & ~copy].sum(), plain[m & ~copy] / plain[m & ~copy].sum()
        )
    espeak, festival = voice <= 1, voice == 2
    assert np.isclose(w[espeak].sum(), w[festival].sum())
    assert np.array_equal(frame_weights(voice, closed, tuning, voices, np.zeros_like(copy)), plain)


def test_the_classifier_is_an_ensemble_whose_logit_is_its_networks_mean():
    rng = np.random.default_rng(5)
    x = rng.normal(size=(300, 4))
    y = (x[:, 0] + 0.5 * x[:, 1] + rng.normal(scale=0.5, size=300) > 0).astype(float)
    weight = np.ones(300)
    model = fit(x, y, weight, l2=1.0, units=3, seeds=(0, 1, 2))
    assert model.hidden.shape == (4, 9) and model.out.shape == (9,)
    members = [fit(x, y, weight, l2=1.0, units=3, seeds=(s,)) for s in (0, 1, 2)]
    assert not np.allclose(members[0].hidden, members[1].hidden)  # different starts

    def logit(m):
        p = np.clip(m.probability(x), 1e-12, 1 - 1e-12)
        return np.log(p / (1 - p))

    assert np.allclose(logit(model), np.mean([logit(m) for m in members], axis=0), atol=1e-6)
    again = fit(x, y, weight, l2=1.0, units=3, seeds=(0, 1, 2))
    assert np.array_equal(again.hidden, model.hidden)  # the same data, the same model
    assert ((model.probability(x) > 0.5) == (y == 1)).mean() > 0.85  # it learnt the rule
    # combine by hand: hidden units side by side, output weights divided by their number
    nets = [(m.hidden, m.hidden_bias, m.out, m.out_bias) for m in members]
    by_hand = combine(nets, members[0].mean, members[0].scale)
    assert np.allclose(by_hand.probability(x), model.probability(x))
