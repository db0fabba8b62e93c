"""The pieces of the pose preview: an image in a box of cells with a caption
(:class:`ImageView`), and a titled window of them (:class:`PreviewWindow`)."""

from __future__ import annotations

from rich.text import Text
from textual.app import ComposeResult
from textual.containers import Horizontal, Vertical
from textual.strip import Strip
from textual.widget import Widget
from textual.widgets import Static

from soundsync_tui.images.load import Thumbnail
from soundsync_tui.model.text import shown
from soundsync_tui.widgets.cells import image_strips
from soundsync_tui.widgets.palette import graphic_widget


class ImageView(Widget):
    """An image in a fixed box of cells, with a caption line under it.

    With ``protocol`` ``"sixel"`` or ``"kitty"`` the image is drawn by a
    textual-image widget instead of half-block cells.  A ``bare`` view is the
    image alone: no border, no caption.
    """

    DEFAULT_CSS = """
    ImageView {
        border: round $panel-lighten-2;
    }
    ImageView.-bare {
        border: none;
    }
    """

    def __init__(
        self,
        size: tuple[int, int],
        mode: str = "truecolor",
        protocol: str = "cells",
        *,
        id=None,
        bare: bool = False,
    ):
        super().__init__(id=id, classes="-bare" if bare else None)
        self.bare = bare
        self.box = size
        self.mode = mode
        self.protocol = protocol
        self.thumbnail: Thumbnail | None = None
        self.caption = Text("")
        self._strips: list[Strip] = []
        self._graphic = None
        self.styles.width = size[0] + (0 if bare else 2)
        self.styles.height = size[1] + (0 if bare else 3)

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

    def show_caption(self, caption: str) -> None:
        """A new caption over the image shown (while the next one is made)."""
        self.caption = Text(shown(caption))
        self.refresh()

    def render_line(self, y: int) -> Strip:
        width = self.size.width
        base = self.rich_style
        if y < self.box[1]:
            if self._graphic is not None or y >= len(self._strips):
                return Strip.blank(width, base)
            return self._strips[y].apply_style(base).adjust_cell_length(width, base)
        if y == self.box[1] and not self.bare:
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
