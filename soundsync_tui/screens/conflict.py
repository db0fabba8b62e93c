"""The editor's guards around its files, as dialogs: a save that finds the
file changed on disk (compare / overwrite / reload and re-apply my edits), a
read-only file (save anyway), a track open in another editor (its lock), the
journals of editors that were killed (restore).  The logic is in
:mod:`soundsync_tui.keeper` (through the services); this module only asks.
Every text from a file or the system goes through
:func:`~soundsync_tui.model.text.shown` and is shown as Rich ``Text``."""

from __future__ import annotations

import os

from rich.text import Text
from textual.app import ComposeResult
from textual.containers import Horizontal, Vertical, VerticalScroll
from textual.widgets import Button, Static

from ..external import CHANGED, DELETED
from ..model.text import shown, shown_lines
from .dialogs import DIALOG_CSS, Choice, _Dialog

CHECK_EVERY = 3.0  # seconds between looks at the file while the editor runs


class ConflictDialog(_Dialog):
    """The file changed on disk: compare (shown here), overwrite, reload and
    re-apply, or cancel.  Dismisses with the chosen button's id."""

    DEFAULT_CSS = (
        DIALOG_CSS.format(name="ConflictDialog")
        + """
    ConflictDialog > Vertical { width: 100; max-width: 100%; }
    ConflictDialog #question { width: 100%; }
    ConflictDialog #diff { height: auto; max-height: 20; width: 100%; display: none; }
    ConflictDialog #diff.-shown { display: block; }
    ConflictDialog #diff-text { width: auto; text-wrap: nowrap; }
    """
    )

    def __init__(self, question: str, services, *, later: str = "Cancel"):
        super().__init__()
        self.question, self.services, self.later = question, services, later

    def compose(self) -> ComposeResult:
        with Vertical():
            yield Static(Text(shown_lines(self.question)), id="question")
            with VerticalScroll(id="diff"):
                yield Static(Text(""), id="diff-text")
            with Horizontal():
                yield Button("Compare", id="compare")
                yield Button("Overwrite with mine", id="overwrite")
                yield Button("Reload, re-apply my edits", id="reload", variant="primary")
                yield Button(self.later, id="cancel")

    def on_button_pressed(self, event: Button.Pressed) -> None:
        if event.button.id == "compare":
            self.diff = self.services.compare()
            self.query_one("#diff-text", Static).update(Text(shown_lines(self.diff)))
            self.query_one("#diff").add_class("-shown")
            return
        self.dismiss(event.button.id)


def _name(services) -> str:
    return shown(os.path.basename(services.session.track.path))


def resolve_save(editor, then=None, *, overwrite: bool = False) -> None:
    """After a save that stopped to ask (``services.conflict``): ask, and do it.
    ``then`` runs once the track is saved (a quit that asked to save first)."""
    services = editor.services
    app = editor.app

    def saved_now(**kw) -> None:
        ok = services.save(**kw)
        editor.changed(follow=False)
        if ok:
            services.claim_lock()  # a new track has a file now
            if then is not None:
                then()
        elif services.conflict is not None:
            resolve_save(editor, then, overwrite=kw.get("overwrite", False))

    if services.conflict == "refused":

        def refused(choice) -> None:
            if choice == "force":
                saved_now(force=True, overwrite=overwrite)

        app.push_screen(
            Choice(
                f"{services.session.message}\nSave anyway (replace it)?",
                [("force", "Save anyway"), ("cancel", "Cancel")],
            ),
            refused,
        )
    elif services.conflict == CHANGED:
        app.push_screen(
            ConflictDialog(
                f"{_name(services)} was changed on disk by another program since you "
                "opened or saved it. Your save would overwrite that change.",
                services,
            ),
            lambda choice: _changed_choice(editor, choice, saved_now),
        )


def _changed_choice(editor, choice, saved_now) -> None:
    services = editor.services
    if choice == "overwrite":
        saved_now(overwrite=True)
    elif choice == "reload":
        if services.reload():
            editor.app.replace_editor(services)
        else:
            editor.changed(follow=False)


def check_disk(editor) -> None:
    """The terminal got the focus back, or the timer: has the file changed?"""
    services = editor.services
    if editor.app.screen is not editor:  # a dialog is open: ask later
        return
    kind = services.disk_changed()
    if kind is None:
        return
    try:
        st = os.stat(services.session.track.path)
        now = (kind, st.st_ino, st.st_size, st.st_mtime_ns)
    except OSError:
        now = (kind,)
    if now == getattr(editor, "_disk_seen", None):  # asked about this version already
        return
    editor._disk_seen = now
    if kind == DELETED:
        services.session.message = f"{_name(services)} was deleted on disk: ctrl+s writes it again"
        editor.changed(follow=False)
        return
    edits = "your unsaved edits" if services.session.dirty else "no unsaved edits"
    editor.app.push_screen(
        ConflictDialog(
            f"{_name(services)} was changed on disk by another program (you have {edits}).",
            services,
            later="Not now",
        ),
        lambda choice: _changed_choice(editor, choice, lambda **kw: _save_again(editor, **kw)),
    )


def _save_again(editor, **kw) -> None:
    editor.services.save(**kw)
    editor.changed(follow=False)
    if editor.services.conflict is not None:
        resolve_save(editor, overwrite=kw.get("overwrite", False))


def watch_disk(editor) -> None:
    """Look at the file every few seconds and when the terminal regains focus."""
    if getattr(editor, "_disk_timer", None) is None:
        editor._disk_timer = editor.set_interval(CHECK_EVERY, lambda: check_disk(editor))
        editor.watch(
            editor.app, "app_focus", lambda focus: focus and check_disk(editor), init=False
        )


def on_open(editor) -> None:
    """At open: warn when another live editor holds the track's lock, then offer
    the journals that editors killed on this file left."""
    services = editor.services
    holder = services.claim_lock()
    if holder is None:
        offer_journals(editor)
        return

    def done(choice) -> None:
        if choice == "quit":
            editor._quit()
        else:
            offer_journals(editor)

    editor.app.push_screen(
        Choice(
            holder.describe(os.path.basename(services.session.track.path)),
            [("edit", "Edit anyway"), ("quit", "Quit")],
        ),
        done,
    )


def offer_journals(editor) -> None:
    services = editor.services
    pending = services.pending_journals()
    if not pending:
        return
    found = pending[0]

    def done(choice) -> None:
        if choice == "restore":
            services.restore_journal(found)
            editor.app.replace_editor(services)
            return
        services.keeper.decline_journal(found, discard=choice == "discard")
        offer_journals(editor)

    editor.app.push_screen(
        Choice(
            found.describe(os.path.basename(services.session.track.path)),
            [("restore", "Restore"), ("discard", "Discard it"), ("later", "Not now")],
        ),
        done,
    )
