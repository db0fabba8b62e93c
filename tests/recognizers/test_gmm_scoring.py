"""Scoring the base phones' senones in NumPy (against PocketSphinx's own scores) and
adapting the model to a voice (unsupervised MLLR of the means, then a scale per
dimension on the variances)."""

import numpy as np
import pytest

from soundsync_dev.evaluation.scoring import score_matches
from soundsync_tui.recognizers import phoneme, sphinx, sphinx_model
from soundsync_tui.recognizers.gmm_scoring import Adaptation, Scorer, as_scores, features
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


def _adapt(model, feats, prior, variance_prior=None):
    scorer = Scorer(model)
    loop = phoneme._loop(LoopSettings())
    loglik = scorer.score(feats)
    states = loop.state_posteriors(as_scores(loglik))
    assert np.allclose(states.sum(axis=1), 1.0)
    adapted = scorer.adapt(feats, states, prior, variance_prior=variance_prior)
    return scorer, loglik, adapted


def _factors(model, adapted, stream):
    """Each dimension's variance factor of ``stream`` (one for all Gaussians)."""
    ratio = (adapted.variances[stream] / model.variances[:, stream]).reshape(-1, 13)
    assert np.allclose(ratio, ratio[0])
    return ratio[0]


def test_adaptation_follows_a_shifted_voice(model, spoken):
    _, feats = spoken
    sd = np.sqrt(model.variances[:, 0].mean(axis=(0, 1)))
    shifted = [feats[0] + 0.8 * sd, feats[1], feats[2]]  # a voice unlike the model's
    scorer, before, adapted = _adapt(model, shifted, 1.0)
    means = adapted.means
    moved = (means[0] - model.means[:, 0]).reshape(-1, 13).mean(axis=0)
    assert np.all(moved > 0.4 * sd) and np.all(moved < 2.0 * sd)
    after = scorer.score(shifted, adapted)
    assert after.max(axis=1).mean() > before.max(axis=1).mean() + 2.0
    # against the same voice unshifted: the shifted stream's means moved by about
    # the shift, the streams that were not shifted much less
    _, _, plain = _adapt(model, feats, 1.0)
    plain = plain.means
    by = (means[0] - plain[0]).reshape(-1, 13).mean(axis=0)
    assert np.all(by > 0.4 * sd)
    assert np.abs(means[1] - plain[1]).mean() < np.abs(means[0] - plain[0]).mean() / 2
    # without a variance prior the variances are the model's own
    for s in range(3):
        assert np.array_equal(adapted.variances[s], model.variances[:, s])


def test_the_variances_follow_a_voice_that_moves_more(model, spoken):
    """A voice whose spectrum moves 1.6 times as far as this one's (the cepstra's
    deviations stretched): its variance factors rise towards 1.6 squared (the moved
    means take a part of the stretch), where the deltas' do not, and the sound is
    more likely with them than with the means moved alone."""
    _, feats = spoken
    wide = [feats[0] * 1.6, feats[1], feats[2]]
    _, _, plain = _adapt(model, feats, 1.0, 1.0)
    scorer, before, adapted = _adapt(model, wide, 1.0, 1.0)
    ratio = _factors(model, adapted, 0) / _factors(model, plain, 0)
    assert np.all(ratio > 1.3) and np.median(ratio) > 1.8 and np.all(ratio < 2.56)
    assert np.allclose(_factors(model, adapted, 1), _factors(model, plain, 1), rtol=0.35)
    means_only = scorer.score(
        wide, Adaptation(adapted.means, [model.variances[:, s] for s in range(3)])
    )
    both = scorer.score(wide, adapted)
    assert both.max(axis=1).mean() > means_only.max(axis=1).mean() + 1.0


def test_a_strong_prior_keeps_the_model(model, spoken):
    _, feats = spoken
    _, _, adapted = _adapt(model, feats, 1e9, 1e9)
    for s in range(3):
        assert np.abs(adapted.means[s] - model.means[:, s]).max() < 1e-3
        assert np.allclose(adapted.variances[s], model.variances[:, s], rtol=1e-4)


def test_the_recognizer_adapts_the_variances(model, spoken, monkeypatch):
    """phoneme's second pass scores with the variances adapted (VARIANCE_PRIOR):
    without them (None) its posteriors differ."""
    cepstra = sphinx.cepstra(spoken[0])
    loop = phoneme._loop(LoopSettings())
    post = phoneme.posteriors_of(cepstra, loop, True, lambda f: None, lambda: None)
    seen = []
    real = Scorer.adapt

    def adapt(self, *args, **kwargs):
        seen.append(args[4] if len(args) > 4 else kwargs.get("variance_prior"))
        return real(self, *args, **kwargs)

    monkeypatch.setattr(Scorer, "adapt", adapt)
    assert np.array_equal(
        phoneme.posteriors_of(cepstra, loop, True, lambda f: None, lambda: None), post
    )
    assert seen == [phoneme.VARIANCE_PRIOR]
    monkeypatch.setattr(phoneme, "VARIANCE_PRIOR", None)
    assert not np.allclose(
        phoneme.posteriors_of(cepstra, loop, True, lambda f: None, lambda: None), post
    )


def test_adaptation_can_be_turned_off(hello):
    rec = Registry().load("phoneme")
    on = rec.recognize(hello.samples, hello.rate, 24)
    off = rec.recognize(hello.samples, hello.rate, 24, {"adaptation": "off"})
    assert on != off
    for matches in (on, off):
        assert score_matches(hello, matches, 24).accuracy >= 0.6
