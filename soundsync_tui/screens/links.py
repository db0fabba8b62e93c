"""The link dialog of the recognizer screen: each target of a recognizer, with its
standard image when it has one, beside the keyshape it is linked to (a Select of
``keyset.key``) and that keyshape's image.

Names come from files and plug-ins and are shown as Rich ``Text`` with control
characters replaced; images load in a thread through the shared thumbnail cache.
"""

from __future__ import annotations

from pathlib import Path

from rich.style import Style
from rich.text import Text
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal, Vertical, VerticalScroll
from textual.screen import ModalScreen
from textual.strip import Strip
from textual.widget import Widget
from textual.widgets import Button, Label, Select

from ..images.load import DEFAULT_CACHE, ThumbnailCache
from ..model.recognizer_links import Link
from ..model.text import shown
from ..widgets.cells import image_strips

IMAGE_SIZE = (8, 4)  # cells


class ImageBox(Widget):
    """A picture from a file drawn in cells (or a short text when there is none).

    Parameters
    ----------
    path : Path or None
        The image file; None draws ``empty`` instead.
    empty : str
        What to show without a picture (``"no image"``, or why there is none).
    mode : {"truecolor", "256", "ascii"}
    """

    DEFAULT_CSS = f"ImageBox {{ width: {IMAGE_SIZE[0]}; height: {IMAGE_SIZE[1]}; }}"

    def __init__(
        self,
        path: Path | None,
        empty: str = "",
        *,
        mode: str = "truecolor",
        cache: ThumbnailCache | None = None,
        id: str | None = None,
    ):
        super().__init__(id=id)
        self.cache = cache or DEFAULT_CACHE
        self.mode = mode
        self.path: Path | None = None
        self.empty = ""
        self.error: str | None = None
        self._strips: list[Strip] | None = None
        self._wanted = (path, empty)

    def on_mount(self) -> None:
        self.show(*self._wanted)

    def show(self, path: Path | None, empty: str = "") -> None:
        """Draw the image at ``path`` (loaded in a thread unless cached)."""
        self.path, self.empty, self.error = path, empty, None
        self._strips = None
        self.tooltip = Text(shown(empty)) if empty and path is None else None
        if path is not None:
            w, h = IMAGE_SIZE
            thumb = self.cache.peek(path, w, 2 * h)
            if thumb is not None:
                self._set(path, thumb)
            else:
                self.run_worker(
                    lambda: self._load(path), thread=True, exclusive=True, group="image"
                )
        self.refresh()

    def _load(self, path: Path) -> None:
        w, h = IMAGE_SIZE
        thumb = self.cache.thumbnail(path, w, 2 * h)
        image_strips(thumb, w, h, self.mode)  # rendered here, off the event loop
        self.app.call_from_thread(self._set, path, thumb)

    def _set(self, path: Path, thumb) -> None:
        if path != self.path:  # another key was chosen meanwhile
            return
        self._strips = image_strips(thumb, IMAGE_SIZE[0], IMAGE_SIZE[1], self.mode)
        self.error = thumb.error
        if thumb.error:
            self.tooltip = Text(shown(thumb.error))
        self.refresh()

    def render_line(self, y: int) -> Strip:
        width = self.size.width
        base = self.rich_style
        if self._strips is not None and y < len(self._strips):
            return self._strips[y].apply_style(base).adjust_cell_length(width, base)
        if self._strips is None:
            text = self.empty if self.path is None else ("loading" if y == 0 else "")
            lines = Text(shown(text), style=base + Style(color="grey62")).wrap(
                self.app.console, max(width, 1), overflow="ellipsis"
            )
            if y < len(lines):
                return Strip(lines[y].render(self.app.console)).adjust_cell_length(width, base)
        return Strip.blank(width, base)


def key_choices(keysets) -> list[tuple[str, str]]:
    """Every ``(keyset, key)`` of a keyset file, in file order."""
    return [(ks.name, key.name) for ks in keysets.sets.values() for key in ks.keys]


def key_image(keysets, project, keyset: str, key: str) -> tuple[Path | None, str]:
    """The image file of a keyshape, or None and why there is none."""
    k = keysets.find_key(keyset, key)
    if k is None:
        return None, f"{keyset}.{key} is not in the keyset file"
    if not k.image:
        return None, "no image"
    try:
        return project.image_path(k.image), ""
    except ValueError as exc:  # a name that leaves the project
        return None, str(exc)


class LinkDialog(ModalScreen):
    """Link each target to a keyshape; dismisses with the chosen links (None: cancel).

    Parameters
    ----------
    recognizer : str
        The recognizer's name (for the title).
    targets : list of (str, Path or None)
        Target names and their standard images.
    links : list of Link
        The current links (their targets' rows start on them).
    keysets : KeysetFile
        Offers every ``keyset.key``.
    project : Project
        Resolves keyshape image names.
    """

    BINDINGS = [Binding("escape", "cancel", "Cancel", id="links.cancel")]

    DEFAULT_CSS = """
    LinkDialog { align: center middle; }
    LinkDialog > Vertical {
        width: 76; height: auto; max-height: 90%;
        border: thick $accent; background: $surface; padding: 0 1;
    }
    LinkDialog VerticalScroll { height: auto; max-height: 30; }
    LinkDialog .link-row { height: 4; width: 100%; }
    LinkDialog .link-row > Label { width: 14; height: 3; content-align: left middle; padding: 0 1; }
    LinkDialog .link-row > Label.arrow { width: 3; padding: 0; }
    LinkDialog .link-row > Select { width: 30; }
    LinkDialog .link-row > ImageBox { margin: 0 1 0 0; }
    LinkDialog #buttons { height: auto; width: auto; }
    LinkDialog Button { margin: 0 1; min-width: 8; }
    LinkDialog #link-problem { color: $error; }
    """

    def __init__(
        self,
        recognizer: str,
        targets: list[tuple[str, Path | None]],
        links: list[Link],
        keysets,
        project,
        *,
        mode: str = "truecolor",
        images: bool = True,
    ):
        super().__init__()
        self.recognizer, self.targets = recognizer, targets
        self.keysets, self.project, self.mode, self.images = keysets, project, mode, images
        self.current = {lk.target: (lk.keyset, lk.key) for lk in links}

    def compose(self) -> ComposeResult:
        choices = key_choices(self.keysets)
        mode = self.mode
        with Vertical():
            yield Label(
                Text(
                    f"Links of recognizer {shown(self.recognizer)}: each target to a keyshape",
                    style="bold",
                )
            )
            with VerticalScroll():
                for i, (target, image) in enumerate(self.targets):
                    with Horizontal(classes="link-row"):
                        if self.images and any(img is not None for _, img in self.targets):
                            yield ImageBox(image, "no standard image", mode=self.mode)
                        yield Label(Text(shown(target, 12), style="bold"))
                        yield Label("->" if mode == "ascii" else "→", classes="arrow")
                        options = [(Text(shown(f"{ks}.{k}")), (ks, k)) for ks, k in choices]
                        now = self.current.get(target)
                        if now is not None and now not in choices:
                            options.append(
                                (Text(shown(f"{now[0]}.{now[1]} (missing)"), style="red"), now)
                            )
                        yield Select(
                            options,
                            value=now if now is not None else Select.NULL,
                            prompt="(not linked)",
                            id=f"link-{i}",
                        )
                        path, why = (
                            key_image(self.keysets, self.project, *now)
                            if now
                            else (None, "not linked")
                        )
                        if self.images:
                            yield ImageBox(path, why, mode=self.mode, id=f"image-{i}")
            yield Label("", id="link-problem")
            with Horizontal(id="buttons"):
                yield Button("OK", id="ok", variant="primary")
                yield Button("Cancel", id="cancel")

    def on_select_changed(self, event: Select.Changed) -> None:
        ident = event.select.id or ""
        if not ident.startswith("link-"):
            return
        if not self.images:
            return
        box = self.query_one(f"#image-{ident[5:]}", ImageBox)
        if event.value is Select.NULL:
            box.show(None, "not linked")
        else:
            box.show(*key_image(self.keysets, self.project, *event.value))

    def chosen(self) -> list[Link]:
        """The links the rows show now (unlinked rows give none)."""
        out = []
        for i, (target, _) in enumerate(self.targets):
            value = self.query_one(f"#link-{i}", Select).value
            if value is not Select.NULL:
                out.append(Link(target, value[0], value[1]))
        return out

    def on_button_pressed(self, event: Button.Pressed) -> None:
        if event.button.id == "ok":
            self.dismiss(self.chosen())
        elif event.button.id == "cancel":
            self.dismiss(None)

    def action_cancel(self) -> None:
        self.dismiss(None)


def target_image(registry, recognizer: str, target) -> Path | None:
    """The standard image file of ``target`` (named in the recognizer's ``.config``,
    beside its module), or None when it has none or the file is not there.  The
    name must stay beside the config (no folders, no ``..``)."""
    from ..recognizers.registry import UnknownRecognizer

    name = getattr(target, "image", None)
    if not name or "/" in name or "\\" in name or name in (".", ".."):
        return None
    try:
        return registry.resource_path(recognizer, name)
    except UnknownRecognizer:
        return None
    except Exception:  # a broken plug-in must not take the screen down
        return None
