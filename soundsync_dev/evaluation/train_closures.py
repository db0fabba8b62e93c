"""Train the phoneme recognizer's lips-closed classifier on the tuning and training corpora.

    python -m soundsync_dev.evaluation.train_closures [--check]

Data: the tuning corpora (espeak-ng voices en-us+m1, en-us+f3, en-us+m7 and
Festival's kal, ked and slt-HTS voices on Harvard lists 3-5) and the espeak
family's training corpus (``corpus.TRAINING_SENTENCES`` in six other espeak-ng
variants), and each of those utterances once more heard in a synthetic room
(:mod:`.reverberant`); never the benchmark sentences or voices, never the held-out
Flite family.  Each 10 ms frame of each piece is labelled closed when the truth has
a P, B or M there; its features are ``lip_closure.frame_features`` (over the
posteriors the recognizer computes with its default settings, ``spread``
included: retrain after changing them).  The model is an ensemble of three networks
of 16 tanh units and a logistic output, each fitted by L-BFGS from its own fixed
seed (deterministic) with L2 weight decay, their logits averaged: it is stored as
one network of 48 units.  Weights (:func:`frame_weights`): each family weighs the
same in all, each voice the same within its family, and each voice's closed frames
are weighted to its family's share of closed frames in the tuning corpus (the
training sentences have more bilabials); a reverberant copy's frames weigh half its
dry frames'.  The weight decay and the decision's ``closure_rise`` were chosen by
leave-one-voice-out cross-validation over the six tuning voices (each scored by a
model trained on everything but that voice: :func:`cross_validate`;
bench/RESULTS.md, session 11); the copies and the ensemble on the pooled check
(``pooled``; session 14).  Then one model is trained on all of it and written to
``soundsync_tui/recognizers/lip_closure.npz``.
``--check`` trains again and fails if the result differs from the stored file.
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

from soundsync_tui.recognizers.lip_closure import MODEL_FILE, ClosureModel, frame_features

from . import reverberant
from .closure_cache import evidence, phone_names, times_of, truth_labels
from .corpus import family_of

TUNING = (("espeak", "tuning"), ("festival", "tuning"))
TRAINING = (("espeak", "training"),)  # for the classifier only: no setting is chosen on it
L2 = 100.0  # weight decay, chosen by cross-validation (see bench/RESULTS.md, session 11)
UNITS = 16  # hidden units, chosen likewise
SEEDS = (0, 1, 2)  # one network fitted from each start, their logits averaged (session 14)
COPY_WEIGHT = 0.5  # a reverberant copy's frame against its dry frame's (session 14)


def dataset(items, voices=None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(features, closed, voice index)`` of every 10 ms frame inside the truth;
    the index into ``voices`` (default: the items' voices in order of appearance)."""
    names = phone_names()
    xs, ys, vs = [], [], []
    voices = list(dict.fromkeys(it.voice for it in items)) if voices is None else voices
    for it in items:
        for piece in it.pieces:
            x = frame_features(piece.cepstra, piece.post, names)
            shape, closed = truth_labels(it.utt, times_of(piece)[: len(x)])
            inside = shape >= 0
            xs.append(x[inside])
            ys.append(closed[inside])
            vs.append(np.full(int(inside.sum()), voices.index(it.voice)))
    return np.concatenate(xs), np.concatenate(ys).astype(float), np.concatenate(vs)


def fit(
    x: np.ndarray,
    y: np.ndarray,
    weight: np.ndarray,
    l2: float = L2,
    units: int = UNITS,
    seeds: tuple[int, ...] = SEEDS,
) -> ClosureModel:
    """An ensemble on standardised features: for each of ``seeds``, a network of
    ``units`` tanh units and a logistic output fitted by L-BFGS (weighted
    cross-entropy, L2 on the weights) from that seed's start; the networks'
    logits averaged (:func:`combine`).  The same data give the same model."""
    mean = x.mean(axis=0)
    scale = x.std(axis=0) + 1e-6
    z = (x - mean) / scale
    return combine([_descend(z, y, weight, l2, units, seed) for seed in seeds], mean, scale)


def _descend(z, y, weight, l2, units, seed) -> tuple:
    """One network's ``(hidden, hidden_bias, out, out_bias)`` from ``seed``'s start."""
    from scipy.optimize import minimize

    d, h = z.shape[1], units
    rng = np.random.default_rng(seed)
    start = np.concatenate(
        [rng.normal(0, 1 / np.sqrt(d), d * h), np.zeros(h), rng.normal(0, 1 / np.sqrt(h), h), [0]]
    )

    def unpack(theta):
        return (
            theta[: d * h].reshape(d, h),
            theta[d * h : d * h + h],
            theta[d * h + h : d * h + 2 * h],
            theta[-1],
        )

    def loss(theta):
        w1, b1, w2, b2 = unpack(theta)
        hid = np.tanh(z @ w1 + b1)
        p = 1 / (1 + np.exp(-np.clip(hid @ w2 + b2, -30, 30)))
        value = -(weight * (y * np.log(p + 1e-12) + (1 - y) * np.log(1 - p + 1e-12))).sum()
        value += 0.5 * l2 * ((w1**2).sum() + (w2**2).sum())
        g = weight * (p - y)
        gh = np.outer(g, w2) * (1 - hid * hid)
        grad = [(z.T @ gh + l2 * w1).ravel(), gh.sum(0), hid.T @ g + l2 * w2, [g.sum()]]
        return value, np.concatenate(grad)

    return unpack(minimize(loss, start, jac=True, method="L-BFGS-B", options={"maxiter": 200}).x)


def combine(networks: list[tuple], mean, scale) -> ClosureModel:
    """One :class:`ClosureModel` whose logit is the mean of ``networks``' logits
    (each ``(hidden, hidden_bias, out, out_bias)`` over the same standardisation):
    their hidden units side by side, their output weights divided by their number."""
    k = len(networks)
    return ClosureModel(
        mean,
        scale,
        np.concatenate([n[0] for n in networks], axis=1),
        np.concatenate([n[1] for n in networks]),
        np.concatenate([n[2] for n in networks]) / k,
        float(np.mean([n[3] for n in networks])),
    )


def frame_weights(voice, closed, tuning, voices, copy=None) -> np.ndarray:
    """Per frame: each family weighs the same in all and each voice (an index into
    ``voices``) the same within its family; each voice's closed frames are weighted
    to its family's share of closed frames among the ``tuning`` frames (the
    training corpus's sentences have more P, B and M than speech has).  Frames of a
    reverberant copy (``copy``, a mask) then weigh ``COPY_WEIGHT`` of that, and all
    are scaled back to the same sum (the L2 means the same)."""
    weight = np.empty(len(voice))
    family = np.array([family_of(voices[i]) for i in voice])
    families = np.unique(family)
    for f in families:
        in_f = family == f
        share = closed[in_f & tuning].mean()
        for v in np.unique(voice[in_f]):
            m = voice == v
            p = closed[m].mean()
            weight[m] = len(voice) / (len(families) * len(np.unique(voice[in_f])) * m.sum())
            weight[m & (closed == 1)] *= share / p
            weight[m & (closed == 0)] *= (1 - share) / (1 - p)
    if copy is not None and copy.any():
        total = weight.sum()
        weight[copy] *= COPY_WEIGHT
        weight *= total / weight.sum()
    return weight


def tuning_items() -> list:
    return [it for family, corpus in TUNING for it in evidence(family, corpus)]


def training_items() -> list:
    return [it for family, corpus in TRAINING for it in evidence(family, corpus)]


def _data(tuning: list, extra: list, copies: list = ()):
    """``(features, closed, voice index, whether a tuning frame, whether a copy's
    frame, voices)``."""
    voices = list(dict.fromkeys(it.voice for it in [*tuning, *extra, *copies]))
    parts = [dataset(items, voices) for items in (tuning, extra, copies) if items]
    x, y, v = (np.concatenate([p[i] for p in parts]) for i in range(3))
    n = len(parts[0][1]) if tuning else 0
    n_copies = len(parts[-1][1]) if copies else 0
    index = np.arange(len(y))
    return x, y, v, index < n, index >= len(y) - n_copies, voices


def train(l2: float = L2, units: int = UNITS) -> ClosureModel:
    tuning, training = tuning_items(), training_items()
    x, y, v, tun, copy, voices = _data(tuning, training, reverberant.copies(tuning + training))
    return fit(x, y, frame_weights(v, y, tun, voices, copy), l2, units)


def lovo_models(
    items, extra=None, l2: float = L2, units: int = UNITS, every_voice: bool = False
) -> dict:
    """``voice ->`` the classifier trained on everything but that voice's frames, for
    each voice of ``items`` (the tuning corpora's; ``every_voice``: and of
    ``extra``'s); ``extra``: frames given to every model but its own voice's
    (default: the training corpus).  As :func:`train`, each is trained on the
    reverberant copies of ``items`` and ``extra`` too; a copy counts as its voice,
    so a voice's model never hears its copies either."""
    extra = training_items() if extra is None else extra
    x, y, v, tuning, copy, voices = _data(items, extra, reverberant.copies(items + extra))
    models = {}
    for voice in dict.fromkeys(it.voice for it in items + (extra if every_voice else [])):
        keep = v != voices.index(voice)
        weight = frame_weights(v[keep], y[keep], tuning[keep], voices, copy[keep])
        models[voice] = fit(x[keep], y[keep], weight, l2, units)
    return models


def cross_validate(items, extra=None, l2: float = L2, units: int = UNITS) -> dict:
    """Leave one voice out: ``id(piece) -> probabilities`` for every piece of
    ``items``, each from a model trained on the other voices' frames (and
    ``extra``'s, as :func:`lovo_models`)."""
    return piece_probabilities(lovo_models(items, extra, l2, units), items)


def piece_probabilities(models: dict, items) -> dict:
    """``id(piece) -> `` the lips-closed probability of each piece of ``items`` from
    its voice's model in ``models`` (``voice -> ClosureModel``, as :func:`lovo_models`)."""
    names = phone_names()
    return {
        id(piece): models[it.voice].probability(frame_features(piece.cepstra, piece.post, names))
        for it in items
        for piece in it.pieces
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="fail if the stored file differs")
    args = parser.parse_args()
    from threadpoolctl import threadpool_limits

    # one numeric thread: with two, L-BFGS's BLAS sums run in another order and the
    # weights differ by up to 1e-2 (seen in session 7)
    with threadpool_limits(1):
        model = train()
    if args.check:
        from soundsync_tui.recognizers.lip_closure import load

        stored = load()
        same = all(
            np.allclose(a, b, atol=1e-5)
            for a, b in zip(stored.arrays().values(), model.arrays().values(), strict=True)
        )
        print("stored model matches" if same else "stored model differs")
        sys.exit(0 if same else 1)
    model.save(MODEL_FILE)
    print(f"wrote {MODEL_FILE} ({model.hidden.size + model.out.size} weights)")


if __name__ == "__main__":
    main()
