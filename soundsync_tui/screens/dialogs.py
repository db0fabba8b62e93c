"""Small modal dialogs: go to, edit an event, choose a key, confirm quit,
fps choice.  Every text from a file is shown as Rich ``Text``, escaped by
:func:`~soundsync_tui.model.text.shown` (the ctrl+o file picker is in
file_picker.py)."""

from __future__ import annotations

from rich.text import Text
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal, Vertical
from textual.screen import ModalScreen
from textual.widgets import Button, Input, Label, OptionList, Select
from textual.widgets.option_list import Option

from ..model.text import shown, shown_lines
from ..model.track import SMOOTH_TYPES

DIALOG_CSS = """
{name} {{ align: center middle; }}
{name} > Vertical {{
    width: auto; max-width: 70; min-width: 30; height: auto;
    border: thick $accent; background: $surface; padding: 0 1;
}}
{name} > Vertical > Label {{ width: auto; max-width: 66; }}
{name} Horizontal {{ height: auto; width: auto; }}
{name} Button {{ margin: 0 1; min-width: 8; }}
{name} Input {{ width: 40; }}
"""


class _Dialog(ModalScreen):
    BINDINGS = [Binding("escape", "cancel", "Cancel", id="dialog.cancel")]

    def action_cancel(self) -> None:
        self.dismiss(None)


class TextPrompt(_Dialog):
    """One line of text (go to a frame, a reference sequence)."""

    DEFAULT_CSS = DIALOG_CSS.format(name="TextPrompt")

    def __init__(self, title: str, placeholder: str = "", value: str = ""):
        super().__init__()
        self.title_text, self.placeholder, self.value = title, placeholder, value

    def compose(self) -> ComposeResult:
        with Vertical():
            yield Label(Text(shown_lines(self.title_text)))
            yield Input(value=self.value, placeholder=self.placeholder, id="prompt")

    def on_input_submitted(self, event: Input.Submitted) -> None:
        self.dismiss(event.value)


class Choice(_Dialog):
    """A question with buttons; dismisses with the chosen button's id."""

    DEFAULT_CSS = DIALOG_CSS.format(name="Choice")

    def __init__(self, question: str, choices: list[tuple[str, str]]):
        super().__init__()
        self.question, self.choices = question, choices

    def compose(self) -> ComposeResult:
        with Vertical():
            yield Label(Text(shown_lines(self.question)))
            with Horizontal():
                for ident, label in self.choices:
                    yield Button(label, id=ident)

    def on_button_pressed(self, event: Button.Pressed) -> None:
        self.dismiss(event.button.id)


class Unsaved(Choice):
    """Unsaved changes and something that would drop them: Save / Discard / Cancel."""

    def __init__(self, before: str):
        super().__init__(
            f"There are unsaved changes. Save them before {before}?",
            [("save", "Save"), ("discard", "Discard changes"), ("cancel", "Cancel")],
        )


class KeyChooser(_Dialog):
    """Pick a key of a keyset (``i``/``enter`` in a keytrack lane)."""

    DEFAULT_CSS = (
        DIALOG_CSS.format(name="KeyChooser")
        + "KeyChooser OptionList { height: auto; max-height: 16; width: 40; }"
    )

    def __init__(self, keyset):
        super().__init__()
        self.keyset = keyset

    def compose(self) -> ComposeResult:
        with Vertical():
            yield Label(Text(f"key of {shown(self.keyset.name)}"))
            options = []
            for i, key in enumerate(self.keyset.keys):
                t = Text(f"{i + 1 if i < 9 else ' '} ", style="bold")
                t.append(shown(key.name))
                options.append(Option(t, id=str(i)))
            yield OptionList(*options, id="keys")

    def on_option_list_option_selected(self, event: OptionList.OptionSelected) -> None:
        self.dismiss(self.keyset.keys[int(event.option.id)].name)


class EventDialog(_Dialog):
    """Edit an event exactly: frame, key, smoothing, value."""

    DEFAULT_CSS = DIALOG_CSS.format(name="EventDialog") + "EventDialog Select { width: 40; }"

    def __init__(self, frame: int, key: str, smooth: str, value: float, keys: list[str]):
        super().__init__()
        self.frame, self.key, self.smooth, self.value, self.keys = frame, key, smooth, value, keys

    def compose(self) -> ComposeResult:
        with Vertical():
            yield Label("frame")
            yield Input(str(self.frame), id="frame", restrict=r"[0-9]*")
            yield Label("key")
            keys = self.keys or [self.key]
            yield Select(
                [(Text(shown(k)), k) for k in keys],
                value=self.key if self.key in keys else keys[0],
                allow_blank=False,
                id="key",
            )
            yield Label("smoothing (incoming)")
            yield Select(
                [(s, s) for s in SMOOTH_TYPES],
                value=self.smooth if self.smooth in SMOOTH_TYPES else "flat",
                allow_blank=False,
                id="smooth",
            )
            yield Label("value")
            yield Input(f"{self.value:g}", id="value", restrict=r"[-0-9.]*")
            yield Label("", id="error")
            with Horizontal():
                yield Button("OK", id="ok", variant="primary")
                yield Button("Cancel", id="cancel")

    def _result(self):
        try:
            frame = int(self.query_one("#frame", Input).value)
            value = float(self.query_one("#value", Input).value)
        except ValueError:
            self.query_one("#error", Label).update(
                Text("frame must be a whole number, value a number")
            )
            return None
        key = self.query_one("#key", Select).value
        smooth = self.query_one("#smooth", Select).value
        return frame, key, smooth, value

    def on_input_submitted(self, event: Input.Submitted) -> None:
        result = self._result()
        if result is not None:
            self.dismiss(result)

    def on_button_pressed(self, event: Button.Pressed) -> None:
        if event.button.id == "cancel":
            self.dismiss(None)
            return
        result = self._result()
        if result is not None:
            self.dismiss(result)
