"""The edit journal: each editor's unsaved edits, one JSON line per edit (its
:class:`~soundsync_tui.editlog.Hunk`), appended and fsynced as the edit is
made, so a ``kill -9`` loses nothing that reached the editor.  No Textual
import.

The line is written on the editing thread, as the edit is made (in the
kernel then: a ``kill -9`` right after keeps it); its ``fsync`` (on the disk
then: a power cut keeps it) runs in the journal's own thread right after, so
that a key does not wait for the disk (one fsync may cover the lines written
while it ran).  An fsync that failed is raised by the next write (after that line is written).

One journal per editor instance, in the recovery folder (mode 0700, files
0600): ``KEY.PID.STARTMS.journal``, KEY from the track's absolute path.  Its
first line names the track, the editor (pid, host, start time) and the hash
of the file the edits were made on (``base``); then ``add`` lines (a hunk)
and ``pop`` lines (an undo of the last hunk); a ``base`` line starts over on
a new base (after a reload).  It is removed when the track is saved and on a
clean quit; the next start on that file offers the journals of editors that
are gone (:func:`journals_for`).
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import socket
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

from .editlog import Hunk
from .model.save import process_alive

SUFFIX = ".journal"


def private_dir(folder: Path) -> Path:
    """``folder``, made if needed, readable only by its owner."""
    folder.mkdir(parents=True, exist_ok=True, mode=0o700)
    with contextlib.suppress(OSError):
        if folder.stat().st_mode & 0o077:
            folder.chmod(0o700)
    return folder


def track_key(track_path: str) -> str:
    raw = os.path.abspath(track_path).encode("utf-8", "surrogateescape")
    return hashlib.sha256(raw).hexdigest()[:24]


class Journal:
    """This editor's journal of one track (written from the first edit on)."""

    def __init__(self, folder: Path, track_path: str, base: str | None, started: float):
        self.folder, self.track_path, self.base, self.started = folder, track_path, base, started
        self.path = folder / (
            f"{track_key(track_path)}.{os.getpid()}.{int(started * 1000)}{SUFFIX}"
        )
        self._fd: int | None = None
        # the fsync thread: writes made / fsynced, the error of a failed fsync
        self._cond = threading.Condition()
        self._written = self._synced = 0
        self._error: OSError | None = None
        self._syncing = False  # an fsync of the descriptor is running
        self._thread: threading.Thread | None = None
        self._opened = 0  # which opening of the file the thread serves

    def _write(self, records: list[dict]) -> None:
        if self._fd is None:
            private_dir(self.folder)
            self._fd = os.open(self.path, os.O_WRONLY | os.O_CREAT | os.O_APPEND, 0o600)
            os.fchmod(self._fd, 0o600)
            records = [self._header(), *records]
        data = "".join(json.dumps(r) + "\n" for r in records).encode()
        os.write(self._fd, data)  # one write: a reader sees whole lines
        with self._cond:
            self._written += 1
            if self._thread is None:
                self._opened += 1
                self._thread = threading.Thread(
                    target=self._sync_loop,
                    args=(self._fd, self._opened),
                    name="journal-fsync",
                    daemon=True,
                )
                self._thread.start()
            self._cond.notify_all()
            error, self._error = self._error, None
        if error is not None:
            raise error  # an earlier line may not be on the disk (this one is written)

    def _sync_loop(self, fd: int, opened: int) -> None:
        """fsync ``fd`` after each write, until the journal is closed."""
        cond = self._cond
        while True:
            with cond:
                while self._synced == self._written and self._opened == opened:
                    cond.wait()
                if self._opened != opened:  # closed (the number may be another file's now)
                    return
                target, self._syncing = self._written, True
            try:
                os.fsync(fd)
                error = None
            except OSError as exc:
                error = exc
            with cond:
                self._syncing = False
                self._synced = target
                if error is not None:
                    self._error = error
                cond.notify_all()

    def synced(self, timeout: float | None = None) -> bool:
        """Wait until every line written is fsynced (True), at most ``timeout`` s."""
        with self._cond:
            return self._cond.wait_for(lambda: self._synced == self._written, timeout)

    def _header(self) -> dict:
        return {
            "journal": 1,
            "track": os.path.abspath(self.track_path),
            "pid": os.getpid(),
            "host": socket.gethostname(),
            "started": self.started,
            "base": self.base,
        }

    def added(self, hunk: Hunk) -> None:
        self._write([{"op": "add", **hunk.to_json()}])

    def popped(self) -> None:
        self._write([{"op": "pop"}])

    def rebase(self, base: str | None, hunks: list[Hunk]) -> None:
        """The edits now stand on another version of the file (a reload)."""
        self.base = base
        if not hunks:
            self.remove()
            return
        self._write([{"op": "base", "base": base}, *({"op": "add", **h.to_json()} for h in hunks)])

    def remove(self) -> None:
        """Saved (or quit): the journal is gone; the next edit starts a new one."""
        if self._fd is not None:
            with self._cond:  # the fsync thread stops; a running fsync ends first
                fd, self._fd, self._thread = self._fd, None, None
                self._opened += 1
                self._cond.notify_all()
                self._cond.wait_for(lambda: not self._syncing)
                self._synced, self._error = self._written, None  # the file is gone
            with contextlib.suppress(OSError):
                os.close(fd)
        with contextlib.suppress(OSError):
            self.path.unlink()


@dataclass
class Found:
    """A journal left by another editor of the same file."""

    path: Path
    pid: int
    host: str
    started: float
    stopped: float  # the time of its last write
    base: str | None
    hunks: list[Hunk] = field(default_factory=list)

    def describe(self, track_name: str) -> str:
        from .model.text import shown

        n = len(self.hunks)
        when = time.strftime("%H:%M", time.localtime(self.stopped))
        labels = [shown(h.label, 40) for h in self.hunks[-3:]]
        last = ("…, " if n > 3 else "") + ", ".join(labels)
        return (
            f"{n} unsaved edit{'s' if n != 1 else ''} of {shown(track_name)} from an editor that "
            f"stopped at {when} (pid {self.pid}; {last}): restore?"
        )


def read_journal(path: Path) -> Found | None:
    try:
        text = path.read_text("utf-8")
        mtime = path.stat().st_mtime
    except (OSError, UnicodeDecodeError):
        return None
    lines = text.split("\n")
    try:
        head = json.loads(lines[0])
        found = Found(
            path, int(head["pid"]), str(head["host"]), float(head["started"]), mtime, head["base"]
        )
    except (ValueError, KeyError, TypeError):
        return None
    for line in lines[1:]:
        try:
            rec = json.loads(line)
            op = rec["op"]
            if op == "add":
                found.hunks.append(Hunk.from_json(rec))
            elif op == "pop" and found.hunks:
                found.hunks.pop()
            elif op == "base":
                found.base, found.hunks = rec["base"], []
        except (ValueError, KeyError, TypeError):
            break  # a line cut short by the kill: the edits before it stand
    return found


def journals_for(folder: Path, track_path: str) -> list[Found]:
    """The journals of ``track_path`` left by editors that are gone (of this
    host; not this editor's own), oldest first; empty ones are removed."""
    out = []
    here = socket.gethostname()
    for path in sorted(folder.glob(f"{track_key(track_path)}.*{SUFFIX}")):
        found = read_journal(path)
        if found is None or found.host != here or process_alive(found.pid):
            continue
        if not found.hunks:
            with contextlib.suppress(OSError):
                path.unlink()
            continue
        out.append(found)
    return sorted(out, key=lambda f: f.stopped)
