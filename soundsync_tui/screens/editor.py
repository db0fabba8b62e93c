"""The editor screen: information bar, timeline, palette and preview,
diagnostics and footer.  It maps keys to :class:`~soundsync_tui.session.Session`
actions and tells the widgets to redraw; it holds no editing logic itself."""

from __future__ import annotations

from textual import events, on
from textual.app import ComposeResult
from textual.containers import Horizontal, Vertical
from textual.css.query import NoMatches
from textual.screen import Screen
from textual.widgets import Footer

from ..model.text import mark_problem, shown
from ..model.timing import parse_time
from ..session import MARK_LANE
from ..widgets.diagnostics_panel import DiagnosticsPanel
from ..widgets.infobar import InfoBar
from ..widgets.timeline import Timeline
from . import layout
from .keymap import bindings
from .layout import fit_layout, show_key_strip, shows_images
from .playback import Playback
from .side import key_list_widget, lane_changed, show_pose


class EditorScreen(Screen):
    BINDINGS = bindings()

    DEFAULT_CSS = layout.CSS

    def __init__(self, services):
        super().__init__()
        self.services = services
        self.session = services.session
        self.view = services.viewport
        self.playback = Playback(services, self)
        self.pending_mark = False
        self._diag_timer = None
        self._diag_of = None  # the snapshot the last check started on
        self.images_mounted = False  # the palette and previews (layout.mount_images)
        self.sessions_taken = 0  # reloads (layout.take_session): a stale remount is dropped

    # -- layout ------------------------------------------------------------------
    def compose(self) -> ComposeResult:
        s = self.services
        yield InfoBar(self.session, self.view, ascii_only=s.ascii_only, id="info")
        with Horizontal(id="main"):
            with Vertical(id="lanes"):
                yield Timeline(self.session, self.view, ascii_only=s.ascii_only, id="timeline")
            with Vertical(id="side"):
                if not shows_images(self):
                    yield key_list_widget(self.session)
        yield from layout.band()
        yield Footer()  # the problems panel goes above it after the first frame

    def reload(self, services) -> None:
        """Edit another session (an opened file, a restored copy) in this screen.
        The widgets take it in place (``layout.take_session``), never recomposed:
        a key typed right after reaches the new session."""
        self.playback.close()  # a closed playback never touches the screen again
        self.services = services
        self.session = services.session
        self.view = services.viewport
        self.playback = Playback(services, self)
        self.pending_mark, self._before = False, None
        layout.take_session(self)
        self._start()

    def on_mount(self) -> None:
        self._start(mount=True)

    def _start(self, mount: bool = False) -> None:
        """A session starts in this screen: at mount, and at each reload (which
        mounts the images itself)."""
        self.timeline.focus()
        if mount:  # the problems panel, then the files are checked
            self.call_after_refresh(layout.mount_panel, self)
        else:  # the panel is there: the new session's files are checked
            self.refresh_diagnostics()
        self.playback.start()
        self._fit_layout(self.size.width, self.size.height)
        if mount:
            self.call_after_refresh(layout.mount_images, self)
        self.call_after_refresh(self.app.guard_files, self)  # lock, journals, changes on disk

    def on_resize(self, event: events.Resize) -> None:
        self._fit_layout(event.size.width, event.size.height)

    def _fit_layout(self, width: int, height: int) -> None:
        fit_layout(self, width, height)

    @property
    def timeline(self) -> Timeline:
        return self.query_one(Timeline)

    def show_playback(self) -> None:
        """Hand the playback's status (audio, playing, waveform) to the widgets
        (the information bar shows it at its next refresh, by ``changed``)."""
        st = self.playback.status
        try:  # (not while the screen is recomposed for another session)
            info, tl = self.query_one(InfoBar), self.timeline
        except NoMatches:
            return
        info.audio, info.playing, info.modes = st.audio, st.playing, st.modes
        tl.wave_status, tl.wave_columns, tl.wave_version = (
            st.wave_status,
            st.wave_columns,
            st.wave_version,
        )
        tl.refresh()

    # -- redraw ------------------------------------------------------------------
    _before: tuple | None = None

    def _before_action(self) -> None:
        """A key or a click: the last message goes if this action moves the
        playhead or edits without a message of its own (``changed``)."""
        s = self.session
        self._before = (s.message, s.playhead, s.version)

    def changed(self, *, doc: bool = False, follow: bool = True) -> None:
        """Redraw after an action (``doc``: the document changed)."""
        s = self.session
        if self._before is not None:
            message, playhead, version = self._before
            self._before = None
            if s.message is message and (s.playhead != playhead or s.version != version):
                s.message = ""
        self.view.set_length(s.length)  # a new event, the sound, a span grown
        if follow:
            self.view.follow(s.playhead)
        s.update_selection()
        if doc:
            self.app.recovery_due(self.services.on_change())
        self.timeline.update()
        self.query_one(InfoBar).refresh()
        show_pose(self, s, s.playhead)
        show_key_strip(self)
        if doc:
            self._schedule_diagnostics()

    def _schedule_diagnostics(self) -> None:
        """Re-check the files after an edit, once the keys stop (not per key)."""
        if self._diag_timer is not None:
            self._diag_timer.stop()
        self._diag_timer = self.set_timer(0.25, self.refresh_diagnostics)

    def refresh_diagnostics(self) -> None:
        """Check the files as they are now: the text is taken here, read and
        checked again in a worker (a long track takes a while)."""
        self._diag_timer = None
        self._diag_of = snapshot = self.session.snapshot(self.services.keeper.text())
        project = self.session.project
        app = self.app

        def work() -> None:
            from ..session import diagnostics_of

            found = diagnostics_of(snapshot, project)
            app.call_from_thread(self._show_diagnostics, found, snapshot)

        self.run_worker(work, thread=True, exclusive=True, group="diagnostics")

    def _show_diagnostics(self, found, snapshot) -> None:
        if snapshot is not self._diag_of:  # an older check (of another session, say)
            return
        try:  # (the screen may be going: its next check shows)
            panel = self.query_one(DiagnosticsPanel)
        except NoMatches:
            return
        had = bool(panel.items)
        panel.show(found)
        if bool(panel.items) != had:  # the panel takes rows, or gives them back
            self._fit_layout(self.size.width, self.size.height)

    def _ring(self, before: int) -> None:
        if self.session.bells > before:
            self.app.bell()

    def _edit(self, fn, *args) -> bool:
        before = self.session.bells
        ok = fn(*args)
        self._ring(before)
        self.changed(doc=ok)
        return ok

    # -- movement ------------------------------------------------------------------
    def action_frame(self, delta: int) -> None:
        self.session.move_by(delta)
        self.playback.stepped()
        self.changed()

    def action_event(self, direction: int) -> None:
        if self.session.next_event(direction) is None:
            self.session.message = "no more events in this lane"
        self.playback.stepped()
        self.changed()

    def action_home(self) -> None:
        self.session.move_to(0)
        self.changed()

    def action_end(self) -> None:
        self.session.move_to(self.session.length - 1)
        self.changed()

    def action_goto(self) -> None:
        from .dialogs import TextPrompt

        def done(text):
            if not text:
                return
            try:
                self.session.move_to(parse_time(text, self.session.fps))
            except ValueError as exc:
                self.session.message = str(exc)
            self.changed()

        self.app.push_screen(
            TextPrompt("go to frame, timecode HH:MM:SS:FF or seconds (2.5s)"), done
        )

    def action_lane(self, delta: int) -> None:
        self.session.step_lane(delta)
        lane_changed(self, self.session)
        self.changed(follow=False)

    # -- selection and zoom ------------------------------------------------------------
    def action_select(self) -> None:
        self.session.toggle_selection()
        self.changed()

    def action_clear_selection(self) -> None:
        self.pending_mark = False
        self.session.clear_selection()
        self.changed(follow=False)

    def action_zoom_in(self) -> None:
        sel = self.session.selection.normalized() if self.session.selection else None
        self.view.zoom_in(self.session.playhead, sel)
        self.playback.view_changed()
        self.changed()

    def action_zoom_out(self) -> None:
        self.view.zoom_out(self.session.playhead)
        self.playback.view_changed()
        self.changed()

    def action_zoom_fit(self) -> None:
        self.view.fit_all()
        self.playback.view_changed()
        self.changed(follow=False)

    # -- playback (delegated) ------------------------------------------------------------
    def action_play_view(self) -> None:
        self.playback.play_view()

    def action_play_from(self) -> None:
        self.playback.play_from()

    def action_toggle_reverse(self) -> None:
        self.playback.toggle("reverse")

    def action_toggle_fast(self) -> None:
        self.playback.toggle("fast")

    def action_toggle_loop(self) -> None:
        self.playback.toggle("loop")

    def action_toggle_scrub(self) -> None:
        self.playback.toggle("scrub")

    # -- editing ----------------------------------------------------------------------
    def action_insert(self, n: int) -> None:
        self._edit(self.session.insert_key, n)

    def action_choose_key(self) -> None:
        from .dialogs import KeyChooser

        ks = self.session.keyset_of()
        if ks is None:
            self.session.message = "no keyset for this lane"
            self.changed(follow=False)
            return

        def done(key):
            if key:
                self._edit(self.session.insert_named, key)

        self.app.push_screen(KeyChooser(ks), done)

    def action_delete(self) -> None:
        self._edit(self.session.delete)

    def action_move(self, delta: int) -> None:
        self._edit(self.session.move_events, delta)

    def action_cycle_smooth(self) -> None:
        self._edit(self.session.cycle_smooth)

    def action_nudge(self, delta: float) -> None:
        self._edit(self.session.nudge_value, delta)

    def action_edit_event(self) -> None:
        from .dialogs import EventDialog

        s = self.session
        if s.lane == MARK_LANE:
            s.message = "choose a keytrack lane"
            self.changed(follow=False)
            return
        kt = s.keytrack()
        ev = kt.event_at(s.playhead) if kt else None
        ks = s.keyset_of()
        keys = ks.key_names if ks else []
        if ev is None and not keys:
            s.message = "no event here and no keyset to choose a key from"
            self.changed(follow=False)
            return
        dialog = EventDialog(
            s.playhead,
            ev.key if ev else keys[0],
            ev.smooth if ev else "flat",
            ev.value if ev else 1.0,
            keys,
        )

        def done(result):
            if result:
                self._edit(s.set_event, *result)

        self.app.push_screen(dialog, done)

    def action_mark(self) -> None:
        self.pending_mark = True
        self.session.message = "mark: type one character"  # never cut: MESSAGE_ROOM cells
        self.changed(follow=False)

    def on_key(self, event: events.Key) -> None:
        if not self.pending_mark:
            self._before_action()
            return
        if event.key == "escape":
            self.session.message = "no mark"  # the prompt goes; escape's binding ends it
            return
        event.stop()
        event.prevent_default()
        char = event.character
        self.pending_mark = False
        problem = mark_problem(char) if char else "a mark is one printable character"
        if problem:
            self.session.message = problem
            self.changed(follow=False)
            return
        self._edit(self.session.insert_mark, char)

    def action_copy(self) -> None:
        self.session.copy()
        self.changed(follow=False)

    def action_cut(self) -> None:
        self._edit(self.session.cut)

    def action_paste(self) -> None:
        self._edit(self.session.paste)

    def action_undo(self) -> None:
        self._edit(self.session.undo)

    def action_redo(self) -> None:
        self._edit(self.session.redo)

    def action_recognize(self) -> None:
        """The recognizer screen (screens/recognize.py) dismisses with
        ``(edit, keyset_changed)`` or None; the edit is applied here, as one undo."""
        try:
            from .recognize import RecognizeScreen
        except ImportError as exc:
            self.session.message = f"recognizers unavailable: {exc}"
            self.changed(follow=False)
            return

        def done(result):
            if not result:
                return
            edit, keyset_changed = result
            self._edit(self.session.apply, edit, keyset_changed)

        self.app.push_screen(RecognizeScreen(self.services), done)

    # -- preview windows ----------------------------------------------------------------
    def _preview(self):
        try:
            return self.query_one("#preview")
        except Exception:  # no images (--no-images, no keyset, narrow screen)
            self.session.message = "no preview (images are off)"
            self.changed(follow=False)
            return None

    def action_window(self, which: str) -> None:
        preview = self._preview()
        if preview is None:
            return
        name = f"show_{which}"
        setattr(preview, name, not getattr(preview, name))
        self.session.message = f"{which} window {'on' if getattr(preview, name) else 'off'}"
        self.changed(follow=False)

    def action_reference(self) -> None:
        """Reference footage: NAME [FIRST [START]] — pix/NAME.FIRST, NAME.FIRST+1 ...
        until the sequence breaks, its first image shown at frame START."""
        from ..images.sequence import parse_reference
        from .dialogs import TextPrompt

        preview = self._preview()
        if preview is None:
            return

        def done(text):
            if text is None:
                return
            try:
                request = parse_reference(text, self.session.playhead)
                if request is None:
                    preview.set_reference(None)
                    self.session.message = "no reference sequence"
                else:
                    seq = preview.set_reference(request.name, request.first, request.start)
                    self.session.message = request.message(len(seq) if seq is not None else 0)
            except ValueError as exc:
                self.session.message = str(exc)
            self.changed(follow=False)

        self.app.push_screen(
            TextPrompt(
                "reference sequence: NAME [FIRST [START]] (pix/NAME.FIRST …, shown from frame "
                "START; empty: none)",
                "ref 1 0",
            ),
            done,
        )

    # -- files ------------------------------------------------------------------------
    def action_save(self) -> None:
        self._save()

    def _save(self, then=None) -> bool:
        """Save; a file changed on disk or read-only asks first (conflict.py),
        and ``then`` runs once that save is done."""
        s = self.session
        keyset = s.keysets if s.keysets is not None and s.keysets_dirty else None
        ok = self.services.save()
        if ok and keyset is not None and s.message.startswith("saved "):
            from pathlib import Path

            s.message += f" and {shown(Path(keyset.path).name)}"  # every file written
        self.changed(follow=False)
        if ok:
            self.services.claim_lock()  # a new track has a file now
        elif self.services.conflict is not None:
            from .conflict import resolve_save

            resolve_save(self, then)
        return ok

    def action_open(self) -> None:
        from .file_picker import FilePicker

        def done(path):
            if not path:
                return
            if self.session.dirty:
                self._ask_before_open(path)
                return
            self._open(path)

        self.app.push_screen(FilePicker.for_track(self.session.track.path), done)

    def action_import_cues(self) -> None:
        from .interop_dialog import open_import

        open_import(self)

    def action_export_track(self) -> None:
        from .interop_dialog import open_export

        open_export(self)

    def _ask_before_open(self, path: str) -> None:
        """Unsaved changes and another file chosen: Save / Discard / Cancel."""
        from pathlib import Path

        from .dialogs import Unsaved

        def done(choice):
            if choice == "save":
                if self._save():
                    self._open(path)
            elif choice == "discard":
                self._open(path, discard=True)
            else:
                self.session.message = "not opened: save first, or discard the changes"
                self.changed(follow=False)

        self.app.push_screen(Unsaved(f"opening {shown(Path(path).name)}"), done)

    def _open(self, path: str, *, discard: bool = False) -> None:
        services = self.services.open_path(path, discard=discard)
        if services is None:
            self.changed(follow=False)
            return
        self.app.recovery_due(None)
        self.app.replace_editor(services)

    def action_help(self) -> None:
        from .help import HelpScreen

        self.app.push_screen(HelpScreen())

    def action_quit_editor(self) -> None:
        from .dialogs import Choice

        if not self.session.dirty:
            self._quit()
            return

        def done(choice):
            if choice == "save":
                if self._save(then=self._quit):
                    self._quit()
            elif choice == "discard":
                self._quit()

        self.app.push_screen(
            Choice(
                "There are unsaved changes. Save them before quitting?",
                [("save", "Save"), ("discard", "Quit without saving"), ("cancel", "Cancel")],
            ),
            done,
        )

    def _quit(self) -> None:
        self.playback.close()
        self.services.quitting()
        self.app.exit()

    # -- mouse and panels ------------------------------------------------------------
    @on(Timeline.Clicked)
    def _clicked(self, msg: Timeline.Clicked) -> None:
        s = self.session
        self._before_action()
        s.move_to(msg.frame)
        if msg.lane is not None:
            s.set_lane(msg.lane)
            lane_changed(self, self.session)
        self.playback.stepped()
        self.changed(follow=False)

    def on_key_palette_key_chosen(self, msg) -> None:
        """A click on a palette key inserts it on its keyset's lane (as 1-9 do)."""
        self._before_action()
        self._edit(self.session.insert_for_keyset, msg.keyset, msg.key)
        lane_changed(self, self.session)

    @on(Timeline.Dragged)
    def _dragged(self, msg: Timeline.Dragged) -> None:
        s = self.session
        if msg.scrub:
            s.move_to(msg.end)
            self.playback.scrub_now()
        else:
            s.select(msg.start, msg.end, all_lanes=msg.ruler)
            s.move_to(msg.end)
        self.changed(follow=False)

    @on(Timeline.Resized)
    def _resized(self, msg: Timeline.Resized) -> None:
        """The lanes changed width (the screen, the side panel): the view was
        fitted again, so the zoom the information bar shows changed too."""
        self.playback.view_changed()
        self.view.follow(self.session.playhead)
        self.timeline.refresh()
        self.query_one(InfoBar).refresh()

    @on(Timeline.Wheel)
    def _wheel(self, msg: Timeline.Wheel) -> None:
        if msg.zoom:  # up zooms in, down out, about the frame under the pointer
            (self.view.zoom_in if msg.direction < 0 else self.view.zoom_out)(msg.frame)
        else:
            self.view.pan(msg.direction * max(1, self.view.width // 8))
        self.playback.view_changed()
        self.changed(follow=False)

    @on(DiagnosticsPanel.Jump)
    def _jump(self, msg: DiagnosticsPanel.Jump) -> None:
        self.services.jump_to(msg.diagnostic)
        self.changed()
