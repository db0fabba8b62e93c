"""The Mixed window's picture: key images cross-faded by their weights at a frame.

Without geometry, SoundSync's Mixed window shows every keyset combined: per
keyset, the images of its keys weighted by
:func:`~soundsync_tui.model.curves.weights_at` (so transitions cross-fade),
then the mean over the keysets that have a pose.

- :func:`mix_layers` says *what* to blend at a frame: per keyset, the image
  paths of its keys and their weights (model work, no pixels).
- :func:`blend` blends pictures on integers: each keyset's weights are made
  to sum to one and quantised to :data:`QUANTUM` steps, the pixels summed in
  ``uint64`` and rounded half to even, so the result is exact and the same on
  every machine (a pixel exactly halfway rounds to even, where the float64
  sums this replaced went either way by their rounding error).
- :class:`BlendCache` keeps recent blends, keyed by the pictures (their
  identity), the quantised weights and the size: asking again for the same
  pose returns the same object without touching a pixel.  It is safe to share
  between threads (the preview blends in a worker).
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np

from soundsync_tui.images.load import Thumbnail, resize_to_fit
from soundsync_tui.model.curves import weights_at

QUANTUM = 65536
"""Steps a keyset's weights are quantised to (they then sum to exactly this)."""

Layer = Sequence[tuple[float, np.ndarray]]
"""One keyset's pictures and their weights."""


def events_of(track, name: str) -> list:
    """The events of keyset ``name``'s keytrack in ``track`` (none without one)."""
    kt = track.keytrack(name) if track is not None else None
    return kt.events if kt is not None else []


def mix_layers(
    keyset_file, track, names: Sequence[str], frame: float, image_path: Callable[[str], Path | None]
) -> list[list[tuple[float, Path]]]:
    """What the Mixed window blends at ``frame``: per keyset (in ``names``
    order), ``(weight, path)`` of each key that weighs more than 0 and has an
    image (``image_path`` gives its path, or None when there is none).  Keys
    are in name order, so the sums come out the same every run; a keyset with
    no such key gives an empty list."""
    layers = []
    for name in names:
        keyset = keyset_file.sets[name]
        layer = []
        for key_name, weight in sorted(weights_at(events_of(track, name), frame).items()):
            key = keyset.key(key_name)
            if weight <= 0 or key is None or not key.image:
                continue
            path = image_path(key.image)
            if path is not None:
                layer.append((weight, path))
        layers.append(layer)
    return layers


def quantise(weights: Sequence[float]) -> tuple[int, ...]:
    """Positive weights made to sum to one, in steps of ``1 / QUANTUM``.

    The remainders are given to the largest fractions (ties to the first), so
    the steps sum to :data:`QUANTUM` exactly: a picture blended with itself
    comes out unchanged.
    """
    if len(weights) <= 1:
        return (QUANTUM,) * len(weights)
    total = float(sum(weights))
    exact = [w / total * QUANTUM for w in weights]
    steps = [int(e) for e in exact]
    left = QUANTUM - sum(steps)
    if left:
        order = sorted(range(len(exact)), key=lambda i: (steps[i] - exact[i], i))
        for i in order[:left]:
            steps[i] += 1
    return tuple(steps)


def fit_in_box(rgb: np.ndarray, box_w: int, box_h: int) -> np.ndarray:
    """A picture resized to fit ``box_w x box_h`` and centred on black (``uint8``)."""
    if rgb.shape[:2] == (box_h, box_w):
        return rgb
    rgb = resize_to_fit(rgb, box_w, box_h)
    out = np.zeros((box_h, box_w, 3), dtype=np.uint8)
    h, w = min(rgb.shape[0], box_h), min(rgb.shape[1], box_w)
    y0, x0 = (box_h - h) // 2, (box_w - w) // 2
    out[y0 : y0 + h, x0 : x0 + w] = rgb[:h, :w]
    return out


def blend(layers: Sequence[Layer]) -> np.ndarray | None:
    """The weighted mean of each layer, then the mean over the layers.

    Parameters
    ----------
    layers : sequence of sequences of (weight, rgb)
        Per keyset, its pictures (``uint8`` ``(h, w, 3)``) and weights; weights
        of 0 or less count as absent, and a layer with none is left out.

    Returns
    -------
    numpy.ndarray or None
        ``uint8``, the size of the first picture (every other one is fitted
        into it and centred); None when no layer has a picture.
    """
    layers = [[(w, rgb) for w, rgb in layer if w > 0] for layer in layers]
    layers = [layer for layer in layers if layer]
    if not layers:
        return None
    box_h, box_w = layers[0][0][1].shape[:2]
    # sums of QUANTUM * 255 per layer: 32 bits hold 256 layers
    acc = np.zeros((box_h, box_w, 3), dtype=np.uint32 if len(layers) <= 256 else np.uint64)
    for layer in layers:
        for step, (_, rgb) in zip(quantise([w for w, _ in layer]), layer, strict=True):
            if step:
                # widen before multiplying: numpy 1.x gives uint8 * scalar a small type
                picture = fit_in_box(np.asarray(rgb, np.uint8), box_w, box_h).astype(acc.dtype)
                acc += acc.dtype.type(step) * picture
    # the exact quotient k + 1/2 is a float; any other is 1/(QUANTUM * layers) or more
    # away from it, far more than float64's error, so this rounds exactly, halves to even
    return np.rint(acc / (QUANTUM * len(layers))).astype(np.uint8)


class BlendCache:
    """Recent blends of thumbnails, least recently used dropped.

    Parameters
    ----------
    max_entries : int
        Blends kept.
    """

    def __init__(self, max_entries: int = 256):
        self.max_entries = max_entries
        self._items: OrderedDict[tuple, tuple[tuple[Thumbnail, ...], Thumbnail | None]] = (
            OrderedDict()
        )
        self._lock = threading.Lock()
        self.hits = 0
        self.misses = 0

    @staticmethod
    def _prepare(layers: Sequence[Sequence[tuple[float, Thumbnail]]]):
        """The pictures that count (positive weight, loaded: a load error shows
        no pose) and the cache key ``(pictures, quantised weights, size)``."""
        usable = [
            [(w, t) for w, t in layer if w > 0 and t is not None and not t.error]
            for layer in layers
        ]
        usable = [layer for layer in usable if layer]
        size = usable[0][0][1].rgb.shape[:2] if usable else None
        key = (
            tuple(
                tuple(zip((id(t) for _, t in layer), quantise([w for w, _ in layer]), strict=True))
                for layer in usable
            ),
            size,
        )
        return usable, key, tuple(t for layer in usable for _, t in layer)

    def _get(self, key, thumbs) -> tuple[bool, Thumbnail | None]:
        with self._lock:
            hit = self._items.get(key)
            if hit is not None and all(a is b for a, b in zip(hit[0], thumbs, strict=True)):
                self._items.move_to_end(key)
                self.hits += 1
                return True, hit[1]
        return False, None

    def peek(
        self, layers: Sequence[Sequence[tuple[float, Thumbnail]]]
    ) -> tuple[bool, Thumbnail | None]:
        """``(found, blend)``: the cached blend, without blending on a miss."""
        _, key, thumbs = self._prepare(layers)
        return self._get(key, thumbs)

    def blended(self, layers: Sequence[Sequence[tuple[float, Thumbnail]]]) -> Thumbnail | None:
        """The blend of thumbnails (see :func:`blend`) as a thumbnail, or None
        when no picture weighs anything; the same object while it is cached.

        The cache holds the pictures themselves, so a key made of their ``id``
        cannot be reused by other objects while the entry lives.
        """
        usable, key, thumbs = self._prepare(layers)
        found, result = self._get(key, thumbs)
        if found:
            return result
        rgb = blend([[(w, t.rgb) for w, t in layer] for layer in usable])
        result = None if rgb is None else Thumbnail(rgb, None, "mixed")
        with self._lock:
            self.misses += 1
            self._items[key] = (thumbs, result)
            while len(self._items) > self.max_entries:
                self._items.popitem(last=False)
        return result
