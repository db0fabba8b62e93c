"""The help screen: every binding of the editor with its keys."""

from __future__ import annotations

from rich.table import Table
from rich.text import Text
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import VerticalScroll
from textual.screen import ModalScreen
from textual.widgets import Static

from .keymap import KEYMAP

_NAMES = {
    "plus": "+",
    "minus": "-",
    "equals_sign": "=",
    "less_than_sign": "<",
    "greater_than_sign": ">",
    "left_square_bracket": "[",
    "right_square_bracket": "]",
    "question_mark": "?",
    "space": "space",
}


def key_text(keys: str) -> str:
    return " / ".join(_NAMES.get(k, k) for k in keys.split(","))


class HelpScreen(ModalScreen):
    BINDINGS = [Binding("escape,q,question_mark", "close", "Close", id="help.close")]
    DEFAULT_CSS = """
    HelpScreen { align: center middle; }
    HelpScreen > VerticalScroll { width: 72; max-width: 100%; height: 90%; border: thick $accent;
        background: $surface; }
    """

    def compose(self) -> ComposeResult:
        table = Table(title="soundsync-tui keys", expand=True, show_edge=False)
        table.add_column("keys", style="bold", no_wrap=True)
        table.add_column("action")
        for keys, _action, desc, _show, ident in KEYMAP:
            if ident.startswith("insert.") and ident[-1].isdigit():
                if ident == "insert.1":
                    table.add_row(Text("1 … 9"), Text("Insert the n-th key of the lane's keyset"))
                continue
            table.add_row(Text(key_text(keys)), Text(desc))
        table.add_row(Text("m then a character"), Text("insert that mark at the playhead"))
        table.add_row(Text("click / drag"), Text("set the playhead and lane / select"))
        table.add_row(Text("shift+drag ruler"), Text("scrub (scratch)"))
        table.add_row(Text("wheel / ctrl+wheel"), Text("pan / zoom"))
        table.add_row(Text("ctrl+p"), Text("command palette (every action)"))
        with VerticalScroll():
            yield Static(table)

    def action_close(self) -> None:
        self.dismiss(None)
