"""Building the pyramid: one streaming pass over a sound, on int16 blocks.

Memory stays constant (one reused ``int16`` buffer and a float32 scratch of
one block) whatever the file's length; only the summaries grow, 12 bytes per
256 frames.
"""

from __future__ import annotations

import math
import threading
from collections.abc import Callable

import numpy as np

from .peaks import BASE, FACTOR, Cancelled, Pyramid, Reader, derive_levels
from .source import SoundError

BLOCK_FRAMES = 1 << 16  # frames read per block while building (a multiple of BASE)
INITIAL_BUCKETS = 1 << 16  # base buckets allocated before the data shows how many there are


def build_pyramid(
    source,
    progress: Callable[[float], object] | None = None,
    cancel: threading.Event | None = None,
    block_frames: int = BLOCK_FRAMES,
) -> Pyramid:
    """Stream ``source`` once and build its pyramid.

    Parameters
    ----------
    source : SoundSource
        An open sound (see :func:`soundsync_tui.audio.source.open_sound`).
    progress : callable(fraction), optional
        Called with the fraction done (0 .. 1), about every 1 %, and with 1.0 at the end.
    cancel : threading.Event, optional
        When set, the build stops at the next block and raises :class:`Cancelled`.
    block_frames : int
        Frames per block read (rounded up to a multiple of :data:`BASE`).

    Returns
    -------
    Pyramid
        With ``reader`` reading from ``source``.

    Raises
    ------
    Cancelled, SoundError
    """
    ch = source.channels
    total = source.frames
    block = max(BASE, -(-int(block_frames) // BASE) * BASE)
    nbuckets = -(-total // BASE)
    # The header's length may be a lie (a FLAC can claim hundreds of hours):
    # start small and grow with the data actually read.
    cap = min(nbuckets, INITIAL_BUCKETS)
    mins = np.empty(cap, np.int16)
    maxs = np.empty(cap, np.int16)
    sumsq = np.empty(cap, np.float64)
    buf = np.empty((block, ch), np.int16)
    scratch = np.empty(block * ch, np.float32)
    ones = np.ones(BASE * ch, np.float32)
    sq_out = np.empty(block // BASE, np.float32)
    pos = 0
    reported = -1.0
    problem = None
    while pos < total:
        if cancel is not None and cancel.is_set():
            raise Cancelled(f"{source.path}: waveform cancelled")
        got, error = _read_block(source, pos, buf[: min(block, total - pos)])
        if error is not None:
            if pos + got == 0:
                raise error
            problem = f"the data stops at sample {pos + got}: {error.reason}"
        if got <= 0:
            break  # the data ends before the header said (a truncated file)
        j = pos // BASE
        full = got // BASE
        if j + full + 1 > len(mins):
            cap = min(nbuckets, max(2 * len(mins), j + full + 1))
            mins, maxs, sumsq = (_grown(a, cap) for a in (mins, maxs, sumsq))
        if full:
            v = buf[: full * BASE].reshape(full, BASE * ch)
            v.min(axis=1, out=mins[j : j + full])
            v.max(axis=1, out=maxs[j : j + full])
            f = scratch[: v.size].reshape(v.shape)
            np.square(v, out=f, dtype=np.float32)  # int16 -> float32 squares in one pass
            np.matmul(f, ones, out=sq_out[:full])
            sumsq[j : j + full] = sq_out[:full]
        tail = got - full * BASE
        if tail:
            t = buf[full * BASE : got]
            mins[j + full] = t.min()
            maxs[j + full] = t.max()
            sumsq[j + full] = np.square(t, dtype=np.float64).sum()
        pos += got
        if got < block or error is not None:
            break
        if progress is not None and pos / total - reported >= 0.01:
            reported = pos / total
            progress(min(1.0, reported))
    used = -(-pos // BASE)
    if used == 0:
        raise SoundError(source.path, "contains no readable samples")
    levels = derive_levels(mins[:used].copy(), maxs[:used].copy(), sumsq[:used].copy())
    if progress is not None:
        progress(1.0)
    pyramid = Pyramid(source.rate, ch, pos, levels, reader=_reader_for(source))
    pyramid.problem = problem
    return pyramid


def _read_block(source, pos: int, out: np.ndarray):
    """Fill ``out`` from ``pos``: ``(frames read, SoundError or None)``.

    When the whole block cannot be decoded (a FLAC whose header claims more
    than it holds fails instead of reading short), read it in small pieces
    up to the first one that fails.
    """
    try:
        return source.read_into(pos, out), None
    except SoundError:
        pass
    got = 0
    piece = BASE * 16
    while got < len(out):
        try:
            n = source.read_into(pos + got, out[got : got + piece])
        except SoundError as exc:
            return got, exc
        got += n
        if n < min(piece, len(out) - got + n):
            break
    return got, None


def _grown(a: np.ndarray, size: int) -> np.ndarray:
    out = np.empty(size, a.dtype)
    out[: len(a)] = a
    return out


def _reader_for(source) -> Reader:
    """A reader over ``source`` that reuses one buffer (its result is valid until the next call)."""
    work = [np.empty((0, source.channels), np.int16)]

    def read(start: int, end: int) -> np.ndarray:
        n = max(0, min(end, source.frames) - max(0, start))
        if len(work[0]) < n:
            work[0] = np.empty((max(n, 1 << 16), source.channels), np.int16)
        got = source.read_into(max(0, start), work[0][:n]) if n else 0
        return work[0][:got]

    return read


def level_count(frames: int) -> int:
    """How many levels a sound of ``frames`` frames has."""
    nb = max(1, -(-frames // BASE))
    return 1 + (math.ceil(math.log(nb, FACTOR) - 1e-12) if nb > 1 else 0)
