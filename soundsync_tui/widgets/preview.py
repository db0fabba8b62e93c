"""The pose preview: SoundSync's Keyset, Mixed and Reference windows.

- *Keyset*: for each keyset, the image of its dominant key at the playhead
  (:func:`soundsync_tui.model.curves.dominant_key`).
- *Mixed*: every keyset combined -- without geometry, the images of all keys
  weighted by :func:`~soundsync_tui.model.curves.weights_at` (so transitions
  cross-fade), averaged over the keysets that have a pose.
- *Reference*: an image sequence ``name.N`` from ``pix/`` placed at a start
  frame (:mod:`soundsync_tui.images.sequence`), the image at the playhead.

:meth:`PosePreview.show_frame` may be called at any rate (playback,
scrubbing): updates are coalesced to at most one every
:data:`MIN_INTERVAL` seconds and the last frame asked for is always shown.
Each window can be switched off (``show_keyset``, ``show_mixed``,
``show_reference``).

Drawing never decodes or blends on the UI thread: a draw shows what the
caches hold (thumbnails, blends of :class:`~soundsync_tui.images.blend.BlendCache`
and their cell strips) and hands what is missing to one thread worker at a
time.  Until a thumbnail arrives its view is blank under the key's caption;
the Mixed window keeps its last blend until the new one is made.  When the
worker is done the preview draws the frame it is at *then* (a result for a
frame left meanwhile is cached, not shown).
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
from textual.app import ComposeResult
from textual.containers import Horizontal
from textual.reactive import reactive
from textual.worker import get_current_worker

from soundsync_tui.images.blend import BlendCache, events_of, mix_layers
from soundsync_tui.images.load import DEFAULT_CACHE, Thumbnail, ThumbnailCache
from soundsync_tui.images.sequence import ReferenceSequence, find_sequence
from soundsync_tui.model.curves import dominant_key
from soundsync_tui.model.timing import format_frame
from soundsync_tui.widgets.cells import image_strips
from soundsync_tui.widgets.image_view import ImageView, PreviewWindow

__all__ = ["MIN_INTERVAL", "ImageView", "PosePreview", "PreviewWindow", "dominant_keys"]

MIN_INTERVAL = 1 / 30
"""Shortest time between two redraws of the preview, in seconds."""


def dominant_keys(keyset_file, track, frame: float) -> dict[str, str | None]:
    """The dominant key of every keyset at ``frame`` (for ``KeyPalette.set_active``)."""
    return {name: dominant_key(events_of(track, name), frame) for name in keyset_file.sets}


class PosePreview(Horizontal):
    """Keyset, Mixed and Reference windows for the pose at a frame.

    Parameters
    ----------
    keyset_file : KeysetFile
    project : Project
    track : TrackFile
        Its keytracks' events give the weights.
    current_keyset : str, optional
        Shown first in the Keyset window.
    image_size : (int, int)
        Each image's box, in cells.
    cache : ThumbnailCache, optional
    mode : {"truecolor", "256"}
    protocol : {"cells", "sixel", "kitty"}
        From :func:`soundsync_tui.widgets.graphics.choose_protocol`.
    compact : bool
        The Mixed picture alone, without frame, title or caption (the narrow
        layout's pose); the other windows stay off.
    """

    DEFAULT_CSS = """
    PosePreview {
        height: auto;
        width: 1fr;
    }
    """

    show_keyset: reactive[bool] = reactive(True)
    show_mixed: reactive[bool] = reactive(True)
    show_reference: reactive[bool] = reactive(True)

    def __init__(
        self,
        keyset_file,
        project,
        track,
        *,
        current_keyset: str | None = None,
        image_size: tuple[int, int] = (20, 10),
        cache: ThumbnailCache | None = None,
        mode: str = "truecolor",
        protocol: str = "cells",
        compact: bool = False,
        name: str | None = None,
        id: str | None = None,
        classes: str | None = None,
    ):
        super().__init__(name=name, id=id, classes=classes)
        self.compact = compact
        if compact:
            self.set_reactive(PosePreview.show_keyset, False)
            self.set_reactive(PosePreview.show_reference, False)
        self.keyset_file = keyset_file
        self.project = project
        self.track = track
        self.image_size = image_size
        self.cache = cache or DEFAULT_CACHE
        self.mode = mode
        names = list(keyset_file.sets)
        names.sort(key=lambda n: n != current_keyset)
        self.keyset_names = names
        self.keyset_views = {
            n: ImageView(image_size, mode, protocol, id=f"keyset-view-{i}")
            for i, n in enumerate(names)
        }
        self.mixed_view = ImageView(
            image_size, mode, protocol, id="pose-view" if compact else "mixed-view", bare=compact
        )
        self.reference_view = ImageView(image_size, mode, protocol, id="reference-view")
        self.reference: ReferenceSequence | None = None
        self.frame: float | None = None
        self.redraws = 0
        self._pending: float | None = None
        self._timer = None
        self._last_draw = 0.0
        self.blends = BlendCache()
        self._working = False  # a draw worker is running
        self.job: tuple[list[Path], list | None] | None = None
        """What the last draw left to the worker (see :meth:`prepare`)."""

    def compose(self) -> ComposeResult:
        if self.compact:
            yield self.mixed_view
            return
        yield PreviewWindow("Keyset", list(self.keyset_views.values()), id="keyset-window")
        yield PreviewWindow("Mixed", [self.mixed_view], id="mixed-window")
        yield PreviewWindow("Reference", [self.reference_view], id="reference-window")

    def on_mount(self) -> None:
        self._sync_windows()
        self.run_worker(self._preload, thread=True, exclusive=True, group="preview-images")
        # a frame asked for before mounting (or the start, frame 0) is shown now
        frame = self._pending if self._pending is not None else (self.frame or 0.0)
        self._pending = None
        self._draw(frame)

    def _preload(self) -> None:
        paths = []
        for s in self.keyset_file.sets.values():
            for key in s.keys:
                path = self._image_path(key.image)
                if path is not None:
                    paths.append(path)
        self._preload_paths(paths)

    def _preload_paths(self, paths) -> None:
        """Decode thumbnails (and draw their cells) ahead, in a thread worker,
        so drawing finds them cached."""
        w, h = self.image_size
        for path in paths:
            image_strips(self.cache.thumbnail(path, w, 2 * h), w, h, self.mode)

    # -- windows on and off ------------------------------------------------
    def watch_show_keyset(self) -> None:
        self._sync_windows()

    def watch_show_mixed(self) -> None:
        self._sync_windows()

    def watch_show_reference(self) -> None:
        self._sync_windows()

    def _sync_windows(self) -> None:
        if not self.is_mounted:
            return
        windows = (
            ("#keyset-window", self.show_keyset),
            ("#mixed-window", self.show_mixed),
            ("#reference-window", self.show_reference),
        )
        for wid, on in windows if not self.compact else ():  # compact: the picture alone
            self.query_one(wid).display = on
        if self.frame is not None:
            self._draw(self.frame)

    # -- reference ---------------------------------------------------------
    def set_reference(
        self, name: str | None, first: int = 1, start: float | None = None
    ) -> ReferenceSequence | None:
        """Load ``name.first``, ``name.first+1`` ... from ``pix/`` and place it at ``start``.

        ``None`` removes the reference.  Raises ``ValueError`` for a name that
        would leave ``pix/``.
        """
        if name is None:
            self.reference = None
        else:
            self.reference = find_sequence(self.project.pix, name, first, start)
            if self.is_mounted and len(self.reference):
                paths = self.reference.paths
                self.run_worker(
                    lambda: self._preload_paths(paths),
                    thread=True,
                    exclusive=True,
                    group="reference-images",
                )
        if self.frame is not None:
            self._draw(self.frame)
        return self.reference

    # -- frames --------------------------------------------------------------
    def show_frame(self, frame: float) -> None:
        """Show the pose at ``frame`` (coalesced; the last call always wins)."""
        self._pending = frame
        if self._timer is not None or not self.is_mounted:
            return
        wait = MIN_INTERVAL - (time.monotonic() - self._last_draw)
        if wait <= 0:
            self._flush()
        else:
            self._timer = self.set_timer(wait, self._flush)

    def _flush(self) -> None:
        self._timer = None
        if self._pending is None:
            return
        frame, self._pending = self._pending, None
        self._draw(frame)

    def _draw(self, frame: float) -> None:
        self.redraws += 1
        self._show_at(frame)

    def _show_at(self, frame: float) -> None:
        """Show ``frame`` from the caches; what is missing goes to the worker."""
        self.frame = frame
        self._last_draw = time.monotonic()
        need: list[Path] = []
        layers = None
        if self.show_keyset:
            self._draw_keysets(frame, need)
        if self.show_mixed:
            layers = self._draw_mixed(frame, need)
        if self.show_reference:
            self._draw_reference(frame, need)
        self.job = (need, layers) if need or layers is not None else None
        if self.job is not None and not self._working:
            # else the running job's end draws the frame shown then, which asks again
            self._working = True
            self.run_worker(self._work, thread=True, group="preview-draw")

    def _work(self) -> None:
        if self.job is not None:
            self.prepare(*self.job)
        if not get_current_worker().is_cancelled:
            self.app.call_from_thread(self._work_done)

    def prepare(self, need: list[Path], layers) -> None:
        """The draw worker's job: decode the thumbnails of ``need``, blend the
        Mixed ``layers`` (thumbnails, or paths to decode) and draw their cells."""
        w, h = self.image_size
        for path in dict.fromkeys(need):
            image_strips(self.cache.thumbnail(path, w, 2 * h), w, h, self.mode)
        if layers is not None:
            mixed = self._blend(layers)
            if mixed is not None:
                image_strips(mixed, w, h, self.mode)

    def _work_done(self) -> None:
        self._working = False
        if self.is_mounted and self.frame is not None:
            self._show_at(self.frame)

    def _image_path(self, image: str | None):
        if not image:
            return None
        try:
            return self.project.image_path(image)
        except ValueError:
            return None

    def _peek(self, path: Path, need: list[Path]) -> Thumbnail | None:
        """The cached thumbnail, or None (and ``path`` added to ``need``)."""
        w, h = self.image_size
        thumb = self.cache.peek(path, w, 2 * h)
        if thumb is None:
            need.append(path)
        return thumb

    def _draw_keysets(self, frame: float, need: list[Path]) -> None:
        for name in self.keyset_names:
            keyset = self.keyset_file.sets[name]
            key_name = dominant_key(events_of(self.track, name), frame)
            key = keyset.key(key_name) if key_name is not None else None
            caption = f"{name}: {key_name if key_name is not None else 'neutral'}"
            thumb = None
            if key is not None:
                path = self._image_path(key.image)
                if path is None:
                    caption += " (no image)"
                else:
                    thumb = self._peek(path, need)  # None until the worker decodes it
                    if thumb is not None and thumb.error:
                        caption += " (image error)"
            self.keyset_views[name].show(thumb, caption)

    def _blend(self, layers) -> Thumbnail | None:
        """The Mixed picture of :func:`mix_layers` layers (paths decoded on a miss)."""
        w, h = self.image_size
        pictures = [
            [
                (wt, p if isinstance(p, Thumbnail) else self.cache.thumbnail(p, w, 2 * h))
                for wt, p in layer
            ]
            for layer in layers
        ]
        return self.blends.blended(pictures)

    def _layers(self, frame: float):
        return mix_layers(self.keyset_file, self.track, self.keyset_names, frame, self._image_path)

    def mixed_image(self, frame: float) -> np.ndarray | None:
        """The Mixed window's picture at ``frame``: per keyset, its key images
        weighted by :func:`weights_at` (negative weights count as 0); then the
        mean over the keysets that have a pose.  None when all are neutral.
        Decodes and blends on the caller's thread (the window uses a worker)."""
        mixed = self._blend(self._layers(frame))
        return None if mixed is None else mixed.rgb

    def _draw_mixed(self, frame: float, need: list[Path]):
        """Show the cached blend at ``frame``; else return the layers the worker
        must blend (their thumbnails when all are at hand, else their paths)."""
        layers = self._layers(frame)
        if not any(layers):
            self._show_mixed(frame, None)
            return None
        missing: list[Path] = []
        pictures = [[(wt, self._peek(p, missing)) for wt, p in layer] for layer in layers]
        need += missing
        if not missing:
            found, mixed = self.blends.peek(pictures)
            if found:
                self._show_mixed(frame, mixed)
                return None
        self.mixed_view.show_caption(f"frame {format_frame(frame)}")
        return layers if missing else pictures

    def _show_mixed(self, frame: float, mixed: Thumbnail | None) -> None:
        if mixed is None:
            self.mixed_view.show(None, f"neutral, frame {format_frame(frame)}")
        else:
            self.mixed_view.show(mixed, f"frame {format_frame(frame)}")

    def _draw_reference(self, frame: float, need: list[Path]) -> None:
        ref = self.reference
        if ref is None:
            self.reference_view.show(None, "no reference")
            return
        path = ref.path_at(frame)
        if path is None:
            self.reference_view.show(None, f"{ref.name}: none at {format_frame(frame)}")
            return
        thumb = self._peek(path, need)
        caption = path.name + (" (image error)" if thumb is not None and thumb.error else "")
        self.reference_view.show(thumb, caption)

    def pose(self) -> dict[str, str | None]:
        """The dominant key of each keyset at the frame shown."""
        if self.frame is None:
            return {}
        return dominant_keys(self.keyset_file, self.track, self.frame)
