"""The timeline: ruler, waveform, mark lane and keytrack lanes, drawn with the
Line API (``render_line`` returning Strips; rows cached per view and document
version, the playhead and selection laid over at render time)."""

from __future__ import annotations

from dataclasses import dataclass

from rich.style import Style
from textual import events
from textual.filter import ANSIToTruecolor
from textual.geometry import Region
from textual.message import Message
from textual.strip import Strip
from textual.widget import Widget

from ..model.text import cells
from ..session import MARK_LANE
from . import timeline_draw as D
from . import timeline_lines
from .lane_curve import curve_rows
from .timeline_draw import GUTTER, PLAYHEAD, SELECTION, STYLES  # noqa: F401 - used by others


@dataclass
class RowKind:
    kind: str  # labels, ticks, wave, marks, events, curve
    lane: int | None = None
    index: int = 0


class _Frame:
    """What the lines of one render share: the rows, the width, the view's part
    of the row cache keys, the playhead's and the selection's columns."""

    __slots__ = ("rows", "width", "view_key", "play", "sel", "all_lanes", "lane", "keys")

    def __init__(self, tl: Timeline):
        s, v = tl.session, tl.view
        self.width = tl.size.width
        if self.width > 0 and v.width != max(1, self.width - GUTTER):
            # drawn at a new width before the resize event came: the waveform's
            # columns must be fetched again for it, as on_resize would ask
            v.resize(max(1, self.width - GUTTER), s.length)
            tl.post_message(tl.Resized())
        self.rows = tl.rows()
        self.view_key = (v.version, v.width, s.length, len(s.lane_names))
        self.play = tl._frame_cols(s.playhead, s.playhead)
        self.sel = self.all_lanes = None
        if s.selection is not None:
            a, b = s.selection.normalized()
            self.sel, self.all_lanes = tl._frame_cols(a, b), s.selection.all_lanes
        self.lane = s.lane
        self.keys: dict = {}

    def row_key(self, tl: Timeline, kind: RowKind) -> tuple:
        k = (kind.kind if kind.kind in ("wave", "marks", "labels", "ticks") else "lane", kind.lane)
        hit = self.keys.get(k)
        if hit is None:
            hit = self.keys[k] = self.view_key + (tl._content_key(kind),)
        return hit

    def selection(self, s, kind: RowKind) -> range | None:
        if self.sel is None:
            return None
        in_lane = self.all_lanes or kind.lane == self.lane or kind.kind in ("labels", "ticks")
        return self.sel if in_lane else None


class Timeline(Widget, can_focus=True):
    """Draws a :class:`~soundsync_tui.session.Session` through a
    :class:`~soundsync_tui.viewport.Viewport`."""

    DEFAULT_CSS = """
    Timeline { height: auto; min-height: 4; }
    """

    class Clicked(Message):
        def __init__(self, frame: int, lane: int | None, ruler: bool):
            super().__init__()
            self.frame, self.lane, self.ruler = frame, lane, ruler

    class Dragged(Message):
        def __init__(self, start: int, end: int, lane: int | None, ruler: bool, scrub: bool):
            super().__init__()
            self.start, self.end, self.lane, self.ruler, self.scrub = start, end, lane, ruler, scrub

    class Resized(Message):
        """The time area changed width: the waveform columns must be fetched again."""

    class Wheel(Message):
        def __init__(self, direction: int, zoom: bool, frame: int):
            super().__init__()
            self.direction, self.zoom, self.frame = direction, zoom, frame

    def __init__(
        self,
        session,
        viewport,
        *,
        ascii_only: bool = False,
        wave_height: int = 6,
        id: str | None = None,
    ):
        super().__init__(id=id)
        self.session = session
        self.view = viewport
        self.ascii_only = ascii_only
        self.glyphs = D.ASCII if ascii_only else D.UNICODE
        self.wave_height = wave_height
        self.curve_rows = 1  # rows of each keytrack lane's value curve (the layout's)
        self.wave_columns = None  # (mins, maxs, rms) for the current view
        self.wave_status: str | None = "no sound"
        self.wave_version = 0
        self._cache: dict[int, tuple[tuple, D.Row]] = {}
        self._strips: dict[int, tuple[tuple, Strip]] = {}
        self._rows: tuple | None = None
        self._last: tuple = (None, None, None)
        self._overlaid: dict[int, tuple[tuple, Strip]] = {}
        self._gutters: dict[int, tuple[tuple, tuple[str, Style]]] = {}
        self._frame: _Frame | None = None
        self._drag_from: tuple[int, int | None, bool, bool] | None = None

    def show_session(self, session, viewport) -> None:
        """Draw another session (EditorScreen.reload: an opened file, a restored
        copy) in this widget, fitted to its width; the waveform comes with its playback."""
        self.session, self.view = session, viewport
        self.wave_columns, self.wave_status, self._rows = None, "no sound", None
        self._last = (None, None, None)
        viewport.resize(self.time_width(), session.length)
        self.refresh_all()
        self.refresh(layout=True)

    # -- layout --------------------------------------------------------------
    def rows(self) -> list[RowKind]:
        key = (self.wave_height, self.curve_rows, len(self.session.lane_names))
        if self._rows is not None and self._rows[0] == key:
            return self._rows[1]
        out = self._make_rows()
        self._rows = (key, out)
        return out

    def _make_rows(self) -> list[RowKind]:
        out = [RowKind("labels"), RowKind("ticks")]
        out += [RowKind("wave", None, i) for i in range(self.wave_height)]
        out.append(RowKind("marks", MARK_LANE))
        for lane in range(len(self.session.lane_names)):
            out.append(RowKind("events", lane))
            out += [RowKind("curve", lane, i) for i in range(self.curve_rows)]
        return out

    def get_content_height(self, container, viewport, width) -> int:
        return len(self.rows())

    def time_width(self) -> int:
        return max(1, self.size.width - GUTTER)

    def _state(self) -> tuple:
        """What all the lines depend on (the document's version apart)."""
        s, v = self.session, self.view
        sel = s.selection.normalized() + (s.selection.all_lanes,) if s.selection else None
        return (v.version, v.width, sel, s.lane, self.wave_version, self.size)

    def update(self) -> None:
        """Redraw after an action: after an edit, the rows it changed; when the
        playhead moved, the columns it left and the columns it reached (the
        compositor then works on those)."""
        s = self.session
        state = self._state()
        play = self._frame_cols(s.playhead, s.playhead)
        old_state, old_play, old_doc = self._last
        self._last = (state, play, s.version)
        if state != old_state or old_play is None or play is None:
            self.refresh()
            return
        regions = []
        if s.version != old_doc:
            regions += [Region(0, y, self.size.width, 1) for y in self._changed_rows()]
        if (old_play.start, old_play.stop) != (play.start, play.stop):
            height = self.size.height
            for cols in {(old_play.start, old_play.stop), (play.start, play.stop)}:
                regions.append(Region(GUTTER + cols[0], 0, cols[1] - cols[0], height))
        if regions:
            self.refresh(*regions)

    def _changed_rows(self) -> list[int]:
        """The rows whose drawing is out of date."""
        frame = _Frame(self)
        out = []
        for y, kind in enumerate(frame.rows):
            hit = self._cache.get(y)
            if hit is None or hit[0] != frame.row_key(self, kind):
                out.append(y)  # not drawn yet (scrolled out of view), or stale
        return out

    def refresh_all(self) -> None:
        self._cache.clear()
        self._strips.clear()
        self._overlaid.clear()
        self._gutters.clear()
        self.refresh()

    # -- drawing --------------------------------------------------------------
    def _row(self, y: int, kind: RowKind, frame: _Frame | None = None) -> D.Row:
        s, v = self.session, self.view
        if frame is None:
            key = (v.version, v.width, s.length, len(s.lane_names), self._content_key(kind))
        else:
            key = frame.row_key(self, kind)
        hit = self._cache.get(y)
        if hit is not None and hit[0] == key:
            return hit[1]
        g, length = self.glyphs, s.length
        if kind.kind in ("labels", "ticks"):
            labels, ticks = D.ruler_rows(v, s.fps, length, g)
            row = labels if kind.kind == "labels" else ticks
        elif kind.kind == "wave":
            rows = D.wave_rows(
                v, self.wave_columns, self.wave_height, g, self.wave_status, s.sound_frames
            )
            for i, r in enumerate(rows):
                self._cache[y - kind.index + i] = (key, r)
            row = rows[kind.index]
        elif kind.kind == "marks":
            row = D.mark_row(v, s.track, length, g, self.ascii_only)
        else:
            kt = s.keytrack(kind.lane)
            ks = s.keyset_of(kind.lane)
            ev = D.event_rows(v, kt, ks, length, g, self.ascii_only)
            curves = curve_rows(v, kt, ks, length, g, self.curve_rows)  # more with spare rows
            first_y = y if kind.kind == "events" else y - 1 - kind.index
            self._cache[first_y] = (key, ev)
            for i, c in enumerate(curves):
                self._cache[first_y + 1 + i] = (key, c)
            row = ev if kind.kind == "events" else curves[kind.index]
        self._cache[y] = (key, row)
        return row

    def _content_key(self, kind: RowKind):
        """What a row's drawing depends on besides the view: each edit gives the
        lane it touched a new events list, so other lanes keep their rows."""
        s = self.session
        if kind.kind == "wave":
            return ("wave", self.wave_version)
        if kind.kind == "marks":
            return ("marks", id(s.track.marks), len(s.track.marks), s.version)
        if kind.kind in ("events", "curve"):
            kt = s.keytrack(kind.lane)
            if kt is None:
                return ("lane", kind.lane, None)
            ks = s.keyset_of(kind.lane)
            last = kt.frames[-1] if kt.frames else None
            return ("lane", kind.lane, id(kt.events), len(kt.events), last, id(ks))
        return (kind.kind, s.fps)

    def _gutter_of(self, y: int, kind: RowKind) -> tuple[str, Style]:
        """:meth:`_gutter`, kept per row while the lane, fps and lane name stay."""
        s = self.session
        name = s.lane_names[kind.lane] if kind.kind == "events" else None
        key = (kind.kind, kind.lane, kind.index, s.lane, s.fps, name)
        hit = self._gutters.get(y)
        if hit is not None and hit[0] == key:
            return hit[1]
        out = self._gutter(kind)
        self._gutters[y] = (key, out)
        return out

    def _gutter(self, kind: RowKind) -> tuple[str, Style]:
        s = self.session
        text = ""
        if kind.kind == "labels":
            text = "frame"
        elif kind.kind == "ticks":
            text = f"{s.fps:g} fps"
        elif kind.kind == "wave" and kind.index == 0:
            text = "sound"
        elif kind.kind == "marks":
            text = "marks"
        elif kind.kind == "events":
            text = cells(s.lane_names[kind.lane], self.ascii_only)
        current = (
            kind.lane is not None
            and kind.lane == s.lane
            and kind.kind != "curve"
            or kind.kind == "curve"
            and kind.lane == s.lane
        )
        style = STYLES["gutter_current"] if current else STYLES["gutter"]
        text = (text[: GUTTER - 1]).ljust(GUTTER - 1) + " "
        return text, style

    def get_line_filters(self):
        """The app's filters without the ANSI-to-truecolor one: every style here is
        truecolor already (the filter would rebuild each segment of each line)."""
        return [f for f in super().get_line_filters() if not isinstance(f, ANSIToTruecolor)]

    def render_lines(self, crop: Region) -> list[Strip]:
        """What every line depends on is worked out once per render, not per line."""
        self._frame = _Frame(self)
        try:
            return timeline_lines.lines(self, crop)  # Widget.render_lines, less per line
        finally:
            self._frame = None

    def _frame_cols(self, a: int, b: int) -> range | None:
        v = self.view
        c0 = int((a - v.first) // v.fpc)
        c1 = int((b + 1 - v.first) / v.fpc - 1e-9)
        c0, c1 = max(c0, 0), min(c1, v.width - 1)
        if c1 < c0:
            c1 = c0
        if c0 >= v.width or c1 < 0 or (b + 1) <= v.first:
            return None
        return range(c0, c1 + 1)

    def render_line(self, y: int) -> Strip:
        frame = self._frame or _Frame(self)
        rows, width = frame.rows, frame.width
        if y >= len(rows) or width <= 0:
            return Strip.blank(width)
        kind = rows[y]
        row = self._row(y, kind, frame)
        gtext, gstyle = self._gutter_of(y, kind)
        play, sel = frame.play, frame.selection(self.session, kind)
        # the row with its gutter and selection is cached; the playhead is laid over
        key = (self._cache[y][0], width, gtext, gstyle, (sel.start, sel.stop) if sel else None)
        base = self._strips.get(y)
        if base is None or base[0] != key:
            base = (key, *D.row_strip(row, gtext, gstyle, sel, width))
            self._strips[y] = base
        _, strip, starts, segments = base
        if play is None:
            return strip
        a, b = GUTTER + play.start, min(GUTTER + play.stop, width)
        if a >= width:
            return strip
        # the same Strip object while nothing under it changed, so Textual's
        # own per-strip caches (filters, crops) keep working
        over = self._overlaid.get(y)
        if over is not None and over[0] == (key, a, b):
            return over[1]
        joined = Strip(D.overlay_segments(row, starts, segments, a, b), width)
        self._overlaid[y] = ((key, a, b), joined)
        return joined

    def on_resize(self, event: events.Resize) -> None:
        if self.view.width != self.time_width():
            self.view.resize(self.time_width(), self.session.length)
            self.post_message(self.Resized())

    # -- mouse ------------------------------------------------------------------
    def _hit(self, x: int, y: int) -> tuple[int, int | None, bool, bool]:
        rows = self.rows()
        kind = rows[y] if 0 <= y < len(rows) else RowKind("labels")
        col = max(0, x - GUTTER)
        frame = self.view.frame_at(col)
        ruler = kind.kind in ("labels", "ticks")
        wave = kind.kind == "wave"
        return frame, kind.lane, ruler, wave

    def on_mouse_down(self, event: events.MouseDown) -> None:
        frame, lane, ruler, wave = self._hit(event.x, event.y)
        self._drag_from = (frame, lane, ruler, bool(event.shift) and (ruler or wave))
        self.capture_mouse()
        self.post_message(self.Clicked(frame, lane, ruler))

    def on_mouse_move(self, event: events.MouseMove) -> None:
        if self._drag_from is None or not event.button:
            return
        start, lane, ruler, scrub = self._drag_from
        frame, *_ = self._hit(event.x, event.y)
        self.post_message(self.Dragged(start, frame, lane, ruler, scrub))

    def on_mouse_up(self, event: events.MouseUp) -> None:
        self._drag_from = None
        self.release_mouse()

    def on_mouse_scroll_down(self, event: events.MouseScrollDown) -> None:
        frame, *_ = self._hit(event.x, event.y)
        self.post_message(self.Wheel(1, bool(event.ctrl), frame))
        event.stop()

    def on_mouse_scroll_up(self, event: events.MouseScrollUp) -> None:
        frame, *_ = self._hit(event.x, event.y)
        self.post_message(self.Wheel(-1, bool(event.ctrl), frame))
        event.stop()
