"""Scoring the base phones' senones in NumPy (against PocketSphinx's own scores) and
adapting the model's means to a voice (unsupervised MLLR)."""

import numpy as np
import pytest

from soundsync_dev.evaluation.scoring import score_matches
from soundsync_tui.recognizers import phoneme, sphinx, sphinx_model
from soundsync_tui.recognizers.gmm_scoring import Scorer, as_scores, features
from soundsync_tui.recognizers.phone_loop import LoopSettings
from soundsync_tui.recognizers.registry import Registry


@pytest.fixture(scope="module")
def model():
    return sphinx_model.acoustic_model(sphinx.model_dir())


@pytest.fixture(scope="module")
def spoken(hello):
    pcm = sphinx.prepare(hello.samples, hello.rate)
    return pcm, features(sphinx.cepstra(pcm))


def test_the_model_files_are_read(model):
    assert model.means.shape == model.variances.shape == (42, 3, 128, 13)
    assert model.variances.min() >= sphinx_model.VARIANCE_FLOOR
    assert model.weights.shape == (3, 128, 126)
    # each senone's mixture weights sum to about 1 (8-bit quantised)
    assert np.allclose(model.weights.sum(axis=1), 1.0, atol=0.1)


def test_features_are_normalised_cepstra_with_deltas():
    cep = np.arange(10 * 13, dtype=float).reshape(10, 13) ** 1.5
    c, d, dd = features(cep)
    assert np.allclose(c.mean(axis=0), 0)
    assert np.allclose(d[5], cep[7] - cep[3])
    assert np.allclose(dd[5], (cep[8] - cep[4]) - (cep[6] - cep[2]))
    assert np.allclose(d[0], cep[2] - cep[0])  # the ends repeat the first and last frames
    assert [len(x) for x in features(np.zeros((0, 13)))] == [0, 0, 0]


def test_our_scores_agree_with_pocketsphinx_on_real_speech(model, spoken):
    pcm, feats = spoken
    ours = as_scores(Scorer(model).score(feats))
    theirs = sphinx.senone_scores(pcm)[:, :126]
    n = min(len(ours), len(theirs))
    assert abs(len(ours) - len(theirs)) <= 6
    speech = [i for i, name in enumerate(model.phones.names) if not name.startswith("+")]
    cols = model.phones.senones[speech].ravel()
    o, t = ours[:n, cols], theirs[:n, cols]
    # PocketSphinx sums only the best 4 of 128 Gaussians and rounds; the ranking agrees
    scored = t < sphinx_model.MISSING
    assert scored.mean() > 0.95
    assert np.corrcoef(o[scored], t[scored])[0, 1] > 0.85
    assert (o.argmin(axis=1) // 3 == t.argmin(axis=1) // 3).mean() > 0.85
    assert (ours.min(axis=1) == 0).all()


def _adapt(model, feats, prior):
    scorer = Scorer(model)
    loop = phoneme._loop(LoopSettings())
    loglik = scorer.score(feats)
    states = loop.state_posteriors(as_scores(loglik))
    assert np.allclose(states.sum(axis=1), 1.0)
    return scorer, loglik, scorer.adapted_means(feats, states, prior)


def test_adaptation_follows_a_shifted_voice(model, spoken):
    _, feats = spoken
    sd = np.sqrt(model.variances[:, 0].mean(axis=(0, 1)))
    shifted = [feats[0] + 0.8 * sd, feats[1], feats[2]]  # a voice unlike the model's
    scorer, before, means = _adapt(model, shifted, 1.0)
    moved = (means[0] - model.means[:, 0]).reshape(-1, 13).mean(axis=0)
    assert np.all(moved > 0.4 * sd) and np.all(moved < 2.0 * sd)
    after = scorer.score(shifted, means)
    assert after.max(axis=1).mean() > before.max(axis=1).mean() + 2.0
    # against the same voice unshifted: the shifted stream's means moved by about
    # the shift, the streams that were not shifted much less
    _, _, plain = _adapt(model, feats, 1.0)
    by = (means[0] - plain[0]).reshape(-1, 13).mean(axis=0)
    assert np.all(by > 0.4 * sd)
    assert np.abs(means[1] - plain[1]).mean() < np.abs(means[0] - plain[0]).mean() / 2


def test_a_strong_prior_keeps_the_model(model, spoken):
    _, feats = spoken
    _, _, means = _adapt(model, feats, 1e9)
    for s in range(3):
        assert np.abs(means[s] - model.means[:, s]).max() < 1e-3


def test_adaptation_can_be_turned_off(hello):
    rec = Registry().load("phoneme")
    on = rec.recognize(hello.samples, hello.rate, 24)
    off = rec.recognize(hello.samples, hello.rate, 24, {"adaptation": "off"})
    assert on != off
    for matches in (on, off):
        assert score_matches(hello, matches, 24).accuracy >= 0.6
