"""Phone posteriors: how likely each base phone is at each 10 ms frame.

PocketSphinx's allphone search gives one best phone sequence; a frame whose sound
is between two phones (a reduced vowel, a stop's closure) gets whichever won.  Here
the same acoustic model's senone scores drive a phone loop (each base phone a
three-state left-to-right HMM with the model's own transition probabilities; phone
to phone by the phone language model's bigram), and the forward-backward
algorithm gives every frame the probability of every phone.  Summing those over
the phones that share a mouth shape decides the shape by what is most probably
seen, not by which phone narrowly won.

The acoustic scale flattens the model's over-confident frame likelihoods (frames
are not independent); the language weight is an exponent on the bigram, the
insertion bonus a factor on every phone change.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from .sphinx_model import SCORE_UNIT, BasePhones

FILLERS = ("SIL", "+NSN+", "+SPN+")
FILLER_P = 0.05  # probability that a filler (silence, noise) comes next
_LOG_BASE = np.log(1.0001)


@dataclass(frozen=True)
class LoopSettings:
    acoustic_scale: float = 0.12
    language_weight: float = 1.0
    insertion: float = 2.0  # log bonus per phone entered


@lru_cache(maxsize=2)
def bigram(lm_path: str, names: tuple[str, ...]) -> np.ndarray:
    """``P[a, b]``: the probability that phone ``b`` follows ``a`` under the phone
    language model (fillers: ``FILLER_P`` shared among them; after a filler, the
    unigram)."""
    from pocketsphinx import Config, LogMath, NGramModel

    lm = NGramModel(Config(loglevel="FATAL"), LogMath(), lm_path)
    k = len(names)
    filler = [n in FILLERS for n in names]
    uni = np.array(
        [0.0 if f else np.exp(lm.prob([n]) * _LOG_BASE) for n, f in zip(names, filler, strict=True)]
    )
    out = np.empty((k, k))
    for a in range(k):
        for b in range(k):
            if filler[b]:
                out[a, b] = FILLER_P / sum(filler)
            elif filler[a]:
                out[a, b] = (1 - FILLER_P) * uni[b]
            else:
                out[a, b] = (1 - FILLER_P) * np.exp(lm.prob([names[b], names[a]]) * _LOG_BASE)
    return out


class PhoneLoop:
    """The phone-loop HMM over a model's base phones."""

    def __init__(
        self, phones: BasePhones, tmat: np.ndarray, lm: np.ndarray, settings: LoopSettings
    ):
        self.phones = phones
        k = len(phones.names)
        n = 3 * k
        t = tmat[phones.tmat]  # (phones, 3, 4)
        trans = np.zeros((n, n))
        enter = np.exp(settings.insertion) * lm**settings.language_weight
        for p in range(k):
            for j in range(3):
                trans[3 * p + j, 3 * p + j] = t[p, j, j]
                if j < 2:
                    trans[3 * p + j, 3 * p + j + 1] = t[p, j, j + 1]
            trans[3 * p + 2, 0::3] = t[p, 2, 3] * enter[p]
        self.trans = trans
        self.trans_t = np.ascontiguousarray(trans.T)
        sil = phones.names.index("SIL") if "SIL" in phones.names else 0
        self.start = np.zeros(n)
        self.start[0::3] = enter[sil]
        self.end = np.zeros(n)
        self.end[2::3] = 1.0
        self.scale = settings.acoustic_scale * SCORE_UNIT
        self.columns = phones.senones.reshape(-1)

    def posteriors(self, scores: np.ndarray, cancel=None) -> np.ndarray:
        """``(frames, phones)`` posteriors (rows sum to 1) from per-frame senone
        scores as :func:`sphinx_model.read_senone_log` returns them (indexed by
        senone id).  ``cancel()`` is called every second of frames and may raise."""
        k = len(self.phones.names)
        states = self.state_posteriors(scores, cancel)[:, self.columns]
        return states.reshape(len(scores), k, 3).sum(axis=2)

    def state_posteriors(self, scores: np.ndarray, cancel=None) -> np.ndarray:
        """``(frames, senones)``: the probability of being in each base phone state
        (columns by senone id up to the last base phone senone, as ``scores``)."""
        frames = len(scores)
        out = np.zeros((frames, int(self.columns.max()) + 1))
        if frames == 0:
            return out
        like = np.exp(-scores[:, self.columns].astype(np.float64) * self.scale)
        alpha = np.empty_like(like)
        a = self.start * like[0]
        alpha[0] = a / a.sum()
        for f in range(1, frames):
            if cancel is not None and f % 100 == 0:
                cancel()
            a = (self.trans_t @ alpha[f - 1]) * like[f]
            alpha[f] = a / a.sum()
        post = alpha  # overwritten in place by alpha * beta
        b = self.end.copy()
        post[-1] *= b
        for f in range(frames - 2, -1, -1):
            if cancel is not None and f % 100 == 0:
                cancel()
            b = self.trans @ (like[f + 1] * b)
            b /= b.sum()
            post[f] *= b
        post /= post.sum(axis=1, keepdims=True)
        out[:, self.columns] = post
        return out
