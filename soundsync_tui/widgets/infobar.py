"""The information bar: file, unsaved marker, fps, playhead timecode and
frame, selection, zoom, audio state, and the last message.

The bar is one line as wide as the screen. The message (an error with its
file, line and column, the result of an action) uses the room there is: when
the whole line does not fit, the status after the frame number gives way to
the message first, then the message is cut with an ellipsis. Nothing wraps.
Text from files is shown as it is written (never read as markup) with control
characters shown as visible escapes (:func:`~soundsync_tui.model.text.shown`)."""

from __future__ import annotations

from pathlib import Path

from rich.cells import cell_len
from rich.text import Text
from textual.widget import Widget

from ..model.text import shown

# The bar's own glyphs and their ASCII spellings (--ascii).
_ASCII = str.maketrans({"\u2026": "...", "\u2502": "|", "\u25b6": ">", "\u25c0": "<"})


def to_ascii(text: str) -> str:
    """``text`` with the bar's glyphs spelled in ASCII and any other non-ASCII
    character shown as ``?`` (as the timeline does in ASCII mode)."""
    text = text.translate(_ASCII)
    if text.isascii():
        return text
    return "".join(ch if ch.isascii() else "?" for ch in text)


MESSAGE_ROOM = 24  # the least room a message gets on a narrow screen, in cells


def cut(text: Text, width: int, ellipsis: str) -> Text:
    """``text`` in at most ``width`` cells: a longer one ends with ``ellipsis``
    (wide characters are never split)."""
    if text.cell_len <= width:
        return text
    out = text.copy()
    room = width - cell_len(ellipsis)
    if room <= 0:
        return Text(ellipsis[: max(0, width)], style=out.style)
    out.truncate(room, overflow="crop")
    out.rstrip()
    out.append(ellipsis)
    return out


class InfoBar(Widget):
    DEFAULT_CSS = """
    InfoBar { height: 1; background: $panel; color: $text; text-wrap: nowrap; }
    """

    def __init__(self, session, viewport, *, ascii_only: bool = False, id: str | None = None):
        super().__init__(id=id)
        self.session = session
        self.view = viewport
        self.ascii_only = ascii_only
        self.audio = "audio off"
        self.playing = ""

    def _text(self, text: str) -> str:
        return to_ascii(text) if self.ascii_only else text

    def status(self) -> tuple[Text, list[Text]]:
        """The status: what is always shown (file, unsaved marker, fps,
        timecode, frame), and the items that give way to a long message
        (selection, zoom, audio, playing)."""
        s = self.session
        name = shown(Path(s.track.path).name if not s.track.path.startswith("<") else "new track")
        core = Text(no_wrap=True)
        core.append(self._text(f" {name}"), style="bold")
        core.append(" [+]" if s.dirty else "    ", style="bold #ffcc66")
        core.append(f"  {s.fps:g} fps  ")
        core.append(f"{s.timecode()}", style="bold #7fb4ff")
        core.append(f"  frame {s.playhead}")
        rest = []
        if s.selection is not None:
            a, b = s.selection.normalized()
            scope = "all" if s.selection.all_lanes else "lane"
            pending = "…" if s.selecting_from is not None else ""
            rest.append(
                Text(
                    self._text(f"  sel {a}-{b}{pending} ({b - a + 1} fr, {scope})"), style="#9fc0ff"
                )
            )
        rest.append(Text(f"  zoom {self.view.describe()}"))
        rest.append(
            Text(
                self._text(f"  {shown(self.audio)}"),
                style="#5fe0b8" if "off" not in self.audio else "#ff9f6b",
            )
        )
        if self.playing:
            rest.append(Text(self._text(f"  {self.playing}"), style="bold #5fe0b8"))
        return core, rest

    def _status_in(self, core: Text, rest: list[Text], width: int, ellipsis: str) -> Text:
        """The status in at most ``width`` cells: the core (cut only when it
        alone is too long), then the items that fit whole, then ``ellipsis``
        when some were left out."""
        if width < core.cell_len:
            return cut(core, width, ellipsis)
        out = core.copy()
        room = width - core.cell_len
        if sum(item.cell_len for item in rest) <= room:
            for item in rest:
                out.append_text(item)
            return out
        room -= cell_len(ellipsis)
        for item in rest:
            if item.cell_len > room:
                break
            out.append_text(item)
            room -= item.cell_len
        if room >= 0:
            out.append(ellipsis)
        return out

    def line(self, width: int) -> Text:
        """The bar in ``width`` cells (never more)."""
        width = max(0, width)
        ellipsis = "..." if self.ascii_only else "\u2026"
        core, rest = self.status()
        message = self.session.message
        if not message:
            return self._status_in(core, rest, width, ellipsis)
        msg = Text(self._text(shown(message)), style="italic", no_wrap=True)
        sep = Text(self._text("  │ "), style="italic")
        # the message first: the status keeps its core, unless that leaves the
        # message fewer than MESSAGE_ROOM cells
        room = max(width - core.cell_len - sep.cell_len, min(msg.cell_len, MESSAGE_ROOM))
        msg = cut(msg, room, ellipsis)
        left = width - sep.cell_len - msg.cell_len
        if left <= 0:
            return cut(msg, width, ellipsis)
        status = self._status_in(core, rest, left, ellipsis)
        return Text.assemble(status, sep, msg, no_wrap=True)

    def render(self) -> Text:
        return self.line(self.size.width)
