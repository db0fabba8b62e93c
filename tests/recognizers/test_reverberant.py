"""Reverberant copies of the classifier's training speech
(``soundsync_dev.evaluation.reverberant``), and the pooled check's models."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from soundsync_dev.evaluation import closure_cache, pooled, reverberant
from soundsync_dev.evaluation import train_closures as tc

RATE = 16000


def test_a_room_is_the_direct_sound_then_a_tail_that_decays_at_the_drawn_rate_and_level():
    h = reverberant.room_response(RATE, np.random.default_rng(3), rt60=(0.3, 0.3), drr_db=(10, 10))
    assert len(h) == int(0.3 * RATE) and h[0] == 1.0
    assert not h[1 : int(reverberant.ONSET * RATE)].any()
    tail = h[1:]
    assert np.isclose(10 * np.log10(1.0 / (tail**2).sum()), 10.0)
    third = len(h) // 3
    first, last = (h[100:third] ** 2).mean(), (h[-third:] ** 2).mean()
    # 60 dB over the whole length: the last third is 40 dB or more under the first
    assert 10 * np.log10(first / last) > 35
    # drawn within the ranges asked for, and the same seed draws the same room
    for seed in range(5):
        g = reverberant.room_response(RATE, np.random.default_rng(seed))
        assert reverberant.RT60[0] * RATE <= len(g) <= reverberant.RT60[1] * RATE
        drr = 10 * np.log10(1.0 / (g[1:] ** 2).sum())
        assert reverberant.DRR_DB[0] - 1e-9 <= drr <= reverberant.DRR_DB[1] + 1e-9
    a, b = (reverberant.room_response(RATE, np.random.default_rng(7)) for _ in range(2))
    assert np.array_equal(a, b)
    assert not np.array_equal(
        a[:1000], reverberant.room_response(RATE, np.random.default_rng(8))[:1000]
    )


def test_reverberation_fills_a_closures_gap_and_keeps_the_sound_in_range():
    t = np.arange(int(0.3 * RATE)) / RATE
    vowel = 0.9 * np.sin(2 * np.pi * 220 * t)
    gap = np.zeros(int(0.04 * RATE))  # a 40 ms closure
    dry = np.concatenate([vowel, gap, vowel]).astype(np.float32)
    wet = reverberant.reverberate(dry, RATE, np.random.default_rng(0))
    assert wet.dtype == np.float32 and len(wet) == len(dry)
    assert np.abs(wet).max() <= reverberant.PEAK + 1e-6
    inside = slice(len(vowel) + 80, len(vowel) + len(gap))
    level = 10 * np.log10((wet[inside] ** 2).mean() / (wet[: len(vowel)] ** 2).mean())
    assert -40 < level < -3  # the gap is no longer silent, and still quieter than the vowel
    assert not dry[inside].any()


def test_the_pooled_check_trains_as_shipped_and_trains_again_when_the_recipe_changes(
    monkeypatch, tmp_path
):
    class Utt:
        text = "a"

    class It:
        def __init__(self, voice):
            self.voice, self.utt, self.pieces = voice, Utt(), []

    corpora = {key: [It(f"{key[0]}-{key[1]}")] for key in (*tc.TUNING, *tc.TRAINING)}
    given = []

    def lovo_models(tuning, training, every_voice):
        given.append(([it.voice for it in tuning], [it.voice for it in training]))
        return {}

    monkeypatch.setattr(pooled, "CACHE", tmp_path)
    monkeypatch.setattr(tc, "lovo_models", lovo_models)
    tuning = [corpora[k][0].voice for k in tc.TUNING]
    training = [corpora[k][0].voice for k in tc.TRAINING]
    pooled.closed_probabilities(corpora)
    pooled.closed_probabilities(corpora)  # cached: not trained again
    assert given == [(tuning, training)]
    # the models' file is named for the code (closure_cache.code_version), which
    # hashes train_closures' source: another recipe, another file
    here = Path(closure_cache.__file__).parent
    other = tmp_path / "evaluation"
    other.mkdir()
    for name in closure_cache._MADE_BY:
        (other / name).write_bytes((here / name).read_bytes())
    with (other / "train_closures.py").open("a") as f:
        f.write("# another recipe\n")
    monkeypatch.setattr(closure_cache, "__file__", str(other / "closure_cache.py"))
    pooled.closed_probabilities(corpora)
    assert len(given) == 2 and len(list(tmp_path.glob("pooled_models_*.pkl"))) == 2
