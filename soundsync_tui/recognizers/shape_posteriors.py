"""Phone posteriors (per 10 ms) to mouth-shape probabilities per animation frame."""

from __future__ import annotations

import numpy as np

from .shapes import NEXT, REST, SHAPE_SETS, normalise_phone

HH_LOOKAHEAD = 6  # 10 ms frames: where an ``HH`` frame looks for the shape it takes
BILABIAL_PHONES = ("M", "B", "P", "EM")
CLOSURE_WINDOW = 3  # 10 ms frames either side within which a closure peak is the highest
CLOSURE_SIDE = 10  # 10 ms frames before and after a peak in which the bilabials must be lower


def shape_matrix(names: tuple[str, ...], shape_set: str) -> tuple[np.ndarray, np.ndarray]:
    """``(phones, shapes)`` 0/1 matrix of each phone's shape, and a mask of the
    phones that take the next phone's shape (``HH``)."""
    table, shapes = SHAPE_SETS[shape_set]
    rest = REST[shape_set]
    m = np.zeros((len(names), len(shapes)))
    follows = np.zeros(len(names), dtype=bool)
    for i, name in enumerate(names):
        shape = table.get(normalise_phone(name), rest)
        if shape == NEXT:
            follows[i] = True
        else:
            m[i, shapes.index(shape)] = 1.0
    return m, follows


def frame_posteriors(
    post: np.ndarray,
    names: tuple[str, ...],
    shape_set: str,
    times: np.ndarray,
    fps: float,
    n: int,
) -> np.ndarray:
    """``(n, shapes)``: the summed probability of each shape over the 10 ms frames
    (centred at ``times`` seconds) that fall in each animation frame.  A phone that
    takes the next phone's shape lends its probability to the shapes seen
    ``HH_LOOKAHEAD`` frames later."""
    m, follows = shape_matrix(names, shape_set)
    q = post @ m
    if follows.any() and len(q):
        ahead = q[np.minimum(np.arange(len(q)) + HH_LOOKAHEAD, len(q) - 1)]
        ahead = ahead / np.maximum(ahead.sum(axis=1, keepdims=True), 1e-12)
        q = q + post[:, follows].sum(axis=1, keepdims=True) * ahead
    out = np.zeros((n, m.shape[1]))
    f = np.floor(np.asarray(times) * fps).astype(np.int64)
    inside = (f >= 0) & (f < n)
    np.add.at(out, f[inside], q[inside])
    return out


def most_probable(frames: np.ndarray, shape_set: str) -> list[str]:
    """The most probable shape of each animation frame (rest where nothing was heard)."""
    _, shapes = SHAPE_SETS[shape_set]
    rest = REST[shape_set]
    best = frames.argmax(axis=1) if len(frames) else []
    return [shapes[b] if frames[i].sum() > 0 else rest for i, b in enumerate(best)]


def with_neighbours(frames: np.ndarray, weight: float) -> np.ndarray:
    """``frames`` (``(n, shapes)`` probabilities) with ``weight`` times each
    neighbouring frame's added; a frame in which nothing was heard stays empty."""
    out = np.array(frames, dtype=np.float64, copy=True)
    if weight <= 0 or len(out) < 2:
        return out
    out[1:] += weight * frames[:-1]
    out[:-1] += weight * frames[1:]
    out[np.asarray(frames).sum(axis=1) <= 0] = 0.0
    return out


def choose(frames: np.ndarray, shape_set: str, neighbours: float, closed: str) -> list[str]:
    """The shape of each animation frame: the most probable once each frame's
    probabilities have ``neighbours`` times its neighbours' added
    (:func:`with_neighbours`: a shape heard for one frame between two others
    must be surer of itself to win it).  A frame whose own most probable shape is
    ``closed`` stays closed (a P, B or M is short).  ``neighbours`` 0: each frame
    alone (:func:`most_probable`)."""
    own = most_probable(frames, shape_set)
    if neighbours <= 0:
        return own
    out = most_probable(with_neighbours(frames, neighbours), shape_set)
    return [a if a == closed else b for a, b in zip(own, out, strict=True)]


def closure_peaks(
    post: np.ndarray,
    names: tuple[str, ...],
    times: np.ndarray,
    fps: float,
    n: int,
    rise: float,
    closed: np.ndarray | None = None,
) -> np.ndarray:
    """The animation frames (sorted, unique) where the summed posterior of the
    bilabial phones (M, B, P) peaks: the highest within ``CLOSURE_WINDOW`` 10 ms
    frames either side, and at least ``rise`` above its lowest in the
    ``CLOSURE_SIDE`` frames before it or in those after it (either: a bilabial
    after another consonant or before a pause may not fall again on that side, and
    a P or B whose burst is heard as another stop rises only into it).  The lips shut
    on a bilabial for a few tens of milliseconds, which the acoustic model often
    hears as a stop or a nasal of another place: the closure then wins no frame of
    its own although the bilabials' probability rises there.  ``closed``: a second
    opinion per 10 ms frame, the probability that the lips are closed
    (:mod:`.lip_closure`); the peaks are then those of the mean of the two.
    ``rise`` above 1 finds none."""
    if rise > 1 or not len(post):
        return np.zeros(0, dtype=np.int64)
    cols = [i for i, name in enumerate(names) if normalise_phone(name) in BILABIAL_PHONES]
    b = post[:, cols].sum(axis=1) if cols else np.zeros(len(post))
    if closed is not None:
        b = 0.5 * (b + np.asarray(closed, dtype=np.float64)[: len(b)])
    view = np.lib.stride_tricks.sliding_window_view
    w, side = CLOSURE_WINDOW, CLOSURE_SIDE
    around = view(np.concatenate([np.full(w, -1.0), b, np.full(w, -1.0)]), 2 * w + 1).max(axis=1)
    padded = np.concatenate([np.full(side, np.inf), b, np.full(side, np.inf)])
    mins = view(padded, side).min(axis=1)  # mins[j]: lowest of padded[j : j + side]
    before, after = mins[: len(b)], mins[side + 1 : side + 1 + len(b)]
    # the lower side; a side with no frames (the piece's first or last) is not one
    floor = np.minimum(before, after)
    floor = np.where(np.isinf(floor), 0.0, floor)
    peaks = np.flatnonzero((b >= around) & (b - floor >= rise))
    f = np.floor(np.asarray(times)[peaks] * fps).astype(np.int64)
    return np.unique(f[(f >= 0) & (f < n)])


def with_closures(frames: list[str], peaks, closed: str) -> list[str]:
    """``frames`` with the closed shape at each peak frame that has none within one
    frame of it."""
    out = list(frames)
    for f in peaks:
        if closed not in out[max(0, f - 1) : f + 2]:
            out[f] = closed
    return out
