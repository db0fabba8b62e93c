"""A keytrack lane's value curve over several rows (#12, 4).

When the layout has rows to spare, each keytrack lane's curve takes up to
:data:`MAX_CURVE_ROWS` rows: a column's weight fills full cells from the
bottom and the eighth (``g["levels"]``, ASCII ``" .:-=+*#%"`` in ``--ascii``)
at its top, so a curve of ``n`` rows shows ``8 * n`` levels; one row is the
curve of a lane with no rows to spare.

Per visible column (one bisection and one weight each), so its cost does not
grow with the number of events in the view; the timeline caches the rows per
lane."""

from __future__ import annotations

from bisect import bisect_right

from ..model.curves import weights_at
from .timeline_draw import Row, key_style

MAX_CURVE_ROWS = 4


def curve_rows(view, kt, keyset, length: int, g: dict, rows: int) -> list[Row]:
    """``rows`` curve rows, top first: the weight of the key of the next event
    (its incoming transition) in each column."""
    out = [Row(view.width) for _ in range(rows)]
    if kt is None or not kt.events:
        return out
    frames, events = kt.frames, kt.events
    levels = g["levels"]
    step = len(levels) - 1  # levels a cell
    top = step * rows
    # zoomed out, a column holds several transitions: one colour reads better
    # (and draws faster) than a colour per key
    per_key = view.fpc <= 2
    first, fpc = view.first, view.fpc  # view.column_frames(col), inlined
    for col in range(view.width):
        a = first + col * fpc
        b = a + fpc
        if a >= length:
            break
        mid = (a + b) / 2 if fpc > 1 else a
        j = bisect_right(frames, mid) - 1
        if j < 0:
            continue
        target = events[j + 1] if j + 1 < len(events) else events[j]
        weight = weights_at(events, mid, frames).get(target.key, 0.0)
        level = int(round(max(0.0, min(1.0, weight)) * top))
        if not level:
            continue
        style = key_style(keyset, target.key) if per_key else "crowded"
        for r in range(rows):  # r = 0 the bottom row
            fill = min(step, level - step * r)
            if fill <= 0:
                break
            row = out[rows - 1 - r]
            row.chars[col], row.styles[col] = levels[fill], style
    return out


def lane_heights(shared: int, lanes: int, wave_min: int) -> tuple[int, int]:
    """(curve rows a lane, waveform rows) for ``shared`` rows between the
    waveform and ``lanes`` keytrack lanes (an events row and its curve rows
    each): the curves grow, up to :data:`MAX_CURVE_ROWS`, while the waveform
    keeps at least half the rows and at least ``wave_min``; the waveform
    takes the rest (2 rows at least)."""
    curve = 1
    while (
        lanes
        and curve < MAX_CURVE_ROWS
        and shared - lanes * (curve + 2) >= max(wave_min, (shared + 1) // 2)
    ):
        curve += 1
    return curve, max(2, shared - lanes * (curve + 1))
