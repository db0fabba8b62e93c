"""Per-frame weight curves (CSV and JSON) for Maya, Blender, Unity or Godot
scripts: one column per key, the weights of FORMAT-NOTES §10 (flat, linear,
smooth) evaluated at every frame from 0 to the end.

:func:`weight_table` evaluates a whole keytrack at once with NumPy; it gives
the same numbers as :func:`soundsync_tui.model.curves.weights_at` frame by
frame (tested), a few hundred times faster.
"""

from __future__ import annotations

import io
import json

import numpy as np

from ..model.track import TrackFile
from .cues import InteropError


def weight_table(events, frames: np.ndarray, keys: list[str]) -> np.ndarray:
    """Weights of ``keys`` at ``frames``: an array (len(frames), len(keys)).

    ``events`` are a keytrack's frame-sorted events (``frame``, ``key``,
    ``smooth``, ``value``).
    """
    frames = np.asarray(frames, dtype=np.float64)
    out = np.zeros((len(frames), len(keys)))
    n = len(events)
    if n == 0 or not keys:
        return out
    col = {k: j for j, k in enumerate(keys)}
    ef = np.array([e.frame for e in events], dtype=np.float64)
    pose = np.zeros((n + 2, len(keys)))  # row r+1 is event r; rows 0 and n+1 stay 0
    for r, e in enumerate(events):
        if e.key in col:
            pose[r + 1, col[e.key]] = e.value
    kind = np.array([{"linear": 1, "smooth": 2}.get(e.smooth, 0) for e in events])
    i = np.searchsorted(ef, frames, side="right") - 1
    held = (i >= 0) & (i >= n - 1)
    out[held] = pose[n]  # after the last event (and on it): the last pose
    seg = (i >= 0) & (i < n - 1)
    if not seg.any():
        return out
    a = i[seg]
    t = frames[seg]
    fa, fb = ef[a], ef[a + 1]
    span = fb - fa
    u = ((t - fa) / span)[:, None]
    p0, p1 = pose[a + 1], pose[a + 2]
    k = kind[a + 1]
    res = p0 + (p1 - p0) * (u * u * (3 - 2 * u))  # flat
    lin = k == 1
    res[lin] = (p0 + (p1 - p0) * u)[lin]
    sm = k == 2
    if sm.any():
        a2, u2, s2 = a[sm], u[sm], span[sm][:, None]
        q0, q1 = p0[sm], p1[sm]
        chord = (q1 - q0) / s2
        has_prev = (a2 > 0)[:, None]
        has_next = (a2 + 2 < n)[:, None]
        fprev = ef[np.maximum(a2 - 1, 0)][:, None]
        fnext = ef[np.minimum(a2 + 2, n - 1)][:, None]
        wprev = pose[a2]  # event a2-1 (row 0, zeros, when none)
        wnext = pose[np.minimum(a2 + 3, n + 1)]
        with np.errstate(divide="ignore", invalid="ignore"):
            m0 = np.where(has_prev, (q1 - wprev) / (fb[sm][:, None] - fprev), chord)
            m1 = np.where(has_next, (wnext - q0) / (fnext - fa[sm][:, None]), chord)
        uu, uuu = u2 * u2, u2 * u2 * u2
        h00 = 2 * uuu - 3 * uu + 1
        h10 = uuu - 2 * uu + u2
        h01 = -2 * uuu + 3 * uu
        h11 = uuu - uu
        res[sm] = h00 * q0 + h10 * s2 * m0 + h01 * q1 + h11 * s2 * m1
    out[seg] = res
    return out


def keys_of(track: TrackFile, name: str, keyset_keys: list[str] | None) -> list[str]:
    kt = track.keytrack(name)
    if kt is None:
        raise InteropError(f"{track.path}: no keytrack '{name}'")
    if keyset_keys:
        return list(keyset_keys)
    seen: dict[str, None] = {}
    for e in kt.events:
        seen.setdefault(e.key, None)
    return list(seen)


def curves(
    track: TrackFile, keytracks: list[str], end: int, keys: dict[str, list[str] | None]
) -> tuple[np.ndarray, list[tuple[str, str]], np.ndarray]:
    """(frames, columns (keytrack, key), table) for frames 0..end inclusive."""
    frames = np.arange(0, end + 1, dtype=np.float64)
    columns, blocks = [], []
    for name in keytracks:
        ks = keys_of(track, name, keys.get(name))
        blocks.append(weight_table(track.keytrack(name).events, frames, ks))
        columns += [(name, k) for k in ks]
    table = np.hstack(blocks) if blocks else np.zeros((len(frames), 0))
    return frames, columns, table


def write_csv(track, keytracks, end, keys) -> str:
    frames, columns, table = curves(track, keytracks, end, keys)
    one = len(keytracks) == 1
    head = ["frame", "seconds"] + [k if one else f"{kt}.{k}" for kt, k in columns]
    buf = io.StringIO()
    buf.write(",".join(_csv_field(h) for h in head) + "\n")
    seconds = frames / track.fps
    data = np.column_stack([frames, seconds, table])
    fmt = ["%d", "%.6f"] + ["%.6f"] * table.shape[1]
    np.savetxt(buf, data, fmt=fmt, delimiter=",")
    return buf.getvalue()


def _csv_field(text: str) -> str:
    if any(c in text for c in ',"\n\r'):
        return '"' + text.replace('"', '""') + '"'
    return text


def write_json(track, keytracks, end, keys) -> str:
    frames, columns, table = curves(track, keytracks, end, keys)
    body: dict = {"fps": track.fps, "start": 0, "frames": int(len(frames)), "keytracks": {}}
    for j, (kt, k) in enumerate(columns):
        body["keytracks"].setdefault(kt, {})[k] = [round(float(v), 6) for v in table[:, j]]
    return json.dumps(body, ensure_ascii=False) + "\n"
