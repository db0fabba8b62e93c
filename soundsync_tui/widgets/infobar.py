"""The information bar: file, unsaved marker, fps, playhead timecode and
frame, selection, zoom, audio state, and the last message.

The bar is one line as wide as the screen. The message (an error with its
file, line and column, the result of an action) uses the room there is: when
the whole line does not fit, the status items give way to the message, in
this order: audio, zoom, fps, the playback modes, the selection, playing,
the current event (the one at the playhead, which the edit keys act on),
and an ellipsis set off like an item ("closed flat 1  …") says some are out;
then the message is cut with an ellipsis (to no fewer than MESSAGE_ROOM
cells). The file, the unsaved marker, the timecode and the frame stay.
Nothing wraps.
Text from files is shown as it is written (never read as markup) with control
characters shown as visible escapes (:func:`~soundsync_tui.model.text.shown`)."""

from __future__ import annotations

from pathlib import Path

from rich.cells import cell_len
from rich.text import Text
from textual.widget import Widget

from ..model.text import shown
from ..navigation import MARK_LANE

# The bar's own glyphs and their ASCII spellings (--ascii).
_ASCII = str.maketrans(
    {"\u2026": "...", "\u2502": "|", "\u25b6": ">", "\u25c0": "<", "\u2192": "->"}
)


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
        self.modes = ""  # loop, reverse, fast, scrub: shown while on

    def _text(self, text: str) -> str:
        return to_ascii(text) if self.ascii_only else text

    def current(self) -> str:
        """The event (mark) at the playhead in the current lane: what ``t``,
        ``[``, ``]``, ``<``, ``>`` and ``x`` act on; empty when there is none."""
        s = self.session
        kt = s.keytrack()
        if kt is not None:
            ev = kt.event_at(s.playhead)
            if ev is not None:
                return f"{shown(ev.key)} {shown(ev.smooth)} {ev.value:g}"
            return ""
        if s.lane == MARK_LANE:
            marks = s.track.marks_between(s.playhead, s.playhead)
            if marks:
                return f"mark {shown(marks[0].char)}"
        return ""

    def status(self) -> tuple[Text, list[tuple[int, Text]]]:
        """The status: what is always shown (file, unsaved marker, timecode,
        frame, the current event), and the items that give way to a long
        message or a narrow screen, each with its rank (the highest gives way
        first): audio 7, zoom 6, fps 5, modes 4, selection 3, playing 2, the
        current event 1 (the rank-0 item, timecode and frame, stays).
        They are shown in screen order, whatever their rank."""
        s = self.session
        name = shown(Path(s.track.path).name if not s.track.path.startswith("<") else "new track")
        core = Text(no_wrap=True)
        core.append(self._text(f" {name}"), style="bold")
        core.append(" [+]" if s.dirty else "    ", style="bold #ffcc66")
        rest: list[tuple[int, Text]] = [(5, Text(f"  {s.fps:g} fps"))]
        time = Text(no_wrap=True)
        time.append("  ")
        time.append(f"{s.timecode()}", style="bold #7fb4ff")
        time.append(f"  frame {s.playhead}")
        rest.append((0, time))
        current = self.current()
        if current:
            # the spaces unstyled: "frame N " stays one run of text on the terminal
            rest.append((1, Text.assemble("  ", (self._text(current), "bold #e0c080"))))
        if s.selection is not None:
            a, b = s.selection.normalized()
            scope = "all" if s.selection.all_lanes else "lane"
            pending = "…" if s.selecting_from is not None else ""
            rest.append(
                (
                    3,
                    Text(
                        self._text(f"  sel {a}-{b}{pending} ({b - a + 1} fr, {scope})"),
                        style="#9fc0ff",
                    ),
                )
            )
        rest.append((6, Text(f"  zoom {self.view.describe()}")))
        if self.modes and "(" not in self.audio:  # else the audio text names them
            rest.append((4, Text(f"  [{self.modes}]", style="bold #ffcc66")))
        rest.append(
            (
                7,
                Text(
                    self._text(f"  {shown(self.audio)}"),
                    style="#5fe0b8" if "off" not in self.audio else "#ff9f6b",
                ),
            )
        )
        if self.playing:
            rest.append((2, Text(self._text(f"  {self.playing}"), style="bold #5fe0b8")))
        return core, rest

    def _status_in(
        self, core: Text, rest: list[tuple[int, Text]], width: int, ellipsis: str
    ) -> Text:
        """The status in at most ``width`` cells: the core and the rank-0 item
        (cut only when they alone are too long), then the items that fit, the
        highest ranks left out first, then ``ellipsis`` when some were left out
        (after two spaces, as between items: "closed flat 1  …")."""
        must = core.copy()
        for rank, item in rest:
            if rank == 0:
                must.append_text(item)
        if width < must.cell_len:
            return cut(must, width, ellipsis)
        kept = list(rest)
        dropped = False
        more = "  " + ellipsis  # items left out: set off as an item is, not glued to the last

        def length() -> int:
            return core.cell_len + sum(item.cell_len for _, item in kept)

        while length() + (cell_len(more) if dropped else 0) > width:
            worst = max(kept, key=lambda pair: pair[0])
            if worst[0] == 0:
                break
            kept.remove(worst)
            dropped = True
        out = core.copy()
        for _, item in kept:
            out.append_text(item)
        if dropped and out.cell_len + cell_len(more) <= width:
            out.append(more)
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
        must = core.cell_len + sum(item.cell_len for rank, item in rest if rank == 0)
        room = max(width - must - sep.cell_len, min(msg.cell_len, MESSAGE_ROOM))
        msg = cut(msg, room, ellipsis)
        left = width - sep.cell_len - msg.cell_len
        if left <= 0:
            return cut(msg, width, ellipsis)
        status = self._status_in(core, rest, left, ellipsis)
        if status.plain.endswith(ellipsis) and status.cell_len < left:
            status.append(" " * (left - status.cell_len))  # items left out: the full width
        return Text.assemble(status, sep, msg, no_wrap=True)

    def render(self) -> Text:
        return self.line(self.size.width)
