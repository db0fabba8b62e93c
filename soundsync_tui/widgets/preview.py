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
"""

from __future__ import annotations

import time

import numpy as np
from rich.text import Text
from textual.app import ComposeResult
from textual.containers import Horizontal, Vertical
from textual.reactive import reactive
from textual.strip import Strip
from textual.widget import Widget
from textual.widgets import Static

from soundsync_tui.images.load import DEFAULT_CACHE, Thumbnail, ThumbnailCache, resize_to_fit
from soundsync_tui.images.render import render_cells, to_segments
from soundsync_tui.images.sequence import ReferenceSequence, find_sequence
from soundsync_tui.model.curves import dominant_key, weights_at
from soundsync_tui.model.text import shown
from soundsync_tui.model.timing import format_frame
from soundsync_tui.widgets.palette import graphic_widget, image_strips

MIN_INTERVAL = 1 / 30
"""Shortest time between two redraws of the preview, in seconds."""


def _events(track, name: str) -> list:
    kt = track.keytrack(name) if track is not None else None
    return kt.events if kt is not None else []


def dominant_keys(keyset_file, track, frame: float) -> dict[str, str | None]:
    """The dominant key of every keyset at ``frame`` (for ``KeyPalette.set_active``)."""
    return {name: dominant_key(_events(track, name), frame) for name in keyset_file.sets}


def fit_in_box(rgb: np.ndarray, box_w: int, box_h: int) -> np.ndarray:
    """Centre an image (already fitted) on a black ``box_w x box_h`` canvas."""
    out = np.zeros((box_h, box_w, 3), dtype=np.float64)
    h, w = min(rgb.shape[0], box_h), min(rgb.shape[1], box_w)
    y0, x0 = (box_h - h) // 2, (box_w - w) // 2
    out[y0 : y0 + h, x0 : x0 + w] = rgb[:h, :w]
    return out


class ImageView(Widget):
    """An image in a fixed box of cells, with a caption line under it.

    With ``protocol`` ``"sixel"`` or ``"kitty"`` the image is drawn by a
    textual-image widget instead of half-block cells.
    """

    DEFAULT_CSS = """
    ImageView {
        border: round $panel-lighten-2;
    }
    """

    def __init__(
        self, size: tuple[int, int], mode: str = "truecolor", protocol: str = "cells", *, id=None
    ):
        super().__init__(id=id)
        self.box = size
        self.mode = mode
        self.protocol = protocol
        self.thumbnail: Thumbnail | None = None
        self.caption = Text("")
        self._strips: list[Strip] = []
        self._graphic = None
        self.styles.width = size[0] + 2
        self.styles.height = size[1] + 3

    def compose(self) -> ComposeResult:
        if self.protocol in ("sixel", "kitty"):
            self._graphic = graphic_widget(self.protocol, *self.box)
            yield self._graphic

    def show(
        self, thumb: Thumbnail | None, caption: str, strips: list[Strip] | None = None
    ) -> None:
        """Show a thumbnail (or nothing) and a caption (shown literally)."""
        self.caption = Text(shown(caption))
        if thumb is not self.thumbnail or strips is not None:
            self.thumbnail = thumb
            if self._graphic is not None:
                from PIL import Image

                self._graphic.image = None if thumb is None else Image.fromarray(thumb.rgb)
            elif thumb is None:
                self._strips = []
            else:
                self._strips = strips or image_strips(thumb, self.box[0], self.box[1], self.mode)
        self.refresh()

    def render_line(self, y: int) -> Strip:
        width = self.size.width
        base = self.rich_style
        if y < self.box[1]:
            if self._graphic is not None or y >= len(self._strips):
                return Strip.blank(width, base)
            return self._strips[y].apply_style(base).adjust_cell_length(width, base)
        if y == self.box[1]:
            caption = self.caption.copy()
            caption.stylize(base)
            caption.truncate(width, overflow="ellipsis")
            return Strip(caption.render(self.app.console)).adjust_cell_length(width, base)
        return Strip.blank(width, base)


class PreviewWindow(Vertical):
    """A titled window holding image views."""

    DEFAULT_CSS = """
    PreviewWindow {
        width: auto;
        height: auto;
        margin-right: 1;
    }
    PreviewWindow > .window-title {
        width: auto;
        text-style: bold;
        color: $text-muted;
    }
    PreviewWindow > Horizontal {
        width: auto;
        height: auto;
    }
    """

    def __init__(self, title: str, views: list[ImageView], *, id: str):
        super().__init__(id=id)
        self.title_text = title
        self.views = views

    def compose(self) -> ComposeResult:
        yield Static(Text(self.title_text), classes="window-title")
        with Horizontal():
            yield from self.views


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
        From :func:`soundsync_tui.images.graphics.choose_protocol`.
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
        name: str | None = None,
        id: str | None = None,
        classes: str | None = None,
    ):
        super().__init__(name=name, id=id, classes=classes)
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
        self.mixed_view = ImageView(image_size, mode, protocol, id="mixed-view")
        self.reference_view = ImageView(image_size, mode, protocol, id="reference-view")
        self.reference: ReferenceSequence | None = None
        self.frame: float | None = None
        self.redraws = 0
        self._pending: float | None = None
        self._timer = None
        self._last_draw = 0.0

    def compose(self) -> ComposeResult:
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
        """Decode thumbnails ahead (in a thread worker) so drawing finds them cached."""
        w, h = self.image_size
        for path in paths:
            self.cache.thumbnail(path, w, 2 * h)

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
        for wid, on in (
            ("#keyset-window", self.show_keyset),
            ("#mixed-window", self.show_mixed),
            ("#reference-window", self.show_reference),
        ):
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
        self.frame = frame
        self._last_draw = time.monotonic()
        self.redraws += 1
        if self.show_keyset:
            self._draw_keysets(frame)
        if self.show_mixed:
            self._draw_mixed(frame)
        if self.show_reference:
            self._draw_reference(frame)

    def _image_path(self, image: str | None):
        if not image:
            return None
        try:
            return self.project.image_path(image)
        except ValueError:
            return None

    def _thumb(self, keyset, key_name: str | None) -> tuple[Thumbnail | None, str]:
        key = keyset.key(key_name) if key_name is not None else None
        if key is None:
            return None, ""
        path = self._image_path(key.image)
        if path is None:
            return None, "no image"
        w, h = self.image_size
        thumb = self.cache.thumbnail(path, w, 2 * h)
        return thumb, ("image error" if thumb.error else "")

    def _draw_keysets(self, frame: float) -> None:
        for name in self.keyset_names:
            keyset = self.keyset_file.sets[name]
            key_name = dominant_key(_events(self.track, name), frame)
            thumb, problem = self._thumb(keyset, key_name)
            caption = f"{name}: {key_name if key_name is not None else 'neutral'}"
            if problem:
                caption += f" ({problem})"
            self.keyset_views[name].show(thumb, caption)

    def mixed_image(self, frame: float) -> np.ndarray | None:
        """The Mixed window's picture at ``frame``: per keyset, its key images
        weighted by :func:`weights_at` (negative weights count as 0); then the
        mean over the keysets that have a pose.  None when all are neutral."""
        w, h = self.image_size
        per_set: list[list[tuple[float, np.ndarray]]] = []
        for name in self.keyset_names:
            keyset = self.keyset_file.sets[name]
            layer = []
            weights = weights_at(_events(self.track, name), frame)
            for key_name, weight in sorted(weights.items()):  # fixed order: same sums every run
                thumb, problem = self._thumb(keyset, key_name)
                if weight > 0 and thumb is not None and not problem:
                    layer.append((weight, thumb.rgb))
            if layer:
                per_set.append(layer)
        if not per_set:
            return None
        box_h, box_w = per_set[0][0][1].shape[:2]  # every image fitted into the first's size
        mean = np.zeros((box_h, box_w, 3))
        for layer in per_set:
            total = sum(weight for weight, _ in layer)
            for weight, rgb in layer:
                mean += (weight / total) * fit_in_box(
                    resize_to_fit(rgb, box_w, box_h), box_w, box_h
                )
        return np.clip(np.rint(mean / len(per_set)), 0, 255).astype(np.uint8)

    def _draw_mixed(self, frame: float) -> None:
        rgb = self.mixed_image(frame)
        if rgb is None:
            self.mixed_view.show(None, f"neutral, frame {format_frame(frame)}")
            return
        w, h = self.image_size
        mixed = Thumbnail(rgb, None, "mixed")  # a new blend each frame: not cached
        strips = [Strip(row, w) for row in to_segments(render_cells(rgb, w, h, self.mode))]
        self.mixed_view.show(mixed, f"frame {format_frame(frame)}", strips)

    def _draw_reference(self, frame: float) -> None:
        ref = self.reference
        if ref is None:
            self.reference_view.show(None, "no reference")
            return
        path = ref.path_at(frame)
        if path is None:
            self.reference_view.show(None, f"{ref.name}: none at {format_frame(frame)}")
            return
        w, h = self.image_size
        thumb = self.cache.thumbnail(path, w, 2 * h)
        caption = path.name + (" (image error)" if thumb.error else "")
        self.reference_view.show(thumb, caption)

    def pose(self) -> dict[str, str | None]:
        """The dominant key of each keyset at the frame shown."""
        if self.frame is None:
            return {}
        return dominant_keys(self.keyset_file, self.track, self.frame)
