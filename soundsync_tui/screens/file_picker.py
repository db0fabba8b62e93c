"""The ctrl+o file picker: a path field above the entries of a folder.

Keyboard first: type a path (Tab completes its last part) or move with
Up/Down, Enter opens a file or enters a folder, Backspace on an empty field
goes up, ctrl+t shows every file, Esc cancels.  Folders come first, then
tracks, keysets and sounds; each track or keyset says what its first 4 KB read
as (:func:`~soundsync_tui.loading.sniff`).

File names are untrusted: they are shown through
:func:`~soundsync_tui.images.labels.printable` as plain text, never as markup.
The folder is read in a thread, and rows are drawn only when visible, so a
folder of many thousand files opens without holding up the keys."""

from __future__ import annotations

import os
import stat
from dataclasses import dataclass
from pathlib import Path

from rich.text import Text
from textual import work
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Vertical
from textual.geometry import Size
from textual.message import Message
from textual.reactive import reactive
from textual.screen import ModalScreen
from textual.scroll_view import ScrollView
from textual.strip import Strip
from textual.widgets import Input, Label
from textual.worker import get_current_worker

from ..model.text import shown as printable

TRACK_SUFFIXES = (".track",)
KEYSET_SUFFIXES = (".keyset", ".ks")
SOUND_SUFFIXES = (
    ".wav",
    ".aif",
    ".aiff",
    ".aifc",
    ".flac",
    ".ogg",
    ".mp3",
    ".au",
    ".snd",
    ".caf",
    ".rf64",
    ".w64",
)
_ORDER = {"up": 0, "folder": 1, "track": 2, "keyset": 2, "sound": 2, "other": 3}
HINT = "up/down move · enter open · backspace up · tab complete · ctrl+t all · esc cancel"


@dataclass(slots=True)
class Entry:
    """One row: ``name`` as the system gives it, ``group`` one of ``up``,
    ``folder``, ``track``, ``keyset``, ``sound``, ``other``."""

    name: str
    group: str
    link: bool = False

    @property
    def label(self) -> str:
        return printable(self.name) + ("/" if self.group in ("folder", "up") else "")


def group_of(name: str, is_dir: bool) -> str:
    if is_dir:
        return "folder"
    suffix = os.path.splitext(name)[1].lower()
    if suffix in TRACK_SUFFIXES:
        return "track"
    if suffix in KEYSET_SUFFIXES:
        return "keyset"
    if suffix in SOUND_SUFFIXES:
        return "sound"
    return "other"


def read_folder(
    folder: Path, show_all: bool = False, cancelled=lambda: False
) -> tuple[list[Entry], int]:
    """The entries of ``folder`` in the picker's order and how many are hidden
    (names starting with ``.``, files the editor does not open).  Raises
    ``OSError`` when the folder cannot be read."""
    entries, hidden = [], 0
    with os.scandir(folder) as it:
        for n, de in enumerate(it):
            if n % 512 == 0 and cancelled():
                break
            try:
                is_dir = de.is_dir()
                link = de.is_symlink()
            except OSError:
                is_dir, link = False, False
            group = group_of(de.name, is_dir)
            if not show_all and (de.name.startswith(".") or group == "other"):
                hidden += 1
                continue
            entries.append(Entry(de.name, group, link))
    entries.sort(key=lambda e: (_ORDER[e.group], e.name.casefold(), e.name))
    if folder.parent != folder:
        entries.insert(0, Entry("..", "up"))
    return entries, hidden


def what_is(path: Path) -> str:
    """What a track or keyset file reads as, from its first 4 KB only."""
    from ..loading import LoadError, sniff

    try:
        if not stat.S_ISREG(os.stat(path).st_mode):
            return "not a file"  # a fifo would block the read
        return sniff(path)
    except (OSError, LoadError):
        return "unreadable"


class EntryList(ScrollView, can_focus=False):
    """The folder's entries, one a row, drawn only when visible."""

    COMPONENT_CLASSES = {
        "entry-list--cursor",
        "entry-list--folder",
        "entry-list--kind",
    }
    DEFAULT_CSS = """
    EntryList { height: 1fr; }
    EntryList > .entry-list--cursor { background: $accent; color: $text; text-style: bold; }
    EntryList > .entry-list--folder { color: $text-primary; text-style: bold; }
    EntryList > .entry-list--kind { color: $text-muted; }
    """
    KIND_WIDTH = 16

    cursor: reactive[int] = reactive(0, always_update=True)

    class Chosen(Message):
        """An entry was clicked while highlighted."""

        def __init__(self, index: int) -> None:
            super().__init__()
            self.index = index

    def __init__(self, **kwargs) -> None:
        super().__init__(**kwargs)
        self.entries: list[Entry] = []
        self.kinds: dict[str, str] = {}  # file name -> what it reads as
        self.wanted: list[int] = []  # visible rows whose kind is not known yet

    def set_entries(self, entries: list[Entry], cursor: int = 0) -> None:
        self.entries, self.kinds, self.wanted = entries, {}, []
        self.virtual_size = Size(self.size.width, len(entries))
        self.cursor = max(0, min(cursor, len(entries) - 1))
        self.scroll_to(y=max(0, self.cursor - self.size.height // 2), animate=False)
        self.refresh()

    def validate_cursor(self, value: int) -> int:
        return max(0, min(value, len(self.entries) - 1)) if self.entries else 0

    def watch_cursor(self, old: int, new: int) -> None:
        if not self.entries:
            return
        top, height = self.scroll_offset.y, self.scrollable_content_region.height
        if new < top:
            self.scroll_to(y=new, animate=False)
        elif height and new >= top + height:
            self.scroll_to(y=new - height + 1, animate=False)
        self.refresh()

    @property
    def current(self) -> Entry | None:
        return self.entries[self.cursor] if self.entries else None

    def page(self) -> int:
        return max(1, self.scrollable_content_region.height - 1)

    def render_line(self, y: int) -> Strip:
        width = self.scrollable_content_region.width
        index = y + self.scroll_offset.y
        base = self.rich_style
        if index >= len(self.entries):
            return Strip.blank(width, base)
        entry = self.entries[index]
        row = Text(no_wrap=True, overflow="ellipsis", end="")
        kind = self._kind(index, entry)
        name_width = max(1, width - self.KIND_WIDTH - 2)
        name = Text(" " + entry.label, end="")
        if entry.group in ("folder", "up"):
            name.stylize(self.get_component_rich_style("entry-list--folder"))
        name.truncate(name_width, overflow="ellipsis", pad=True)
        row.append_text(name)
        row.append(
            " " + kind.rjust(self.KIND_WIDTH)[: self.KIND_WIDTH] + " ",
            style=self.get_component_rich_style("entry-list--kind"),
        )
        if index == self.cursor:
            row.stylize(self.get_component_rich_style("entry-list--cursor"))
        segments = list(row.render(self.app.console))
        strip = Strip(segments).apply_style(base)
        return strip.adjust_cell_length(width, base)

    def _kind(self, index: int, entry: Entry) -> str:
        link = " link" if entry.link else ""
        if entry.group in ("track", "keyset"):
            kind = self.kinds.get(entry.name)
            if kind is None:
                self.wanted.append(index)
                return "…"
            return kind + link
        if entry.group == "up":
            return "parent"
        return entry.group + link if entry.group != "other" else ("file" + link)

    def on_click(self, event) -> None:
        index = event.y + self.scroll_offset.y
        if 0 <= index < len(self.entries):
            if index == self.cursor:
                self.post_message(self.Chosen(index))
            else:
                self.cursor = index


def shown_path(folder: Path) -> str:
    """``folder`` to show: under the home folder as ``~/…``, made printable."""
    try:
        rel = folder.relative_to(Path.home())
    except (ValueError, RuntimeError):
        return printable(str(folder))
    return printable("~" if str(rel) == "." else f"~/{rel}")


def safe_prefix(text: str) -> str:
    """``text`` up to its first character :func:`printable` would replace (the
    path field shows what it holds as it is, so nothing else goes in it)."""
    for i, ch in enumerate(text):
        if printable(ch) != ch:
            return text[:i]
    return text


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
        """What each track and keyset reads as: the visible rows first."""
        view = self.entries
        if view.entries is not entries:
            return
        kinds = view.kinds
        order = iter([e.name for e in entries if e.group in ("track", "keyset")])
        done = 0
        while not worker.is_cancelled and view.entries is entries:
            name, urgent = None, False
            while view.wanted and name is None:
                index = view.wanted.pop()
                if index < len(entries) and entries[index].name not in kinds:
                    name, urgent = entries[index].name, True
            if name is None:
                name = next(order, None)
                if name is None:
                    break
                if name in kinds:
                    continue
            kinds[name] = what_is(folder / name)
            done += 1
            if (urgent and not view.wanted) or done % 64 == 0:
                self._call(view.refresh)
        if not worker.is_cancelled and view.entries is entries:
            self._call(view.refresh)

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
        self._status(f"cannot read this folder: {printable(reason)} (backspace goes up)")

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
        typed = field.value
        head, _, prefix = typed.rpartition("/")
        base = self._resolve(head + "/") if head or typed.startswith("/") else self.folder
        try:
            with os.scandir(base) as it:
                names = [(de.name, _is_dir(de)) for de in it if de.name.startswith(prefix)]
        except OSError as exc:
            self._status(
                f"cannot read {printable(str(base))}: {printable(exc.strerror or str(exc))}"
            )
            return
        if not prefix.startswith("."):
            names = [(n, d) for n, d in names if not n.startswith(".")]
        if not names:
            self._status("nothing starts with that")
            return
        common = os.path.commonprefix([n for n, _ in names])
        safe = safe_prefix(common)
        completed = (head + "/" if head or typed.startswith("/") else "") + safe
        if len(names) == 1 and safe != common:
            self._status("that name has control characters: pick it in the list")
            if base == self.folder:
                self._highlight(names[0][0])
                completed = ""
        elif len(names) == 1 and names[0][1]:
            completed += "/"
        elif len(names) > 1:
            shown = ", ".join(printable(n, 30) for n, _ in sorted(names)[:8])
            more = f" and {len(names) - 8} more" if len(names) > 8 else ""
            self._status(f"{len(names)} match: {shown}{more}")
        self._completed = completed  # its Changed message keeps the status shown
        field.value = completed
        field.cursor_position = len(completed)

    def _highlight(self, name: str) -> None:
        view = self.entries
        for i, e in enumerate(view.entries):
            if e.name == name:
                view.cursor = i
                return

    def _resolve(self, typed: str) -> Path:
        p = Path(os.path.expanduser(typed))
        if not p.is_absolute():
            p = self.folder / p
        return Path(os.path.normpath(p))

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
            self._status(
                f"cannot open {printable(path.name)}: {printable(exc.strerror or str(exc))}"
            )
            return
        if not regular:
            self._status(f"{printable(path.name)} is not a regular file")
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
        target = self._resolve(typed)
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
            self._status(f"no such file: {printable(str(target))}")

    def on_entry_list_chosen(self, event: EntryList.Chosen) -> None:
        self._open_entry(self.entries.entries[event.index])


def _is_dir(de: os.DirEntry) -> bool:
    try:
        return de.is_dir()
    except OSError:
        return False
