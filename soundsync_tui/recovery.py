"""Recovery copies: when the SSH link drops (SIGHUP) or the editor is
terminated with unsaved edits, the track is written to the user state folder;
the next start on that file offers to restore it.  No Textual import."""

from __future__ import annotations

import contextlib
import hashlib
import os
import signal
from pathlib import Path

from .model.blockfile import dump_bytes
from .model.save import atomic_write


def recovery_dir() -> Path:
    from platformdirs import user_state_dir

    return Path(os.environ.get("SOUNDSYNC_TUI_STATE") or user_state_dir("soundsync-tui")) / "recovery"


def recovery_file(track_path: str) -> Path:
    key = hashlib.sha256(os.path.abspath(track_path).encode("utf-8", "surrogateescape")).hexdigest()
    return recovery_dir() / f"{key[:24]}.track"


class Recovery:
    def __init__(self, track_path: str):
        self.path = recovery_file(track_path)
        self.session = None

    @classmethod
    def for_session(cls, session) -> Recovery:
        return cls(session.track.path)

    def pending(self) -> bytes | None:
        try:
            return self.path.read_bytes()
        except OSError:
            return None

    def when(self) -> str:
        import time

        try:
            return time.strftime("%Y-%m-%d %H:%M", time.localtime(self.path.stat().st_mtime))
        except OSError:
            return "earlier"

    def write(self, session) -> Path | None:
        if not session.dirty:
            return None
        self.path.parent.mkdir(parents=True, exist_ok=True)
        atomic_write(self.path, dump_bytes(session.track.doc))
        return self.path

    def discard(self) -> None:
        with contextlib.suppress(OSError):
            self.path.unlink()

    def changed(self, session) -> None:
        self.session = session

    def saved(self, session) -> None:
        self.discard()

    @contextlib.contextmanager
    def guard(self, session):
        """Write a recovery copy on SIGHUP/SIGTERM while ``session`` has unsaved edits."""
        self.session = session
        old = {}

        def handler(signum, frame):
            try:
                self.write(self.session)
            finally:
                signal.signal(signum, old.get(signum, signal.SIG_DFL))
                os.kill(os.getpid(), signum)

        for sig in (signal.SIGHUP, signal.SIGTERM):
            try:
                old[sig] = signal.signal(sig, handler)
            except (ValueError, OSError):
                pass
        try:
            yield self
        finally:
            for sig, h in old.items():
                with contextlib.suppress(ValueError, OSError):
                    signal.signal(sig, h)
