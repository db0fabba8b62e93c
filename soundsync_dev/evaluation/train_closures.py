"""Train the phoneme recognizer's lips-closed classifier on the tuning corpora.

    python -m soundsync_dev.evaluation.train_closures [--check]

Data: the tuning corpora only (espeak-ng voices en-us+m1, en-us+f3, en-us+m7
and Festival's kal, ked and slt-HTS voices on Harvard lists 3-5); never the
benchmark sentences, never the held-out Flite family.  Each 10 ms frame of each
piece is labelled closed when the truth has a P, B or M there; its features are
``lip_closure.frame_features`` (over the posteriors the recognizer computes with its
default settings, ``spread`` included: retrain after changing them).  The model is a network of 16 tanh units and
a logistic output, fitted by L-BFGS from a fixed seed (deterministic) with L2
weight decay, each voice's frames weighted equally.  Its strength and the decision's settings were chosen by leave-one-
voice-out cross-validation over the six tuning voices (each voice's frames
scored by a model trained on the other five; ``cross_validate``), then one model
is trained on all six and written to ``soundsync_tui/recognizers/lip_closure.npz``.
``--check`` trains again and fails if the result differs from the stored file.
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

from soundsync_tui.recognizers.lip_closure import MODEL_FILE, ClosureModel, frame_features

from .closure_cache import evidence, phone_names, times_of, truth_labels

TUNING = (("espeak", "tuning"), ("festival", "tuning"))
L2 = 30.0  # weight decay, chosen by cross-validation (see bench/RESULTS.md)
UNITS = 16  # hidden units, chosen likewise


def dataset(items) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(features, closed, voice index)`` of every 10 ms frame inside the truth."""
    names = phone_names()
    xs, ys, vs = [], [], []
    voices = list(dict.fromkeys(it.voice for it in items))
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
    x: np.ndarray, y: np.ndarray, weight: np.ndarray, l2: float = L2, units: int = UNITS
) -> ClosureModel:
    """A network of ``units`` tanh units and a logistic output, on standardised
    features, fitted by L-BFGS (weighted cross-entropy, L2 on the weights), from a
    fixed seed: the same data give the same model."""
    from scipy.optimize import minimize

    mean = x.mean(axis=0)
    scale = x.std(axis=0) + 1e-6
    z = (x - mean) / scale
    d, h = z.shape[1], units
    rng = np.random.default_rng(0)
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

    theta = minimize(loss, start, jac=True, method="L-BFGS-B", options={"maxiter": 200}).x
    w1, b1, w2, b2 = unpack(theta)
    return ClosureModel(mean, scale, w1, b1, w2, b2)


def voice_weights(voice: np.ndarray) -> np.ndarray:
    """Each voice's frames weigh as much in all as any other voice's."""
    counts = np.bincount(voice)
    return (len(voice) / (len(counts) * counts))[voice]


def tuning_items() -> list:
    return [it for family, corpus in TUNING for it in evidence(family, corpus)]


def train(l2: float = L2, units: int = UNITS) -> ClosureModel:
    x, y, v = dataset(tuning_items())
    return fit(x, y, voice_weights(v), l2, units)


def cross_validate(items, l2: float = L2, units: int = UNITS) -> dict:
    """Leave one voice out: ``id(piece) -> probabilities`` for every piece of
    ``items``, each from a model trained on the other voices' frames."""
    names = phone_names()
    x, y, v = dataset(items)
    voices = list(dict.fromkeys(it.voice for it in items))
    out = {}
    for k, voice in enumerate(voices):
        keep = v != k
        weight = voice_weights(np.unique(v[keep], return_inverse=True)[1])
        model = fit(x[keep], y[keep], weight, l2, units)
        for it in items:
            if it.voice == voice:
                for piece in it.pieces:
                    out[id(piece)] = model.probability(
                        frame_features(piece.cepstra, piece.post, names)
                    )
    return out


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
