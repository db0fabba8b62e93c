"""Signal helpers shared by the recognizers: mixing, resampling, framing."""

from __future__ import annotations

from math import gcd

import numpy as np
from scipy.signal import resample_poly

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
    return resample_poly(x, up, down).astype(np.float32)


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
