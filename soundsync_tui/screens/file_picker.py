"""The ctrl+o file picker: a path field above the entries of a folder.

Keyboard first: type a path (Tab completes its last part) or move with
Up/Down, Enter opens a file or enters a folder, Backspace on an empty field
goes up, ctrl+t shows every file, Esc cancels.  Folders come first, then
tracks, keysets and sounds; each track or keyset says what its first 4 KB read
as (the one content rule, :mod:`soundsync_tui.model.sniff`).

The list is Textual's :class:`~textual.widgets.OptionList`; what it lists,
what each file reads as and what Tab completes are pure functions of
:mod:`soundsync_tui.model.folder_listing`.  File names are untrusted: they are
shown through :func:`~soundsync_tui.model.text.shown` as plain
:class:`rich.text.Text`, never as markup.  The folder is read in a thread,
and the kinds are read in a thread too, the visible rows first, so a folder of
many thousand files opens without holding up the keys."""

from __future__ import annotations

import os
import stat
from pathlib import Path

from rich.text import Text
from textual import events, work
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Vertical
from textual.screen import ModalScreen
from textual.strip import Strip
from textual.visual import Visual
from textual.widgets import Input, Label, OptionList
from textual.widgets.option_list import Option
from textual.worker import get_current_worker

from ..model.folder_listing import Entry, complete, read_folder, resolve, shown_path, what_is
from ..model.text import shown

__all__ = ["EntryList", "FilePicker", "read_folder"]

HINT = "up/down move · enter open · backspace up · tab complete · ctrl+t all · esc cancel"


class _Row(Visual):
    """One entry drawn at the list's width: its name (cut with an ellipsis)
    and, right-aligned, what it is.  Rows are one line high, so the list
    never measures ten thousand names to lay itself out."""

    __slots__ = ("owner", "index", "entry")

    def __init__(self, owner: EntryList, index: int, entry: Entry) -> None:
        self.owner, self.index, self.entry = owner, index, entry

    def get_optimal_width(self, rules, container_width: int) -> int:
        return len(self.entry.label) + EntryList.KIND_WIDTH + 3

    def get_height(self, rules, width: int) -> int:
        return 1

    def render_strips(self, width: int, height, style, options) -> list[Strip]:
        owner, entry = self.owner, self.entry
        base = style.rich_style
        row = Text(no_wrap=True, overflow="ellipsis", end="")
        name = Text(" " + entry.label, end="")
        if entry.group in ("folder", "up"):
            name.stylize(owner.get_component_rich_style("entry-list--folder"))
        name.truncate(max(1, width - owner.KIND_WIDTH - 2), overflow="ellipsis", pad=True)
        row.append_text(name)
        kind = owner.kind_of(self.index, entry)
        row.append(
            " " + kind.rjust(owner.KIND_WIDTH)[: owner.KIND_WIDTH] + " ",
            style=owner.get_component_rich_style("entry-list--kind"),
        )
        if self.index == owner.highlighted:
            row.stylize(base)  # the cursor's colours over the name's and the kind's
        strip = Strip(list(row.render(owner.app.console))).apply_style(base)
        return [strip.adjust_cell_length(width, base)]


class EntryList(OptionList, can_focus=False):
    """The folder's entries, one option a row (the path field keeps the focus).

    ``entries`` holds the :class:`Entry` of each option; ``kinds`` what each
    track and keyset reads as, filled in by the picker's thread; ``wanted``
    the drawn rows whose kind is not known yet, which that thread reads
    first, and ``waiting`` those rows until they are drawn again."""

    COMPONENT_CLASSES = OptionList.COMPONENT_CLASSES | {
        "entry-list--folder",
        "entry-list--kind",
    }
    DEFAULT_CSS = """
    EntryList, EntryList:focus { height: 1fr; max-height: 100%; border: none; padding: 0;
        background: transparent; background-tint: transparent 0%; }
    EntryList > .option-list--option { padding: 0; }
    EntryList > .option-list--option-highlighted,
    EntryList:focus > .option-list--option-highlighted {
        background: $accent; color: $text; text-style: bold; }
    EntryList > .entry-list--folder { color: $text-primary; text-style: bold; }
    EntryList > .entry-list--kind { color: $text-muted; }
    """
    KIND_WIDTH = 16

    def __init__(self, **kwargs) -> None:
        super().__init__(markup=False, **kwargs)
        self.entries: list[Entry] = []
        self.kinds: dict[str, str] = {}  # file name -> what it reads as
        self.wanted: list[int] = []  # drawn rows whose kind is not known yet, to read first
        self.waiting: set[int] = set()  # rows drawn with "…": drawn again once known

    def set_entries(self, entries: list[Entry], cursor: int = 0) -> None:
        self.entries, self.kinds, self.wanted, self.waiting = entries, {}, [], set()
        self.set_options(Option(_Row(self, i, e)) for i, e in enumerate(entries))
        if entries:
            self.highlighted = max(0, min(cursor, len(entries) - 1))
            self.scroll_to(y=max(0, self.highlighted - self.size.height // 2), animate=False)

    def kind_of(self, index: int, entry: Entry) -> str:
        """The kind column of row ``index``; ``…`` (and the row wanted) while
        a track's or keyset's content is not read yet."""
        link = " link" if entry.link else ""
        if entry.group in ("track", "keyset"):
            kind = self.kinds.get(entry.name)
            if kind is None:
                self.wanted.append(index)
                self.waiting.add(index)
                return "…"
            return kind + link
        if entry.group == "up":
            return "parent"
        return entry.group + link if entry.group != "other" else ("file" + link)

    def kinds_changed(self) -> None:
        """Draw again the rows whose kinds were read (the rows' drawings are
        cached by the list: replacing one prompt clears them all)."""
        if self.option_count:
            index = self.highlighted or 0
            self.replace_option_prompt_at_index(index, self.options[index].prompt)

    @property
    def cursor(self) -> int:
        return self.highlighted or 0

    @cursor.setter
    def cursor(self, value: int) -> None:
        if self.entries:
            self.highlighted = max(0, min(value, len(self.entries) - 1))

    @property
    def current(self) -> Entry | None:
        return self.entries[self.cursor] if self.entries else None

    def page(self) -> int:
        return max(1, self.scrollable_content_region.height - 1)

    def on_click(self, event: events.Click) -> None:
        """A click highlights a row; a click on the highlighted row opens it."""
        event.prevent_default()  # not the list's own select-on-first-click
        index = event.style.meta.get("option")
        if index is None or not 0 <= index < len(self.entries):
            return
        if index == self.highlighted:
            self.action_select()
        else:
            self.highlighted = index


# no control or direction-changing characters in the path field, typed or pasted
_FIELD_CHARS = r"[^\x00-\x1f\x7f-\x9f\u200b-\u200f\u2028-\u202e\u2060-\u206f\ufeff]*"


class _PathInput(Input):
    """The path field; Backspace with nothing typed goes to the parent folder."""

    def __init__(self, **kwargs) -> None:
        super().__init__(restrict=_FIELD_CHARS, **kwargs)

    def action_delete_left(self) -> None:
        if not self.value:
            self.screen.action_go_up()
        else:
            super().action_delete_left()


class FilePicker(ModalScreen):
    """Dismisses with the chosen file's path (a string) or ``None``."""

    BINDINGS = [
        Binding("escape", "cancel", "Cancel", id="picker.cancel"),
        Binding("up", "move(-1)", "Up", show=False),
        Binding("down", "move(1)", "Down", show=False),
        Binding("pageup", "move(-1, True)", "Page up", show=False),
        Binding("pagedown", "move(1, True)", "Page down", show=False),
        Binding("tab", "complete", "Complete", show=False, priority=True),
        Binding("ctrl+t,ctrl+h", "toggle_all", "All files", show=False, id="picker.all"),
    ]
    DEFAULT_CSS = """
    FilePicker { align: center middle; }
    FilePicker > Vertical { width: 90%; max-width: 110; height: 85%; border: thick $accent;
        background: $surface; padding: 0 1; }
    FilePicker #folder { color: $text-muted; width: 1fr; }
    FilePicker Input { width: 1fr; }
    FilePicker #status { width: 1fr; color: $text-muted; }
    """

    def __init__(
        self,
        folder: Path,
        select: str | None = None,
        title: str = "open a track, keyset or sound file",
    ):
        super().__init__()
        self.folder = Path(os.path.abspath(folder))
        self.title_text = title
        self.show_all = False
        self._hint = ""
        self._completed: str | None = None
        self._select_name = select

    @classmethod
    def for_track(cls, track_path: str) -> FilePicker:
        """Starting in the folder of the opened track (or the working folder
        for a track without a file yet)."""
        if track_path.startswith("<"):
            return cls(Path.cwd())
        path = Path(os.path.abspath(track_path))
        return cls(path.parent, path.name) if path.parent.is_dir() else cls(Path.cwd())

    def compose(self) -> ComposeResult:
        with Vertical():
            yield Label(Text(self.title_text, style="bold"))
            yield Label(Text(""), id="folder")
            yield _PathInput(placeholder="a path, or pick below", id="path")
            yield EntryList(id="entries")
            yield Label(Text(HINT), id="status")

    def on_mount(self) -> None:
        self.query_one("#path", Input).focus()
        self.load(self.folder, self._select_name)

    # -- the folder ---------------------------------------------------------------
    @property
    def entries(self) -> EntryList:
        return self.query_one("#entries", EntryList)

    def load(self, folder: Path, select: str | None = None) -> None:
        self.folder = folder
        self._select_name = select
        self.query_one("#folder", Label).update(Text(shown_path(folder)))
        self._hint = ""
        self._status("reading the folder…")
        self.entries.set_entries([])
        self._read(folder, self.show_all)

    @work(thread=True, exclusive=True, group="picker.read")
    def _read(self, folder: Path, show_all: bool) -> None:
        worker = get_current_worker()
        try:
            entries, hidden = read_folder(folder, show_all, lambda: worker.is_cancelled)
        except OSError as exc:
            reason = exc.strerror or str(exc)
            self._call(self._failed, folder, reason)
            return
        if worker.is_cancelled:
            return
        self._call(self._listed, folder, entries, hidden)
        self._sniff(folder, entries, worker)

    def _sniff(self, folder: Path, entries: list[Entry], worker) -> None:
        """What each track and keyset reads as: the drawn rows first.  The
        list is drawn again only when a row drawn with ``…`` learns its kind
        (the others are drawn right when they come into view)."""
        view = self.entries
        if view.entries is not entries:
            return
        kinds, waiting = view.kinds, view.waiting
        order = iter([i for i, e in enumerate(entries) if e.group in ("track", "keyset")])
        stale, done = False, 0
        while not worker.is_cancelled and view.entries is entries:
            index = None
            while view.wanted and index is None:
                i = view.wanted.pop()
                if i < len(entries) and entries[i].name not in kinds:
                    index = i
            if index is None:
                index = next(order, None)
                if index is None:
                    break
                if entries[index].name in kinds:
                    continue
            name = entries[index].name
            kinds[name] = what_is(folder / name)
            done += 1
            if index in waiting:
                waiting.discard(index)
                stale = True
            if stale and (not view.wanted or done % 64 == 0):
                self._call(view.kinds_changed)
                stale = False
        if not worker.is_cancelled and view.entries is entries:
            self._call(view.kinds_changed)  # once more: a row may have been drawn meanwhile

    def _call(self, callback, *args) -> None:
        try:
            self.app.call_from_thread(callback, *args)
        except RuntimeError:  # the app has closed
            pass

    def _listed(self, folder: Path, entries: list[Entry], hidden: int) -> None:
        if folder != self.folder or self not in self.app.screen_stack:
            return
        cursor = 1 if entries and entries[0].group == "up" and len(entries) > 1 else 0
        if self._select_name is not None:
            for i, e in enumerate(entries):
                if e.name == self._select_name:
                    cursor = i
                    break
        self.entries.set_entries(entries, cursor)
        folders = sum(e.group == "folder" for e in entries)
        files = len(entries) - folders - (1 if entries and entries[0].group == "up" else 0)
        text = f"{folders} folders, {files} files"
        if hidden:
            text += f", {hidden} hidden"
        self.query_one("#folder", Label).update(Text(f"{shown_path(folder)}  ({text})"))
        self._hint = HINT
        self._status(HINT)

    def _failed(self, folder: Path, reason: str) -> None:
        if folder != self.folder or self not in self.app.screen_stack:
            return
        self.entries.set_entries([Entry("..", "up")] if folder.parent != folder else [])
        self._status(f"cannot read this folder: {shown(reason)} (backspace goes up)")

    def _status(self, text: str) -> None:
        self.query_one("#status", Label).update(Text(text))

    # -- actions ------------------------------------------------------------------
    def action_cancel(self) -> None:
        self.dismiss(None)

    def action_move(self, step: int, page: bool = False) -> None:
        """Moving in the list leaves the typed text: Enter opens the highlighted entry."""
        view = self.entries
        self.query_one("#path", Input).value = ""
        view.cursor = view.cursor + step * (view.page() if page else 1)

    def action_go_up(self) -> None:
        parent = self.folder.parent
        if parent != self.folder:
            self.load(parent, select=self.folder.name)

    def action_toggle_all(self) -> None:
        self.show_all = not self.show_all
        current = self.entries.current
        self.load(self.folder, select=current.name if current else None)

    def action_complete(self) -> None:
        field = self.query_one("#path", Input)
        done = complete(field.value, self.folder)
        if done.status is not None:
            self._status(done.status)
        if done.highlight is not None:
            self._highlight(done.highlight)
        if done.value is None:
            return
        self._completed = done.value  # its Changed message keeps the status shown
        field.value = done.value
        field.cursor_position = len(done.value)

    def _highlight(self, name: str) -> None:
        view = self.entries
        for i, e in enumerate(view.entries):
            if e.name == name:
                view.cursor = i
                return

    def _open_entry(self, entry: Entry) -> None:
        if entry.group == "up":
            self.action_go_up()
        elif entry.group == "folder":
            self.load(self.folder / entry.name)
        else:
            self._open_file(self.folder / entry.name)

    def _open_file(self, path: Path) -> None:
        try:
            regular = stat.S_ISREG(os.stat(path).st_mode)
        except OSError as exc:
            self._status(f"cannot open {shown(path.name)}: {shown(exc.strerror or str(exc))}")
            return
        if not regular:
            self._status(f"{shown(path.name)} is not a regular file")
            return
        self.dismiss(str(path))

    def on_input_changed(self, event: Input.Changed) -> None:
        """Typing a name highlights the first entry that starts with it."""
        typed = event.value
        if self._completed == typed:
            self._completed = None
        elif self._hint:
            self._status(self._hint)
        if not typed or "/" in typed:
            return
        view, low = self.entries, typed.casefold()
        for i, e in enumerate(view.entries):
            if e.group != "up" and e.name.casefold().startswith(low):
                view.cursor = i
                return

    def on_input_submitted(self, event: Input.Submitted) -> None:
        event.stop()
        typed = event.value
        if not typed.strip():
            entry = self.entries.current
            if entry is not None:
                self._open_entry(entry)
            return
        target = resolve(self.folder, typed)
        field = self.query_one("#path", Input)
        if target.is_dir():
            field.value = ""
            self.load(target)
        elif target.exists():
            self._open_file(target)
        elif (
            "/" not in typed
            and (entry := self.entries.current) is not None
            and entry.group != "up"
            and entry.name.casefold().startswith(typed.casefold())
        ):
            field.value = ""
            self._open_entry(entry)  # the entry typing highlighted
        else:
            self._status(f"no such file: {shown(str(target))}")

    def on_option_list_option_selected(self, event: OptionList.OptionSelected) -> None:
        event.stop()
        if 0 <= event.option_index < len(self.entries.entries):
            self._open_entry(self.entries.entries[event.option_index])
