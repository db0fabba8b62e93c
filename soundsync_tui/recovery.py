"""Recovery copies of unsaved edits, in the user state folder; the next start
on that file offers to restore them.  No Textual import.

A copy is written

* a few seconds after the edits stop (:data:`IDLE_DELAY`), and at least every
  :data:`LONGEST_DELAY` seconds during continuous editing: the editor asks
  :meth:`Recovery.changed` after each edit and gets a delay back, takes the
  bytes with :meth:`Recovery.take` on its own thread when the delay is over,
  and writes them with :meth:`Recovery.write_taken` in a worker thread;
* when the SSH link drops (SIGHUP) or the editor is terminated (SIGTERM),
  from the signal handler (:meth:`Recovery.guard`).

It is removed when the track is saved (this run's copy only), when the edits
are undone back to the saved state, when another file is opened, and on a
clean quit.  kill -9 leaves the
last periodic copy, and the edit journal (journal.py), which has every edit.
Copies are private: mode 0600 in a 0700 folder."""

from __future__ import annotations

import contextlib
import hashlib
import os
import signal
import threading
import time
from pathlib import Path

from .model.blockfile import dump_bytes
from .model.save import atomic_write

IDLE_DELAY = 5.0  # seconds after the last edit
LONGEST_DELAY = 30.0  # seconds from the first unwritten edit, however fast the keys come


def recovery_dir() -> Path:
    from platformdirs import user_state_dir

    return (
        Path(os.environ.get("SOUNDSYNC_TUI_STATE") or user_state_dir("soundsync-tui")) / "recovery"
    )


def recovery_file(track_path: str) -> Path:
    key = hashlib.sha256(os.path.abspath(track_path).encode("utf-8", "surrogateescape")).hexdigest()
    return recovery_dir() / f"{key[:24]}.track"


class Recovery:
    def __init__(
        self,
        track_path: str,
        *,
        idle: float = IDLE_DELAY,
        longest: float = LONGEST_DELAY,
        clock=time.monotonic,
    ):
        self._track_path = track_path
        self.session = None
        self.idle, self.longest, self.clock = idle, longest, clock
        self.on_term = None  # set by the running app: ask it to exit (from the signal handler)
        self.on_signal = None  # set by the services: the editor ends (its lock is removed)
        self.on_discard = None  # set by the services: journals holding the same edits go too
        self.on_take = None  # set by the services: the copy's bytes checked against the journal
        self._first_unwritten: float | None = None  # clock time of the oldest edit not in the copy
        self._generation = 0  # bumped by discard: a write taken before it is dropped
        self._taken = self._stored = 0  # numbers of copies taken / last written (in order)
        self._written: set[Path] = set()  # copies this run wrote (not an earlier run's)
        self._closed = False
        self._lock = threading.RLock()

    @classmethod
    def for_session(cls, session, **kw) -> Recovery:
        rec = cls(session.track.path, **kw)
        rec.session = session
        return rec

    @property
    def path(self) -> Path:
        """Keyed by the track's path as it is now (save-as moves it)."""
        return recovery_file(
            self.session.track.path if self.session is not None else self._track_path
        )

    def pending(self) -> bytes | None:
        try:
            return self.path.read_bytes()
        except OSError:
            return None

    def when(self) -> str:
        try:
            return time.strftime("%Y-%m-%d %H:%M", time.localtime(self.path.stat().st_mtime))
        except OSError:
            return "earlier"

    # -- periodic copies --------------------------------------------------------------
    def changed(self, session) -> float | None:
        """After an edit (on the editing thread): the seconds until a copy is due,
        or None when none is (no unsaved edits: this run's copy is removed)."""
        self.session = session
        if self._closed:
            return None
        if not session.dirty:
            self._first_unwritten = None
            if self._written:
                self.discard()
            return None
        now = self.clock()
        if self._first_unwritten is None:
            self._first_unwritten = now
        return max(0.0, min(now + self.idle, self._first_unwritten + self.longest) - now)

    def take(self, session=None, *, check: bool = True):
        """The copy to write, taken on the editing thread (the document is not read
        by another thread while it may change), or None when there is nothing to write.
        ``check``: :attr:`on_take` sees the bytes (not from a signal handler, which
        may have stopped the editing thread in the middle of journaling an edit)."""
        session = session or self.session
        if session is None or self._closed or not session.dirty:
            return None
        self._first_unwritten = None
        self._taken += 1
        data = dump_bytes(session.track.doc)
        if check and self.on_take is not None:
            self.on_take(data)
        return self.path, data, self._generation, self._taken

    def write_taken(self, taken) -> Path | None:
        """Write what :meth:`take` returned (any thread), unless the copy was
        discarded since (saved, undone, quit) or a later copy was written first."""
        path, data, generation, number = taken
        with self._lock:
            if generation != self._generation or self._closed or number <= self._stored:
                return None
            from .journal import private_dir  # (json: not needed for the first frame)

            private_dir(path.parent)
            # private from its first byte: the temporary is made 0600 before the rename,
            # so the copy never exists empty or readable by others
            atomic_write(path, data, mode=0o600)
            self._stored = number
            self._written.add(path)
            return path

    # -- now ----------------------------------------------------------------------
    def write(self, session) -> Path | None:
        """Write the copy now (signal handlers, tests)."""
        with self._lock:
            taken = self.take(session, check=False)
            return self.write_taken(taken) if taken is not None else None

    def discard(self) -> None:
        """The copy is given up (undone to the saved state, or the user said
        so): removed, and :attr:`on_discard` told what it held."""
        data = self.pending()
        with self._lock:
            self._generation += 1
            self._first_unwritten = None
            for path in {self.path, *self._written}:
                with contextlib.suppress(OSError):
                    path.unlink()
            self._written.clear()
        if data is not None and self.on_discard is not None:
            with contextlib.suppress(Exception):
                self.on_discard(data)

    def restored(self) -> None:
        """The pending copy was restored into this run: it is this run's copy now."""
        self._written.add(self.path)

    def saved(self, session) -> None:
        """Saved: this run's copies go (another editor's copy of the file stays:
        its edits are not in this save)."""
        self.session = session
        self.left()

    def left(self) -> None:
        """This run's copies go and a write taken before is dropped: saved, or
        another file opened (the edits saved, or discarded)."""
        with self._lock:
            self._generation += 1
            self._first_unwritten = None
            for path in self._written:
                with contextlib.suppress(OSError):
                    path.unlink()
            self._written.clear()

    def quit(self) -> None:
        """A clean quit: this run's copy is removed, none is written after.  A copy
        left by an earlier run that the user did not restore is kept."""
        with self._lock:
            self._closed = True
            self._generation += 1
            for path in self._written:
                with contextlib.suppress(OSError):
                    path.unlink()
            self._written.clear()

    # -- signals ------------------------------------------------------------------
    @contextlib.contextmanager
    def guard(self, session):
        """Write a recovery copy on SIGHUP/SIGTERM while ``session`` has unsaved edits.

        SIGHUP (the terminal is gone) then ends the process at once.  SIGTERM asks
        the running app to exit through :attr:`on_term` (so the terminal modes are
        restored) and is re-raised once the app has returned; without a running
        app, or on a second SIGTERM, the process ends at once."""
        if self.session is None:
            self.session = session
        old = {}
        terminated = []

        def die(signum):
            signal.signal(signum, old.get(signum, signal.SIG_DFL))
            os.kill(os.getpid(), signum)

        def handler(signum, frame):
            try:
                self.write(self.session)
            except Exception:  # dying anyway; the copy is best effort
                pass
            try:
                if self.on_signal is not None:
                    self.on_signal()
            except Exception:
                pass
            if signum == signal.SIGTERM and not terminated and self.on_term is not None:
                terminated.append(signum)
                try:
                    self.on_term()
                    return
                except Exception:  # the app is gone: end as before
                    pass
            die(signum)

        for sig in (signal.SIGHUP, signal.SIGTERM):
            try:
                old[sig] = signal.signal(sig, handler)
            except (ValueError, OSError):
                pass
        try:
            yield self
        finally:
            self.on_term = None
            for sig, h in old.items():
                with contextlib.suppress(ValueError, OSError):
                    signal.signal(sig, h)
            if terminated:
                die(terminated[0])
