"""The lock beside a track an editor has open: ``.NAME.lock`` holding the
editor's pid, host and start time as JSON, written atomically.  A second
editor on the file sees it and warns before it edits; a lock left by a dead
process on this host is taken over.  Removed on quit.  No Textual import.
"""

from __future__ import annotations

import contextlib
import json
import os
import socket
import time
from dataclasses import dataclass
from pathlib import Path

from .model.save import atomic_write, process_alive
from .model.text import shown


def lock_path(track_path) -> Path:
    """``.NAME.lock`` beside the file itself (a symlink's target: every name
    of the track finds the same lock)."""
    track = Path(os.path.realpath(track_path))
    return track.with_name(f".{track.name}.lock")


def process_start(pid: int) -> float | None:
    """When process ``pid`` started (seconds since the epoch), where the system
    says (Linux ``/proc``); None elsewhere or when it cannot be read."""
    try:
        stat_line = Path(f"/proc/{pid}/stat").read_text()
        ticks = int(stat_line.rsplit(")", 1)[1].split()[19])
        boot = next(
            float(line.split()[1])
            for line in Path("/proc/stat").read_text().splitlines()
            if line.startswith("btime ")
        )
        return boot + ticks / os.sysconf("SC_CLK_TCK")
    except (OSError, ValueError, IndexError, StopIteration):
        return None


@dataclass(frozen=True)
class Holder:
    pid: int
    host: str
    started: float

    @property
    def ours(self) -> bool:
        return self.pid == os.getpid() and self.host == socket.gethostname()

    @property
    def stale(self) -> bool:
        """Left by a process of this host that is gone, or whose pid a later
        process has now (another host's lock is never stale: its process
        cannot be seen from here)."""
        if self.host != socket.gethostname():
            return False
        if not process_alive(self.pid):
            return True
        start = process_start(self.pid)
        return start is not None and start > self.started + 2.0  # the pid was reused

    def describe(self, track_name: str) -> str:
        since = time.strftime("%H:%M", time.localtime(self.started))
        return (
            f"{shown(track_name)} is open in another editor "
            f"(pid {self.pid} on {shown(self.host)}, since {since}): edit anyway?"
        )


def read_lock(track_path) -> Holder | None:
    """The holder written in the track's lock, or None (no lock, or unreadable)."""
    try:
        data = json.loads(lock_path(track_path).read_text("utf-8"))
        return Holder(int(data["pid"]), str(data["host"]), float(data["started"]))
    except (OSError, ValueError, KeyError, TypeError):
        return None


class TrackLock:
    """This editor's claim on a track."""

    def __init__(self, track_path, started: float | None = None):
        self.track = track_path
        self.path = lock_path(track_path)
        self.started = time.time() if started is None else started
        self.held = False

    def acquire(self) -> Holder | None:
        """Write our lock unless a live editor holds it; returns that editor
        (we then do not write: it keeps its lock), else None.  A stale lock is
        taken over.  A folder we may not write is not an error (no lock)."""
        holder = read_lock(self.track)
        if holder is not None and not holder.ours and not holder.stale:
            return holder
        data = {"pid": os.getpid(), "host": socket.gethostname(), "started": self.started}
        try:
            atomic_write(self.path, json.dumps(data).encode() + b"\n", force=True)
        except OSError:
            return None
        self.held = True
        return None

    def release(self) -> None:
        """Remove the lock if it is still ours."""
        if not self.held:
            return
        self.held = False
        holder = read_lock(self.track)
        if holder is not None and holder.ours:
            with contextlib.suppress(OSError):
                self.path.unlink()
