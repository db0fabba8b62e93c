"""Scoring the base phones' senones with PocketSphinx's en-us model in NumPy, and
adapting the model to the voice of the sound being recognised.

Features are Sphinx's ``1s_c_d_dd`` over cepstra PocketSphinx's own front end
computed: the cepstra less their mean over the utterance (batch normalisation),
their deltas ``c[t+2] - c[t-2]`` and delta-deltas, as three 13-wide streams.
Each base phone's three senones mix its codebook of 128 diagonal Gaussians per
stream; all 128 are summed (PocketSphinx keeps the best 4).

Before scoring, each cepstrum's spread over the sound may be brought part of the
way to the spread of the model's own Gaussians (:meth:`Scorer.spread_factors`, a
cepstral variance normalisation towards the model rather than to 1).

Adaptation (unsupervised MLLR, Leggetter & Woodland 1995): a first pass gives
each frame's state probabilities; with them the Gaussians' means are moved by
one affine transform per stream that makes this sound most likely, then each
stream's variances are scaled per dimension by the factor that makes the sound
most likely about those means (a global diagonal variance transform, Gales &
Woodland 1996), and the sound is scored again.  It brings the model to the
speaker (a synthetic voice, a child, a cartoon voice) without anything but the
sound itself: a dimension that this voice moves unlike the model's speakers
weighs less.  The priors pull the transforms towards no change, so a short line
cannot move the model far.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property, lru_cache

import numpy as np

from . import sphinx_model
from .sphinx_model import SCORE_UNIT, AcousticModel

CHUNK = 200  # frames scored at a time (2 s): the steps at which a cancel is seen
KEEP_FRAMES = 600  # a sound this short keeps its densities for the adaptation (~40 MB)


@dataclass(frozen=True)
class Adaptation:
    """The model brought to one voice: per stream, the Gaussians' means and
    variances, each ``(codebooks, 128, 13)`` as the model's."""

    means: list[np.ndarray]
    variances: list[np.ndarray]


def features(cepstra: np.ndarray, spread: np.ndarray | None = None) -> list[np.ndarray]:
    """The three streams (c, delta, delta-delta) of ``(frames, 13)`` cepstra, the
    ends padded by repeating the first and last frames; ``spread``: a factor per
    cepstrum on its deviations from the mean (:meth:`Scorer.spread_factors`)."""
    c = cepstra - cepstra.mean(axis=0) if len(cepstra) else cepstra
    if spread is not None and len(c):
        c = c * spread
    p = np.concatenate([c[:1].repeat(3, 0), c, c[-1:].repeat(3, 0)]) if len(c) else c
    i = np.arange(len(c)) + 3
    delta = p[i + 2] - p[i - 2]
    delta2 = (p[i + 3] - p[i - 1]) - (p[i + 1] - p[i - 3])
    return [c, delta, delta2]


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
        # each cepstrum's spread over the model's Gaussians (all weighted alike): the
        # spread the model's speakers had
        mu, var = model.means[:, 0].reshape(-1, 13), model.variances[:, 0].reshape(-1, 13)
        self.spread = np.sqrt((var + mu * mu).mean(axis=0) - mu.mean(axis=0) ** 2)
        self._unadapted = [self._make_projection(s, None) for s in range(3)]

    @cached_property
    def _outer(self) -> list[np.ndarray]:
        """Per stream, each Gaussian's ``[1, means]`` outer product with itself,
        ``(14 * 14, gaussians)``: the MLLR normal equations of all 13 dimensions in
        one product (made at the first adaptation: 25 MB a scorer that never adapts,
        dialog's, need not hold)."""
        out = []
        for st in range(3):
            mu = self.model.means[:, st].reshape(-1, 13)
            xi = np.concatenate([np.ones((len(mu), 1)), mu], axis=1)
            out.append(
                np.ascontiguousarray((xi[:, :, None] * xi[:, None, :]).reshape(len(xi), -1).T)
            )
        return out

    def spread_factors(self, cepstra: np.ndarray, strength: float) -> np.ndarray | None:
        """Per cepstrum, the factor that brings the sound's spread (standard
        deviation over its frames) ``strength`` of the way (on a log scale) to the
        model's: formant-synthesised voices move their spectrum more than the
        recorded speakers the model learned, and a wider spread than the model's
        reads as other phones.  The energy (``c0``) is left alone (pauses widen
        it).  None when ``strength`` is 0 or the sound is too short to tell."""
        if strength <= 0 or len(cepstra) < 2:
            return None
        sd = np.asarray(cepstra, dtype=np.float64).std(axis=0)
        out = (self.spread / np.maximum(sd, 1e-6)) ** strength
        out[0] = 1.0
        return np.where(sd > 1e-6, out, 1.0)

    def _projection(self, stream: int, adapted: Adaptation | None) -> np.ndarray:
        """``(27, gaussians)`` float32 such that ``[x*x, x, 1] @ it`` is every
        Gaussian's log density at ``x`` (one matrix product per stream); the
        model's own is made once."""
        return (
            self._unadapted[stream] if adapted is None else self._make_projection(stream, adapted)
        )

    def _make_projection(self, stream: int, adapted: Adaptation | None) -> np.ndarray:
        m = self.model
        mu = (m.means[:, stream] if adapted is None else adapted.means[stream]).reshape(-1, 13)
        var = m.variances[:, stream] if adapted is None else adapted.variances[stream]
        var = var.reshape(-1, 13)
        iv = 1.0 / var
        const = -0.5 * np.log(2 * np.pi * var).sum(-1) - 0.5 * (mu * mu * iv).sum(-1)
        return np.concatenate([-0.5 * iv.T, (mu * iv).T, const[None]]).astype(np.float32)

    def _stream(self, x: np.ndarray, proj: np.ndarray, stream: int):
        """For frames ``x`` of one stream: every Gaussian's density over the frame's
        best in its codebook ``(frames, codebooks, 128)``, that best (log), and each
        senone's mixture sum on the same scale ``(frames, codebooks, 3)``."""
        frames = len(x)
        x = x.astype(np.float32)
        rows = np.concatenate([x * x, x, np.ones((frames, 1), np.float32)], axis=1)
        ln = (rows @ proj).reshape(frames, self.codebooks, -1)
        top = ln.max(axis=2, keepdims=True)
        dens = np.exp(ln - top, out=ln)
        sums = np.matmul(dens.transpose(1, 0, 2), self.weights[stream]).transpose(1, 0, 2)
        return dens, top, sums

    def _chunks(self, feats: list[np.ndarray], tick=None):
        frames = len(feats[0])
        for a in range(0, max(frames, 1), CHUNK):
            yield a, [f[a : a + CHUNK] for f in feats]
            if tick is not None:
                tick(min(1.0, (a + CHUNK) / max(frames, 1)))

    def score(
        self,
        feats: list[np.ndarray],
        adapted: Adaptation | None = None,
        tick=None,
        kept: list | None = None,
    ) -> np.ndarray:
        """``(frames, base senones)`` log-likelihoods in nats with the model's own
        Gaussians or ``adapted``'s, ``CHUNK`` frames at a time (``tick(fraction)``
        after each, which may raise to cancel).  ``kept``: a list to which each
        chunk's densities are added (for :meth:`adapt`, which then need not work
        them out again) when the sound has at most ``KEEP_FRAMES`` frames."""
        frames = len(feats[0])
        k = self.codebooks
        proj = [self._projection(s, adapted) for s in range(3)]
        keep = kept is not None and frames <= KEEP_FRAMES
        loglik = np.empty((frames, k * 3))
        for a, part in self._chunks(feats, tick):
            total = np.zeros((len(part[0]), k, 3))
            streams = []
            for s in range(3):
                dens, top, sums = self._stream(part[s], proj[s], s)
                total += np.log(np.maximum(sums, 1e-30)) + top
                if keep:
                    streams.append((dens, sums))
            if keep:
                kept.append(streams)
            loglik[a : a + len(part[0]), self.columns] = total.reshape(-1, k * 3)
        return loglik

    def adapt(
        self,
        feats: list[np.ndarray],
        states: np.ndarray,
        prior: float,
        kept: list | None = None,
        variance_prior: float | None = None,
    ) -> Adaptation:
        """The model brought to the voice of ``feats`` given ``states`` (frames,
        base senones) probabilities: the means moved by the MLLR transform (one per
        stream) that best explains them, ``prior`` frames' worth of evidence for no
        change; then, unless ``variance_prior`` is None, each stream's variances
        scaled per dimension by the factor that best explains them about those
        means, ``variance_prior`` frames' worth of evidence for a factor of 1.  The
        densities are those :meth:`score` kept of the same features with the
        model's own Gaussians (``kept``), or are worked out again chunk by chunk."""
        m = self.model
        frames = len(feats[0])
        k = self.codebooks
        gamma = states[:, self.columns].reshape(frames, k, 3)
        n = k * m.means.shape[2]
        count = [np.zeros(n) for _ in range(3)]
        first = [np.zeros((n, 13)) for _ in range(3)]
        second = [np.zeros((n, 13)) for _ in range(3)]
        for c, (a, part) in enumerate(self._chunks(feats)):
            g = gamma[a : a + len(part[0])]
            for s in range(3):
                if kept:
                    dens, sums = kept[c][s]
                else:
                    dens, _, sums = self._stream(part[s], self._projection(s, None), s)
                # each Gaussian's share of each frame: over the codebook's senones,
                # the senone's probability times the Gaussian's part of that senone
                share = (g / np.maximum(sums, 1e-30)).astype(np.float32)
                occ = dens * np.matmul(
                    share.transpose(1, 0, 2), self.weights[s].transpose(0, 2, 1)
                ).transpose(1, 0, 2)
                occ = occ.reshape(len(g), -1).astype(np.float64)  # (frames, gaussians)
                count[s] += occ.sum(axis=0)
                first[s] += occ.T @ part[s]
                if variance_prior is not None:
                    second[s] += occ.T @ np.square(part[s], dtype=np.float64)
        means, variances = [], []
        for s in range(3):
            mu = m.means[:, s].reshape(-1, 13)
            var = m.variances[:, s].reshape(-1, 13)
            xi = np.concatenate([np.ones((len(mu), 1)), mu], axis=1)  # (gaussians, 14)
            # the 13 dimensions' normal equations: sum over Gaussians of xi xi^T weighted
            grams = (self._outer[s] @ (count[s][:, None] / var)).T.reshape(13, 14, 14)
            transform = np.empty((13, 14))
            for d in range(13):
                gram = grams[d]
                z = xi.T @ (first[s][:, d] / var[:, d])
                keep = np.zeros(14)
                keep[d + 1] = 1.0
                reg = prior / max(frames, 1) * np.diag(np.diag(gram))
                transform[d] = np.linalg.solve(gram + reg, z + reg @ keep)
            moved = xi @ transform.T
            means.append(moved.reshape(k, -1, 13))
            if variance_prior is None:
                variances.append(m.variances[:, s])
                continue
            # each dimension's squared distance from the moved means, in the model's
            # variances, over the frames (each Gaussian's share): 1 a frame if the
            # model's variances fit this voice
            spread = (second[s] - 2 * moved * first[s] + moved * moved * count[s][:, None]) / var
            factor = (spread.sum(axis=0) + variance_prior) / (count[s].sum() + variance_prior)
            variances.append((var * factor).reshape(k, -1, 13))
        return Adaptation(means, variances)


def as_scores(loglik: np.ndarray) -> np.ndarray:
    """Log-likelihoods as the phone loop takes scores: 0 for each frame's best
    senone, larger is worse, in ``SCORE_UNIT`` steps."""
    if not len(loglik):
        return loglik
    return (loglik.max(axis=1, keepdims=True) - loglik) / SCORE_UNIT


@lru_cache(maxsize=2)
def scorer_for(model_dir: str) -> Scorer:
    """The one :class:`Scorer` of the acoustic model in ``model_dir`` in this process
    (phoneme's scoring and dialog's phone placement share it)."""
    return Scorer(sphinx_model.acoustic_model(model_dir))
