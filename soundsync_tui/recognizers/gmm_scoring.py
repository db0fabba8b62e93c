"""Scoring the base phones' senones with PocketSphinx's en-us model in NumPy, and
adapting the model to the voice of the sound being recognised.

Features are Sphinx's ``1s_c_d_dd`` over cepstra PocketSphinx's own front end
computed: the cepstra less their mean over the utterance (batch normalisation),
their deltas ``c[t+2] - c[t-2]`` and delta-deltas, as three 13-wide streams.
Each base phone's three senones mix its codebook of 128 diagonal Gaussians per
stream; all 128 are summed (PocketSphinx keeps the best 4).

Adaptation (unsupervised MLLR, Leggetter & Woodland 1995): a first pass gives
each frame's state probabilities; with them the Gaussians' means are moved by
one affine transform per stream that makes this sound most likely, and the sound
is scored again.  It brings the model to the speaker (a synthetic voice, a child,
a cartoon voice) without anything but the sound itself.  ``prior`` pulls the
transform towards no change, so a short line cannot move the model far.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .sphinx_model import SCORE_UNIT, AcousticModel

CHUNK = 200  # frames scored at a time (2 s): the steps at which a cancel is seen


def features(cepstra: np.ndarray) -> list[np.ndarray]:
    """The three streams (c, delta, delta-delta) of ``(frames, 13)`` cepstra, the
    ends padded by repeating the first and last frames."""
    c = cepstra - cepstra.mean(axis=0) if len(cepstra) else cepstra
    p = np.concatenate([c[:1].repeat(3, 0), c, c[-1:].repeat(3, 0)]) if len(c) else c
    i = np.arange(len(c)) + 3
    delta = p[i + 2] - p[i - 2]
    delta2 = (p[i + 3] - p[i - 1]) - (p[i + 1] - p[i - 3])
    return [c, delta, delta2]


@dataclass
class Scored:
    """One scoring pass: ``loglik`` (frames, base senones) in nats, and what the
    adaptation needs from it."""

    loglik: np.ndarray
    dens: list[np.ndarray]  # per stream: (frames, codebooks, 128) densities / frame max
    mix: list[np.ndarray]  # per stream: (frames, codebooks, 3) mixture sums (same scale)


class Scorer:
    """The base phones' senones of one acoustic model."""

    def __init__(self, model: AcousticModel):
        self.model = model
        k = model.means.shape[0]
        order = model.phones.senones  # (phones, 3): senone ids, phone k on codebook k
        # per stream: (codebooks, 128, 3) weights of each codebook's three senones
        self.weights = [
            model.weights[s][:, order].transpose(1, 0, 2).astype(np.float32) for s in range(3)
        ]
        self.columns = order.reshape(-1)
        self.codebooks = k

    def _projection(self, stream: int, means: np.ndarray | None) -> np.ndarray:
        """``(27, gaussians)`` float32 such that ``[x*x, x, 1] @ it`` is every
        Gaussian's log density at ``x`` (one matrix product per stream)."""
        m = self.model
        mu = (m.means[:, stream] if means is None else means).reshape(-1, 13)
        var = m.variances[:, stream].reshape(-1, 13)
        iv = 1.0 / var
        const = -0.5 * np.log(2 * np.pi * var).sum(-1) - 0.5 * (mu * mu * iv).sum(-1)
        return np.concatenate([-0.5 * iv.T, (mu * iv).T, const[None]]).astype(np.float32)

    def score(
        self, feats: list[np.ndarray], means: list[np.ndarray] | None = None, tick=None
    ) -> Scored:
        """Score every frame, ``CHUNK`` frames at a time (``tick(fraction)`` after
        each, which may raise to cancel)."""
        frames = len(feats[0])
        proj = [self._projection(s, None if means is None else means[s]) for s in range(3)]
        parts = []
        for a in range(0, max(frames, 1), CHUNK):
            parts.append(self._score([f[a : a + CHUNK] for f in feats], proj))
            if tick is not None:
                tick(min(1.0, (a + CHUNK) / max(frames, 1)))
        if len(parts) == 1:
            return parts[0]
        return Scored(
            np.concatenate([p.loglik for p in parts]),
            [np.concatenate([p.dens[s] for p in parts]) for s in range(3)],
            [np.concatenate([p.mix[s] for p in parts]) for s in range(3)],
        )

    def _score(self, feats: list[np.ndarray], proj: list[np.ndarray]) -> Scored:
        frames = len(feats[0])
        k = self.codebooks
        total = np.zeros((frames, k, 3))
        dens, mix = [], []
        for s in range(3):
            x = feats[s].astype(np.float32)
            rows = np.concatenate([x * x, x, np.ones((frames, 1), np.float32)], axis=1)
            ln = (rows @ proj[s]).reshape(frames, k, -1)
            top = ln.max(axis=2, keepdims=True)
            e = np.exp(ln - top, out=ln)
            sums = np.matmul(e.transpose(1, 0, 2), self.weights[s]).transpose(1, 0, 2)
            total += np.log(np.maximum(sums, 1e-30)) + top
            dens.append(e)
            mix.append(sums)
        loglik = np.empty((frames, k * 3))
        loglik[:, self.columns] = total.reshape(frames, k * 3)
        return Scored(loglik, dens, mix)

    def adapted_means(
        self, feats: list[np.ndarray], scored: Scored, states: np.ndarray, prior: float
    ) -> list[np.ndarray]:
        """Means moved by the MLLR transform (one per stream) that best explains
        ``feats`` given ``states`` (frames, base senones) probabilities."""
        m = self.model
        frames = len(feats[0])
        k = self.codebooks
        gamma = states[:, self.columns].reshape(frames, k, 3)
        out = []
        for s in range(3):
            # each Gaussian's share of each frame: sum over the codebook's senones of
            # the senone's probability times the Gaussian's part of that senone
            share = (gamma / np.maximum(scored.mix[s], 1e-30)).astype(np.float32)
            occ = scored.dens[s] * np.matmul(
                share.transpose(1, 0, 2), self.weights[s].transpose(0, 2, 1)
            ).transpose(1, 0, 2)
            occ = occ.reshape(frames, -1).astype(np.float64)  # (frames, gaussians)
            count = occ.sum(axis=0)
            first = occ.T @ feats[s]  # (gaussians, 13)
            mu = m.means[:, s].reshape(-1, 13)
            var = m.variances[:, s].reshape(-1, 13)
            xi = np.concatenate([np.ones((len(mu), 1)), mu], axis=1)  # (gaussians, 14)
            transform = np.empty((13, 14))
            for d in range(13):
                w = count / var[:, d]
                g = (xi * w[:, None]).T @ xi
                z = xi.T @ (first[:, d] / var[:, d])
                keep = np.zeros(14)
                keep[d + 1] = 1.0
                reg = prior / max(frames, 1) * np.diag(np.diag(g))
                transform[d] = np.linalg.solve(g + reg, z + reg @ keep)
            out.append((xi @ transform.T).reshape(k, -1, 13))
        return out


def as_scores(loglik: np.ndarray) -> np.ndarray:
    """Log-likelihoods as the phone loop takes scores: 0 for each frame's best
    senone, larger is worse, in ``SCORE_UNIT`` steps."""
    if not len(loglik):
        return loglik
    return (loglik.max(axis=1, keepdims=True) - loglik) / SCORE_UNIT
