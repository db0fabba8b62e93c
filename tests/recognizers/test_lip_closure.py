"""The phoneme recognizer's trained lips-closed classifier (recognizers/lip_closure.py)."""

import numpy as np
import pytest
import soundfile as sf

from soundsync_tui.recognizers import lip_closure, phoneme, sphinx
from soundsync_tui.recognizers.lip_closure import (
    GROUPS,
    OFFSETS,
    WIDTH,
    closed_probability,
    frame_features,
    group_matrix,
    load,
)
from soundsync_tui.recognizers.phone_loop import LoopSettings
from soundsync_tui.recognizers.registry import Registry
from soundsync_tui.recognizers.shape_posteriors import closure_peaks

DEMO = lip_closure.Path(phoneme.__file__).parent.parent / "demo" / "frog" / "sound" / "frog.wav"


def test_the_trained_file_loads_and_fits_the_features():
    model = load()
    assert lip_closure.MODEL_FILE.name == "lip_closure.npz" and lip_closure.MODEL_FILE.exists()
    assert model.mean.shape == model.scale.shape == (len(OFFSETS) * WIDTH,)
    assert model.hidden.shape == (len(OFFSETS) * WIDTH, len(model.out))
    assert np.all(model.scale > 0) and np.all(np.isfinite(model.hidden))
    assert model.probability(np.zeros((0, len(model.mean)))).shape == (0,)


def test_every_phone_is_in_one_group():
    names = ("AA", "B", "M", "P", "N", "T", "S", "L", "SIL", "+NSN+", "F")
    m = group_matrix(names)
    assert m.shape == (len(names), len(GROUPS) + 1)
    assert np.all(m.sum(axis=1) == 1)
    assert m[1, 0] == m[2, 0] == m[3, 0] == 1  # the bilabials together
    assert m[0, -1] == 1 and m[8, 6] == m[9, 6] == 1  # a vowel is "the rest"; noise is silence


@pytest.fixture(scope="module")
def demo_piece():
    """The demo sound's first piece ("Ribbit."): cepstra, phone posteriors, times."""
    pcm, rate = sf.read(DEMO, dtype="float32")
    loop = phoneme._loop(LoopSettings(acoustic_scale=0.12, language_weight=0.8))
    a, _b, pcm16, _tick = next(phoneme._pieces(pcm, rate, {"silence_db": -38}, None, 0, 1))
    cep = sphinx.cepstra(pcm16)
    post = phoneme.posteriors_of(cep, loop, True, lambda f: None, lambda: None)
    times = a / rate + np.arange(len(post)) * sphinx.FRAME + sphinx.SHIFT
    return cep, post, times, loop.phones.names


def test_features_and_probabilities_are_deterministic(demo_piece):
    cep, post, _times, names = demo_piece
    x = frame_features(cep, post, names)
    assert x.shape == (len(post), len(OFFSETS) * WIDTH)
    assert np.array_equal(x, frame_features(cep.copy(), post.copy(), names))
    p = closed_probability(cep, post, names)
    assert p.shape == (len(post),) and np.all((p >= 0) & (p <= 1))
    assert np.array_equal(p, closed_probability(cep, post, names))
    # the voice's loudness and spectral colour are normalised out per piece
    assert np.allclose(frame_features(cep * 1.0 + 3.0, post, names)[:, :13], x[:, :13])


def test_the_classifier_hears_the_bb_of_ribbit(demo_piece):
    """In "Ribbit" the bilabial posterior rises to only 0.2 at the "bb" (0.19-0.27
    s); the classifier is surer there, and sure the "i" before it is open (its
    first frames, after the R's rounded lips, at most a quarter as sure)."""
    cep, post, times, names = demo_piece
    p = closed_probability(cep, post, names)
    bb = (times > 0.18) & (times < 0.28)
    vowel = (times > 0.08) & (times < 0.18)
    assert p[bb].max() >= 0.3
    assert p[vowel & (times > 0.1)].max() <= 0.05
    assert p[vowel].max() <= p[bb].max() / 4
    # averaged with the posterior, the closure rule (at its default rise) finds a
    # peak at the bb's frames
    frames = closure_peaks(post, names, times, 24, 100, phoneme.CLOSURE_RISE, p)
    assert any(4 <= f <= 6 for f in frames)


def test_the_classifier_is_a_setting_on_by_default():
    from soundsync_dev.evaluation.corpus import spoken

    rec = Registry().load("phoneme")
    assert rec.spec.resolve({})["closure_classifier"] == "on"
    # the module's default is the setting's (used where a caller gives no value)
    assert rec.spec.resolve({})["closure_rise"] == phoneme.CLOSURE_RISE == 0.25
    u = spoken("Bob paid.")
    on = rec.recognize(u.samples, u.rate, 24)
    assert on == rec.recognize(u.samples, u.rate, 24, {"closure_classifier": "on"})
    off = rec.recognize(u.samples, u.rate, 24, {"closure_classifier": "off"})
    assert "A" in {m.target for m in on} and "A" in {m.target for m in off}
