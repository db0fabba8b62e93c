"""An editing session: the open files, the playhead, the current lane, the
selection, the clipboard and the history.  Every editor action is a method
here, so it is tested without a terminal; the Textual screens only call them.
No Textual import.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from .model import edits as E
from .model import timing
from .model.diagnostics import Diagnostic
from .model.keyset import KeysetFile
from .model.project import Project
from .model.save import save
from .model.track import SMOOTH_TYPES, TrackFile

MARK_LANE = -1  # lane index of the mark lane; keytrack lanes are 0..n-1


@dataclass
class Selection:
    start: int
    end: int
    all_lanes: bool = False

    def normalized(self) -> tuple[int, int]:
        return (min(self.start, self.end), max(self.start, self.end))


@dataclass
class Clip:
    """Copied events/marks, frames relative to the selection start."""

    events: dict[str, list[tuple]] = field(default_factory=dict)
    marks: list[tuple] = field(default_factory=list)


class Session:
    def __init__(
        self,
        track: TrackFile,
        keysets: KeysetFile | None,
        project: Project,
        *,
        sound_frames: int = 0,
        bell: bool = False,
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
        self.keysets_dirty = False
        self._ensure_lanes()

    # -- lanes -------------------------------------------------------------
    def _ensure_lanes(self) -> None:
        """Every keyset of the keyset file gets a lane (an empty keytrack is
        only written when it gets its first event)."""
        self.lane_names = [kt.name for kt in self.track.keytracks]
        if self.keysets is not None:
            for name in self.keysets.sets:
                if name not in self.lane_names:
                    self.lane_names.append(name)
        if self.lane >= len(self.lane_names):
            self.lane = len(self.lane_names) - 1 if self.lane_names else MARK_LANE

    @property
    def fps(self) -> float:
        return self.track.fps

    @property
    def length(self) -> int:
        """Frames the editor shows: the sound, or past the last event."""
        return max(self.sound_frames, self.track.last_frame() + 1, 1)

    def lane_name(self, lane: int | None = None) -> str | None:
        lane = self.lane if lane is None else lane
        if lane == MARK_LANE or lane >= len(self.lane_names):
            return None
        return self.lane_names[lane]

    def keyset_of(self, lane: int | None = None):
        name = self.lane_name(lane)
        if name is None or self.keysets is None:
            return None
        return self.keysets.sets.get(name)

    def keytrack(self, lane: int | None = None):
        name = self.lane_name(lane)
        return self.track.keytrack(name) if name else None

    def lane_count(self) -> int:
        return len(self.lane_names) + 1  # plus the mark lane

    def set_lane(self, lane: int) -> None:
        order = [MARK_LANE] + list(range(len(self.lane_names)))
        if lane not in order:
            lane = order[0] if lane < MARK_LANE else order[-1]
        self.lane = lane

    def step_lane(self, delta: int) -> None:
        order = [MARK_LANE] + list(range(len(self.lane_names)))
        i = order.index(self.lane) + delta
        self.lane = order[i % len(order)]

    # -- playhead and selection ----------------------------------------------
    def move_to(self, frame: float) -> int:
        self.playhead = int(min(max(0, round(frame)), max(self.length - 1, 0)))
        return self.playhead

    def move_by(self, delta: int) -> int:
        return self.move_to(self.playhead + delta)

    def next_event(self, direction: int) -> int | None:
        frames = self._lane_frames()
        if direction > 0:
            nxt = next((f for f in frames if f > self.playhead), None)
        else:
            nxt = next((f for f in reversed(frames) if f < self.playhead), None)
        if nxt is not None:
            self.move_to(nxt)
        return nxt

    def _lane_frames(self) -> list[float]:
        if self.lane == MARK_LANE:
            return self.track.mark_frames
        kt = self.keytrack()
        return kt.frames if kt else []

    def toggle_selection(self, all_lanes: bool = False) -> None:
        if self.selecting_from is None:
            self.selecting_from = self.playhead
            self.selection = Selection(self.playhead, self.playhead, all_lanes)
        else:
            self.selection = Selection(
                self.selecting_from,
                self.playhead,
                self.selection.all_lanes if self.selection else all_lanes,
            )
            self.selecting_from = None

    def update_selection(self) -> None:
        if self.selecting_from is not None and self.selection is not None:
            self.selection.end = self.playhead

    def select(self, start: int, end: int, all_lanes: bool = False) -> None:
        self.selecting_from = None
        self.selection = Selection(start, end, all_lanes)

    def clear_selection(self) -> None:
        self.selection = None
        self.selecting_from = None

    def range(self) -> tuple[int, int]:
        """The selected frames, or the playhead's frame."""
        if self.selection is not None:
            return self.selection.normalized()
        return self.playhead, self.playhead

    # -- editing --------------------------------------------------------------
    def _do(self, edit: E.Edit, bell: bool = False) -> bool:
        try:
            self.history.do(edit)
        except E.EditError as exc:
            self.message = str(exc)
            return False
        self.version += 1
        self.message = edit.label
        if bell and self.bell:
            self.bells += 1
        return True

    def insert_key(self, n: int) -> bool:
        """Insert the n-th (1-based) key of the current lane's keyset."""
        ks = self.keyset_of()
        if ks is None:
            self.message = (
                "no keyset for this lane" if self.lane != MARK_LANE else "marks are inserted with m"
            )
            return False
        if not 1 <= n <= len(ks.keys):
            self.message = f"{ks.name} has {len(ks.keys)} keys"
            return False
        return self.insert_named(ks.keys[n - 1].name)

    def insert_named(self, key: str, smooth: str | None = None, value: float | None = None) -> bool:
        name = self.lane_name()
        if name is None:
            self.message = "choose a keytrack lane first"
            return False
        old = self.track.keytrack(name)
        old_ev = old.event_at(self.playhead) if old else None
        smooth = smooth or (old_ev.smooth if old_ev else "flat")
        value = 1.0 if value is None else value
        return self._do(
            E.InsertEvent(self.track, name, self.playhead, key, smooth, value), bell=True
        )

    def _targets(self):
        """Events of the current lane at the playhead or in the selection."""
        kt = self.keytrack()
        if kt is None:
            return None, []
        a, b = self.range()
        return kt, kt.events_between(a, b)

    def delete(self) -> bool:
        a, b = self.range()
        if self.selection is not None and self.selection.all_lanes:
            edits = []
            for kt in self.track.keytracks:
                evs = kt.events_between(a, b)
                if evs:
                    edits.append(E.DeleteEvents(self.track, kt.name, evs))
            marks = self.track.marks_between(a, b)
            if marks:
                edits.append(E.DeleteMarks(self.track, marks))
            if not edits:
                self.message = "nothing to delete"
                return False
            return self._do(E.Compound(edits, "delete range"), bell=True)
        if self.lane == MARK_LANE:
            marks = self.track.marks_between(a, b)
            if not marks:
                self.message = "no mark here"
                return False
            return self._do(E.DeleteMarks(self.track, marks))
        kt, evs = self._targets()
        if not evs:
            self.message = "no event here"
            return False
        return self._do(E.DeleteEvents(self.track, kt.name, evs), bell=True)

    def move_events(self, delta: int) -> bool:
        if self.lane == MARK_LANE:
            a, b = self.range()
            marks = self.track.marks_between(a, b)
            if not marks:
                self.message = "no mark here"
                return False
            ok = self._do(E.MoveMarks(self.track, marks, delta))
        else:
            kt, evs = self._targets()
            if not evs:
                self.message = "no event here"
                return False
            ok = self._do(E.MoveEvents(self.track, kt.name, evs, delta))
        if ok:
            if self.selection is not None:
                self.selection = Selection(
                    self.selection.start + delta,
                    self.selection.end + delta,
                    self.selection.all_lanes,
                )
            self.move_by(delta)
        return ok

    def cycle_smooth(self) -> bool:
        kt, evs = self._targets()
        if not evs:
            self.message = "no event here"
            return False
        nxt = (
            SMOOTH_TYPES[(SMOOTH_TYPES.index(evs[0].smooth) + 1) % 3]
            if evs[0].smooth in SMOOTH_TYPES
            else "flat"
        )
        return self._do(E.SetEvents(self.track, kt.name, evs, smooth=nxt))

    def nudge_value(self, delta: float) -> bool:
        kt, evs = self._targets()
        if not evs:
            self.message = "no event here"
            return False
        return self._do(E.SetEvents(self.track, kt.name, evs, value=lambda v: round(v + delta, 4)))

    def set_event(self, frame: float, key: str, smooth: str, value: float) -> bool:
        """The exact edit of the event at the playhead (the 'e' dialog)."""
        kt, evs = self._targets()
        name = self.lane_name()
        if name is None:
            self.message = "choose a keytrack lane first"
            return False
        old = kt.event_at(self.playhead) if kt else None
        if old is None:
            return self._do(E.InsertEvent(self.track, name, frame, key, smooth, value), bell=True)
        edits = [E.SetEvents(self.track, name, [old], key=key, smooth=smooth, value=value)]
        if frame != old.frame:
            edits.append(E.MoveEvents(self.track, name, [old], frame - old.frame))
        ok = self._do(E.Compound(edits, "edit event"))
        if ok:
            self.move_to(frame)
        return ok

    def insert_mark(self, char: str) -> bool:
        try:
            edit = E.InsertMark(self.track, self.playhead, char)
        except E.EditError as exc:
            self.message = str(exc)
            return False
        return self._do(edit)

    # -- clipboard ----------------------------------------------------------------
    def copy(self) -> bool:
        a, b = self.range()
        clip = Clip()
        lanes = (
            self.lane_names
            if (self.selection and self.selection.all_lanes)
            else [self.lane_name()]
            if self.lane != MARK_LANE
            else []
        )
        for name in lanes:
            kt = self.track.keytrack(name)
            if kt:
                clip.events[name] = [
                    (e.frame - a, e.key, e.smooth, e.value) for e in kt.events_between(a, b)
                ]
        if self.lane == MARK_LANE or (self.selection and self.selection.all_lanes):
            clip.marks = [(m.frame - a, m.char) for m in self.track.marks_between(a, b)]
        n = sum(len(v) for v in clip.events.values()) + len(clip.marks)
        if not n:
            self.message = "nothing to copy"
            return False
        self.clip = clip
        self.message = f"copied {n}"
        return True

    def cut(self) -> bool:
        return self.copy() and self.delete()

    def paste(self) -> bool:
        if self.clip is None:
            self.message = "the clipboard is empty"
            return False
        at = self.playhead
        edits = []
        for name, rows in self.clip.events.items():
            target = (
                name if len(self.clip.events) > 1 or self.lane_name() is None else self.lane_name()
            )
            for f, k, s, v in rows:
                edits.append(E.InsertEvent(self.track, target, at + f, k, s, v))
        for f, c in self.clip.marks:
            edits.append(E.InsertMark(self.track, at + f, c))
        return self._do(E.Compound(edits, f"paste {len(edits)}"), bell=True)

    # -- history and files ------------------------------------------------------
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
        self.message = f"{word} {edit.label}"
        return True

    def replace_track(self, track: TrackFile) -> None:
        """Edit another version of the track (a restored recovery copy): a new
        history, and unsaved until saved."""
        self.track = track
        self.history = E.History()
        self.track_is_new = True
        self.clear_selection()
        self.version += 1
        self._ensure_lanes()

    @property
    def dirty(self) -> bool:
        return self.history.dirty or self.track_is_new

    track_is_new = False

    def save(self, path: str | None = None) -> Path:
        target = Path(path or self.track.path)
        save(self.track, target)
        self.track.path = str(target)
        self.track.doc.path = str(target)
        if self.keysets is not None and self.keysets_dirty:
            save(self.keysets)
            self.keysets_dirty = False
        self.history.mark_saved()
        self.track_is_new = False
        self.message = f"saved {target.name}"
        return target

    def diagnostics(self) -> list[Diagnostic]:
        """The problems of the open files as they are now (after edits)."""
        return diagnostics_of(self.snapshot(), self.project)

    def snapshot(self) -> tuple:
        """The open files' current text, taken on the editing thread, so the
        checks can run in a worker: ((path, bytes, is_track), ...)."""
        from .model.blockfile import dump_bytes

        files = [(self.track.path, dump_bytes(self.track.doc), True)]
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
