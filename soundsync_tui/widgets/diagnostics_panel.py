"""The problems of the open files; choosing one jumps to it."""

from __future__ import annotations

from pathlib import Path

from rich.text import Text
from textual.message import Message
from textual.widgets import OptionList
from textual.widgets.option_list import Option

from ..model.text import shown


class DiagnosticsPanel(OptionList):
    DEFAULT_CSS = """
    DiagnosticsPanel { height: 5; border-top: solid $panel-lighten-2; }
    DiagnosticsPanel.-empty { height: 2; }
    """

    class Jump(Message):
        def __init__(self, diagnostic):
            super().__init__()
            self.diagnostic = diagnostic

    def __init__(self, *, id: str | None = None):
        super().__init__(id=id)
        self.items = []
        self._shown = False

    def show(self, diagnostics) -> None:
        """Show ``diagnostics``; the same problems as shown already leave the list
        as it is (the re-check after each pause of the keys: no rebuild, no
        layout, the highlighted problem kept)."""
        items = list(diagnostics)
        if self._shown and items == self.items:
            return
        self.items, self._shown = items, True
        self.clear_options()
        self.set_class(not self.items, "-empty")
        if not self.items:
            self.add_option(Option(Text("no problems", style="dim"), disabled=True))
            return
        options = []
        for i, d in enumerate(self.items):
            colour = "#ff6b6b" if d.severity == "error" else "#ffcc66"
            text = Text(no_wrap=True, overflow="ellipsis")
            text.append(f"{d.severity:<8}", style=f"bold {colour}")
            text.append(f"{shown(Path(d.path).name)}:{d.line}:{d.column} ", style="dim")
            text.append(shown(d.message))
            text.append(f" [{d.code}]", style="dim")
            options.append(Option(text, id=str(i)))
        self.add_options(options)

    def on_option_list_option_selected(self, event: OptionList.OptionSelected) -> None:
        event.stop()
        if event.option.id is not None:
            self.post_message(self.Jump(self.items[int(event.option.id)]))
