"""The information bar: file, unsaved marker, fps, playhead timecode and
frame, selection, zoom, audio state, and the last message."""

from __future__ import annotations

from pathlib import Path

from rich.text import Text
from textual.widget import Widget

from ..images.labels import printable


class InfoBar(Widget):
    DEFAULT_CSS = """
    InfoBar { height: 1; background: $panel; color: $text; }
    """

    def __init__(self, session, viewport, *, id: str | None = None):
        super().__init__(id=id)
        self.session = session
        self.view = viewport
        self.audio = "audio off"
        self.playing = ""

    def render(self) -> Text:
        s = self.session
        name = printable(Path(s.track.path).name if not s.track.path.startswith("<") else "new track")
        text = Text(no_wrap=True, overflow="ellipsis")
        text.append(f" {name}", style="bold")
        text.append(" [+]" if s.dirty else "    ", style="bold #ffcc66")
        text.append(f"  {s.fps:g} fps  ")
        text.append(f"{s.timecode()}", style="bold #7fb4ff")
        text.append(f"  frame {s.playhead}")
        if s.selection is not None:
            a, b = s.selection.normalized()
            scope = "all" if s.selection.all_lanes else "lane"
            pending = "…" if s.selecting_from is not None else ""
            text.append(f"  sel {a}-{b}{pending} ({b - a + 1} fr, {scope})", style="#9fc0ff")
        text.append(f"  zoom {self.view.describe()}")
        text.append(f"  {printable(self.audio)}", style="#5fe0b8" if "off" not in self.audio else "#ff9f6b")
        if self.playing:
            text.append(f"  {self.playing}", style="bold #5fe0b8")
        if s.message:
            text.append(f"  │ {printable(s.message)}", style="italic")
        return text
