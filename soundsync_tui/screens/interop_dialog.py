"""The editor's Import… and Export… dialogs (command palette, ``alt+i`` and
``alt+e``): format, keytrack, name map and path, then the same job the
``import`` / ``export`` commands run (:mod:`soundsync_tui.interop.jobs`).

An import is applied as one undoable edit of the open track (saved with
ctrl+s as any edit); an export writes its files at once, atomically.  Every
text from a file is shown escaped (:func:`~soundsync_tui.model.text.shown`)
as plain ``Text``.
"""

from __future__ import annotations

from pathlib import Path

from rich.text import Text
from textual.app import ComposeResult
from textual.containers import Horizontal, Vertical
from textual.widgets import Button, Checkbox, Input, Label, Select

from ..model.edits import EditError
from ..model.text import shown
from .dialogs import DIALOG_CSS, _Dialog

ALL = "(all keytracks)"
AUTO = "(from the extension)"
EXTENSIONS = {
    "dat": ".dat", "tsv": ".tsv", "json": ".json", "xml": ".xml", "pgo": ".pgo",
    "labels": ".txt", "textgrid": ".TextGrid", "csv": ".csv", "curves-json": ".json",
    "blender": ".py", "images": "",
}  # fmt: skip


class _InteropDialog(_Dialog):
    DEFAULT_CSS = ""
    TEMPLATE = (
        DIALOG_CSS
        + """
    {name} Select {{ width: 40; }}
    {name} Input {{ background: $boost; }}
    {name} .row {{ height: auto; }}
    {name} .row {{ margin: 1 0 0 0; }}
    {name} .row Label {{ width: 10; }}
    {name} #problem {{ color: $error; max-width: 66; }}
    """
    )

    def _row(self, label: str, widget):
        return Horizontal(Label(label), widget, classes="row")

    def _problem(self, text: str) -> None:
        self.query_one("#problem", Label).update(Text(shown(text, 400)))

    def on_button_pressed(self, event: Button.Pressed) -> None:
        if event.button.id == "cancel":
            self.dismiss(None)
        else:
            self._go()

    def on_input_submitted(self, event: Input.Submitted) -> None:
        self._go()

    def _maps(self) -> list[str]:
        text = self.query_one("#map", Input).value.strip()
        return [part for part in text.split() if part]

    def _keytracks(self) -> list[str] | None:
        value = self.query_one("#keytrack", Select).value
        return None if value in (ALL, Select.BLANK) else [str(value)]

    def _go(self) -> None:  # pragma: no cover - each dialog has its own
        raise NotImplementedError


class ImportDialog(_InteropDialog):
    """Import a Rhubarb, Moho, Papagayo, Audacity or TextGrid file into the track;
    dismisses with ``(edit, notes)``, the edit not applied yet."""

    DEFAULT_CSS = _InteropDialog.TEMPLATE.format(name="ImportDialog")

    def __init__(self, session):
        super().__init__()
        self.session = session

    def compose(self) -> ComposeResult:
        names = [kt.name for kt in self.session.track.keytracks]
        if self.session.keysets is not None:
            names += [n for n in self.session.keysets.sets if n not in names]
        folder = Path(self.session.track.path).parent if self.session.track.path else Path.cwd()
        with Vertical():
            yield Label(Text("Import cues into this track (one undoable edit)", style="bold"))
            yield self._row("file", Input(value=f"{folder}/", id="path", compact=True))
            from ..interop.formats import IMPORT_FORMATS  # (imported when first opened)

            formats = [(AUTO, AUTO)] + [(f, f) for f in IMPORT_FORMATS]
            yield self._row(
                "format", Select(formats, value=AUTO, allow_blank=False, id="format", compact=True)
            )
            keytracks = [("(as the file says)", ALL)] + [(Text(shown(n)), n) for n in names]
            yield self._row(
                "keytrack",
                Select(keytracks, value=ALL, allow_blank=False, id="keytrack", compact=True),
            )
            yield self._row(
                "map",
                Input(placeholder="A=closed,B=open  rhubarb:preston  FILE", id="map", compact=True),
            )
            yield Checkbox("leave out names that map to no key", id="drop", compact=True)
            yield Label("", id="problem")
            with Horizontal():
                yield Button("Import", id="go", variant="primary")
                yield Button("Cancel", id="cancel")

    def _go(self) -> None:
        from ..interop.cues import InteropError
        from ..interop.jobs import ImportRequest, import_file

        path = self.query_one("#path", Input).value.strip()
        fmt = self.query_one("#format", Select).value
        if not path or Path(path).is_dir():
            self._problem("name the file to import")
            return
        request = ImportRequest(
            path,
            None if fmt == AUTO else str(fmt),
            (self._keytracks() or [None])[0],
            self._maps(),
            self.query_one("#drop", Checkbox).value,
        )
        try:
            edit, notes = import_file(self.session.track, request, self.session.keysets)
        except (InteropError, EditError, ValueError) as exc:
            self._problem(str(exc))
            return
        self.dismiss((edit, notes))


class ExportDialog(_InteropDialog):
    """Export the track for another tool; dismisses with a message saying what
    was written (the files are written here)."""

    DEFAULT_CSS = _InteropDialog.TEMPLATE.format(name="ExportDialog")

    def __init__(self, session):
        super().__init__()
        self.session = session

    def _default_path(self, fmt: str) -> str:
        track = Path(self.session.track.path or "new.track")
        return str(track.with_suffix(EXTENSIONS.get(fmt, "")))

    def compose(self) -> ComposeResult:
        names = [kt.name for kt in self.session.track.keytracks]
        with Vertical():
            yield Label(Text("Export this track (written at once)", style="bold"))
            from ..interop.formats import EXPORT_FORMATS

            formats = [(f, f) for f in EXPORT_FORMATS]
            yield self._row(
                "format", Select(formats, value="dat", allow_blank=False, id="format", compact=True)
            )
            keytracks = [(ALL, ALL)] + [(Text(shown(n)), n) for n in names]
            yield self._row(
                "keytrack",
                Select(keytracks, value=ALL, allow_blank=False, id="keytrack", compact=True),
            )
            yield self._row(
                "map",
                Input(placeholder="closed=MBP,open=AI  rhubarb:preston", id="map", compact=True),
            )
            yield self._row("to", Input(value=self._default_path("dat"), id="path", compact=True))
            yield Label("", id="problem")
            with Horizontal():
                yield Button("Export", id="go", variant="primary")
                yield Button("Cancel", id="cancel")

    def on_select_changed(self, event: Select.Changed) -> None:
        if event.select.id == "format":
            self.query_one("#path", Input).value = self._default_path(str(event.value))

    def _go(self) -> None:
        from ..interop.cues import InteropError
        from ..interop.jobs import ExportRequest, export_files, export_images, write_files

        s = self.session
        fmt = str(self.query_one("#format", Select).value)
        path = self.query_one("#path", Input).value.strip()
        if not path:
            self._problem("name the file to write")
            return
        request = ExportRequest(fmt, path, self._keytracks(), self._maps())
        try:
            if fmt == "images":
                count, first, last = export_images(
                    s.track, request, s.keysets, s.project, (256, 256), "mixed"
                )
                self.dismiss(f"exported {count} images: {first.name} ... {last.name}")
                return
            _, files = export_files(s.track, request, s.keysets, s.project)
            written = write_files(files)
        except (InteropError, ValueError) as exc:
            self._problem(str(exc))
            return
        except OSError as exc:
            self._problem(f"cannot be written: {exc.strerror or exc}")
            return
        names = ", ".join(Path(p).name for p in written)
        self.dismiss(f"exported {names}")


def open_import(screen) -> None:
    """Show the Import… dialog over the editor ``screen``; apply its edit."""

    def done(result):
        if not result:
            return
        edit, notes = result
        ok = screen.session.apply(edit)
        if ok:
            note = f" ({'; '.join(notes)})" if notes else ""
            screen.session.message = f"{edit.label}{note}"
        screen.changed(doc=True)

    screen.app.push_screen(ImportDialog(screen.session), done)


def open_export(screen) -> None:
    """Show the Export… dialog over the editor ``screen``."""

    def done(message):
        if message:
            screen.session.message = message
            screen.changed(follow=False)

    screen.app.push_screen(ExportDialog(screen.session), done)
