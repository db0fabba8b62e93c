"""The spoken-text prompt of the recognizer screen: a recognizer that aligns the
words said in the sound (dialog) was run without them.  Type them, or pick a
transcript file (the ctrl+o file picker, every file shown); Enter runs, Escape
goes back to the recognizer screen with nothing run.

It dismisses with the text (one line, its words separated by single spaces) or
None; the recognizer screen runs it, and keeps a text typed or picked (there or
in its own field) in :data:`given` for the sound's next runs.  File text
is untrusted: it is read by the core's
:func:`~soundsync_tui.recognizers.transcript.read_transcript` (the same reader
and messages as the command line's), shown escaped (``shown``) as plain Rich
``Text``, and handed to the recognizer raw (:class:`FieldText`).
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
from ..recognizers.transcript import LONGEST, TranscriptError, beside, read_transcript
from .file_picker import FilePicker

# the text given for each sound (by absolute path), typed or picked, in the prompt
# or the recognizer screen's field, while the editor runs: the spoken text of the
# next runs on that sound, before its SOUND-STEM.txt
given: dict[str, str] = {}


class FieldText:
    """A text field's words and the raw text behind them: a file's text is shown
    escaped (``shown``), and while the field still shows it unchanged its words
    stand for the file's own (the prompt's field and the recognizer screen's)."""

    def __init__(self) -> None:
        self._raw: dict[str, str] = {}  # as shown -> as the file has it

    def shown(self, text: str) -> str:
        """``text`` (raw) as the field shows it."""
        self._raw[shown(text)] = text
        return shown(text)

    def raw(self, value: str) -> str:
        """The field's ``value``, single-spaced, as the recognizer takes it."""
        value = " ".join(value.split())
        return self._raw.get(value, value)


def remember(sound: Path | None, text: str) -> None:
    """``text`` is the spoken text of the next runs on ``sound`` (while the editor runs)."""
    if sound is not None and text:
        given[os.path.abspath(sound)] = text


def remembered(sound: Path | None) -> str | None:
    return given.get(os.path.abspath(sound)) if sound is not None else None


def read_beside(sound: Path) -> str:
    """SOUND-STEM.txt's words (raw), named by its file name in the messages."""
    path = beside(sound)
    return read_transcript(path, name=path.name, longest=LONGEST)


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
        self.field_text = FieldText()  # the field's words, and a file's raw text behind them
        self.why = self._why()

    def _why(self) -> str:
        """What was looked for beside the sound (and what was found there)."""
        if self.sound is None:
            return "Type the words, or pick a transcript file."
        names = (shown(self.sound.name, 30), shown(beside(self.sound).name, 30))
        if not beside(self.sound).exists():
            return f"{names[0]} has no {names[1]} beside it. Type the words, or pick a file."
        try:
            self.value = self.field_text.shown(read_beside(self.sound))
        except TranscriptError as exc:
            return f"{exc}. Type the words, or pick a file."
        if self.value:
            return f"The words of {names[1]} beside the sound: edit them, or pick a file."
        return f"{names[1]} beside {names[0]} is empty. Type the words, or pick a file."

    def spoken(self) -> str:
        """The field's words: a file's raw text while the field shows it unchanged."""
        return self.field_text.raw(self.query_one("#transcript", Input).value)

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
        text = self.spoken()
        if not text:
            self.say("type the words first, or pick a transcript file (ctrl+o)")
            return
        self.dismiss(text)  # remembered by the recognizer screen's run (``remember``)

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
            text = read_transcript(path, name=Path(path).name, longest=LONGEST)
        except TranscriptError as exc:
            self.say(str(exc))
            return
        if not text:
            self.say(f"{name} is empty")
            return
        field.value = self.field_text.shown(text)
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


def offer_to_keep(screen, sound: Path | None, text: str | None, then) -> None:
    """A run on a text typed or picked (not the words of SOUND-STEM.txt beside the
    sound): ask whether to save it there, where the command line and the editor
    look for it; a file there is replaced only when the answer says so.  ``then()``
    runs after the answer (at once when there is nothing to ask)."""
    from .dialogs import Choice

    if not text or sound is None:
        then()
        return
    path = beside(sound)
    exists = os.path.lexists(path)
    if exists:
        try:
            if read_beside(sound) == text:
                then()
                return
        except TranscriptError:
            pass  # not a transcript: other words all the same
    name, of = shown(path.name, 30), shown(Path(sound).name, 30)
    if exists:
        question = f"{name} beside {of} holds other words. Replace it with this run's spoken text?"
        choices = [("keep", f"Keep {name}"), ("save", f"Replace {name}")]
    else:
        question = (
            f"Save this run's spoken text as {name} beside {of}? The command line and "
            "the editor read it from there."
        )
        choices = [("save", f"Save {name}"), ("keep", "Don't save")]

    def done(choice) -> None:
        if choice == "save":
            _save(screen, path, text)
        then()

    screen.app.push_screen(Choice(question, choices), done)


def _save(screen, path: Path, text: str) -> None:
    from ..model.save import atomic_write

    try:
        atomic_write(path, (text + "\n").encode("utf-8"))
    except OSError as exc:  # SaveRefused (read-only) is an OSError
        message = f"{path.name} not saved: {exc.strerror or exc}"
        screen.app.notify(shown(message), severity="error", markup=False)
        return
    screen.app.notify(shown(f"saved the spoken text as {path.name}"), markup=False)
