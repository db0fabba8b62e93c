"""The pooled check of phoneme's decision (``soundsync_dev.evaluation.pooled``): its
corpora are never the benchmark's and never trained on where it says so, and every
voice is scored by a classifier trained without it."""

from __future__ import annotations

import re

import numpy as np

from soundsync_dev.evaluation import pooled
from soundsync_dev.evaluation import train_closures as tc
from soundsync_dev.evaluation.corpus import (
    FAMILIES,
    FESTIVAL_VOICES,
    HARVARD,
    HARVARD_TUNING,
    TRAINING_SENTENCES,
    voice_of,
)


def _words(sentence: str) -> str:
    return re.sub(r"[^a-z ]", "", sentence.lower())


def test_festivals_check_corpus_is_the_training_sentences_in_every_voice_and_not_trained_on():
    texts, voices = FAMILIES["festival"]["check"]
    assert voices == FESTIVAL_VOICES and len(texts) == len(TRAINING_SENTENCES) * len(voices)
    said = {(texts[i], voice_of("festival", "check", i)) for i in range(len(texts))}
    assert said == {(t, v) for t in TRAINING_SENTENCES for v in voices}
    assert not {_words(t) for t in texts} & {_words(t) for t in HARVARD + HARVARD_TUNING}
    trained = set(tc.TUNING) | set(tc.TRAINING)
    assert ("festival", "check") not in trained
    # the pooled sets: each family's tuning corpus and one more, never the benchmark
    assert {c for corpora in pooled.SETS.values() for _, c in corpora} == {
        "tuning",
        "training",
        "check",
    }
    assert all(f == family for family, corpora in pooled.SETS.items() for f, _ in corpora)


def test_every_voice_gets_a_model_trained_without_its_frames_or_copies(monkeypatch):
    class It:
        def __init__(self, voice):
            self.voice = voice

    tuning = [It("en-us+m1"), It("en-us+f3"), It("kal_diphone"), It("ked_diphone")]
    training = [It("en-us+f1"), It("en-us+f4")]
    voices = [it.voice for it in tuning + training]
    # 6 dry frames a voice, then 6 of each voice's reverberant copy
    v = np.concatenate([np.repeat(np.arange(6), 6)] * 2)
    x = np.arange(72.0)[:, None]
    y = (np.arange(72) % 3 == 0).astype(float)
    copy = np.arange(72) >= 36
    copied = []

    def copies(items):
        copied.append([it.voice for it in items])
        return [It(it.voice) for it in items]

    def data(items, extra, made):
        assert items is tuning and extra is training
        assert [it.voice for it in made] == voices
        return x, y, v, (v < 4) & ~copy, copy, voices

    given = {}

    def fit(xs, ys, weight, l2, units):
        given[len(given)] = {voices[int(i)] for i in v[np.isin(x[:, 0], xs[:, 0])]}
        assert len(weight) == len(xs) and np.isfinite(weight).all() and l2 == tc.L2
        # the copies' frames weigh COPY_WEIGHT of the dry frames'
        kept_copy = copy[np.isin(x[:, 0], xs[:, 0])]
        assert np.isclose(weight[kept_copy].sum(), tc.COPY_WEIGHT * weight[~kept_copy].sum())
        return len(given) - 1

    monkeypatch.setattr(tc.reverberant, "copies", copies)
    monkeypatch.setattr(tc, "_data", data)
    monkeypatch.setattr(tc, "fit", fit)
    models = tc.lovo_models(tuning, training, every_voice=True)
    assert copied == [voices]  # a copy of every utterance the models train on
    assert list(models) == voices
    for voice, k in models.items():  # neither the voice's frames nor its copy's
        assert given[k] == set(voices) - {voice}
    # without every_voice, only the tuning voices (as the shipped cross-validation)
    assert list(tc.lovo_models(tuning, training)) == voices[:4]


def test_a_row_reads_as_the_tables_do():
    row = pooled.Row(frames=200, tolerant=170, exact=150, shown=9, bilabials=10, false=2, runs=12)
    assert str(row) == "85.00% (75.00%), 9/10, false 2/12"


def test_a_familys_figures_are_its_corpora_summed_and_the_tuning_corpus_comes_first(
    monkeypatch,
):
    rows = {
        key: pooled.Row(10 * (i + 1), 8 * (i + 1), 6 * (i + 1), i, 2 * i + 1, i, 3 * i + 1)
        for i, key in enumerate(k for keys in pooled.SETS.values() for k in keys)
    }
    monkeypatch.setattr(pooled, "corpus_rows", lambda corpora, closed, decision: rows)
    got = pooled.score({}, {})
    for family, keys in pooled.SETS.items():
        assert keys[0] == (family, "tuning")  # main prints its accuracy beside the pool's
        want = pooled.Row()
        for key in keys:
            for field in ("frames", "tolerant", "exact", "shown", "bilabials", "false", "runs"):
                setattr(want, field, getattr(want, field) + getattr(rows[key], field))
        assert got[family] == want
    assert rows[("espeak", "tuning")].accuracy() == "80.00% (60.00%)"
