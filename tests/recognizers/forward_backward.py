"""The textbook forward-backward recursion, in the log domain over a dense
transition matrix: the reference the phone loops' scaled passes are checked
against (``test_phone_loop``, ``test_trigram_loop``)."""

from __future__ import annotations

import numpy as np
from scipy.special import logsumexp


def state_posteriors(
    trans: np.ndarray, start: np.ndarray, end: np.ndarray, like: np.ndarray
) -> np.ndarray:
    """``(frames, states)`` probabilities of each state, from the transition
    matrix, the start and end weights and the per-frame log-likelihoods."""
    with np.errstate(divide="ignore"):
        lt, ls, le = np.log(trans), np.log(start), np.log(end)
    t, n = like.shape
    a, b = np.empty((t, n)), np.empty((t, n))
    a[0] = ls + like[0]
    for f in range(1, t):
        a[f] = logsumexp(a[f - 1][:, None] + lt, axis=0) + like[f]
    b[-1] = le
    for f in range(t - 2, -1, -1):
        b[f] = logsumexp(lt + (like[f + 1] + b[f + 1])[None, :], axis=1)
    g = a + b
    return np.exp(g - logsumexp(g, axis=1, keepdims=True))
