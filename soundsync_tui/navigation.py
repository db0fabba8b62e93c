"""Where the editor is: the lanes (the mark lane and one per keytrack or
keyset), the current lane, the playhead and the selection.  A part of
:class:`~soundsync_tui.session.Session`, the public face; no Textual import.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

MARK_LANE = -1  # lane index of the mark lane; keytrack lanes are 0..n-1


@dataclass
class Selection:
    start: int
    end: int
    all_lanes: bool = False

    def normalized(self) -> tuple[int, int]:
        return (min(self.start, self.end), max(self.start, self.end))


class Navigation:
    """The lanes, the playhead and the selection of a session.

    Mixed into :class:`~soundsync_tui.session.Session`, which holds ``track``,
    ``keysets``, ``sound_frames``, ``lane``, ``playhead``, ``selection`` and
    ``selecting_from``.

    Without a sound (a keyset opened alone, a new track) the timeline spans
    ``min_frames`` (set by the loader), and with ``open_ended`` the playhead may
    go past the end: the span grows by ``grow_by`` frames each time it is reached."""

    min_frames = 0
    open_ended = False
    grow_by = 0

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
        return max(self.sound_frames, self.track.last_frame() + 1, self.min_frames, 1)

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
        if self.open_ended and not self.sound_frames:
            frame = max(0, round(frame))
            while frame >= self.length - 1 and self.grow_by > 0:
                self.min_frames = self.length + self.grow_by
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

    def jump_to_line(self, path: str, line: int) -> bool:
        """Put the playhead on what line ``line`` of the track file ``path``
        holds (an event: its lane; a mark: the mark lane).  False when the
        line is not an event or a mark of the open track."""
        if Path(path) != Path(self.track.path):
            return False
        self.track.doc.renumber()  # line numbers as the file is now
        found = False
        for kt_index, name in enumerate(self.lane_names):
            kt = self.track.keytrack(name)
            if kt is None:
                continue
            for ev in kt.events:
                if ev.line.lineno == line:
                    self.set_lane(kt_index)
                    self.move_to(ev.frame)
                    found = True
                    break
        for m in self.track.marks:
            if m.line.lineno == line:
                self.set_lane(MARK_LANE)
                self.move_to(m.frame)
                found = True
        return found
