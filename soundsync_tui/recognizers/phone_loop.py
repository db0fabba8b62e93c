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

:class:`TrigramLoop` uses the phone language model's trigrams (it is a trigram
model): each state also remembers the phone before, so the next phone's
probability depends on the two before it.  Its posteriors cost about six times
the bigram loop's, so the adaptation's first pass (:meth:`PhoneLoop.state_posteriors`)
stays on the bigram and only the posteriors that decide the shapes use the trigram.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from .sphinx_model import SCORE_UNIT, BasePhones

FILLERS = ("SIL", "+NSN+", "+SPN+")
FILLER_P = 0.05  # probability that a filler (silence, noise) comes next
RENORMALISE = 8  # the trigram loop rescales its sums every this many frames (no underflow)
SEGMENT = 768  # frames of the trigram loop's forward sums kept at a time (42 kB a frame)
_LOG_BASE = np.log(1.0001)


@dataclass(frozen=True)
class LoopSettings:
    acoustic_scale: float = 0.12
    language_weight: float = 1.0
    insertion: float = 2.0  # log bonus per phone entered
    trigram: bool = False  # the posteriors from the trigram (TrigramLoop)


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


@lru_cache(maxsize=2)
def trigram(lm_path: str, names: tuple[str, ...]) -> np.ndarray:
    """``P[a, b, c]``: the probability that phone ``c`` follows ``a`` then ``b``
    under the phone language model (its own back-off where it has no trigram),
    each row ``[a, b]`` normalised to sum to 1; fillers as in :func:`bigram`, and a
    filler before ``b`` leaves the bigram's row."""
    from pocketsphinx import Config, LogMath, NGramModel

    lm = NGramModel(Config(loglevel="FATAL"), LogMath(), lm_path)
    big = bigram(lm_path, names)
    k = len(names)
    filler = [n in FILLERS for n in names]
    real = ~np.array(filler)
    out = np.empty((k, k, k))
    for a in range(k):
        for b in range(k):
            if filler[a] or filler[b]:
                out[a, b] = big[b]
                continue
            for c in range(k):
                if filler[c]:
                    out[a, b, c] = FILLER_P / sum(filler)
                else:
                    logp = lm.prob([names[c], names[b], names[a]])
                    out[a, b, c] = np.exp(logp * _LOG_BASE)
            # the model's back-off leaves some rows short of 1 (0.53 at the least):
            # each is made a distribution, the phones sharing what the fillers leave
            out[a, b, real] *= (1 - FILLER_P) / out[a, b, real].sum()
    return out


class TrigramLoop(PhoneLoop):
    """The phone loop whose :meth:`posteriors` follow the trigram: a state is
    ``(phone before, phone, state)``, ``3 * k * k`` of them, laid out ``[state,
    phone before, phone]``; ``state_posteriors`` (the adaptation's) stay the
    bigram loop's."""

    segment = SEGMENT  # frames of forward sums kept at a time (at least 2)

    def __init__(
        self,
        phones: BasePhones,
        tmat: np.ndarray,
        lm: np.ndarray,
        lm3: np.ndarray,
        settings: LoopSettings,
    ):
        super().__init__(phones, tmat, lm, settings)
        k = len(phones.names)
        t = tmat[phones.tmat]
        self.stay = np.stack([t[:, j, j] for j in range(3)])  # (3, phones)
        self.step = np.stack([t[:, 0, 1], t[:, 1, 2], t[:, 2, 3]])  # to the next state, or out
        enter = np.exp(settings.insertion) * lm3**settings.language_weight  # [a, b, c]
        self.enter_from = np.ascontiguousarray(enter.transpose(1, 0, 2))  # [b, a, c]
        self.enter_to = np.ascontiguousarray(enter.transpose(1, 2, 0))  # [b, c, a]
        sil = phones.names.index("SIL") if "SIL" in phones.names else 0
        self.first = np.zeros((3, k, k))
        self.first[0, sil] = np.exp(settings.insertion) * lm[sil] ** settings.language_weight

    def posteriors(self, scores: np.ndarray, cancel=None) -> np.ndarray:
        k = len(self.phones.names)
        frames = len(scores)
        if frames == 0:
            return np.zeros((0, k))
        like = np.exp(-scores[:, self.columns].astype(np.float64) * self.scale)
        like = np.ascontiguousarray(like.reshape(frames, k, 3).transpose(0, 2, 1))[:, :, None, :]
        # each frame's likelihoods times the ways into a state: staying, and (states
        # 1 and 2) stepping from the state before
        stay = like * self.stay[None, :, None, :]
        step = like[:, 1:] * self.step[None, :2, None, :]
        entry = np.empty((k, 1, k))

        def forward(f: int, p: np.ndarray, n: np.ndarray) -> None:  # frame f's sums n from p's
            if cancel is not None and f % 100 == 0:
                cancel()
            # into (b, c, 0) from (a, b, 2): sum over a of the exit times P(c | a, b)
            np.matmul((p[2] * self.step[2]).T[:, None, :], self.enter_from, out=entry)
            np.multiply(p, stay[f], out=n)
            n[1:] += p[:2] * step[f]
            n[0] += entry[:, 0, :] * like[f, 0]
            if f % RENORMALISE == 0:
                n /= n.sum()

        # The forward sums are kept a segment at a time: the first pass keeps each
        # segment's first frame and the last segment whole, and the backward pass
        # works each earlier segment out again from its first frame.  The sums are
        # the same, in 32 MB however long the sound (a piece shorter than a segment
        # is not worked out again).
        seg = max(2, self.segment)
        starts = range(0, frames, seg)
        first = np.empty((len(starts), 3, k, k))
        alpha = np.empty((min(seg, frames), 3, k, k))
        x = self.first * like[0]
        alpha[0] = x / x.sum()
        for i, a in enumerate(starts):
            if a:
                forward(a, alpha[-1], alpha[0])
            first[i] = alpha[0]
            for f in range(a + 1, min(a + seg, frames)):
                forward(f, alpha[f - a - 1], alpha[f - a])
        beta = np.zeros((3, k, k))
        beta[2] = 1.0
        nb = np.empty((3, k, k))
        phone = np.empty((frames, k))
        for i in range(len(starts) - 1, -1, -1):
            a = starts[i]
            b = min(a + seg, frames)
            if b < frames:
                alpha[0] = first[i]
                for f in range(a + 1, b):
                    forward(f, alpha[f - a - 1], alpha[f - a])
            post = alpha[: b - a]  # overwritten in place by alpha * beta
            for f in range(b - 1, a - 1, -1):
                if f < frames - 1:
                    if cancel is not None and f % 100 == 0:
                        cancel()
                    np.multiply(stay[f + 1], beta, out=nb)
                    nb[:2] += step[f + 1] * beta[1:]
                    # out of (a, b, 2) into (b, c, 0): sum over c of P(c | a, b)
                    # times what follows
                    lb0 = like[f + 1, 0] * beta[0]
                    out_of = np.matmul(lb0[:, None, :], self.enter_to)[:, 0, :]  # [b, a]
                    nb[2] += self.step[2] * out_of.T
                    beta, nb = nb, beta
                    if f % RENORMALISE == 0:
                        beta /= beta.sum()
                post[f - a] *= beta
            phone[a:b] = post.sum(axis=(1, 2))  # (frames, phones)
        return phone / phone.sum(axis=1, keepdims=True)
