"""Changes behind the editor's back: what a file was when the editor loaded
or last saved it (its content hash, and its stat to skip hashing when nothing
moved), and whether it is still that.  No Textual import."""

from __future__ import annotations

import hashlib
import os
import stat
from dataclasses import dataclass

CHANGED, DELETED = "changed", "deleted"


def digest(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


@dataclass(frozen=True)
class DiskState:
    """A file as the editor last saw it (``digest`` None: it did not exist)."""

    path: str
    digest: str | None
    signature: tuple | None = None  # (device, inode, size, mtime_ns)
    mode: int | None = None

    @classmethod
    def of(cls, path) -> DiskState:
        """The file as it is now (a file that cannot be read counts as absent)."""
        try:
            return cls.read(path)[0]
        except OSError:
            return cls(str(path), None)

    @classmethod
    def read(cls, path) -> tuple[DiskState, bytes]:
        """The file's state and its bytes, read at once (raises ``OSError``)."""
        with open(path, "rb") as fh:
            st = os.fstat(fh.fileno())
            data = fh.read()
        return cls(str(path), digest(data), _signature(st), stat.S_IMODE(st.st_mode)), data

    def change(self) -> tuple[str | None, DiskState]:
        """``(CHANGED | DELETED | None, the file now)``: None when the content is
        what was seen (a touch without a change is not a change)."""
        if self.digest is None:
            return None, self
        try:
            st = os.stat(self.path)
        except FileNotFoundError:
            return DELETED, DiskState(self.path, None)
        except OSError:
            return None, self
        if _signature(st) == self.signature:
            return None, self
        now = DiskState.of(self.path)
        if now.digest is None:
            return DELETED, now
        return (None if now.digest == self.digest else CHANGED), now


def _signature(st: os.stat_result) -> tuple:
    return (st.st_dev, st.st_ino, st.st_size, st.st_mtime_ns)
