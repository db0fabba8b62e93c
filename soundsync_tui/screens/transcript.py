"""The spoken-text prompt of the recognizer screen: a recognizer that aligns the
words said in the sound (dialog) was run without them.  Type them, or pick a
transcript file (the ctrl+o file picker, every file shown); Enter runs, Escape
goes back to the recognizer screen with nothing run.

It dismisses with the text (one line, its words separated by single spaces) or
None; the text is kept in :data:`given` for the sound's next runs.  File text is untrusted: it is read through :func:`read_transcript`
(control characters escaped by :func:`~soundsync_tui.model.text.shown`) and
shown as plain Rich ``Text``.
"""

from __future__ import annotations

import os
from pathlib import Path

from rich.text import Text
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal, Vertical
from textual.screen import ModalScreen
from textual.widgets import Button, Input, Label, Static

from ..model.text import shown
from .file_picker import FilePicker

LONGEST = 65536  # characters read of a transcript: a transcript, not a book

# the text given in the prompt for each sound (by absolute path), while the editor
# runs: the spoken text of the next runs on that sound, before its SOUND-STEM.txt
given: dict[str, str] = {}


class NotText(ValueError):
    """A file that is not a transcript (binary, unreadable)."""


def read_transcript(path: str | os.PathLike) -> str:
    """The words of the text file ``path`` on one line, single-spaced (the first
    :data:`LONGEST` characters, undecodable bytes replaced, control characters
    escaped).

    Raises
    ------
    NotText
        When the file cannot be read or holds NUL bytes (a sound, an image...).
    """
    try:
        with open(path, "rb") as f:
            data = f.read(LONGEST * 4)
    except OSError as exc:
        raise NotText(
            f"cannot read {shown(Path(path).name)}: {shown(exc.strerror or exc)}"
        ) from exc
    if b"\0" in data:
        raise NotText(f"{shown(Path(path).name)} is not a text file")
    return shown(" ".join(data.decode("utf-8", errors="replace")[:LONGEST].split()))


class TranscriptPrompt(ModalScreen):
    """Ask for the words spoken in the sound (see the module docstring)."""

    BINDINGS = [
        Binding("escape", "cancel", "Cancel", id="transcript.cancel"),
        Binding("ctrl+o", "pick", "Pick a file", id="transcript.pick"),
    ]

    DEFAULT_CSS = """
    TranscriptPrompt { align: center middle; }
    TranscriptPrompt > #box {
        width: 80; max-width: 100%; height: auto; max-height: 100%;
        border: thick $accent; background: $surface; padding: 0 1;
    }
    TranscriptPrompt #why, TranscriptPrompt #keys { color: $text-muted; }
    TranscriptPrompt #transcript { width: 1fr; margin: 1 0 0 0; }
    TranscriptPrompt #status { color: $warning; height: auto; min-height: 1; max-height: 3; }
    TranscriptPrompt #buttons { height: 1; width: auto; margin: 1 0 0 0; }
    TranscriptPrompt Button { margin: 0 2 0 0; min-width: 8; }
    """

    def __init__(self, recognizer: str, sound: Path | None, *, ascii_only: bool = False):
        super().__init__()
        self.recognizer, self.sound, self.ascii = recognizer, sound, ascii_only
        self.value = ""  # the field's first text: the transcript beside the sound
        self.why = self._why()

    def _why(self) -> str:
        """What was looked for beside the sound (and what was found there)."""
        if self.sound is None:
            return "Type the words, or pick a transcript file."
        beside = self.sound.with_suffix(".txt")
        names = (shown(self.sound.name, 30), shown(beside.name, 30))
        if not beside.exists():
            return f"{names[0]} has no {names[1]} beside it. Type the words, or pick a file."
        try:
            self.value = read_transcript(beside)
        except NotText as exc:
            return f"{exc}. Type the words, or pick a file."
        if self.value:
            return f"The words of {names[1]} beside the sound: edit them, or pick a file."
        return f"{names[1]} beside {names[0]} is empty. Type the words, or pick a file."

    def compose(self) -> ComposeResult:
        dots = "..." if self.ascii else "…"
        with Vertical(id="box"):
            title = f"The {shown(self.recognizer, 20)} recognizer needs the words spoken"
            yield Label(Text(title, style="bold"), id="title")
            yield Label(Text(self.why), id="why")
            yield Input(self.value, placeholder="the words said in the sound", id="transcript")
            yield Static("", id="status")
            with Horizontal(id="buttons"):
                yield Button("Run", id="run", variant="primary", compact=True)
                yield Button(f"Pick a file{dots}", id="pick", compact=True)
                yield Button("Cancel", id="cancel", compact=True)
            yield Label("enter: run  ctrl+o: pick a file  esc: cancel", id="keys")

    def on_mount(self) -> None:
        self.query_one("#transcript", Input).focus()

    def say(self, text: str) -> None:
        """Show ``text`` (already escaped) under the field."""
        self.query_one("#status", Static).update(Text(text))

    # -- actions -----------------------------------------------------------------------
    def action_run(self) -> None:
        text = " ".join(self.query_one("#transcript", Input).value.split())
        if not text:
            self.say("type the words first, or pick a transcript file (ctrl+o)")
            return
        if self.sound is not None:
            given[os.path.abspath(self.sound)] = text
        self.dismiss(text)

    def action_cancel(self) -> None:
        self.dismiss(None)

    def action_pick(self) -> None:
        """The file picker in the sound's folder, every file shown (transcripts are
        not among the kinds it lists by default)."""
        folder = self.sound.parent if self.sound is not None else Path.cwd()
        picker = FilePicker(
            folder if folder.is_dir() else Path.cwd(),
            title="pick the transcript: a text file of the words spoken",
        )
        picker.show_all = True
        self.app.push_screen(picker, self._picked)

    def _picked(self, path: str | None) -> None:
        field = self.query_one("#transcript", Input)
        field.focus()
        if not path:
            return
        name = shown(Path(path).name, 40)
        try:
            text = read_transcript(path)
        except NotText as exc:
            self.say(str(exc))
            return
        if not text:
            self.say(f"{name} is empty")
            return
        field.value = text
        field.cursor_position = 0
        n = len(text.split())
        self.say(f"read {n} word{'s' if n != 1 else ''} from {name}: enter runs")

    def on_input_submitted(self, event: Input.Submitted) -> None:
        event.stop()
        self.action_run()

    def on_button_pressed(self, event: Button.Pressed) -> None:
        actions = {"run": self.action_run, "pick": self.action_pick, "cancel": self.action_cancel}
        action = actions.get(event.button.id or "")
        if action is not None:
            event.stop()
            action()
