"""The pose at every frame as an image sequence, ``NAME.0001.png`` ...
(for compositing and animatics), drawn from the keyshape images as the
preview's windows draw them, without geometry:

- ``view="mixed"`` (the Mixed window): each keyset's key images cross-faded
  by their weights at the frame, averaged over the keysets that have a pose;
- ``view="keyset"`` with one keyset: that keyset's pose alone (the Keyset
  window).

Frame ``f`` (ours, 0-based) is file number ``f + 1``, four digits or more.
Before the first event (no pose) a frame is black.  Every picture is fitted
into ``size`` pixels; a pose that repeats is encoded once.  A key whose
image cannot be loaded is an error that names it, before anything is written.
"""

from __future__ import annotations

import io
from collections.abc import Callable
from pathlib import Path

import numpy as np
from PIL import Image

from ..images.blend import BlendCache, fit_in_box, mix_layers
from ..images.load import ThumbnailCache
from ..model.text import shown
from .cues import InteropError


def _png(rgb: np.ndarray) -> bytes:
    buf = io.BytesIO()
    Image.fromarray(rgb, "RGB").save(buf, format="PNG", optimize=False)
    return buf.getvalue()


def render_sequence(
    keyset_file,
    track,
    names: list[str],
    end: int,
    image_path: Callable[[str], Path | None],
    size: tuple[int, int] = (256, 256),
):
    """Yield ``(frame, png_bytes)`` for frames 0..end.

    Parameters
    ----------
    names : list of str
        The keysets drawn (one: the Keyset window; several: the Mixed window).
    image_path : callable
        A key's image name -> its path (None when it has none).
    """
    w, h = size
    thumbs = ThumbnailCache(max_entries=4096)
    blends = BlendCache(max_entries=64)
    problems = []
    for name in names:
        ks = keyset_file.sets.get(name)
        if ks is None:
            raise InteropError(f"no keyset '{shown(name)}' in {keyset_file.path}")
        for key in ks.keys:
            path = image_path(key.image) if key.image else None
            if path is None:
                problems.append(f"{name}.{key.name} has no image")
                continue
            t = thumbs.thumbnail(path, w, h)
            if t.error:
                problems.append(f"{name}.{key.name}: {t.error}")
    if problems:
        raise InteropError("; ".join(shown(p, 200) for p in problems))
    black = _png(np.zeros((h, w, 3), np.uint8))
    last_pose, last_png = None, None
    for frame in range(end + 1):
        layers = mix_layers(keyset_file, track, names, frame, image_path)
        pose = [[(weight, thumbs.thumbnail(p, w, h)) for weight, p in layer] for layer in layers]
        picture = blends.blended(pose)
        if picture is None:
            yield frame, black
            continue
        if picture is last_pose:
            yield frame, last_png
            continue
        last_pose, last_png = picture, _png(fit_in_box(picture.rgb, w, h))
        yield frame, last_png


def file_name(stem: Path, frame: int) -> Path:
    return stem.with_name(f"{stem.name}.{frame + 1:04d}.png")
