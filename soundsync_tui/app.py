"""The Textual app, built by :func:`make_app` from services handed in (the
session, the player, the sound, options: :class:`~soundsync_tui.services.Services`),
so tests can hand in a capturing player.  Wiring only: the logic is in the
session, the services and the screens."""

from __future__ import annotations

import asyncio
import gc
from collections.abc import Iterable

from textual import events
from textual.app import App, SystemCommand
from textual.binding import Binding
from textual.screen import Screen

from .key_order import KeyOrder
from .screens.editor import EditorScreen
from .screens.keymap import KEYMAP, load_user_keymap
from .services import Services


class SoundSyncApp(App):
    TITLE = "soundsync-tui"
    ENABLE_COMMAND_PALETTE = True

    # --ascii: plain borders where Textual would draw blocks; the AsciiOnly
    # filter (widgets/ascii.py) turns whatever else is not ASCII into ASCII.
    # Only an --ascii app has these rules (parsing them, and matching the last
    # one against every widget, is start-up time the others do not need)
    ASCII_CSS = """
    SoundSyncApp.-ascii ModalScreen > Vertical,
    SoundSyncApp.-ascii ModalScreen > VerticalScroll,
    SoundSyncApp.-ascii ModalScreen > Horizontal { border: ascii $accent; }
    SoundSyncApp.-ascii Input { border: ascii $panel-lighten-2; }
    SoundSyncApp.-ascii Input:focus { border: ascii $accent; }
    SoundSyncApp.-ascii Button { border: none; height: 1; min-width: 8; }
    SoundSyncApp.-ascii * { scrollbar-size-vertical: 1; }
    """

    def __init__(self, services: Services):
        super().__init__()
        self.services = services
        self._ascii_filter = None
        self.key_order = KeyOrder(self, super().on_event)
        if services.ascii_only:
            from .widgets.ascii import AsciiOnly

            self._ascii_filter = AsciiOnly()
            self.add_class("-ascii")
            self.CSS = self.ASCII_CSS  # (App reads self.CSS when it starts)

    def get_line_filters(self):
        filters = list(super().get_line_filters())
        if self._ascii_filter is not None:
            filters.append(self._ascii_filter)
        return filters

    async def on_event(self, event: events.Event) -> None:
        """Each key, paste or mouse button is handled (and a dialog it opens or
        closes has settled) before the next is handed out (:mod:`.key_order`)."""
        if not isinstance(event, (events.Key, events.Paste, events.MouseEvent)):
            await super().on_event(event)
        elif not event.is_forwarded:  # from the terminal
            await self.key_order.arrived(event)
        elif isinstance(event, events.MouseEvent):  # bubbled back: Textual's as before
            await super().on_event(event)
        else:  # back from the widgets: its bindings run here
            self.key_order.returning(event)
            await super().on_event(event)
            self.key_order.bubbled(event)

    def get_default_screen(self) -> Screen:
        return EditorScreen(self.services)

    async def action_quit(self) -> None:
        """ctrl+q and the command palette's Quit ask about unsaved changes, as the
        editor's own quit key does (Textual's default quits at once)."""
        editor = next((s for s in self.screen_stack if isinstance(s, EditorScreen)), None)
        if editor is None:
            self.exit()
            return
        editor.action_quit_editor()

    def _collector_on(self) -> None:
        """After the first frame: what the start-up made (Textual, the parsed
        files) is moved out of the collector's passes (``gc.freeze``), then it runs
        again; once more 2 s later, when the lanes' text and the images are made.
        On a long track a full pass over them took ~330 ms, which paused the keys."""
        gc.freeze()
        gc.enable()
        self.set_timer(2.0, gc.freeze)

    def on_mount(self) -> None:
        self.call_after_refresh(self._collector_on)  # off for the start-up (cli.py)
        keymap, problems = load_user_keymap(self.services.keymap_file)
        if keymap:
            self.set_keymap(keymap)
        if problems:
            self.services.session.message = "; ".join(problems)[:200]
        if self.services.fps_question is not None:
            self.call_after_refresh(self._ask_fps)
        recovery = self.services.recovery
        if recovery is not None:
            loop = asyncio.get_running_loop()
            # SIGTERM: the copy is written in the handler, then the app exits as on a
            # quit, so the driver restores the terminal modes.
            recovery.on_term = lambda: loop.call_soon_threadsafe(self.exit)
        if recovery is not None and recovery.pending() is not None:
            self.call_after_refresh(self._ask_restore)

    def guard_files(self, editor: EditorScreen) -> None:
        """The editor's file guards, after its first frame: the lock, the journals
        of editors that were killed, the watch for changes on disk."""
        from .screens import conflict

        conflict.watch_disk(editor)
        conflict.on_open(editor)

    _recovery_timer = None

    def recovery_due(self, delay: float | None) -> None:
        """After an edit: the recovery copy is due in ``delay`` seconds (None: not due)."""
        if self._recovery_timer is not None:
            self._recovery_timer.stop()
            self._recovery_timer = None
        if delay is not None:
            self._recovery_timer = self.set_timer(delay, self._write_recovery)

    def _write_recovery(self) -> None:
        """The bytes are taken here, on the app's thread; the file is written in a worker."""
        self._recovery_timer = None
        recovery = self.services.recovery
        taken = recovery.take(self.services.session) if recovery is not None else None
        if taken is None:
            return

        def work() -> None:
            try:
                recovery.write_taken(taken)
            except OSError as exc:
                self.call_from_thread(self._recovery_failed, exc)

        self.run_worker(work, thread=True, group="recovery")

    def _recovery_failed(self, exc: OSError) -> None:
        self.services.session.message = f"cannot write the recovery copy: {exc}"
        for screen in self.screen_stack:
            if isinstance(screen, EditorScreen):
                screen.changed(follow=False)

    def _ask_restore(self) -> None:
        from .model.blockfile import dump_bytes
        from .model.track import parse_track
        from .screens.dialogs import Choice

        recovery, session = self.services.recovery, self.services.session
        data = recovery.pending()
        if data is None or data == dump_bytes(session.track.doc):
            recovery.discard()
            return

        def done(choice):
            if choice == "restore":
                session.replace_track(parse_track(data, session.track.path))
                recovery.restored()
                session.message = "restored the recovery copy (not saved yet)"
                self.replace_editor(self.services)
            elif choice == "discard":
                recovery.discard()

        when = recovery.when()
        self.push_screen(
            Choice(
                f"A recovery copy of this track with unsaved edits was written {when} when an "
                "earlier session ended. Restore it?",
                [("restore", "Restore"), ("discard", "Discard it"), ("later", "Not now")],
            ),
            done,
        )

    def replace_editor(self, services: Services) -> None:
        """The editor edits another session (another file, a restored copy) from
        now on: its widgets take it at once (no recompose), so the next key,
        typed as the dialog that asked for it goes, reaches the new session."""
        self.services = services
        editor = next(s for s in self.screen_stack if isinstance(s, EditorScreen))
        editor.reload(services)

    def _ask_fps(self) -> None:
        from .screens.dialogs import Choice

        file_fps, asked = self.services.fps_question
        session = self.services.session

        def done(choice):
            from .model import edits as E

            if choice in ("frames", "time"):
                session.apply(E.ChangeFps(session.track, asked, choice))
            self.screen.changed(doc=True)

        self.push_screen(
            Choice(
                f"The track runs at {file_fps:g} fps, -fps asks for {asked:g}. Keep the frame numbers "
                "(the sync moves) or retime the events to keep their moment in the sound?",
                [
                    ("frames", "Keep frame numbers"),
                    ("time", "Retime (keep time)"),
                    ("cancel", f"Stay at {file_fps:g} fps"),
                ],
            ),
            done,
        )

    def get_system_commands(self, screen: Screen) -> Iterable[SystemCommand]:
        yield from super().get_system_commands(screen)
        if not isinstance(screen, EditorScreen):
            return
        for keys, action, desc, _, _ident in KEYMAP:
            # the keys as the footer spells them ("=", "^s"), not Textual's names
            shown = " ".join(self.get_key_display(Binding(k, action)) for k in keys.split(","))
            yield SystemCommand(desc, shown, _runner(screen, action))


def _runner(screen, action: str):
    async def run() -> None:
        await screen.run_action(action)

    return run


def make_app(services: Services) -> SoundSyncApp:
    return SoundSyncApp(services)
