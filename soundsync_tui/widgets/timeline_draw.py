"""Drawing the timeline rows as cells: characters and style names per column.

Pure functions of the session, the viewport and the waveform columns; the
cells become Strips here too (:func:`row_strip`, :func:`overlay_segments`),
which the widget caches.  Text from files is
sanitised (:func:`~soundsync_tui.model.text.one_cell`).
"""

from __future__ import annotations

import math
from bisect import bisect_left, bisect_right

from rich.segment import Segment
from rich.style import Style
from textual.strip import Strip

from ..model.text import cells, one_cell, shown
from ..model.timing import format_frame

UNICODE = {
    "flat": "┃",
    "linear": "╱",
    "smooth": "∿",
    "grid": "┊",
    "tick10": "│",
    "tick1": "╵",
    "second": "┃",
    "many": "╪",
    "base": "─",
    "levels": " ▁▂▃▄▅▆▇█",
    "full": "█",
    "upper": "▀",
    "lower": "▄",
    "center": "─",
}
ASCII = {
    "flat": "|",
    "linear": "/",
    "smooth": "~",
    "grid": ":",
    "tick10": "|",
    "tick1": "'",
    "second": "!",
    "many": "#",
    "base": "-",
    "levels": " .:-=+*#%",
    "full": "#",
    "upper": "'",
    "lower": ".",
    "center": "-",
}

KEY_COLOURS = 8  # style names key0 .. key7


class Row:
    """``width`` cells: characters and style names."""

    __slots__ = ("chars", "styles")

    def __init__(self, width: int, fill: str = " ", style: str = "bg"):
        self.chars = [fill] * width
        self.styles = [style] * width

    def put(self, col: int, text: str, style: str) -> None:
        for i, ch in enumerate(text):
            c = col + i
            if 0 <= c < len(self.chars):
                self.chars[c] = ch
                self.styles[c] = style


def label_step(fpc: float, width_chars: int) -> int:
    """Frames between ruler labels: a multiple of 10 (or 1, 2, 5) wide enough."""
    for step in (
        1,
        2,
        5,
        10,
        20,
        50,
        100,
        200,
        500,
        1000,
        2000,
        5000,
        10000,
        20000,
        50000,
        100000,
        200000,
        500000,
    ):
        if step / fpc >= width_chars + 1:
            return step
    return 1000000


def _column_has_multiple(view, col: int, n: float) -> float | None:
    a, b = view.column_frames(col)
    m = math.ceil(a / n - 1e-9) * n
    return m if m < b - 1e-9 else None


def ruler_rows(view, fps: float, length: int, g: dict) -> tuple[Row, Row]:
    w = view.width
    labels, ticks = Row(w), Row(w, g["base"], "grid")
    label_chars = len(str(int(view.last))) + 1
    step = label_step(view.fpc, label_chars)
    first, last = view.visible_frames()
    if (last - first) / step > w + 1:  # zoomed out past label_step's steps: a power of ten
        step = 10 ** math.ceil(math.log10(view.fpc * (label_chars + 1)))
    f = math.ceil(first / step) * step
    for _ in range(w + 2):  # bounded: at most one label per column
        if f > last:
            break
        col = view.column_of(f)
        if col is not None:
            labels.put(col, str(f), "ruler")
        f += step
    sec = max(1, round(fps))
    for col in range(w):
        a, _ = view.column_frames(col)
        if a >= length:
            ticks.chars[col] = " "
            continue
        if _column_has_multiple(view, col, fps) is not None:
            ticks.chars[col], ticks.styles[col] = g["second"], "second"
        elif _column_has_multiple(view, col, 10) is not None:
            ticks.chars[col], ticks.styles[col] = g["tick10"], "ruler"
        elif view.fpc <= 1 and _column_has_multiple(view, col, 1) is not None:
            ticks.chars[col] = g["tick1"]
    # seconds labels after each second tick, when there is room
    s_step = max(1, math.ceil((6 * view.fpc) / sec))
    s = math.ceil(first / (sec * s_step)) * s_step
    for _ in range(w + 2):  # bounded, as above
        if s * sec > last:
            break
        col = view.column_of(s * fps)
        if col is not None and col + 1 < w:
            ticks.put(col + 1, f"{s}s", "seconds")
        s += s_step
    return labels, ticks


def wave_rows(
    view, columns, height: int, g: dict, status: str | None, sound_frames: int
) -> list[Row]:
    """Waveform rows from per-column (mins, maxs, rms) in [-1, 1]; ``status``
    replaces the drawing (computing, no sound): it may quote a file name, so it
    is shown with visible escapes, one cell per character."""
    w = view.width
    rows = [Row(w) for _ in range(height)]
    if columns is not None and len(columns[0]) != w:
        columns, status = None, status or "…"  # computed for another width; a redraw follows
    if columns is None:
        mid = rows[height // 2]
        for col in range(w):
            a, _ = view.column_frames(col)
            if a < max(sound_frames, 1):
                mid.chars[col], mid.styles[col] = g["center"], "grid"
        if status:
            status = cells(shown(status))
            mid.put(max(0, (w - len(status)) // 2), status[:w], "status")
        return rows
    mins, maxs, rms = columns
    sub = 2 * height
    for col in range(w):
        lo, hi, r = float(mins[col]), float(maxs[col]), float(rms[col])
        if lo > hi:  # no samples in this column (past the end)
            continue
        top = int(math.floor((1 - hi) / 2 * sub))
        bottom = int(math.ceil((1 - lo) / 2 * sub))
        if bottom <= top:
            top = min(top, sub - 1)
            bottom = top + 1
        rtop = (1 - r) / 2 * sub
        rbot = (1 + r) / 2 * sub
        for y in range(height):
            u, d = 2 * y, 2 * y + 1
            up = top <= u < bottom
            down = top <= d < bottom
            if not (up or down):
                continue
            ch = g["full"] if up and down else g["upper"] if up else g["lower"]
            inner = rtop <= d and u < rbot
            rows[y].chars[col] = ch
            rows[y].styles[col] = "rms" if inner else "peak"
    return rows


_GRID: dict = {}  # the last grid drawn (every lane's row starts from the same one)


def grid_row(view, length: int, g: dict) -> Row:
    key = (view.first, view.fpc, view.width, length, g["grid"])
    got = _GRID.get(key)
    if got is None:
        got = Row(view.width)
        for col in range(view.width):
            a, _ = view.column_frames(col)
            if a < length and _column_has_multiple(view, col, 10) is not None:
                got.chars[col], got.styles[col] = g["grid"], "grid"
        _GRID.clear()
        _GRID[key] = got
    row = Row(0)
    row.chars, row.styles = list(got.chars), list(got.styles)
    return row


def mark_row(view, track, length: int, g: dict, ascii_only: bool) -> Row:
    row = grid_row(view, length, g)
    first, last = view.first, view.last
    used: dict[int, int] = {}
    for m in track.marks_between(math.floor(first), last):
        col = view.column_of(m.frame)
        if col is None:
            continue
        used[col] = used.get(col, 0) + 1
        ch = one_cell(m.char, ascii_only) if used[col] == 1 else "+"
        row.chars[col], row.styles[col] = ch, "mark"
    return row


def key_style(keyset, key: str) -> str:
    if keyset is None:
        return "key0"
    i = keyset.index(key)
    return "unknown" if i < 0 else f"key{i % KEY_COLOURS}"


def event_rows(view, kt, keyset, length: int, g: dict, ascii_only: bool) -> Row:
    """The events row (glyph + label per occupied column); its curve rows are
    :func:`~soundsync_tui.widgets.lane_curve.curve_rows`.

    Works per visible column (two bisections each), so its cost does not grow
    with the number of events in the view."""
    events_row = grid_row(view, length, g)
    if kt is None or not kt.events:
        return events_row
    w = view.width
    frames, events = kt.frames, kt.events
    first, fpc = view.first, view.fpc  # view.column_frames(col), inlined
    occupied = []  # (column, index of its first event, count)
    for col in range(w):
        a = first + col * fpc
        b = a + fpc
        i = bisect_left(frames, a - 1e-9)
        j = bisect_left(frames, b - 1e-9)
        if j > i:
            occupied.append((col, i, j - i))
    for k, (col, i, count) in enumerate(occupied):
        e = events[i]
        style = key_style(keyset, e.key) if count == 1 else "crowded"
        glyph = g["many"] if count > 1 else g.get(e.smooth, "?")
        events_row.chars[col], events_row.styles[col] = glyph, style
        nxt = occupied[k + 1][0] if k + 1 < len(occupied) else w
        room = nxt - col - 1
        if room > 0:
            # a label never shows a number cut short ("×0" for ×0.9, "1" for 12):
            # the value goes first, then the count is left out
            if count > 1:
                label = f"{count}" if len(str(count)) <= room else ""
            else:
                label = cells(e.key[: room + 1], ascii_only)[:room]
                if e.value != 1.0:
                    value = ("x" if ascii_only else "\u00d7") + format_frame(round(e.value, 3))
                    if len(label) + len(value) <= room:
                        label += value
            if label:
                events_row.put(col + 1, label, style)
    return events_row


# -- from cells to Strips ------------------------------------------------------
GUTTER = 9  # the lane names' columns, left of the time columns

STYLES = {
    "bg": Style(color="#808080", bgcolor="#101418"),
    "grid": Style(color="#3a4048", bgcolor="#101418"),
    "ruler": Style(color="#c0c8d0", bgcolor="#101418"),
    "second": Style(color="#f0d060", bgcolor="#101418", bold=True),
    "seconds": Style(color="#f0d060", bgcolor="#101418"),
    "peak": Style(color="#2e7d6b", bgcolor="#101418"),
    "rms": Style(color="#5fe0b8", bgcolor="#101418"),
    "status": Style(color="#e0e0e0", bgcolor="#101418", italic=True),
    "mark": Style(color="#ffcc66", bgcolor="#101418", bold=True),
    "unknown": Style(color="#ff5050", bgcolor="#101418", bold=True),
    "crowded": Style(color="#8fa8c8", bgcolor="#101418"),
    "gutter": Style(color="#a0a8b0", bgcolor="#1c2128"),
    "gutter_current": Style(color="#101418", bgcolor="#7fb4ff", bold=True),
}
_KEY_COLOURS = [
    "#7fb4ff",
    "#ff9f6b",
    "#b8e986",
    "#e58fff",
    "#ffd866",
    "#6be0ff",
    "#ff6b9f",
    "#c0c0ff",
]
for _i, _c in enumerate(_KEY_COLOURS):
    STYLES[f"key{_i}"] = Style(color=_c, bgcolor="#101418", bold=True)
PLAYHEAD = Style(bgcolor="#e8e8e8", color="#101418")
SELECTION = Style(bgcolor="#2a3f66")
# each style under the playhead, combined once (not per cell and key); the same
# object for styles that come out alike, so that the cells join into few runs
_ALIKE: dict[Style, Style] = {PLAYHEAD: PLAYHEAD}
_UNDER_PLAYHEAD = {
    name: _ALIKE.setdefault(style + PLAYHEAD, style + PLAYHEAD) for name, style in STYLES.items()
}


def overlay_segments(
    row, starts: list[int], segments: list[Segment], a: int, b: int
) -> list[Segment]:
    """The row's segments with columns ``a:b`` in the playhead's style: the
    runs before and after are reused, the two runs it cuts are split (every
    cell is one character wide, see :func:`~soundsync_tui.model.text.one_cell`)."""
    chars, styles = row.chars, row.styles
    i = bisect_right(starts, a) - 1
    j = bisect_right(starts, b - 1) - 1
    out = segments[:i]
    if a > starts[i]:
        seg = segments[i]
        out.append(Segment(seg.text[: a - starts[i]], seg.style))
    n = len(chars)
    under = _UNDER_PLAYHEAD
    run: list[str] = []
    run_style = None
    for c in range(a - GUTTER, b - GUTTER):  # runs of one style, not a Segment a cell
        ch, style = (chars[c], under[styles[c]]) if c < n else (" ", PLAYHEAD)
        if style is not run_style:
            if run:
                out.append(Segment("".join(run), run_style))
            run, run_style = [], style
        run.append(ch)
    if run:
        out.append(Segment("".join(run), run_style))
    seg = segments[j]
    end = starts[j] + len(seg.text)
    if b < end:
        out.append(Segment(seg.text[b - starts[j] :], seg.style))
    out += segments[j + 1 :]
    return out


def row_strip(row, gtext: str, gstyle, sel, width: int):
    """The row's Strip, with the first column of each of its segments and the
    segments themselves (for :func:`overlay_segments`)."""
    segments = [Segment(gtext[:width], gstyle)]
    starts = [0]
    chars, styles = row.chars, row.styles
    run_text, run_style, run_start = [], None, GUTTER
    for col in range(min(len(chars), width - GUTTER)):
        st = STYLES[styles[col]]
        if sel is not None and col in sel:
            st = st + SELECTION
        if st is not run_style and st != run_style:
            if run_text:
                segments.append(Segment("".join(run_text), run_style))
                starts.append(run_start)
            run_text, run_style, run_start = [], st, GUTTER + col
        run_text.append(chars[col])
    if run_text:
        segments.append(Segment("".join(run_text), run_style))
        starts.append(run_start)
    used = min(width, len(gtext)) + max(0, min(len(chars), width - GUTTER))
    strip = Strip(segments, used).adjust_cell_length(width)
    if len(strip) != len(segments):  # padded (or cut) to the width
        segments = list(strip)
        starts = [0]
        for seg in segments[:-1]:
            starts.append(starts[-1] + len(seg.text))
    return strip, starts, segments
