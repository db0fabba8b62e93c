"""The phoneme recognizer's acoustic settings re-tuned around today's values on the
tuning corpora (``tune_decision --acoustic``): the posteriors recomputed for each
setting from the cached cepstra, the closures placed by the lips-closed classifier
trained on the other five voices (leave one voice out)."""

from __future__ import annotations

import pickle

import numpy as np

from soundsync_tui.model.timing import frames_in
from soundsync_tui.recognizers import phoneme
from soundsync_tui.recognizers.gmm_scoring import as_scores, features
from soundsync_tui.recognizers.lip_closure import frame_features
from soundsync_tui.recognizers.phone_loop import LoopSettings
from soundsync_tui.recognizers.shape_posteriors import closure_peaks, frame_posteriors
from soundsync_tui.recognizers.speech import shapes_from_frames

from . import replay, train_closures
from .closure_cache import CACHE, code_version, phone_names, times_of
from .closure_cache import SETTINGS as SETTINGS_NOW

# (acoustic scale, language weight, insertion bonus, adaptation prior, adaptation
# passes, acoustic scale of the adaptation pass); today's first
SETTINGS = (
    (0.12, 0.8, 2.0, 75.0, 1, 0.12),
    (0.09, 0.8, 2.0, 75.0, 1, 0.09),
    (0.15, 0.8, 2.0, 75.0, 1, 0.15),
    (0.12, 0.6, 2.0, 75.0, 1, 0.12),
    (0.12, 1.0, 2.0, 75.0, 1, 0.12),
    (0.12, 0.8, 1.0, 75.0, 1, 0.12),
    (0.12, 0.8, 3.0, 75.0, 1, 0.12),
    (0.12, 0.8, 2.0, 40.0, 1, 0.12),
    (0.12, 0.8, 2.0, 150.0, 1, 0.12),
    (0.12, 0.8, 2.0, 75.0, 1, 0.06),
    (0.12, 0.8, 2.0, 75.0, 1, 0.2),
    (0.12, 0.8, 2.0, 75.0, 1, 0.3),
    (0.12, 0.8, 2.0, 75.0, 2, 0.12),
    (0.12, 0.8, 2.0, 75.0, 0, 0.12),
)


def lovo_models(items) -> dict:
    """``voice ->`` the lips-closed classifier trained on the other voices (and the
    training corpus: ``train_closures.lovo_models``), cached."""
    path = CACHE / f"lovo_models_spread{float(SETTINGS_NOW['spread']):g}_{code_version()}.pkl"
    if path.exists():
        return pickle.loads(path.read_bytes())
    models = train_closures.lovo_models(items)
    path.write_bytes(pickle.dumps(models))
    return models


def posteriors(cepstra, scale, lw, insertion, prior, passes, adapt_scale):
    scorer = phoneme._scorer()
    loop = phoneme._loop(LoopSettings(scale, lw, insertion))
    first = phoneme._loop(LoopSettings(adapt_scale, lw, insertion))
    feats = features(cepstra, scorer.spread_factors(cepstra, float(SETTINGS_NOW["spread"])))
    loglik = scorer.score(feats)
    for _ in range(passes):
        states = first.state_posteriors(as_scores(loglik))
        adapted = scorer.adapt(feats, states, prior, variance_prior=phoneme.VARIANCE_PRIOR)
        loglik = scorer.score(feats, adapted)
    return loop.posteriors(as_scores(loglik))


def acoustic_rows(items):
    from .tune_decision import scored

    names = phone_names()
    models = lovo_models(items)
    s = replay.DEFAULTS
    for setting in SETTINGS:
        made = {}
        for it in items:
            u = it.utt
            n = frames_in(len(u.samples), 24.0, u.rate)
            probs, peaks = np.zeros((n, 9)), []
            for piece in it.pieces:
                post = posteriors(piece.cepstra, *setting)
                t = times_of(piece)
                probs += frame_posteriors(post, names, "rhubarb", t, 24.0, n)
                closed = models[it.voice].probability(frame_features(piece.cepstra, post, names))
                peaks.append(closure_peaks(post, names, t, 24.0, n, 0.2, closed))
            frames = phoneme.decided_frames(probs, np.unique(np.concatenate(peaks)), s)
            made[id(it)] = shapes_from_frames(frames, u.samples, u.rate, 24.0, s, None)
        name = "scale {}, language weight {}, insertion {}, prior {}, {} adaptation pass(es) at scale {}"
        yield (
            name.format(*setting) + f", neighbours {s['neighbours']}, spread {s['spread']}",
            scored(items, lambda it, made=made: made[id(it)]),
        )
