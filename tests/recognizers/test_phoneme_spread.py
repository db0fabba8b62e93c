"""The phoneme recognizer's cepstral spread brought towards the acoustic model's
(``spread``: gmm_scoring.Scorer.spread_factors, features)."""

import numpy as np

from soundsync_tui.recognizers import phoneme
from soundsync_tui.recognizers.gmm_scoring import features
from soundsync_tui.recognizers.registry import Registry


def test_the_model_spread_is_each_cepstrum_over_all_gaussians():
    scorer = phoneme._scorer()
    mu = scorer.model.means[:, 0].reshape(-1, 13)
    assert scorer.spread.shape == (13,) and np.all(scorer.spread > 1)
    # at least the spread of the Gaussians' means, and more: each adds its variance
    assert np.all(scorer.spread > mu.std(axis=0))


def test_a_sound_twice_as_spread_as_the_model_is_brought_part_of_the_way():
    scorer = phoneme._scorer()
    rng = np.random.default_rng(1)
    cep = rng.normal(0, 1, (400, 13)) * 2 * scorer.spread + 5
    cep[:, 0] = rng.normal(0, 30, 400)  # energy: left alone
    sd = cep.std(axis=0)
    half = scorer.spread_factors(cep, 0.5)
    assert np.allclose(half[1:], np.sqrt(scorer.spread[1:] / sd[1:]))
    assert half[0] == 1.0 and np.all(half[1:] < 0.8)
    full = scorer.spread_factors(cep, 1.0)
    c = features(cep, full)[0]
    assert np.allclose(c[:, 1:].std(axis=0), scorer.spread[1:])  # all the way
    assert np.allclose(c.mean(axis=0), 0, atol=1e-9)
    assert np.allclose(c[:, 0], cep[:, 0] - cep[:, 0].mean())
    assert scorer.spread_factors(cep, 0.0) is None  # 0: as it is
    assert scorer.spread_factors(cep[:1], 0.5) is None  # one frame: nothing to tell
    flat = cep.copy()
    flat[:, 3] = 7.0
    assert scorer.spread_factors(flat, 0.5)[3] == 1.0  # a constant cepstrum stays


def test_the_setting_changes_the_posteriors_and_zero_is_the_plain_features(hello):
    from soundsync_tui.recognizers import sphinx
    from soundsync_tui.recognizers.phone_loop import LoopSettings

    spec = Registry().load("phoneme").spec
    assert spec.resolve(None)["spread"] == phoneme.SPREAD == 0.625
    rec = Registry().load("phoneme")
    # the adapted model takes most of a stretch of the features (its means move
    # and its variances scale), so the shapes show the setting without adaptation
    off = {"adaptation": "off"}
    a = rec.recognize(hello.samples, hello.rate, 24, {"spread": 0.0, **off})
    b = rec.recognize(hello.samples, hello.rate, 24, off)
    assert a != b and len(a) > 5 and len(b) > 5
    # and with it, the posteriors: the first pass, which the adaptation follows
    cepstra = sphinx.cepstra(sphinx.prepare(hello.samples, hello.rate))
    loop = phoneme._loop(LoopSettings())
    heard = [
        phoneme.posteriors_of(cepstra, loop, True, lambda f: None, lambda: None, spread)
        for spread in (0.0, phoneme.SPREAD)
    ]
    assert np.abs(heard[0] - heard[1]).max() > 0.1
