"""A Blender Python script that keys the shape keys of the active object.

SoundSync's ``-B`` batch mode applied a track to geometry; without geometry
here, the script carries the evaluated animation: for each key of the chosen
keytracks, the weight curve of FORMAT-NOTES §10 at every frame (a run of equal
values is keyed at its ends only), keyed on the shape key of the same name
with linear interpolation.  Our frame ``f`` is Blender's frame
``scene.frame_start + f``; the scene's rate is set to the track's.  A key the
object has no shape key for is an error that names every missing one, before
anything is keyed.  Run it in Blender (Text Editor > Run Script, or
``blender file.blend --python keys.py``).
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from ..model.text import shown
from .cues import InteropError
from .weights import curves

TEMPLATE = '''"""Shape-key animation written by soundsync-tui from {source}."""
import bpy

FPS = {fps!r}
CURVES = {curves_literal}


def main(obj=None):
    obj = obj or bpy.context.active_object
    if obj is None or getattr(obj.data, "shape_keys", None) is None:
        raise RuntimeError("select an object with shape keys named after the keys")
    blocks = obj.data.shape_keys.key_blocks
    missing = sorted(k for k in CURVES if k not in blocks)
    if missing:
        raise RuntimeError("no shape key for: " + ", ".join(missing))
    scene = bpy.context.scene
    scene.render.fps = max(1, round(FPS))
    scene.render.fps_base = scene.render.fps / FPS
    start = scene.frame_start
    prefs = bpy.context.preferences.edit
    old = prefs.keyframe_new_interpolation_type
    prefs.keyframe_new_interpolation_type = "LINEAR"
    try:
        last = 0
        for name, points in CURVES.items():
            block = blocks[name]
            for frame, value in points:
                block.value = value
                block.keyframe_insert("value", frame=start + frame)
                last = max(last, frame)
        scene.frame_end = max(scene.frame_end, start + last)
    finally:
        prefs.keyframe_new_interpolation_type = old
    return obj


if __name__ == "__main__":
    main()
'''


def _thin(values: np.ndarray) -> list[list[float]]:
    """(frame, value) points: every change, and both ends of a run of equal values."""
    n = len(values)
    keep = np.ones(n, dtype=bool)
    if n > 2:
        same_prev = np.isclose(values[1:-1], values[:-2], atol=1e-7)
        same_next = np.isclose(values[1:-1], values[2:], atol=1e-7)
        keep[1:-1] = ~(same_prev & same_next)
    return [[int(f), round(float(values[f]), 6)] for f in np.nonzero(keep)[0]]


def write_script(track, keytracks: list[str], end: int, keys) -> str:
    """The script's text: the curves of ``keytracks`` from frame 0 to ``end``."""
    frames, columns, table = curves(track, keytracks, end, keys)
    data: dict[str, list[list[float]]] = {}
    for j, (_kt, key) in enumerate(columns):
        if key in data:
            raise InteropError(
                f"key '{shown(key)}' is in two of the keytracks exported: export one of them"
            )
        data[key] = _thin(table[:, j])
    literal = json.dumps(data, ensure_ascii=True)
    return TEMPLATE.format(
        source=shown(Path(str(track.path)).name).replace('"', "'"),
        fps=float(track.fps),
        curves_literal=literal,
    )
