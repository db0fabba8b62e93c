"""The Textual app, built by :func:`make_app` from services handed in (the
session, the player, the sound, options), so tests can hand in a capturing
player.  Wiring only: the logic is in the session and the screens."""

from __future__ import annotations

import asyncio
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path

from textual.app import App, SystemCommand
from textual.screen import Screen

from .model.text import shown
from .screens.editor import EditorScreen
from .screens.keymap import KEYMAP, load_user_keymap
from .session import Session
from .viewport import Viewport


@dataclass
class Services:
    session: Session
    player: object | None = None
    player_factory: object | None = None
    sound_path: Path | None = None
    sound_problem: str | None = None
    ascii_only: bool = False
    verbose: bool = False
    images: bool = True
    graphics: str = "cells"  # or "sixel" / "kitty", chosen before the app starts
    viewport: Viewport = field(default=None)
    keymap_file: Path | None = None
    recovery: object | None = None
    fps_question: tuple[float, float] | None = None  # (file's fps, -fps asked)

    def __post_init__(self):
        if self.viewport is None:
            self.viewport = Viewport(80, self.session.length)

    # -- hooks the editor screen calls ---------------------------------------------
    @property
    def make_palette(self):
        if not self.images or self.session.keysets is None:
            return None
        from .screens.side import side_widgets

        return lambda session: side_widgets(self, session)

    def show_pose(self, screen, frame: int) -> None:
        from .screens.side import show_pose

        show_pose(screen, self.session, frame)

    def lane_changed(self, screen) -> None:
        from .screens.side import lane_changed

        lane_changed(screen, self.session)

    def on_change(self, session, screen=None) -> None:
        if self.recovery is not None:
            delay = self.recovery.changed(session)
            if screen is not None:
                screen.app.recovery_due(delay)

    def quitting(self) -> None:
        """A clean quit (saved, or unsaved edits given up): no recovery copy kept."""
        if self.recovery is not None:
            self.recovery.quit()

    def save(self, screen) -> bool:
        s = self.session
        if s.track.path.startswith("<"):
            s.message = (
                "this track has no file yet: give it a name with ctrl+o… (saved as new.track)"
            )
            target = Path.cwd() / "new.track"
        else:
            target = None
        try:
            s.save(target)
        except OSError as exc:
            s.message = f"cannot save: {exc}"
            screen.changed(follow=False)
            return False
        if self.recovery is not None:
            self.recovery.saved(s)
        screen.changed(follow=False)
        return True

    def open_path(self, screen, path: str) -> None:
        from .loading import LoadError, load_session

        try:
            services = load_session([path])
        except LoadError as exc:
            self.session.message = str(exc)
            screen.changed(follow=False)
            return
        if self.session.dirty:
            self.session.message = "save first: there are unsaved changes"
            screen.changed(follow=False)
            return
        if self.recovery is not None:  # the same copy keeper follows the opened track
            self.recovery.session = services.session
            services.recovery = self.recovery
            screen.app.recovery_due(None)
        screen.app.replace_editor(services)

    def jump_to(self, screen, diagnostic) -> None:
        s = self.session
        if Path(diagnostic.path) == Path(s.track.path):
            s.track.doc.renumber()  # line numbers as the file is now
            line = diagnostic.line
            for kt_index, name in enumerate(s.lane_names):
                kt = s.track.keytrack(name)
                if kt is None:
                    continue
                for ev in kt.events:
                    if ev.line.lineno == line:
                        s.set_lane(kt_index)
                        s.move_to(ev.frame)
                        break
            for m in s.track.marks:
                if m.line.lineno == line:
                    s.set_lane(-1)
                    s.move_to(m.frame)
        s.message = shown(str(diagnostic))
        screen.changed()


class SoundSyncApp(App):
    TITLE = "soundsync-tui"
    ENABLE_COMMAND_PALETTE = True

    def __init__(self, services: Services):
        super().__init__()
        self.services = services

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

    def on_mount(self) -> None:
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
        """A new editor screen (another file, a restored copy), once the dialog
        that asked for it is gone."""

        async def swap() -> None:
            self.services = services
            editor = next(s for s in self.screen_stack if isinstance(s, EditorScreen))
            await editor.reload(services)

        self.call_after_refresh(swap)

    def _ask_fps(self) -> None:
        from .screens.dialogs import Choice

        file_fps, asked = self.services.fps_question
        session = self.services.session

        def done(choice):
            from .model import edits as E

            if choice in ("frames", "time"):
                session._do(E.ChangeFps(session.track, asked, choice))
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
            shown = keys.split(",")[0]
            yield SystemCommand(desc, f"{shown}", _runner(screen, action))


def _runner(screen, action: str):
    async def run() -> None:
        await screen.run_action(action)

    return run


def make_app(services: Services) -> SoundSyncApp:
    return SoundSyncApp(services)
