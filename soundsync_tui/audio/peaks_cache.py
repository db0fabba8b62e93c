"""The on-disk pyramid cache: a second open of the same sound is instant.

A pyramid is saved as an uncompressed ``.npz`` in the user cache folder
(``platformdirs.user_cache_dir("soundsync-tui")/peaks``), named by a hash of
the sound's absolute path, size and modification time (and the pyramid's
layout), so an edited or replaced file is summarised again.  A cache that is
missing, unreadable, stale or malformed is ignored and rebuilt; a cache folder
that cannot be written only costs the next open its speed.
"""

from __future__ import annotations

import hashlib
import io
import os
import threading
import zipfile
from collections.abc import Callable
from pathlib import Path

import numpy as np

from ..model.save import atomic_write
from .peaks import BASE, FACTOR, Pyramid, derive_levels
from .peaks_build import _reader_for, build_pyramid
from .source import SoundSource, open_sound

CACHE_VERSION = 1


def default_cache_dir() -> Path:
    """The folder where pyramids are cached."""
    import platformdirs

    return Path(platformdirs.user_cache_dir("soundsync-tui")) / "peaks"


def cache_key(path: str | os.PathLike) -> str:
    """The cache file name for ``path``: a hash of its absolute path, size and mtime."""
    p = Path(path).resolve()
    st = p.stat()
    ident = f"{p}\0{st.st_size}\0{st.st_mtime_ns}\0v{CACHE_VERSION}\0{BASE}\0{FACTOR}"
    return hashlib.sha256(ident.encode("utf-8", "surrogateescape")).hexdigest()[:32] + ".npz"


def save_pyramid(pyramid: Pyramid, file: str | os.PathLike) -> None:
    """Write ``pyramid``'s base level (coarser levels are derived on load)
    through the project's one atomic writer (:func:`~soundsync_tui.model.save.atomic_write`:
    temporary file, fsync, rename, folder fsync)."""
    file = Path(file)
    file.parent.mkdir(parents=True, exist_ok=True)
    mins, maxs, sumsq = pyramid.levels[0]
    buf = io.BytesIO()
    np.savez(
        buf,
        meta=np.array(
            [CACHE_VERSION, BASE, FACTOR, pyramid.rate, pyramid.channels, pyramid.frames],
            dtype=np.int64,
        ),
        mins=mins,
        maxs=maxs,
        sumsq=sumsq,
    )
    atomic_write(file, buf.getvalue(), force=True)  # the cache is ours to replace


def load_pyramid(file: str | os.PathLike, source: SoundSource | None = None) -> Pyramid | None:
    """Read a cached pyramid; ``None`` when it is missing, malformed or not ``source``'s."""
    try:
        with np.load(str(file), allow_pickle=False) as z:
            meta = z["meta"]
            mins, maxs, sumsq = z["mins"], z["maxs"], z["sumsq"]
    except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile):
        return None
    if meta.shape != (6,) or mins.dtype != np.int16 or maxs.dtype != np.int16:
        return None
    version, base, factor, rate, channels, frames = (int(v) for v in meta)
    if (version, base, factor) != (CACHE_VERSION, BASE, FACTOR) or frames <= 0:
        return None
    if sumsq.dtype != np.float64 or not len(mins) == len(maxs) == len(sumsq) == -(-frames // BASE):
        return None
    if source is not None and (rate, channels) != (source.rate, source.channels):
        return None
    if source is not None and frames > source.frames:
        return None
    reader = _reader_for(source) if source is not None else None
    return Pyramid(rate, channels, frames, derive_levels(mins, maxs, sumsq), reader=reader)


def load_or_build_pyramid(
    path: str | os.PathLike,
    progress: Callable[[float], object] | None = None,
    cancel: threading.Event | None = None,
    cache: bool = True,
    cache_dir: str | os.PathLike | None = None,
    source: SoundSource | None = None,
) -> Pyramid:
    """The pyramid of the sound at ``path``, from the cache when it is fresh.

    Parameters
    ----------
    path : str or PathLike
        The sound file.
    progress, cancel
        As for :func:`~soundsync_tui.audio.peaks_build.build_pyramid` (not called on a cache hit,
        except ``progress(1.0)``).
    cache : bool
        Use (read and write) the on-disk cache.
    cache_dir : path, optional
        Where to cache; defaults to :func:`default_cache_dir`.
    source : SoundSource, optional
        An already open source for ``path`` (else it is opened, and kept open
        for the pyramid's close-in reads).

    Raises
    ------
    SoundError
        When the sound cannot be opened or read.
    Cancelled
        When ``cancel`` was set during the build.
    """
    if source is None:
        source = open_sound(path)
    file = None
    if cache:
        try:
            file = Path(cache_dir) if cache_dir is not None else default_cache_dir()
            file = file / cache_key(path)
        except OSError:
            file = None
    if file is not None and file.exists():
        pyramid = load_pyramid(file, source)
        if pyramid is not None:
            if progress is not None:
                progress(1.0)
            return pyramid
    pyramid = build_pyramid(source, progress=progress, cancel=cancel)
    if file is not None:
        try:
            save_pyramid(pyramid, file)
        except OSError:
            pass  # a read-only cache folder only costs the next open its speed
    return pyramid
