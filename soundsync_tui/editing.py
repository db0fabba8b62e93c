"""The editing actions of the editor (insert, delete, move, retime, smoothing
and value, marks) and the clipboard (copy, cut, paste).  Each builds an edit
of :mod:`~soundsync_tui.model.edits` and hands it to
:meth:`Session.apply <soundsync_tui.session.Session.apply>`.  A part of
:class:`~soundsync_tui.session.Session`, the public face; no Textual import.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from .model import edits as E
from .model.text import shown
from .model.timing import format_frame
from .model.track import SMOOTH_TYPES
from .navigation import MARK_LANE, Selection


@dataclass
class Clip:
    """Copied events/marks, frames relative to the selection start."""

    events: dict[str, list[tuple]] = field(default_factory=dict)
    marks: list[tuple] = field(default_factory=list)


class Editing:
    """The editing actions and the clipboard of a session.

    Mixed into :class:`~soundsync_tui.session.Session`, which gives ``apply``,
    the lanes, the playhead and the selection, ``clip`` and ``message``."""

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

    def insert_for_keyset(self, keyset: str, key: str) -> bool:
        """Insert ``key`` of ``keyset`` at the playhead on that keyset's lane, which
        becomes the current lane (a click on a key in the palette)."""
        if keyset not in self.lane_names:
            self.message = f"no keytrack lane for {shown(keyset)}"
            return False
        self.set_lane(self.lane_names.index(keyset))
        return self.insert_named(key)

    def insert_named(self, key: str, smooth: str | None = None, value: float | None = None) -> bool:
        name = self.lane_name()
        if name is None:
            self.message = "choose a keytrack lane first"
            return False
        old = self.track.keytrack(name)
        old_ev = old.event_at(self.playhead) if old else None
        smooth = smooth or (old_ev.smooth if old_ev else "flat")
        value = 1.0 if value is None else value
        return self.apply(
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
            return self.apply(E.Compound(edits, "delete range"), bell=True)
        if self.lane == MARK_LANE:
            marks = self.track.marks_between(a, b)
            if not marks:
                self.message = "no mark here"
                return False
            return self.apply(E.DeleteMarks(self.track, marks))
        kt, evs = self._targets()
        if not evs:
            self.message = "no event here"
            return False
        return self.apply(E.DeleteEvents(self.track, kt.name, evs), bell=True)

    def move_events(self, delta: int) -> bool:
        """Move the events (marks) at the playhead or in the selection; the
        playhead and the selection follow by as far as they really went (a
        move may stop at a neighbour: the edit's label says so), and the
        message names the new frame."""
        if self.lane == MARK_LANE:
            a, b = self.range()
            items = self.track.marks_between(a, b)
            if not items:
                self.message = "no mark here"
                return False
            index, was = self.track.marks.index(items[0]), items[0].frame
            edit = E.MoveMarks(self.track, items, delta)
            what = "mark" if len(items) == 1 else f"{len(items)} marks"
        else:
            kt, items = self._targets()
            if not items:
                self.message = "no event here"
                return False
            index, was = kt.events.index(items[0]), items[0].frame
            edit = E.MoveEvents(self.track, kt.name, items, delta)
            what = items[0].key if len(items) == 1 else f"{len(items)} events"
        if not self.apply(edit):
            return False
        # the order of a lane's events never changes: the first moved one is
        # where it was in the list
        frames = self.track.mark_frames if self.lane == MARK_LANE else self.keytrack().frames
        landed = frames[index] if index < len(frames) else was + delta
        moved = landed - was
        if self.selection is not None:
            self.selection = Selection(
                self.selection.start + moved, self.selection.end + moved, self.selection.all_lanes
            )
        self.move_to(self.playhead + moved)
        note = "" if moved == delta else f": {edit.label}"
        self.message = f"moved {what} to frame {format_frame(landed)}{note}"
        return True

    def cycle_smooth(self) -> bool:
        kt, evs = self._targets()
        if not evs:
            self.message = "no event here"
            return False
        old = evs[0].smooth
        nxt = SMOOTH_TYPES[(SMOOTH_TYPES.index(old) + 1) % 3] if old in SMOOTH_TYPES else "flat"
        if not self.apply(E.SetEvents(self.track, kt.name, evs, smooth=nxt)):
            return False
        many = f" ({len(evs)} events)" if len(evs) > 1 else ""
        self.message = f"smooth {old} \u2192 {nxt}{many}"
        return True

    def nudge_value(self, delta: float) -> bool:
        kt, evs = self._targets()
        if not evs:
            self.message = "no event here"
            return False
        a, b = self.range()
        if not self.apply(
            E.SetEvents(self.track, kt.name, evs, value=lambda v: round(v + delta, 4))
        ):
            return False
        values = [e.value for e in self.keytrack().events_between(a, b)]
        if len(set(values)) == 1:
            self.message = f"value {values[0]:g}"
        else:
            self.message = f"values {min(values):g} to {max(values):g} ({len(values)} events)"
        return True

    def set_event(self, frame: float, key: str, smooth: str, value: float) -> bool:
        """The exact edit of the event at the playhead (the 'e' dialog)."""
        kt, evs = self._targets()
        name = self.lane_name()
        if name is None:
            self.message = "choose a keytrack lane first"
            return False
        old = kt.event_at(self.playhead) if kt else None
        if old is None:
            return self.apply(E.InsertEvent(self.track, name, frame, key, smooth, value), bell=True)
        edits = [E.SetEvents(self.track, name, [old], key=key, smooth=smooth, value=value)]
        if frame != old.frame:
            edits.append(E.MoveEvents(self.track, name, [old], frame - old.frame))
        ok = self.apply(E.Compound(edits, "edit event"))
        if ok:
            self.move_to(frame)
        return ok

    def insert_mark(self, char: str) -> bool:
        try:
            edit = E.InsertMark(self.track, self.playhead, char)
        except E.EditError as exc:
            self.message = str(exc)
            return False
        return self.apply(edit)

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
        return self.apply(E.Compound(edits, f"paste {len(edits)}"), bell=True)
