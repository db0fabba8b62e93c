"""An editing session: the open files, the playhead, the current lane, the
selection, the clipboard and the history.  Every editor action is a method
of :class:`Session`, so it is tested without a terminal; the Textual screens
only call its public methods.  No Textual import.

:class:`Session` is the public face; its parts live beside it:

- :mod:`~soundsync_tui.navigation` -- lanes, playhead, selection;
- :mod:`~soundsync_tui.editing` -- the editing actions and the clipboard;
- here -- the history (:meth:`Session.apply`, undo, redo), saving, checks.
"""

from __future__ import annotations

from pathlib import Path

from .editing import Clip, Editing
from .model import edits as E
from .model import timing
from .model.diagnostics import Diagnostic
from .model.keyset import KeysetFile
from .model.project import Project
from .model.save import save
from .model.track import TrackFile
from .navigation import MARK_LANE, Navigation, Selection

__all__ = ["MARK_LANE", "Clip", "Selection", "Session", "diagnostics_of"]


class Session(Navigation, Editing):
    """The editor's state and actions.

    Parameters
    ----------
    track, keysets, project
        The open files.
    sound_frames : int
        The sound's length in frames (0 until it is read).
    bell : bool
        Count a bell (:attr:`bells`) on each insert and delete (``-a``).
    track_is_new : bool
        The track was made here and has no file yet: it is unsaved until
        saved, and its path is only a proposed name (see
        :func:`soundsync_tui.services.free_track_path`).
    """

    def __init__(
        self,
        track: TrackFile,
        keysets: KeysetFile | None,
        project: Project,
        *,
        sound_frames: int = 0,
        bell: bool = False,
        track_is_new: bool = False,
    ):
        self.track = track
        self.keysets = keysets
        self.project = project
        self.history = E.History()
        self.sound_frames = sound_frames
        self.playhead = 0
        self.lane = 0 if track.keytracks or keysets and keysets.sets else MARK_LANE
        self.selection: Selection | None = None
        self.selecting_from: int | None = None
        self.clip: Clip | None = None
        self.message = ""
        self.bell = bell
        self.bells = 0
        self.version = 0  # bumps on every change of the document
        self.keysets_dirty = False  # the keyset file is saved with the track
        self.track_is_new = track_is_new
        self._restored = False  # the track was replaced by a copy not saved yet
        self._keyset_edits: list[E.Edit] = []  # applied edits that change the keysets
        self._ensure_lanes()

    # -- history --------------------------------------------------------------
    def apply(self, edit: E.Edit, keysets_changed: bool = False, *, bell: bool = False) -> bool:
        """Apply ``edit`` as one step of the history (undone and redone whole).

        Parameters
        ----------
        edit : Edit
            An edit of :mod:`soundsync_tui.model.edits` on this session's files.
        keysets_changed : bool
            The edit changes the keyset file too (a recognizer's settings):
            the next save writes it (again after an undo or redo of it).
        bell : bool
            Count a bell when the session rings (``-a``).

        Returns
        -------
        bool
            False when the edit was refused (:attr:`message` says why;
            nothing changed).
        """
        try:
            self.history.do(edit)
        except E.EditError as exc:
            self.message = str(exc)
            return False
        self.version += 1
        self.message = edit.label
        if keysets_changed:
            self._keyset_edits.append(edit)
            self.keysets_dirty = True
        if bell and self.bell:
            self.bells += 1
        return True

    def undo(self) -> bool:
        return self._history_step(self.history.undo, "undo")

    def redo(self) -> bool:
        return self._history_step(self.history.redo, "redo")

    def _history_step(self, step, word: str) -> bool:
        edit = step()
        if edit is None:
            self.message = f"nothing to {word}"
            return False
        self.version += 1
        if any(e is edit for e in self._keyset_edits):
            self.keysets_dirty = True
        self.message = f"{word} {edit.label}"
        return True

    # -- files ------------------------------------------------------------------
    def replace_track(self, track: TrackFile, *, unsaved: bool = True) -> None:
        """Edit another version of the track (a restored recovery copy, the file
        reloaded from disk): a new history, and unsaved until saved (``unsaved``
        False: it is the file as saved)."""
        self.track = track
        self.history = E.History()
        self._keyset_edits.clear()
        self._restored = unsaved
        self.clear_selection()
        self.version += 1
        self._ensure_lanes()

    @property
    def dirty(self) -> bool:
        """Unsaved changes: edits since the last save, a new track never
        saved, a restored copy not saved yet."""
        return self.history.dirty or self.track_is_new or self._restored

    def save(self, path: str | None = None, *, force: bool = False) -> Path:
        """Write the track (and the keyset file when it changed); ``force``
        replaces read-only files (:class:`~soundsync_tui.model.save.SaveRefused`)."""
        target = Path(path or self.track.path)
        save(self.track, target, force=force)
        self.track.path = str(target)
        self.track.doc.path = str(target)
        if self.keysets is not None and self.keysets_dirty:
            save(self.keysets, force=force)
            self.keysets_dirty = False
        self.history.mark_saved()
        self.track_is_new = self._restored = False
        self.message = f"saved {target.name}"
        return target

    def diagnostics(self) -> list[Diagnostic]:
        """The problems of the open files as they are now (after edits)."""
        return diagnostics_of(self.snapshot(), self.project)

    def snapshot(self, track_text: str | None = None) -> tuple:
        """The open files' current text, taken on the editing thread, so the
        checks can run in a worker: ((path, bytes, is_track), ...).
        ``track_text``: the track's text when the caller keeps it already (the
        keeper's, edit by edit), so a long track is not dumped whole again."""
        from .model.blockfile import dump_bytes

        track = (
            dump_bytes(self.track.doc)
            if track_text is None
            else track_text.encode("utf-8", "surrogateescape")
        )
        files = [(self.track.path, track, True)]
        if self.keysets is not None:
            files.append((self.keysets.path, dump_bytes(self.keysets.doc), False))
        return tuple(files)

    # -- what is at a frame -----------------------------------------------------------
    def active_keys(self, frame: float | None = None) -> dict[str, str | None]:
        from .model.curves import dominant_key

        frame = self.playhead if frame is None else frame
        out = {}
        for name in self.lane_names:
            kt = self.track.keytrack(name)
            out[name] = dominant_key(kt.events, frame) if kt else None
        return out

    def timecode(self, frame: float | None = None) -> str:
        return timing.timecode(self.playhead if frame is None else frame, self.fps)


def diagnostics_of(snapshot, project: Project) -> list[Diagnostic]:
    """Read ``snapshot`` (from :meth:`Session.snapshot`) again and check it: the
    files' own problems, the track against its keyset, missing images and sound."""
    from .model.keyset import parse_keyset
    from .model.track import parse_track
    from .model.validate import check_project_files, check_track_against

    track = keysets = None
    for path, data, is_track in snapshot:
        if is_track:
            track = parse_track(data, path)
        else:
            keysets = parse_keyset(data, path)
    out = []
    if keysets is not None:
        out += keysets.diagnostics + check_project_files(keysets, project)
    out += track.diagnostics + check_track_against(track, keysets)
    out += check_project_files(track, project)
    return out
