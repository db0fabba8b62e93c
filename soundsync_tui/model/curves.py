"""Key weights at any frame (FORMAT-NOTES §10), a pure function of the events.

An event of key ``k`` with value ``v`` at frame ``f`` means: at ``f``, ``k``
weighs ``v`` and every other key of the keyset weighs 0.  Between two events
the *incoming* smooth type of the later one shapes the transition:

- ``flat``: zero tangents at both keys (ease out of one, ease into the next;
  each key holds still for an instant);
- ``linear``: a straight segment from the previous event;
- ``smooth``: a cubic Hermite spline whose tangents follow the neighbouring
  keys (Catmull-Rom), as an Alias animation curve's spline tangents do.

Before the first event every weight is 0 (neutral); after the last, the last
pose holds.
"""

from __future__ import annotations

from bisect import bisect_right

_EPS = 1e-12


def _frame(e) -> float:
    return e.frame


def _weight(e, key: str) -> float:
    return e.value if e.key == key else 0.0


def weights_at(events, frame: float, frames=None) -> dict[str, float]:
    """The weight of every key at ``frame`` (FORMAT-NOTES §10).

    Parameters
    ----------
    events : list
        Frame-sorted objects with ``frame``, ``key``, ``smooth`` and
        ``value`` (a :class:`~.keytrack.Keytrack`'s ``events``).
    frame : float
        Any frame, fractional or outside the events.
    frames : list, optional
        The events' frames (a keytrack's ``frames``): searched instead of the events.

    Returns
    -------
    dict of str to float
        Every key that does not weigh 0 (absent keys weigh 0); empty before
        the first event, the last pose after the last.
    """
    i = (bisect_right(frames, frame) if frames else bisect_right(events, frame, key=_frame)) - 1
    if i < 0:
        return {}
    a = events[i]
    if a.frame == frame or i == len(events) - 1:
        return {a.key: a.value} if abs(a.value) > _EPS else {}
    b = events[i + 1]
    span = b.frame - a.frame
    u = (frame - a.frame) / span
    keys = {a.key, b.key}
    out = {}
    if b.smooth == "linear":
        for k in keys:
            p0, p1 = _weight(a, k), _weight(b, k)
            out[k] = p0 + (p1 - p0) * u
    elif b.smooth == "smooth":
        prev = events[i - 1] if i > 0 else None
        nxt = events[i + 2] if i + 2 < len(events) else None
        if prev is not None:
            keys.add(prev.key)
        if nxt is not None:
            keys.add(nxt.key)
        u2, u3 = u * u, u * u * u
        h00 = 2 * u3 - 3 * u2 + 1
        h10 = u3 - 2 * u2 + u
        h01 = -2 * u3 + 3 * u2
        h11 = u3 - u2
        for k in keys:
            p0, p1 = _weight(a, k), _weight(b, k)
            chord = (p1 - p0) / span
            m0 = ((p1 - _weight(prev, k)) / (b.frame - prev.frame)) if prev is not None else chord
            m1 = ((_weight(nxt, k) - p0) / (nxt.frame - a.frame)) if nxt is not None else chord
            out[k] = h00 * p0 + h10 * span * m0 + h01 * p1 + h11 * span * m1
    else:  # flat, and anything unknown
        h = u * u * (3 - 2 * u)
        for k in keys:
            p0, p1 = _weight(a, k), _weight(b, k)
            out[k] = p0 + (p1 - p0) * h
    return {k: w for k, w in out.items() if abs(w) > _EPS}


def dominant_key(events, frame: float) -> str | None:
    """The key that weighs most at ``frame`` (``None`` before the first event or
    when every weight is 0).  A tie goes to the key of the later event."""
    weights = weights_at(events, frame)
    if not weights:
        return None
    i = bisect_right(events, frame, key=_frame)
    later = events[i].key if i < len(events) else None
    return max(weights, key=lambda k: (weights[k], k == later))
