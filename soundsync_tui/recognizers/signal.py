"""Signal helpers shared by the recognizers: mixing, resampling, framing.

The resampler is numpy's own (no scipy.signal: importing it took about a second of
every worker's start): the same polyphase filter as ``scipy.signal.resample_poly``
with its default Kaiser window, summed in the same order, so the samples are the
same to the bit (tests/recognizers/test_signal.py compares them).
"""

from __future__ import annotations

from functools import lru_cache
from math import gcd

import numpy as np

from soundsync_tui.model.timing import frame_to_sample, frames_in

from .errors import RecognizerError


def as_mono(samples) -> np.ndarray:
    """Mix ``samples`` (``(n,)`` or ``(n, channels)``; float or integer PCM) down to
    float32 mono in [-1, 1]."""
    x = np.asarray(samples)
    if x.ndim not in (1, 2):
        raise RecognizerError(f"samples must be (frames,) or (frames, channels), not {x.shape}")
    if x.ndim == 2 and x.shape[1] == 0:
        raise RecognizerError("the sound has no channels")
    if np.issubdtype(x.dtype, np.integer):
        x = x.astype(np.float32) / (float(np.iinfo(x.dtype).max) + 1.0)
    elif not np.issubdtype(x.dtype, np.floating):
        raise RecognizerError(f"samples must be numbers, not {x.dtype}")
    if x.ndim == 2:
        x = x.mean(axis=1, dtype=np.float64)
    x = np.asarray(x, dtype=np.float32)
    if not np.all(np.isfinite(x)):
        x = np.nan_to_num(x, nan=0.0, posinf=1.0, neginf=-1.0)
    return x


def resample(x: np.ndarray, rate: int, target: int) -> np.ndarray:
    """``x`` resampled from ``rate`` to ``target`` Hz (polyphase, anti-aliased)."""
    if rate == target or len(x) == 0:
        return x.astype(np.float32, copy=False)
    g = gcd(int(rate), int(target))
    up, down = target // g, rate // g
    if up > 4096 or down > 4096:  # odd rates: go through a close rational ratio
        ratio = target / rate
        up, down = round(ratio * 1000), 1000
        g = gcd(up, down)
        up, down = up // g, down // g
    return resample_poly(x, up, down).astype(np.float32, copy=False)


@lru_cache(maxsize=8)
def _polyphase(up: int, down: int, dtype: type) -> tuple[np.ndarray, int, int]:
    """``(taps, first, per_phase)`` of the anti-aliasing low-pass for ``up/down``:
    ``taps[t, j]`` the coefficient (of ``dtype``) of phase ``t`` on the ``j``-th of
    the ``per_phase`` inputs it sums, ``first`` the first output kept.  The filter
    is scipy's ``firwin(2 * half + 1, 1 / max(up, down), window=("kaiser", 5.0))``
    (``half = 10 * max(up, down)``) scaled by ``up``, zero-padded in front to centre
    the outputs."""
    rate = max(up, down)
    half = 10 * rate
    m = np.arange(2 * half + 1, dtype=np.float64) - half
    cutoff = 1.0 / rate
    h = cutoff * np.sinc(cutoff * m)
    n = np.arange(2 * half + 1, dtype=np.float64)
    h *= np.i0(5.0 * np.sqrt(1 - ((n - half) / half) ** 2.0)) / np.i0(np.float64(5.0))
    h /= np.sum(h)
    h = h.astype(dtype)
    h *= up
    pad = down - half % down
    full = np.concatenate([np.zeros(pad, dtype), h])
    per_phase = -(-len(full) // up)
    full = np.concatenate([full, np.zeros(per_phase * up - len(full), dtype)])
    flipped = full.reshape(per_phase, up).T[:, ::-1]  # phase t: full[t + up * (per_phase - 1 - j)]
    return flipped, (half + pad) // down, per_phase


def resample_poly(x: np.ndarray, up: int, down: int) -> np.ndarray:
    """``x`` upsampled by ``up``, low-passed and downsampled by ``down`` (coprime):
    ``ceil(len(x) * up / down)`` samples, as ``scipy.signal.resample_poly(x, up,
    down)`` gives them (zero padding at both ends); float32 for float32 ``x``, else
    float64."""
    dtype = np.float32 if x.dtype == np.float32 else np.float64
    taps, first, per_phase = _polyphase(up, down, dtype)
    n_out = -(-(len(x) * up) // down)
    # output first + r + up * b reads inputs base[r] - (per_phase - 1) + j + down * b
    r = np.arange(up)
    phase = ((first + r) * down) % up
    base = ((first + r) * down) // up
    coef = np.ascontiguousarray(taps[phase])  # (up, per_phase)
    blocks = -(-n_out // up)
    padded = np.zeros(int(base[-1]) + per_phase + down * blocks + 1 + len(x), dtype)
    padded[per_phase - 1 : per_phase - 1 + len(x)] = x
    rows = len(padded) - down * (blocks - 1)
    view = np.lib.stride_tricks.as_strided(
        padded, (rows, blocks), (padded.itemsize, down * padded.itemsize), writeable=False
    )
    out = np.zeros((up, blocks), dtype)
    for j in range(per_phase):  # in scipy's order, one product at a time
        out += view[base + j] * coef[:, j, None]
    return out.T.reshape(-1)[:n_out]


def frame_rms(
    x: np.ndarray, rate: int, fps: float, first: int = 0, count: int | None = None, start: int = 0
) -> np.ndarray:
    """RMS loudness of each frame (frame ``f`` covers ``f/fps`` to ``(f+1)/fps`` s).

    By default every frame of ``x``; with ``first``/``count``/``start``, frames
    ``first .. first + count - 1`` of a longer sound of which ``x`` holds the
    samples from sample ``start`` on (a block read from a file)."""
    n = frames_in(len(x), fps, rate) if count is None else count
    if n <= 0:
        return np.zeros(0, np.float32)
    edges = np.array([frame_to_sample(f, fps, rate) for f in range(first, first + n + 1)]) - start
    edges = np.clip(edges, 0, len(x))
    sq = np.concatenate([[0.0], np.cumsum(x.astype(np.float64) ** 2)])
    counts = np.maximum(edges[1:] - edges[:-1], 1)
    return np.sqrt((sq[edges[1:]] - sq[edges[:-1]]) / counts).astype(np.float32)


def to_pcm16(x: np.ndarray) -> bytes:
    """Float samples as little-endian 16-bit PCM bytes."""
    return (np.clip(x, -1.0, 1.0) * 32767.0).astype("<i2").tobytes()
