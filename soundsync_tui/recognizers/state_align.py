"""Phone and state alignment inside words already placed, in NumPy.

PocketSphinx's forced alignment is two passes: a word-level search places the
words (and the pauses between them), then a state-level search places every
phone's three states, each word kept to the frames the first pass gave it.  The
second pass is a Viterbi search along a chain of states with the words' bounds
fixed, so it is worked out here instead, over the same senones and transition
matrices: each word's frames scored against only its own phones' codebooks.  It
costs a few milliseconds a line where PocketSphinx's pass cost tens
(bench/RESULTS.md, session 9).

The senones of each phone are PocketSphinx's own (the word pass's alignment
lists them, with their triphone contexts), and each is scored as PocketSphinx
scores it: the best ``TOPN`` Gaussians of its codebook in each stream, mixed by
the senone's weights.  Frame ``t`` here is frame ``t`` of the decoder.
"""

from __future__ import annotations

from contextlib import contextmanager
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from . import gmm_scoring, sphinx_model
from .sphinx_model import SCORE_UNIT

TOPN = 4  # Gaussians per codebook in a senone's score: PocketSphinx's default for en-us
STATES = 3  # emitting states per phone


@dataclass(frozen=True)
class Phone:
    """A phone to align: its base phone's name and its three senones."""

    name: str
    senones: tuple[int, ...]


@dataclass(frozen=True)
class Placed:
    """A phone as aligned: ``start`` frame and ``frames``."""

    name: str
    start: int
    frames: int


class _Model:
    """The parts of the acoustic model the alignment scores with."""

    def __init__(self, model_dir: str):
        am = sphinx_model.acoustic_model(model_dir)
        weights = sphinx_model.read_mixture_weights(Path(model_dir) / "sendump")
        # (streams, senones, densities): one senone's weights are a row
        self.weights = np.ascontiguousarray(weights.transpose(0, 2, 1)).astype(np.float32)
        scorer = gmm_scoring.scorer_for(model_dir)
        dens = am.means.shape[2]
        self.projection = [scorer._projection(s, None).reshape(27, -1, dens) for s in range(3)]
        self.index = {name: i for i, name in enumerate(am.phones.names)}
        self.tmat = am.phones.tmat
        tm = sphinx_model.transition_matrices(model_dir)
        with np.errstate(divide="ignore"):
            self.log_tm = np.log(tm) / SCORE_UNIT


@lru_cache(maxsize=2)
def _model(model_dir: str) -> _Model:
    return _Model(model_dir)


def senone_scores(feats: list[np.ndarray], phones: list[Phone], model: _Model) -> np.ndarray:
    """``(frames, 3 * len(phones))`` log-likelihoods of each phone's states (in
    ``SCORE_UNIT`` steps) over the frames of ``feats`` (the three streams)."""
    frames = len(feats[0])
    codebooks = sorted({model.index[p.name] for p in phones})
    column = {c: j for j, c in enumerate(codebooks)}
    out = np.zeros((frames, STATES * len(phones)), dtype=np.float32)
    senones = np.array([s for p in phones for s in p.senones])
    book = np.repeat([column[model.index[p.name]] for p in phones], STATES)
    for s in range(3):
        x = feats[s].astype(np.float32)
        rows = np.concatenate([x * x, x, np.ones((frames, 1), np.float32)], axis=1)
        ln = (rows @ model.projection[s][:, codebooks].reshape(27, -1)).reshape(
            frames, len(codebooks), -1
        )
        top = ln.max(axis=2, keepdims=True)
        if TOPN < ln.shape[2]:
            kth = np.partition(ln, -TOPN, axis=2)[:, :, -TOPN:][:, :, :1]
            ln[ln < kth] = -np.inf
        dens = np.exp(ln - top)
        for j in range(len(codebooks)):
            cols = np.flatnonzero(book == j)
            mix = dens[:, j] @ model.weights[s][senones[cols]].T
            out[:, cols] += np.log(np.maximum(mix, 1e-30)) + top[:, j]
    return out / SCORE_UNIT


def _viterbi(emit: np.ndarray, stay, step, skip) -> np.ndarray | None:
    """The best state of each frame along a left-to-right chain that starts in
    its first state and leaves from its last (or, by a skip, from the one
    before); None when the frames are too few to pass through it."""
    frames, n = emit.shape
    score = np.full(n, -np.inf)
    score[0] = emit[0, 0]
    back = np.zeros((frames, n), dtype=np.int8)
    cand = np.full((3, n), -np.inf)
    cols = np.arange(n)
    for t in range(1, frames):
        cand[0] = score + stay
        cand[1, 1:] = score[:-1] + step[:-1]
        cand[2, 2:] = score[:-2] + skip[:-2]
        best = cand.argmax(axis=0)
        back[t] = best
        score = cand[best, cols] + emit[t]
    ends = [score[-1] + step[-1], score[-2] + skip[-2] if n > 1 else -np.inf]
    state = n - 1 if ends[0] >= ends[1] else n - 2
    if not np.isfinite(max(ends)):
        return None
    path = np.empty(frames, dtype=np.int64)
    for t in range(frames - 1, -1, -1):
        path[t] = state
        state -= back[t, state]
    return path


def align_word(
    feats: list[np.ndarray], start: int, frames: int, phones: list[Phone], model_dir: str
) -> list[Placed]:
    """The phones of one word placed in its ``frames`` from ``start`` (decoder
    frames of ``feats``, the utterance's three streams)."""
    if not phones or frames <= 0:
        return []
    model = _model(model_dir)
    part = [f[start : start + frames] for f in feats]
    emit = senone_scores(part, phones, model)
    tm = model.log_tm[np.repeat([model.tmat[model.index[p.name]] for p in phones], STATES)]
    k = np.tile(np.arange(STATES), len(phones))
    i = np.arange(len(k))
    stay, step = tm[i, k, k], tm[i, k, k + 1]
    skip = np.where(k + 2 <= STATES, tm[i, k, np.minimum(k + 2, STATES)], -np.inf)
    path = _viterbi(emit, stay, step, skip)
    if path is None:  # too short for its phones (cannot happen after the word pass)
        edges = np.linspace(0, frames, len(phones) + 1).round().astype(int)
        return [
            Placed(p.name, start + a, b - a)
            for p, a, b in zip(phones, edges[:-1], edges[1:], strict=True)
            if b > a
        ]
    phone = path // STATES
    firsts = np.flatnonzero(np.diff(phone, prepend=-1))
    lengths = np.diff(np.append(firsts, frames))
    return [
        Placed(phones[phone[a]].name, start + int(a), int(n))
        for a, n in zip(firsts, lengths, strict=True)
    ]


@lru_cache(maxsize=1)
def _pools():
    from threadpoolctl import ThreadpoolController

    return ThreadpoolController()


@contextmanager
def one_thread():
    """BLAS kept to one thread: the products here are small, and a second thread
    spins for each of them (the alignment took twice the CPU on two)."""
    with _pools().limit(limits=1, user_api="blas"):
        yield


def utterance_features(cepstra: np.ndarray) -> list[np.ndarray]:
    """The three streams of an utterance's cepstra, normalised over the whole of
    it as the decoder's batch normalisation does (:func:`.gmm_scoring.features`)."""
    return gmm_scoring.features(np.asarray(cepstra, dtype=np.float64))
