"""Atomic saves that keep what the file was: the one atomic writer.

A temporary file in the same folder is written, fsynced, given the old file's
owner, group, mode and extended attributes (so ACLs), then renamed over it;
a symlink is followed, so the link stays a link and its target gets the new
content.  A file the user may not write, or a read-only one (no write bit for
its owner, even for root), is not replaced unless ``force`` is given
(:class:`SaveRefused`).  A file with several hard links is written in place
after a verified backup, so every name sees the new text.

Temporaries are named ``.NAME.<pid>.<random>.tmp`` (backups ``….bak``): one
left by a save that was killed is removed by the next save of that file, or
by :func:`clean_stale_temporaries`, once its process is gone.
"""

from __future__ import annotations

import contextlib
import errno
import os
import stat
import tempfile
from pathlib import Path

from .blockfile import dump_bytes
from .stale_temporaries import clean_stale_temporaries, process_alive

__all__ = [
    "SaveRefused",
    "atomic_write",
    "save",
    "clean_stale_temporaries",
    "process_alive",
]

# temporaries of the format before the pid was in the name (tempfile's 8
# random characters) are removed when they are this old
_OLD_TEMPORARY_AGE = 3600.0


class SaveRefused(PermissionError):
    """A save refused to protect a file: it is not writable by the user, or it
    is read-only.  ``force=True`` (``--force``, the editor's "save anyway")
    replaces it.  ``path`` is the file, ``reason`` the words without the path."""

    def __init__(self, path, reason: str):
        self.path = str(path)
        self.reason = reason
        message = f"{self.path}: {reason}; use --force/save anyway to replace it"
        super().__init__(errno.EACCES, message)

    def __str__(self) -> str:
        return self.strerror or ""


def _refusal(target: Path, st: os.stat_result) -> str | None:
    """Why ``target`` may not be replaced without ``force``, or ``None``."""
    if stat.S_ISREG(st.st_mode) and not st.st_mode & stat.S_IWUSR:
        return "read-only (its owner has no write permission)"
    kwargs = {"effective_ids": True} if os.access in os.supports_effective_ids else {}
    if not os.access(target, os.W_OK, **kwargs):
        return "not writable by you"
    return None


def _umask() -> int:
    """The process's umask, read without changing it (Linux reports it in
    /proc); elsewhere by setting and restoring it, which is safe only before
    threads start, hence read once."""
    try:
        with open("/proc/self/status", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except (OSError, ValueError):
        pass
    return _UMASK_AT_IMPORT


def _read_umask_once() -> int:
    value = os.umask(0o022)
    os.umask(value)
    return value


_UMASK_AT_IMPORT = _read_umask_once()  # the main thread, at import: no other thread yet


def atomic_write(
    path, data: bytes, *, force: bool = False, mode: int | None = None, clean: bool = True
) -> None:
    """Write ``data`` to ``path`` so that readers see the old or the new file.

    Parameters
    ----------
    path : str or Path
        The file; a symlink is followed (the link stays a link).
    data : bytes
    force : bool
        Replace the file even when it is read-only or not writable by you.
    mode : int, optional
        The new file's permission bits (e.g. ``0o600`` for a private file);
        default: the old file's, or for a new file those the umask allows.
    clean : bool
        Remove the file's stale temporaries first (a folder listing); a batch
        that writes many files of one folder does it once for them all
        (:func:`~.stale_temporaries.clean_stale_temporaries_of`) and passes False.

    Raises
    ------
    SaveRefused
        Without ``force``, for a read-only file or one you may not write.
    OSError
        When writing fails; the old file is then untouched.

    Notes
    -----
    A temporary file ``.NAME.<pid>.<random>.tmp`` in the same folder is written,
    flushed and fsynced, given the old file's owner and group (when permitted:
    as root; a user keeps the group when a member of it), mode and extended
    attributes (best effort where the file system refuses), then renamed over
    it, and the folder is fsynced.  A file with several hard links is instead
    written in place after a backup (see :func:`_write_in_place`).  Stale
    temporaries of the file (their process gone) are removed first.
    """
    target = Path(os.path.realpath(path))
    folder = target.parent
    if clean:
        clean_stale_temporaries(target)
    try:
        st = os.stat(target)
    except FileNotFoundError:
        st = None
    if st is not None and not force:
        reason = _refusal(target, st)
        if reason:
            raise SaveRefused(target, reason)
    if st is not None and st.st_nlink > 1 and stat.S_ISREG(st.st_mode):
        try:
            _write_in_place(target, data)
        except PermissionError:
            if not force:
                raise
            # forced over a file we may not write: replace it (the link splits)
        else:
            _fsync_folder(folder)
            return
    if mode is None:
        mode = 0o666 & ~_umask() if st is None else stat.S_IMODE(st.st_mode)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.{os.getpid()}.", suffix=".tmp", dir=folder)
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        if st is not None:
            _keep_owner(tmp, st)
        os.chmod(tmp, mode)  # after chown, which may clear set-id bits
        if st is not None:
            _copy_xattrs(str(target), tmp)
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise
    _fsync_folder(folder)


def _keep_owner(tmp: str, st: os.stat_result) -> None:
    """Give ``tmp`` the owner and group of ``st``: both as root, the group alone
    when the user belongs to it; otherwise the user's own (as before)."""
    mine = os.stat(tmp)
    if (mine.st_uid, mine.st_gid) == (st.st_uid, st.st_gid):
        return
    try:
        os.chown(tmp, st.st_uid, st.st_gid)
    except OSError:
        with contextlib.suppress(OSError):
            os.chown(tmp, -1, st.st_gid)


def _copy_xattrs(source: str, dest: str) -> None:
    """Copy the extended attributes (ACLs are ``system.posix_acl_access``) of
    ``source`` onto ``dest``, each one best effort (a file system or a user that
    refuses one leaves it out)."""
    try:
        names = os.listxattr(source)
    except (OSError, AttributeError):  # no xattrs here (file system, platform)
        return
    for name in names:
        try:
            os.setxattr(dest, name, os.getxattr(source, name))
        except OSError:
            pass


def _write_in_place(target: Path, data: bytes) -> None:
    """Overwrite ``target`` itself (so all its hard links see ``data``): its
    bytes are first copied to a backup ``.NAME.<pid>.<random>.bak`` beside it,
    fsynced and read back; then the file is overwritten, truncated and fsynced;
    then the backup is removed.  When the overwrite fails, the old bytes are
    written back from the backup; when even that fails, the backup is kept and
    the error names it."""
    # unbuffered: a failed write leaves no bytes pending in a buffer that a
    # later seek or close would try (and fail) to write over the restored text
    with open(target, "r+b", buffering=0) as fh:  # fails early when we may not write it
        old = fh.readall()
        fd, backup = tempfile.mkstemp(
            prefix=f".{target.name}.{os.getpid()}.", suffix=".bak", dir=target.parent
        )
        try:
            with os.fdopen(fd, "wb") as bh:
                bh.write(old)
                bh.flush()
                os.fsync(bh.fileno())
            with open(backup, "rb") as bh:
                if bh.read() != old:
                    raise OSError(errno.EIO, f"the backup {backup} does not read back")
            # read-only marks it finished (see clean_stale_temporaries)
            with contextlib.suppress(OSError):
                os.chmod(backup, 0o400)
            _fsync_folder(target.parent)
        except BaseException:
            with contextlib.suppress(OSError):
                os.unlink(backup)
            raise
        try:
            _overwrite(fh, data)
        except BaseException as exc:
            try:
                _overwrite(fh, old)
            except BaseException:
                raise OSError(
                    getattr(exc, "errno", None) or errno.EIO,
                    f"{target}: the save failed half-way ({exc}); the old content is in {backup}",
                ) from exc
            os.unlink(backup)
            raise
    os.unlink(backup)


def _overwrite(fh, data: bytes) -> None:
    """Write ``data`` over the whole file of ``fh`` (raw writes, short ones
    continued), cut it to that length and fsync it."""
    fd = fh.fileno()
    view = memoryview(data)
    done = 0
    while done < len(data):
        done += os.pwrite(fd, view[done:], done)
    os.ftruncate(fd, len(data))
    os.fsync(fd)


def _fsync_folder(folder: Path) -> None:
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


def save(file, path=None, *, force: bool = False) -> Path:
    """Save a :class:`~.keyset.KeysetFile` or :class:`~.track.TrackFile`.

    Parameters
    ----------
    file : KeysetFile or TrackFile
    path : str or Path, optional
        Where to write (default: the file's own path).
    force : bool
        Replace a read-only file or one you may not write (see :func:`atomic_write`).

    Returns
    -------
    Path
        The path written, atomically (:func:`atomic_write`).

    Raises
    ------
    SaveRefused
        Without ``force``, for a read-only file or one you may not write.
    """
    path = Path(path or file.path)
    atomic_write(path, dump_bytes(file.doc), force=force)
    return path
