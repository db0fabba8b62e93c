"""The editor's hold on its files (for :class:`~soundsync_tui.services.Services`):
what the track and keyset file were when loaded or last saved (to see changes
behind the editor's back), the edit log since then (to re-apply the edits on
a reloaded file), this editor's journal of them (to survive a kill) and its
lock beside the track (to warn a second editor).  No Textual import."""

from __future__ import annotations

import contextlib
from pathlib import Path
from typing import TYPE_CHECKING

from .editlog import EditLog, Hunk, as_bytes, as_text, replay, split_lines, unified_diff
from .external import CHANGED, DELETED, DiskState
from .model.blockfile import dump_bytes
from .model.text import shown
from .tracktext import TrackText

if TYPE_CHECKING:  # the journal and lock (and json) are imported when first used
    from .journal import Found, Journal
    from .lockfile import Holder, TrackLock


def _named(path: str) -> bool:
    return not str(path).startswith("<")


class Keeper:
    def __init__(self, session, started: float):
        self.session = session
        self.started = started
        self.journal_folder: Path | None = None  # set when recovery is on: journals are kept
        self.journal: Journal | None = None
        self.lock: TrackLock | None = None
        self.declined: set[Path] = set()  # journals the user said "not now" to
        self.tracked = TrackText(session)  # the text, edit by edit (not dumped whole)
        self.watch()

    # -- what the files were ---------------------------------------------------------
    def watch(self) -> None:
        """The files as they are now are the editor's (loaded, saved)."""
        s = self.session
        path = s.track.path
        self.disk = DiskState.of(path) if _named(path) and not s.track_is_new else None
        ks = s.keysets
        self.keyset_disk = DiskState.of(ks.path) if ks is not None and _named(ks.path) else None
        self.log = EditLog(self.text())

    def text(self) -> str:
        """The track's text as a save would write it."""
        return self.tracked.text()

    def change(self) -> str | None:
        """CHANGED when the track (or the keyset file a save would write) differs
        from what the editor loaded or saved, DELETED when the track is gone."""
        kind = None
        if self.disk is not None:
            kind, now = self.disk.change()
            if kind is None:
                self.disk = now
        if kind is None and self.keyset_disk is not None and self.session.keysets_dirty:
            k, now = self.keyset_disk.change()
            if k == CHANGED:
                kind = CHANGED
            elif k is None:
                self.keyset_disk = now
        return kind

    def deleted_mode(self) -> int | None:
        """The mode the track had, when it was deleted since (a save recreates it)."""
        if self.disk is None or self.disk.digest is None:
            return None
        kind, _ = self.disk.change()
        return self.disk.mode if kind == DELETED else None

    def compare(self) -> str:
        """The unified diff of each file on disk against what a save would write."""
        s = self.session
        files = [(s.track.path, dump_bytes(s.track.doc))]
        if s.keysets is not None and s.keysets_dirty:
            files.append((s.keysets.path, dump_bytes(s.keysets.doc)))
        out = []
        for path, ours in files:
            try:
                disk = Path(path).read_bytes()
            except OSError:
                disk = b""
            out.append(unified_diff(as_text(disk), as_text(ours), Path(path).name))
        return "".join(out) or "(no difference)"

    # -- the edit log and journal -----------------------------------------------------
    def record(self, label: str | None = None) -> str | None:
        """After a change of the document: log (and journal) its effect.  Returns
        a problem to show, or None."""
        s = self.session
        text = self.text()
        label = shown(label or s.message or "edit", 60)
        op, hunk = self.log.record(text, label, self.tracked.unchanged)
        return self._journal_op(op, hunk)

    def verify(self, data: bytes) -> str | None:
        """``data`` is the track as dumped whole (for the recovery copy): when the
        text kept edit by edit differs (which would be a bug), the log and
        journal take the difference as one more edit, so that they restore
        ``data``.  Returns a problem to show, or None."""
        text = as_text(data)
        if text == self.log.text:
            return None
        op, hunk = self.log.record(text, "edit")
        return self._journal_op(op, hunk)

    def _journal_op(self, op: str, hunk: Hunk | None) -> str | None:
        s = self.session
        journal = self._journal()
        if journal is None or op == "none":
            return None
        try:
            if not self.log.hunks and not s.dirty:
                journal.remove()  # back at the saved state
            elif op == "add":
                journal.added(hunk)
            else:
                journal.popped()
        except OSError as exc:
            return f"cannot write the edit journal: {shown(exc)}"
        return None

    def _journal(self) -> Journal | None:
        path = self.session.track.path
        if self.journal_folder is None or not _named(path):
            return None
        if self.journal is None or self.journal.track_path != path:
            if self.journal is not None:
                self.journal.remove()
            from .journal import Journal

            base = self.disk.digest if self.disk is not None else None
            self.journal = Journal(self.journal_folder, path, base, self.started)
        return self.journal

    def saved(self) -> None:
        self.watch()
        if self.journal is not None:
            self.journal.remove()
        if self.lock is not None and self.lock.track != self.session.track.path:
            self.claim_lock()  # saved under another name: the lock moves with it

    def _take(self, lines: list[str], hunks: list[Hunk], base: str | None, base_text: str) -> None:
        """The document is now ``lines``: the log's edits are ``hunks`` on the
        file ``base_text`` (of hash ``base``)."""
        s = self.session
        from .model.track import parse_track

        s.replace_track(parse_track(as_bytes("".join(lines)), s.track.path), unsaved=bool(hunks))
        self.log.take(base_text, hunks, "".join(lines))
        journal = self._journal()
        if journal is not None:
            with contextlib.suppress(OSError):
                journal.rebase(base, hunks)

    def reload(self) -> tuple[int, list[str]] | str:
        """Read the track from disk again and re-apply this editor's edits on it:
        ``(edits re-applied, labels of those that no longer apply)``, or a
        problem (the file cannot be read)."""
        s = self.session
        self.record("unsaved changes")
        try:
            disk, data = DiskState.read(s.track.path)
        except OSError as exc:
            return f"cannot reload: {shown(exc)}"
        theirs = as_text(data)
        lines, applied, conflicts = replay(split_lines(theirs), self.log.hunks)
        self.disk = disk
        labels = [h.label for h in conflicts]
        ks = s.keysets
        if self.keyset_disk is not None and ks is not None:
            kind, now = self.keyset_disk.change()
            if kind == CHANGED and s.keysets_dirty:
                labels.append(f"{Path(ks.path).name}: your recognizer settings kept over theirs")
                self.keyset_disk = now
            elif kind == CHANGED:
                from .model.keyset import load_keyset

                with contextlib.suppress(OSError):
                    s.keysets = load_keyset(ks.path)
                    self.keyset_disk = now
        self._take(lines, applied, disk.digest, theirs)
        return len(applied), labels

    # -- journals of other editors ------------------------------------------------------
    def _journal_result(self, found: Found) -> bytes | None:
        """What ``found`` makes of the file, when it was made on the file as
        this editor loaded it (else None: it cannot be said exactly)."""
        if found.base != (self.disk.digest if self.disk is not None else None):
            return None
        return as_bytes("".join(replay(split_lines(self.log.base), found.hunks)[0]))

    def forget_journals_like(self, copy: bytes) -> None:
        """A recovery copy was given up: the gone editors' journals that would
        restore the same text go with it."""
        if self.journal_folder is None or not _named(self.session.track.path):
            return
        from .journal import journals_for

        for found in journals_for(self.journal_folder, self.session.track.path):
            if self._journal_result(found) == copy:
                with contextlib.suppress(OSError):
                    found.path.unlink()

    def pending_journals(self, copy: bytes | None = None) -> list[Found]:
        """The journals of this track left by editors that are gone, that would
        restore something this editor does not have (one that only repeats the
        recovery copy ``copy`` is left to the copy's offer)."""
        path = self.session.track.path
        if self.journal_folder is None or not _named(path):
            return []
        from .journal import journals_for

        out = []
        here = as_bytes(self.text())
        for found in journals_for(self.journal_folder, path):
            if found.path in self.declined:
                continue
            result = self._journal_result(found)
            if result == here:
                with contextlib.suppress(OSError):
                    found.path.unlink()  # nothing this editor has not
                continue
            if result is not None and result == copy:
                continue  # the copy's offer asks about these edits
            out.append(found)
        return out

    def restore_journal(self, found: Found) -> tuple[int, list[str]]:
        """Replay another editor's journal onto the document; the journal file is
        then this editor's to remove.  ``(edits restored, labels not restored)``."""
        self.record("unsaved changes")
        lines, applied, conflicts = replay(split_lines(self.text()), found.hunks)
        digest = self.disk.digest if self.disk else None
        self._take(lines, self.log.hunks + applied, digest, self.log.base)
        with contextlib.suppress(OSError):
            found.path.unlink()
        return len(applied), [h.label for h in conflicts]

    def decline_journal(self, found: Found, discard: bool) -> None:
        if discard:
            with contextlib.suppress(OSError):
                found.path.unlink()
        else:
            self.declined.add(found.path)

    # -- the lock ----------------------------------------------------------------------
    def claim_lock(self) -> Holder | None:
        """Lock the track for this editor: the live editor holding it, if one does."""
        s = self.session
        if s.track_is_new or not _named(s.track.path):
            return None
        if self.lock is not None:
            if self.lock.track == s.track.path:
                return None
            self.lock.release()
        from .lockfile import TrackLock

        self.lock = TrackLock(s.track.path, self.started)
        return self.lock.acquire()

    def release_lock(self) -> None:
        if self.lock is not None:
            self.lock.release()

    def close(self) -> None:
        """A clean quit (or another file opened): no journal kept, the lock gone."""
        if self.journal is not None:
            self.journal.remove()
            self.journal = None
        if self.lock is not None:
            self.lock.release()
            self.lock = None
