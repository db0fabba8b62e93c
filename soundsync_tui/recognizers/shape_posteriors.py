"""Phone posteriors (per 10 ms) to mouth-shape probabilities per animation frame."""

from __future__ import annotations

import numpy as np

from .shapes import NEXT, REST, SHAPE_SETS, normalise_phone

HH_LOOKAHEAD = 6  # 10 ms frames: where an ``HH`` frame looks for the shape it takes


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
