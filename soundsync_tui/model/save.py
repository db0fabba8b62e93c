"""Atomic saves: a temporary file in the same folder, fsync, then replace.

The file's permissions are kept; a symlink is followed, so the link stays a
link and its target gets the new content.
"""

from __future__ import annotations

import os
import stat
import tempfile
from pathlib import Path

from .blockfile import dump_bytes


def atomic_write(path, data: bytes) -> None:
    """Write ``data`` to ``path`` atomically.

    Parameters
    ----------
    path : str or Path
        The file; a symlink is followed (the link stays a link).
    data : bytes

    Notes
    -----
    A temporary file in the same folder is written, flushed and fsynced,
    given the old file's permissions, then renamed over it: readers see the
    old or the new file, never a part.  On failure the old file is untouched.
    """
    target = Path(os.path.realpath(path))
    folder = target.parent
    try:
        mode = stat.S_IMODE(target.stat().st_mode)
    except FileNotFoundError:
        umask = os.umask(0)
        os.umask(umask)
        mode = 0o666 & ~umask
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=folder)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.chmod(tmp, mode)
        os.replace(tmp, target)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise
    try:
        dir_fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(dir_fd)
    except OSError:
        pass
    finally:
        os.close(dir_fd)


def save(file, path=None) -> Path:
    """Save a :class:`~.keyset.KeysetFile` or :class:`~.track.TrackFile`.

    Parameters
    ----------
    file : KeysetFile or TrackFile
    path : str or Path, optional
        Where to write (default: the file's own path).

    Returns
    -------
    Path
        The path written, atomically (:func:`atomic_write`).
    """
    path = Path(path or file.path)
    atomic_write(path, dump_bytes(file.doc))
    return path
