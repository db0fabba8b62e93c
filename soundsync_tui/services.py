"""What the editor holds besides its session, and what it does with files:
save (the save policy), open another file, jump to a problem's line.  Built
by :func:`soundsync_tui.loading.load_session`; the editor screen calls these
methods and redraws.  No Textual import.

The save policy
---------------
A track made in the editor (a keyset or a sound was opened, or nothing) gets
a proposed name when it is made: the first free one of ``STEM.track``,
``STEM-2.track``, ``STEM-3.track`` … in its folder (:func:`free_track_path`).
Saving it never overwrites a file: when the proposed name was taken since
(or the track had no name at all, ``new`` in the current folder), the save
goes to the next free name, claimed with an exclusive create
(:func:`claim_free_track_path`), and the message names it.  A track that was
opened from a file is saved over that file (atomically).
"""

from __future__ import annotations

import contextlib
import itertools
import os
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path

from .external import CHANGED, DELETED
from .keeper import Keeper
from .model.save import SaveRefused
from .model.text import shown
from .session import Session
from .viewport import Viewport

TRACK_SUFFIX = ".track"


# -- free names ---------------------------------------------------------------------
def track_names(folder: Path, stem: str = "new") -> Iterator[Path]:
    """The names a new track may get, in order: ``stem.track``, ``stem-2.track``, …"""
    folder = Path(folder)
    yield folder / f"{stem}{TRACK_SUFFIX}"
    n = 2
    while True:
        yield folder / f"{stem}-{n}{TRACK_SUFFIX}"
        n += 1


def free_track_path(folder: Path, stem: str = "new") -> Path:
    """The first of :func:`track_names` that no file (or link) has."""
    return next(p for p in track_names(folder, stem) if not os.path.lexists(p))


def claim_free_track_path(folder: Path, stem: str = "new", first: Path | None = None) -> Path:
    """``first`` if no file has it, else the first of :func:`track_names` that no
    file has: created empty with an exclusive create, so that no other writer
    takes it between the choice and the save (which replaces it)."""
    candidates = track_names(folder, stem)
    if first is not None:
        candidates = itertools.chain([Path(first)], candidates)
    for path in candidates:
        try:
            fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666)
        except FileExistsError:
            continue
        os.close(fd)
        return path
    raise AssertionError("unreachable")  # track_names never ends


class LoadError(Exception):
    """A file that cannot be opened (the message names it and why)."""


# -- the services -----------------------------------------------------------------
@dataclass
class Services:
    session: Session
    player: object | None = None
    player_factory: object | None = None
    sound_path: Path | None = None
    sound_problem: str | None = None
    ascii_only: bool = False
    verbose: bool = False
    images: bool = True
    graphics: str = "cells"  # or "sixel" / "kitty", chosen before the app starts
    viewport: Viewport = field(default=None)
    keymap_file: Path | None = None
    recovery: object | None = None
    fps_question: tuple[float, float] | None = None  # (file's fps, -fps asked)
    # a new track's name stem (its free name is found again on save if taken)
    new_stem: str = "new"
    # opens another file with this run's options (set by loading.load_session)
    opener: Callable[[str], Services] | None = None
    # when this editor started (its lock and journal say so)
    started: float = field(default_factory=time.time)

    def __post_init__(self):
        if self.viewport is None:
            self.viewport = Viewport(80, self.session.length)
        # the files as loaded, the edit log, the journal and the lock (keeper.py)
        self.keeper = Keeper(self.session, self.started)
        # why the last save stopped to ask: CHANGED (the file changed on disk) or
        # "refused" (a read-only file: SaveRefused); None when it did not
        self.conflict: str | None = None

    # -- recovery copies and the journal -----------------------------------------------
    def on_change(self) -> float | None:
        """After an edit: the edit goes into the log and journal; the seconds
        until the recovery copy is due (None: none is)."""
        if self.recovery is not None and self.keeper.journal_folder is None:
            from .recovery import recovery_dir

            self.keeper.journal_folder = recovery_dir()
        problem = self.keeper.record()
        if problem:
            self.session.message = problem
        if self.recovery is None:
            return None
        self.recovery.on_take = self._check_copy
        return self.recovery.changed(self.session)

    def _check_copy(self, data: bytes) -> None:
        """The recovery copy's bytes (the whole dump) against the edit log's text."""
        problem = self.keeper.verify(data)
        if problem:
            self.session.message = problem

    def quitting(self) -> None:
        """A clean quit (saved, or unsaved edits given up): no recovery copy or
        journal kept, the lock removed."""
        self.keeper.close()
        if self.recovery is not None:
            self.recovery.quit()

    def pending_journals(self):
        """The journals of this track left by editors that are gone, with edits
        this editor does not have (see :meth:`Keeper.pending_journals`)."""
        if self.recovery is None:
            return []
        if self.keeper.journal_folder is None:
            from .recovery import recovery_dir

            self.keeper.journal_folder = recovery_dir()
        return self.keeper.pending_journals(self.recovery.pending())

    def restore_journal(self, found) -> None:
        n, lost = self.keeper.restore_journal(found)
        msg = f"restored {n} edit{'s' if n != 1 else ''} of the journal (not saved yet)"
        self.session.message = msg + (f"; not restored: {', '.join(lost)}" if lost else "")

    # -- changes behind the editor's back ------------------------------------------------
    def disk_changed(self) -> str | None:
        """CHANGED / DELETED when the track (or a keyset file a save would write)
        is no longer what this editor loaded or saved."""
        return self.keeper.change()

    def compare(self) -> str:
        return self.keeper.compare()

    def reload(self) -> bool:
        """Read the track again from disk and re-apply this editor's edits on it
        (the editor screen is then rebuilt); the message names the conflicts."""
        got = self.keeper.reload()
        if isinstance(got, str):
            self.session.message = got
            return False
        n, lost = got
        name = shown(os.path.basename(self.session.track.path))
        msg = f"reloaded {name}: {n} of your edits re-applied"
        self.session.message = msg + (
            f"; not re-applied (conflict): {', '.join(lost)}" if lost else ""
        )
        return True

    def claim_lock(self):
        """Lock the track: the other live editor holding it (a lockfile.Holder), if any."""
        if self.recovery is not None:  # SIGHUP/SIGTERM: this editor ends, its lock goes
            self.recovery.on_signal = self.keeper.release_lock
            self.recovery.on_discard = self.keeper.forget_journals_like
        return self.keeper.claim_lock()

    # -- save --------------------------------------------------------------------
    def _proposed(self) -> Path | None:
        """A new track's proposed name (None: the track has a file of its own)."""
        s = self.session
        if s.track.path.startswith("<"):  # no name at all
            return Path.cwd() / f"{self.new_stem}{TRACK_SUFFIX}"
        return Path(s.track.path) if s.track_is_new else None

    def save(self, *, overwrite: bool = False, force: bool = False) -> bool:
        """Save the track (and the keyset file when it changed) by the save
        policy; :attr:`Session.message` says where, or why not.

        A file changed on disk since it was loaded or saved is not replaced
        unless ``overwrite`` (:attr:`conflict` is then CHANGED); one deleted
        is written again with its mode; a read-only one only with ``force``
        (:attr:`conflict` is then ``"refused"``)."""
        s = self.session
        self.conflict = None
        proposed = self._proposed()
        claimed = None
        recreate = None
        if proposed is None:
            change = self.keeper.change()
            if change == CHANGED and not overwrite:
                self.conflict = CHANGED
                s.message = (
                    f"{shown(os.path.basename(s.track.path))} changed on disk since it was "
                    "opened: not saved"
                )
                return False
            if change == DELETED:
                recreate = self.keeper.disk.mode
        try:
            if proposed is not None:
                claimed = claim_free_track_path(proposed.parent, self.new_stem, proposed)
            target = s.save(claimed, force=force)
            if recreate is not None:
                os.chmod(target, recreate)
                s.message = f"saved {shown(target.name)} again (it was deleted)"
        except SaveRefused as exc:
            self.conflict = "refused"
            s.message = f"not saved: {shown(exc)}"
            return False
        except OSError as exc:
            if claimed is not None:
                with contextlib.suppress(OSError):
                    if claimed.stat().st_size == 0:  # still only the claim
                        claimed.unlink()
            s.message = f"cannot save: {shown(exc)}"
            return False
        if claimed is not None and claimed != proposed:
            s.message = (
                f"saved {shown(claimed.name)} ({shown(proposed.name)} exists: left as it is)"
            )
        self.keeper.saved()
        if self.recovery is not None:
            self.recovery.saved(s)
        return True

    # -- open --------------------------------------------------------------------
    def open_path(self, path: str, *, discard: bool = False) -> Services | None:
        """The services for editing ``path`` instead, with this run's options and
        recovery keeper; None when it cannot be opened or there are unsaved
        changes not to be discarded (:attr:`Session.message` says which)."""
        if self.opener is None:
            self.session.message = "cannot open another file here"
            return None
        try:
            services = self.opener(path)
        except LoadError as exc:
            self.session.message = str(exc)
            return None
        if self.session.dirty and not discard:
            self.session.message = "save first: there are unsaved changes"
            return None
        services.graphics = self.graphics
        services.keymap_file = self.keymap_file
        services.started = services.keeper.started = self.started  # the same editor
        self.keeper.close()  # its lock and journal: the new file gets its own
        if self.recovery is not None:  # the same copy keeper follows the opened track
            self.recovery.left()  # the old track's copies: saved or discarded edits
            self.recovery.session = services.session
            services.recovery = self.recovery
        return services

    # -- problems ----------------------------------------------------------------
    def jump_to(self, diagnostic) -> None:
        """Put the playhead on the event or mark of a problem's line (when the
        problem is in the track) and show the problem."""
        s = self.session
        s.jump_to_line(diagnostic.path, diagnostic.line)
        s.message = shown(str(diagnostic))
