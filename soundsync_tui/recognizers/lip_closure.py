"""A small trained classifier: are the lips closed (P, B, M) in this 10 ms frame?

The phone posteriors often give a bilabial little probability where the lips
shut (espeak's M heard as L or R, a P after S as K or T), so the phoneme
recognizer asks a second model too.  Each 10 ms frame is described by the
piece's cepstra normalised per piece (mean and variance: the voice's spectral
colour and loudness taken out), their deltas, the log energy under the piece's
loudest frame, and the probability of each mouth shape from the phone
posteriors; those of a few frames before and after are stacked beside it (a
stop's closure is a quiet gap before a burst, a nasal murmur sits between two
vowels).  Three small networks over them (16 ``tanh`` units and a logistic output
each, fitted from different starts), their logits averaged, give the probability
that the lips are closed; they are stored as one network of 48 units, a small data
file in the package (``lip_closure.npz``), trained by
``soundsync_dev/evaluation/train_closures.py`` on the tuning corpora and the espeak
family's training corpus (six more espeak-ng voices), each utterance also heard in
a synthetic room (an echo or a room fills a closure's quiet gap), never on the
benchmark's sentences or voices.
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import numpy as np

from .shape_posteriors import BILABIAL_PHONES
from .shapes import normalise_phone

MODEL_FILE = Path(__file__).with_name("lip_closure.npz")
OFFSETS = (-8, -4, -2, 0, 2, 4, 8)  # 10 ms frames stacked around each frame
PROBABILITY_FLOOR = 0.01  # added before the log of each group's probability
# Phone groups whose summed probability is a feature (every other phone: vowels).
GROUPS = (
    BILABIAL_PHONES,
    ("F", "V"),
    ("T", "D", "K", "G"),
    ("N", "NG"),
    ("S", "Z", "SH", "ZH", "TH", "DH", "CH", "JH", "HH"),
    ("L", "R", "W", "Y"),
    ("SIL",),
)
WIDTH = 13 + 13 + 1 + len(GROUPS) + 1  # per stacked frame


@lru_cache(maxsize=4)
def group_matrix(names: tuple[str, ...]) -> np.ndarray:
    """``(phones, groups + 1)`` 0/1: each phone's group (the last: the rest)."""
    m = np.zeros((len(names), len(GROUPS) + 1))
    for i, name in enumerate(names):
        phone = normalise_phone(name)
        k = next((g for g, members in enumerate(GROUPS) if phone in members), len(GROUPS))
        m[i, k] = 1.0
    return m


def frame_features(cepstra: np.ndarray, post: np.ndarray, names: tuple[str, ...]) -> np.ndarray:
    """``(frames, features)`` of one piece: ``cepstra`` (``(frames, 13)``, before
    normalisation) and its ``(frames, phones)`` posteriors, ``names`` the phones."""
    n = min(len(cepstra), len(post))
    c = np.asarray(cepstra[:n], dtype=np.float64)
    if n == 0:
        return np.zeros((0, len(OFFSETS) * WIDTH))
    z = (c - c.mean(axis=0)) / (c.std(axis=0) + 1e-6)
    padded = np.concatenate([z[:1].repeat(2, 0), z, z[-1:].repeat(2, 0)])
    delta = padded[4:] - padded[:-4]
    energy = (c[:, :1] - c[:, 0].max()) / 10.0
    q = post[:n] @ group_matrix(tuple(names))
    base = np.concatenate([z, delta, energy, np.log(q + PROBABILITY_FLOOR)], axis=1)
    index = np.clip(np.arange(n)[:, None] + np.array(OFFSETS)[None], 0, n - 1)
    return base[index].reshape(n, -1)


class ClosureModel:
    """A small network over standardised :func:`frame_features`: one hidden layer
    of ``tanh`` units and a logistic output."""

    def __init__(self, mean, scale, hidden, hidden_bias, out, out_bias):
        self.mean = np.asarray(mean, dtype=np.float64)
        self.scale = np.asarray(scale, dtype=np.float64)
        self.hidden = np.asarray(hidden, dtype=np.float64)  # (features, units)
        self.hidden_bias = np.asarray(hidden_bias, dtype=np.float64)
        self.out = np.asarray(out, dtype=np.float64)  # (units,)
        self.out_bias = float(out_bias)

    def probability(self, features: np.ndarray) -> np.ndarray:
        """Per frame, the probability that the lips are closed."""
        if not len(features):
            return np.zeros(0)
        h = np.tanh(((features - self.mean) / self.scale) @ self.hidden + self.hidden_bias)
        return 1.0 / (1.0 + np.exp(-np.clip(h @ self.out + self.out_bias, -30, 30)))

    def arrays(self) -> dict[str, np.ndarray]:
        return {
            "mean": self.mean,
            "scale": self.scale,
            "hidden": self.hidden,
            "hidden_bias": self.hidden_bias,
            "out": self.out,
            "out_bias": np.array(self.out_bias),
        }

    def save(self, path: Path) -> None:
        np.savez(path, **self.arrays())


@lru_cache(maxsize=1)
def load(path: Path = MODEL_FILE) -> ClosureModel:
    """The trained model in the package."""
    with np.load(path) as f:
        return ClosureModel(
            f["mean"], f["scale"], f["hidden"], f["hidden_bias"], f["out"], float(f["out_bias"])
        )


def closed_probability(cepstra: np.ndarray, post: np.ndarray, names: tuple[str, ...]) -> np.ndarray:
    """Per 10 ms frame of ``post``, the trained model's probability that the lips
    are closed (0 past the cepstra's end)."""
    p = load().probability(frame_features(cepstra, post, names))
    return np.concatenate([p, np.zeros(len(post) - len(p))]) if len(p) < len(post) else p
