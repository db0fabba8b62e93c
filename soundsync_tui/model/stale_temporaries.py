"""Stale temporaries of killed saves (``.NAME.<pid>.<random>.tmp`` and
``….bak``, see :mod:`.save`): found by one listing of the folder and removed
once their process is gone.  :func:`clean_stale_temporaries` does it for one
file (every save does); :func:`clean_stale_temporaries_of` for many files with
one listing a folder (a batch writing thousands of tracks into one folder would
otherwise list it once a track)."""

from __future__ import annotations

import os
import re
import stat
import time
from pathlib import Path

_OLD_TEMPORARY_AGE = 3600.0


def process_alive(pid: int) -> bool:
    """Whether process ``pid`` (on this host) still runs: the one rule for
    stale temporaries here and stale locks and journals of the editor."""
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:  # it exists, owned by someone else
        return True
    return True


def clean_stale_temporaries(path) -> list[Path]:
    """Remove the temporaries that saves of ``path`` left behind when they were
    killed (``.NAME.<pid>.<random>.tmp`` whose process is gone; those of the
    older ``.NAME.<random>.tmp`` form when over an hour old).

    A backup of an in-place save (``….bak``) whose process is gone is removed
    when the file holds the same bytes, or when the backup was not finished (it
    is still writable and holds the start of the file: the save died writing
    it, before touching the file); otherwise (the save died while overwriting)
    it is kept: it holds the file's old content.

    Returns
    -------
    list of Path
        The backups kept (for the caller to report), usually none.  Call it when
        opening a file; every save calls it.  Never raises.
    """
    target = Path(os.path.realpath(path))
    try:
        entries = list(os.scandir(target.parent))
    except OSError:
        return []
    return _clean(target, entries)


def clean_stale_temporaries_of(paths) -> list[Path]:
    """:func:`clean_stale_temporaries` for each of ``paths``, with one listing of
    each folder (the entries are matched to the files by name).  Returns the
    backups kept, as it does; never raises."""
    folders: dict[Path, dict[str, Path]] = {}
    for path in paths:
        target = Path(os.path.realpath(path))
        folders.setdefault(target.parent, {})[target.name] = target
    kept: list[Path] = []
    for folder, targets in folders.items():
        try:
            entries = [e for e in os.scandir(folder) if e.name.startswith(".")]
        except OSError:
            continue
        of: dict[str, list[os.DirEntry]] = {}
        for entry in entries:  # .NAME.<pid>.<random>.tmp, .NAME.<random>.tmp
            parts = entry.name[1:].rsplit(".", 3)
            for name in (parts[0], ".".join(parts[:2])):
                if name in targets:
                    of.setdefault(name, []).append(entry)
        for name, found in of.items():
            kept += _clean(targets[name], found)
    return kept


def _clean(target: Path, entries) -> list[Path]:
    """Remove those of ``entries`` (of ``target``'s folder) that are stale
    temporaries of ``target``; return the backups kept."""
    name = re.escape(target.name)
    ours = re.compile(rf"\.{name}\.(\d+)\.[A-Za-z0-9_]+\.(tmp|bak)")
    older = re.compile(rf"\.{name}\.[a-z0-9_]{{8}}\.tmp")
    kept: list[Path] = []
    now = time.time()
    for entry in entries:
        if not entry.name.startswith("." + target.name + "."):
            continue
        try:
            m = ours.fullmatch(entry.name)
            if m:
                if process_alive(int(m.group(1))):
                    continue
                if m.group(2) == "bak" and not _same_bytes(entry.path, target):
                    if not (_unfinished(entry) and _is_prefix(entry.path, target)):
                        kept.append(Path(entry.path))
                        continue
                    # killed while writing the backup: the file was not touched yet
            elif not (
                older.fullmatch(entry.name)
                and now - entry.stat(follow_symlinks=False).st_mtime > _OLD_TEMPORARY_AGE
            ):
                continue
            if entry.is_file(follow_symlinks=False):
                os.unlink(entry.path)
        except (OSError, ValueError, OverflowError):
            continue
    return kept


def _unfinished(entry: os.DirEntry) -> bool:
    """A backup still writable was not finished (a finished one is made
    read-only once it reads back)."""
    return bool(entry.stat(follow_symlinks=False).st_mode & stat.S_IWUSR)


def _is_prefix(a, b) -> bool:
    """The bytes of file ``a`` begin the bytes of file ``b``."""
    try:
        with open(a, "rb") as fa, open(b, "rb") as fb:
            head = fa.read()
            return fb.read(len(head)) == head
    except OSError:
        return False


def _same_bytes(a, b) -> bool:
    try:
        with open(a, "rb") as fa, open(b, "rb") as fb:
            return fa.read() == fb.read()
    except OSError:
        return False
