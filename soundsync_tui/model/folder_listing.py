"""What the file picker lists and completes, as pure functions (no Textual).

:func:`read_folder` gives a folder's entries in the picker's order (folders,
then tracks, keysets and sounds by their names, then the rest), :func:`what_is`
what a track or keyset entry reads as (the one content rule of
:mod:`.sniff`), and :func:`complete` what Tab makes of a typed path.  Names
are untrusted: :meth:`Entry.label` and every message pass them through
:func:`~.text.shown`.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

from .sniff import sniff_path
from .text import shown

TRACK_SUFFIXES = (".track",)
KEYSET_SUFFIXES = (".keyset", ".ks")
SOUND_SUFFIXES = (
    ".wav",
    ".aif",
    ".aiff",
    ".aifc",
    ".flac",
    ".ogg",
    ".mp3",
    ".au",
    ".snd",
    ".caf",
    ".rf64",
    ".w64",
)
_ORDER = {"up": 0, "folder": 1, "track": 2, "keyset": 2, "sound": 2, "other": 3}


@dataclass(slots=True)
class Entry:
    """One row: ``name`` as the system gives it, ``group`` one of ``up``,
    ``folder``, ``track``, ``keyset``, ``sound``, ``other``."""

    name: str
    group: str
    link: bool = False

    @property
    def label(self) -> str:
        return shown(self.name) + ("/" if self.group in ("folder", "up") else "")


def group_of(name: str, is_dir: bool) -> str:
    if is_dir:
        return "folder"
    suffix = os.path.splitext(name)[1].lower()
    if suffix in TRACK_SUFFIXES:
        return "track"
    if suffix in KEYSET_SUFFIXES:
        return "keyset"
    if suffix in SOUND_SUFFIXES:
        return "sound"
    return "other"


def read_folder(
    folder: Path, show_all: bool = False, cancelled=lambda: False
) -> tuple[list[Entry], int]:
    """The entries of ``folder`` in the picker's order and how many are hidden
    (names starting with ``.``, files the editor does not open).  Raises
    ``OSError`` when the folder cannot be read."""
    entries, hidden = [], 0
    with os.scandir(folder) as it:
        for n, de in enumerate(it):
            if n % 512 == 0 and cancelled():
                break
            try:
                is_dir = de.is_dir()
                link = de.is_symlink()
            except OSError:
                is_dir, link = False, False
            group = group_of(de.name, is_dir)
            if not show_all and de.name.startswith(".") and de.name.endswith(".track.lock"):
                continue  # an open editor's lock (soundsync_tui/lockfile.py): not a file of yours
            if not show_all and (de.name.startswith(".") or group == "other"):
                hidden += 1
                continue
            entries.append(Entry(de.name, group, link))
    entries.sort(key=lambda e: (_ORDER[e.group], e.name.casefold(), e.name))
    if folder.parent != folder:
        entries.insert(0, Entry("..", "up"))
    return entries, hidden


def what_is(path: Path) -> str:
    """What a track or keyset file reads as, in a word or two, from its first
    4 KB only (:func:`~.sniff.sniff_path`: ``track``, ``keyset``, ``sound``,
    ``UTF-16 text``, ``binary``, ``not a file``; ``unreadable``)."""
    try:
        return sniff_path(path).short
    except (OSError, ValueError):
        return "unreadable"


def shown_path(folder: Path) -> str:
    """``folder`` to show: under the home folder as ``~/…``, made printable."""
    try:
        rel = folder.relative_to(Path.home())
    except (ValueError, RuntimeError):
        return shown(str(folder))
    return shown("~" if str(rel) == "." else f"~/{rel}")


def safe_prefix(text: str) -> str:
    """``text`` up to its first character :func:`~.text.shown` would escape
    (the path field shows what it holds as it is, so nothing else goes in it)."""
    for i, ch in enumerate(text):
        if shown(ch) != ch:
            return text[:i]
    return text


def resolve(folder: Path, typed: str) -> Path:
    """The path ``typed`` names, relative to ``folder`` (``~`` expanded)."""
    p = Path(os.path.expanduser(typed))
    if not p.is_absolute():
        p = folder / p
    return Path(os.path.normpath(p))


@dataclass(frozen=True, slots=True)
class Completion:
    """What Tab does: ``value`` the path field's new text (None: leave it),
    ``status`` a message to show (None: none), ``highlight`` the name of an
    entry of the listed folder to highlight instead."""

    value: str | None
    status: str | None = None
    highlight: str | None = None


def complete(typed: str, folder: Path) -> Completion:
    """Tab on ``typed`` in the picker showing ``folder``: the last part of the
    path completed as far as the names that start with it agree.

    A name whose common part holds a character that would be escaped on
    screen is not put into the field (the field shows its text as it is):
    when it is the only match in the listed folder, it is highlighted instead.
    Names starting with ``.`` count only when the typed part does.
    """
    head, _, prefix = typed.rpartition("/")
    rooted = bool(head) or typed.startswith("/")
    base = resolve(folder, head + "/") if rooted else folder
    try:
        with os.scandir(base) as it:
            names = [(de.name, _is_dir(de)) for de in it if de.name.startswith(prefix)]
    except OSError as exc:
        return Completion(None, f"cannot read {shown(str(base))}: {shown(exc.strerror or exc)}")
    if not prefix.startswith("."):
        names = [(n, d) for n, d in names if not n.startswith(".")]
    if not names:
        return Completion(None, "nothing starts with that")
    common = os.path.commonprefix([n for n, _ in names])
    safe = safe_prefix(common)
    completed = (head + "/" if rooted else "") + safe
    if len(names) == 1 and safe != common:
        status = "that name has control characters: pick it in the list"
        if base == folder:
            return Completion("", status, names[0][0])
        return Completion(completed, status)
    if len(names) == 1 and names[0][1]:
        return Completion(completed + "/")
    if len(names) > 1:
        listed = ", ".join(shown(n, 30) for n, _ in sorted(names)[:8])
        more = f" and {len(names) - 8} more" if len(names) > 8 else ""
        return Completion(completed, f"{len(names)} match: {listed}{more}")
    return Completion(completed)


def _is_dir(de: os.DirEntry) -> bool:
    try:
        return de.is_dir()
    except OSError:
        return False
