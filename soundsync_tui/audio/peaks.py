"""The waveform pyramid: min / max / RMS summaries of a sound at several scales.

:func:`~soundsync_tui.audio.peaks_build.build_pyramid` streams the file once in blocks (one reused ``int16``
buffer, so memory does not grow with the file's length) and computes a base
level of :data:`BASE` sample frames per bucket; coarser levels, each
:data:`FACTOR` times coarser, are derived from it, as Audacity's summaries
are.  Everything is computed on integers: libsndfile reads 16-bit PCM as
``int16`` several times faster than as float.

Channels: a bucket's min and max are taken over *every channel* of its
samples (the envelope of all channels) and its RMS over all of them, so a
stereo file draws as one waveform whose peaks are the loudest channel's.

:meth:`Pyramid.columns` answers a view of ``n`` terminal columns; see there
for how it stays exact at every zoom.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

BASE = 256
FACTOR = 8

_IMAX = np.int16(32767)
_IMIN = np.int16(-32768)


class Cancelled(Exception):
    """Raised by :func:`~soundsync_tui.audio.peaks_build.build_pyramid` when its ``cancel`` event was set."""


Reader = Callable[[int, int], np.ndarray]


class Pyramid:
    """Min / max / sum-of-squares summaries of one sound.

    Parameters
    ----------
    rate, channels, frames : int
        The sound's sample rate, channel count and length in sample frames.
    levels : list of (mins, maxs, sumsq)
        Level ``l`` has buckets of ``BASE * FACTOR**l`` frames: ``mins`` and
        ``maxs`` are ``int16`` over all channels, ``sumsq`` the ``float64``
        sum of squared ``int16`` values.  The last bucket may be partial.
    reader : callable(start, end) -> int16 array, optional
        Reads raw frames; used only for views closer in than one base bucket
        per column.  Without it such views use base buckets.
    """

    def __init__(self, rate, channels, frames, levels, reader: Reader | None = None):
        self.rate = int(rate)
        self.channels = int(channels)
        self.frames = int(frames)
        self.reader = reader
        self.problem: str | None = None  # set when the data could not all be read
        self._work = None
        self.levels = [(np.asarray(a), np.asarray(b), np.asarray(c)) for a, b, c in levels]
        # One sentinel bucket per level lets reduceat take an index equal to the length.
        self._padded = [
            (np.append(a, _IMAX), np.append(b, _IMIN), np.append(c, 0.0)) for a, b, c in self.levels
        ]

    @property
    def base_buckets(self) -> int:
        """Number of buckets in the base level."""
        return len(self.levels[0][0])

    def level_size(self, level: int) -> int:
        """Frames per bucket at ``level``."""
        return BASE * FACTOR**level

    # -- the query ---------------------------------------------------------
    def column_edges(self, start: int, end: int, n: int) -> np.ndarray:
        """The sample edges (``n + 1`` of them) whose ranges :meth:`columns` summarises.

        Column ``i`` nominally covers ``[start + i*(end-start)//n, ...)``.  When a
        column spans at least :data:`BASE` frames its edges are rounded to the
        base grid (at most ``BASE // 2`` frames away, under half a column);
        closer in they are used as they are.  Edges are clipped to the sound.
        """
        start, end, n = _check_query(start, end, n)
        edges = start + (np.arange(n + 1, dtype=np.int64) * (end - start)) // n
        if (end - start) >= BASE * n:
            edges = ((edges + BASE // 2) // BASE) * BASE
        return np.clip(edges, 0, self.frames)

    def columns(self, start: int, end: int, n: int):
        """Per-column min, max and RMS of the frames ``[start, end)``, in [-1, 1].

        Parameters
        ----------
        start, end : int
            Sample range of the view; it may reach outside the sound (those
            columns are 0).
        n : int
            Number of columns.

        Returns
        -------
        mins, maxs, rms : numpy.ndarray
            ``float32`` arrays of length ``n``.  A column's min and max are the
            true min and max over all channels of the frames between its
            :meth:`column_edges`, and its RMS theirs: columns of one base bucket
            or more are combined from whole buckets of the coarsest level that
            fits, plus finer buckets at their edges (never one bucket standing
            for a whole column); closer in, the visible frames (at most
            ``BASE * n``) are read and reduced.  A column narrower than a
            frame shows the frame under it.
        """
        start, end, n = _check_query(start, end, n)
        if (end - start) >= BASE * n:
            ends = -(
                -self.column_edges(start, end, n) // BASE
            )  # base units; the clipped end rounds up
            return self._coarse(ends[:-1], ends[1:])
        nominal = start + (np.arange(n + 1, dtype=np.int64) * (end - start)) // n
        # a column wholly outside the sound is 0; an empty one inside shows the frame under it
        inside = (nominal[:-1] < self.frames) & (np.maximum(nominal[1:], nominal[:-1] + 1) > 0)
        edges = np.clip(nominal, 0, self.frames)
        if self.reader is None:
            lo = np.where(inside, np.minimum(edges[:-1] // BASE, self.base_buckets), 0)
            return self._coarse(lo, np.where(inside, np.minimum(lo + 1, self.base_buckets), 0))
        return self._fine(edges, inside)

    def _fine(self, edges, inside):
        """Columns computed from the frames themselves (``edges``: n + 1 sample edges)."""
        lo = int(edges[0])
        hi = int(min(self.frames, edges[-1] + 1))  # one more frame, for an empty last column
        raw = self.reader(lo, hi) if hi > lo else np.zeros((0, self.channels), np.int16)
        m = len(raw)
        a = np.minimum(edges[:-1] - lo, m)
        b = np.clip(edges[1:] - lo, a, m)
        valid = inside & (a < m)
        # per-frame envelope over channels, plus one sentinel frame for index m
        pm, px, ps, sq = self._scratch(m + 1)
        pm[m], px[m], ps[m] = _IMAX, _IMIN, 0.0
        pm, px, ps, sq = pm[: m + 1], px[: m + 1], ps[: m + 1], sq[:m]
        pm[:m] = raw[:, 0]
        px[:m] = raw[:, 0]
        ps[:m] = 0.0
        for c in range(raw.shape[1]):
            col = raw[:, c]
            np.minimum(pm[:m], col, out=pm[:m])
            np.maximum(px[:m], col, out=px[:m])
            np.square(col, out=sq, dtype=np.float64)
            ps[:m] += sq
        mn, mx, ss = _reduce(pm, px, ps, a, b, empty_is_point=True)
        count = np.maximum(b - a, 1) * self.channels
        mins = np.where(valid, mn / 32768.0, 0.0).astype(np.float32)
        maxs = np.where(valid, mx / 32768.0, 0.0).astype(np.float32)
        rms = np.where(valid, np.sqrt(ss / count) / 32768.0, 0.0).astype(np.float32)
        return mins, maxs, rms

    def _scratch(self, size):
        """Reused work arrays for close-in views (fresh large arrays cost page faults)."""
        if self._work is None or len(self._work[0]) < size:
            size = max(size, 1 << 16)
            self._work = (
                np.empty(size, np.int16),
                np.empty(size, np.int16),
                np.empty(size, np.float64),
                np.empty(size, np.float64),
            )
        return self._work

    def _coarse(self, lo, hi):
        """Columns over the base-bucket ranges ``[lo_i, hi_i)``."""
        n = len(lo)
        mins = np.full(n, _IMAX, np.int16)
        maxs = np.full(n, _IMIN, np.int16)
        sums = np.zeros(n, np.float64)
        width = hi - lo
        live = width > 0
        if not live.any():
            z = np.zeros(n, np.float32)
            return z, z.copy(), z.copy()
        # the coarsest level whose buckets fit in the narrowest column
        w = int(width[live].min())
        top = 0
        while top + 1 < len(self.levels) and FACTOR ** (top + 1) <= w:
            top += 1
        size_top = FACTOR**top
        parts = [(top, -(-lo // size_top), hi // size_top)]  # whole top-level buckets
        for lvl in range(top):
            s, s1 = FACTOR**lvl, FACTOR ** (lvl + 1)
            parts.append((lvl, -(-lo // s), (-(-lo // s1)) * FACTOR))  # after each left edge
            parts.append((lvl, (hi // s1) * FACTOR, hi // s))  # before each right edge
        for lvl, a, b in parts:
            pm, px, ps = self._padded[lvl]
            m = len(pm) - 1
            a = np.minimum(a, m)
            b = np.clip(b, a, m)
            mn, mx, ss = _gather(pm, px, ps, a, b)
            np.minimum(mins, mn, out=mins)
            np.maximum(maxs, mx, out=maxs)
            sums += ss
        count = (
            np.minimum(hi * BASE, self.frames) - np.minimum(lo * BASE, self.frames)
        ) * self.channels
        out_min = np.where(live, mins / 32768.0, 0.0).astype(np.float32)
        out_max = np.where(live, maxs / 32768.0, 0.0).astype(np.float32)
        out_rms = np.where(live, np.sqrt(sums / np.maximum(count, 1)) / 32768.0, 0.0)
        return out_min, out_max, out_rms.astype(np.float32)


# Sample positions are clamped to this (about 290 days at 44.1 kHz), so the
# int64 arithmetic of the edges cannot overflow whatever view asks.
_FAR = 2**40


def _check_query(start, end, n):
    for x in (start, end):
        if x != x or x in (math.inf, -math.inf):
            raise ValueError(f"sample range [{start}, {end}) is not finite")
    start = min(max(int(start), -_FAR), _FAR)
    end = min(max(int(end), -_FAR), _FAR + 1)
    n = int(n)
    if n < 1:
        raise ValueError(f"columns needs at least one column, not {n}")
    if end <= start:
        raise ValueError(f"empty sample range [{start}, {end})")
    return start, end, n


def _gather(pm, px, ps, a, b):
    """min, max, sum over short ranges ``[a_i, b_i)`` (a few buckets each) of padded arrays.

    Gathers a fixed-width window per range, the cells past ``b_i`` pointing at
    the sentinel, so the cost is ``O(n * width)`` whatever lies between ranges.
    """
    n = len(a)
    w = int((b - a).max()) if n else 0
    if w <= 0:
        return np.full(n, _IMAX, np.int16), np.full(n, _IMIN, np.int16), np.zeros(n)
    idx = a[:, None] + np.arange(w)
    idx = np.where(idx < b[:, None], idx, len(pm) - 1)
    return pm[idx].min(axis=1), px[idx].max(axis=1), ps[idx].sum(axis=1)


def _reduce(pm, px, ps, a, b, empty_is_point=False):
    """min, max, sum over the ranges ``[a_i, b_i)`` of arrays padded with one sentinel.

    An empty range gives the neutral values, or with ``empty_is_point`` the
    element at ``a_i`` (what ``reduceat`` does).
    """
    idx = np.empty(2 * len(a), dtype=np.intp)
    idx[0::2] = a
    idx[1::2] = b
    mn = np.minimum.reduceat(pm, idx)[0::2]
    mx = np.maximum.reduceat(px, idx)[0::2]
    ss = np.add.reduceat(ps, idx)[0::2]
    if empty_is_point:
        return mn, mx, ss
    empty = b <= a
    mn[empty] = _IMAX
    mx[empty] = _IMIN
    ss[empty] = 0.0
    return mn, mx, ss


def derive_levels(mins, maxs, sumsq):
    """The base level and every coarser one, down to a single bucket."""
    levels = [(mins, maxs, sumsq)]
    while len(levels[-1][0]) > 1:
        a, b, c = levels[-1]
        m = -(-len(a) // FACTOR)
        pad = m * FACTOR - len(a)
        if pad:
            a = np.concatenate([a, np.full(pad, _IMAX, np.int16)])
            b = np.concatenate([b, np.full(pad, _IMIN, np.int16)])
            c = np.concatenate([c, np.zeros(pad)])
        levels.append(
            (
                a.reshape(m, FACTOR).min(axis=1),
                b.reshape(m, FACTOR).max(axis=1),
                c.reshape(m, FACTOR).sum(axis=1),
            )
        )
    return levels
