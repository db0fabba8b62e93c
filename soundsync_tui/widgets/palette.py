"""The keyshape palette: every key of every keyset and shapeset, with its image.

The current lane's keyset comes first and its first nine keys are labelled
1-9, as the insert keys; the key active at the playhead in each keyset is
highlighted (:meth:`KeyPalette.set_active`).  A key without an image is
listed by name with its -nogeom error; an image that fails to load shows a
placeholder and the error in its tooltip.

Thumbnails are decoded in a thread worker through a shared
:class:`~soundsync_tui.images.load.ThumbnailCache`; their cell strips are
cached per image and size (:func:`~soundsync_tui.widgets.cells.image_strips`),
so redraws never touch pixels.  Key names come from files and are shown
literally (Rich ``Text``, control characters as visible escapes).
"""

from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass
from pathlib import Path

from rich.style import Style
from rich.text import Text
from textual import events
from textual.app import ComposeResult
from textual.containers import Container, VerticalScroll
from textual.message import Message
from textual.reactive import reactive
from textual.strip import Strip
from textual.widget import Widget
from textual.widgets import Static

from soundsync_tui.images.load import DEFAULT_CACHE, Thumbnail, ThumbnailCache
from soundsync_tui.model.text import shown
from soundsync_tui.model.timing import format_frame
from soundsync_tui.widgets.cells import image_strips

_IMAGE_CODES = ("key-without-image", "name-escapes-project")


def graphic_widget(protocol: str, width: int, height: int):
    """A textual-image widget (Sixel or Kitty graphics) of a fixed cell size."""
    from textual_image.widget import SixelImage, TGPImage

    widget = (SixelImage if protocol == "sixel" else TGPImage)(None)
    widget.styles.width = width
    widget.styles.height = height
    return widget


@dataclass
class _Entry:
    keyset: str
    key: str
    kind: str
    position: str  # "frame 10" or "value 0.5"
    number: int | None  # 1-9 for the current keyset's first keys
    path: Path | None
    problem: str | None  # the -nogeom error, or why the image name is refused


def key_problem(keyset_file, keyset, key) -> str | None:
    """The error to show for a key without a usable image, or None."""
    if key.image:
        return None
    line = getattr(getattr(key, "line", None), "lineno", None)
    for d in getattr(keyset_file, "diagnostics", ()):
        if d.code in _IMAGE_CODES and line is not None and d.line == line:
            return d.message
    return (
        f"key '{key.name}' of {keyset.kind} '{keyset.name}' has no image; "
        "without geometry (-nogeom) every key needs one"
    )


def palette_entries(keyset_file, project, current_keyset: str | None) -> list[_Entry]:
    """Every key, current keyset first, numbered 1-9 there."""
    sets = list(keyset_file.sets.values())
    sets.sort(key=lambda s: s.name != current_keyset)  # stable: file order otherwise
    entries = []
    for s in sets:
        for i, key in enumerate(s.keys):
            number = i + 1 if s.name == current_keyset and i < 9 else None
            if s.kind == "shapeset":
                position = f"value {format_frame(key.value)}" if key.value is not None else ""
            else:
                position = f"frame {format_frame(key.frame)}" if key.frame is not None else ""
            problem = key_problem(keyset_file, s, key)
            path = None
            if key.image:
                try:
                    path = project.image_path(key.image)
                except ValueError as exc:  # NameEscapes
                    problem = str(exc)
            entries.append(_Entry(s.name, key.name, s.kind, position, number, path, problem))
    return entries


class KeyTile(Widget):
    """One key: thumbnail, then number and name, then frame (or value)."""

    DEFAULT_CSS = """
    KeyTile {
        border: round $panel-lighten-2;
        padding: 0;
    }
    KeyTile.-missing {
        border: round $error 60%;
    }
    KeyTile.-error {
        border: round $warning 60%;
    }
    KeyTile.-active {  /* last: the playhead's key shows even when broken */
        border: heavy $accent;
        background: $accent 15%;
    }
    """

    def __init__(
        self, entry: _Entry, thumb_size: tuple[int, int], mode: str, protocol: str = "cells"
    ):
        super().__init__(classes="-missing" if entry.path is None else "")
        self.entry = entry
        self.thumb_w, self.thumb_h = thumb_size
        self.mode = mode
        self.protocol = protocol
        self.graphic = None
        self.thumbnail: Thumbnail | None = None
        self._strips: list[Strip] | None = None
        self.styles.width = self.thumb_w + 2
        self.styles.height = self.thumb_h + 4
        if entry.problem:
            self.tooltip = Text(shown(entry.problem))

    def compose(self) -> ComposeResult:
        if self.protocol in ("sixel", "kitty") and self.entry.path is not None:
            self.graphic = graphic_widget(self.protocol, self.thumb_w, self.thumb_h)
            if self.thumbnail is not None:
                from PIL import Image

                self.graphic.image = Image.fromarray(self.thumbnail.rgb)
            yield self.graphic

    def set_thumbnail(self, thumb: Thumbnail, strips: list[Strip]) -> None:
        """Show a loaded thumbnail (its strips already rendered)."""
        self.thumbnail = thumb
        self._strips = strips
        if self.graphic is not None:
            from PIL import Image

            self.graphic.image = Image.fromarray(thumb.rgb)
        if thumb.error:
            self.tooltip = Text(shown(thumb.error))
            self.add_class("-error")
        self.refresh()

    def _text_lines(self, text: str, style: Style) -> list[Strip]:
        t = Text()
        t.append(shown(text), style=style)
        lines = t.wrap(self.app.console, self.thumb_w, overflow="ellipsis")
        return [Strip(line.render(self.app.console), self.thumb_w) for line in lines]

    def render_line(self, y: int) -> Strip:
        width = self.size.width
        base = self.rich_style
        if y < self.thumb_h:
            if self.entry.path is None:
                lines = self._text_lines(
                    self.entry.problem or "no image", base + Style(color="red")
                )
                strip = lines[y] if y < len(lines) else Strip.blank(width, base)
            elif self.graphic is not None:  # drawn by the graphics widget over this area
                strip = Strip.blank(width, base)
            elif self._strips is None:
                strip = (
                    self._text_lines("loading…", base)[0] if y == 0 else Strip.blank(width, base)
                )
            else:
                strip = self._strips[y] if y < len(self._strips) else Strip.blank(width, base)
            return strip.apply_style(base).adjust_cell_length(width, base)
        active = self.has_class("-active")
        if y == self.thumb_h:
            label = Text(style=base)
            if self.entry.number is not None:
                label.append(f"{self.entry.number} ", style=Style(bold=True, color="yellow"))
            mark = "!" if (self.entry.problem or (self.thumbnail and self.thumbnail.error)) else ""
            label.append(shown(self.entry.key), style=Style(bold=True, reverse=active))
            if mark:
                label.append(" " + mark, style=Style(color="red", bold=True))
            label.truncate(width, overflow="ellipsis")
            return Strip(label.render(self.app.console)).adjust_cell_length(width, base)
        if y == self.thumb_h + 1:
            pos = Text()
            pos.append(self.entry.position, style=base + Style(color="grey62"))
            pos.truncate(width, overflow="ellipsis")
            return Strip(pos.render(self.app.console)).adjust_cell_length(width, base)
        return Strip.blank(width, base)

    def on_click(self, event: events.Click) -> None:
        self.post_message(KeyPalette.KeyChosen(self.entry.keyset, self.entry.key))


class KeyPalette(VerticalScroll):
    """Keyshape palette for a keyset file.

    Parameters
    ----------
    keyset_file : KeysetFile
        ``.sets`` of keysets and shapesets with ``.keys`` (``name``,
        ``frame`` or ``value``, ``image``).
    project : Project
        Resolves image names (``image_path(name)``).
    current_keyset : str, optional
        The current lane's keyset: listed first, keys numbered 1-9.
    thumb_size : (int, int)
        Thumbnail size in cells.
    cache : ThumbnailCache, optional
        Shared decoded-image cache (default: the process-wide one).
    mode : {"truecolor", "256", "ascii"}
        Cell colours (Textual downgrades further for poorer terminals).
    protocol : {"cells", "sixel", "kitty"}
        From :func:`soundsync_tui.widgets.graphics.choose_protocol` (called
        before the app starts); anything but ``"cells"`` draws thumbnails with
        textual-image.
    """

    DEFAULT_CSS = """
    KeyPalette {
        height: 1fr;
    }
    KeyPalette > .keyset-header {
        height: 1;
        text-style: bold;
        color: $text-muted;
    }
    KeyPalette > .keyset-header.-current {
        color: $accent;
    }
    KeyPalette > .keyset-grid {
        layout: grid;
        grid-size: 4;
        grid-gutter: 0 1;
        height: auto;
    }
    """

    current_keyset: reactive[str | None] = reactive(None, recompose=True)

    class KeyChosen(Message):
        """A key was clicked (the editor may insert it at the playhead)."""

        def __init__(self, keyset: str, key: str):
            super().__init__()
            self.keyset = keyset
            self.key = key

    def __init__(
        self,
        keyset_file,
        project,
        current_keyset: str | None = None,
        *,
        thumb_size: tuple[int, int] = (12, 6),
        cache: ThumbnailCache | None = None,
        mode: str = "truecolor",
        protocol: str = "cells",
        name: str | None = None,
        id: str | None = None,
        classes: str | None = None,
    ):
        super().__init__(name=name, id=id, classes=classes)
        self.protocol = protocol
        self.keyset_file = keyset_file
        self.project = project
        self.thumb_size = thumb_size
        self.cache = cache or DEFAULT_CACHE
        self.mode = mode
        self._active: dict[str, str | None] = {}
        self.tiles: dict[tuple[str, str], KeyTile] = {}
        self.loads_started = 0
        """Thumbnails the last composition had to load (the others were cached)."""
        self.set_reactive(KeyPalette.current_keyset, current_keyset)

    def compose(self) -> ComposeResult:
        entries = palette_entries(self.keyset_file, self.project, self.current_keyset)
        self.tiles = {}
        by_set: OrderedDict[str, list[_Entry]] = OrderedDict()
        for e in entries:
            by_set.setdefault(e.keyset, []).append(e)
        for set_name, set_entries in by_set.items():
            kind = set_entries[0].kind
            current = set_name == self.current_keyset
            header = Text(shown(set_name), style="bold")
            header.append(f"  {kind}, {len(set_entries)} keys" + ("  (current)" if current else ""))
            yield Static(header, classes="keyset-header" + (" -current" if current else ""))
            tiles = []
            for e in set_entries:
                tile = KeyTile(e, self.thumb_size, self.mode, self.protocol)
                if self._active.get(e.keyset) == e.key:
                    tile.add_class("-active")
                self.tiles[(e.keyset, e.key)] = tile
                tiles.append(tile)
            grid = Container(*tiles, classes="keyset-grid")
            grid.styles.grid_rows = str(self.thumb_size[1] + 4)
            grid.styles.grid_columns = str(self.thumb_size[0] + 2)
            yield grid
        self._load_thumbnails()

    def _load_thumbnails(self) -> None:
        tw, th = self.thumb_size
        jobs = []
        for key, tile in self.tiles.items():
            if tile.entry.path is None:
                continue
            cached = self.cache.peek(tile.entry.path, tw, 2 * th)
            if cached is not None:  # e.g. after a re-order: no "loading" flash
                tile.set_thumbnail(cached, image_strips(cached, tw, th, self.mode))
            else:
                jobs.append((key, tile.entry.path))
        self.loads_started = len(jobs)
        if jobs:
            self.run_worker(
                lambda: self._load(jobs), thread=True, exclusive=True, group="thumbnails"
            )

    def _load(self, jobs) -> None:
        tw, th = self.thumb_size
        done = []
        for key, path in jobs:
            thumb = self.cache.thumbnail(path, tw, 2 * th)
            done.append((key, thumb, image_strips(thumb, tw, th, self.mode)))
        self.app.call_from_thread(self._apply_thumbnails, done)

    def _apply_thumbnails(self, done) -> None:
        for key, thumb, strips in done:
            tile = self.tiles.get(key)
            if tile is not None:
                tile.set_thumbnail(thumb, strips)

    def on_resize(self, event: events.Resize) -> None:
        self._fit_columns()

    def on_mount(self) -> None:
        self._fit_columns()

    def _fit_columns(self) -> None:
        tile_w = self.thumb_size[0] + 2 + 1
        columns = max(1, (self.scrollable_content_region.width + 1) // tile_w)
        for grid in self.query(".keyset-grid"):
            grid.styles.grid_size_columns = columns

    def set_active(self, active: dict[str, str | None]) -> None:
        """Highlight the key active at the playhead in each named keyset.

        Parameters
        ----------
        active : dict
            ``{keyset_name: key_name}``; ``None`` (or an unknown key) clears
            that keyset's highlight.  Keysets not named keep theirs.
        """
        for set_name, key_name in active.items():
            old = self._active.get(set_name)
            if old == key_name:
                continue
            if old is not None and (set_name, old) in self.tiles:
                self.tiles[(set_name, old)].remove_class("-active")
            if key_name is not None and (set_name, key_name) in self.tiles:
                self.tiles[(set_name, key_name)].add_class("-active")
            self._active[set_name] = key_name

    @property
    def active(self) -> dict[str, str | None]:
        """The highlighted key of each keyset."""
        return dict(self._active)
