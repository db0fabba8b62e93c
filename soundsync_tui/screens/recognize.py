"""The recognizer screen (``R`` in the editor): choose a recognizer, edit its
settings (widgets made from its declared settings), link its targets to keyshapes,
and run it over the selection (else the whole sound) in a thread, with a progress
bar and a Cancel that sets the recognizer's cancel flag.  The run is a
:class:`~soundsync_tui.recognizers.request.Request` (plan, run in the worker, edit).

It dismisses with ``(edit, True)``: one Compound of the ``SetRecognizerConfig``
that stores settings and links in the keyset file and the events the run
proposes over the range, which the editor applies as one undoable edit; or with
None.  Recognizer names are listed without importing plug-ins; a plug-in that
fails to read or load is reported on the screen.  A recognizer that needs the
spoken text (it raises ``TextNeeded``: dialog) run without it asks for it
(:class:`~.transcript.TranscriptPrompt`: type it or pick a file), then runs.
Text from files and plug-ins is shown as Rich ``Text`` with control characters
replaced.
"""

from __future__ import annotations

import math
import threading

from rich.text import Text
from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal, Vertical
from textual.screen import ModalScreen
from textual.widgets import Button, Input, Label, OptionList, ProgressBar, Select, Static
from textual.widgets.option_list import Option
from textual.worker import Worker, WorkerState

from ..audio.source import SoundError, open_sound
from ..model.edits import Compound, SetRecognizerConfig
from ..model.text import shown
from ..recognizers.base import RecognizerError, TextNeeded
from ..recognizers.links import uninstalled
from ..recognizers.registry import default_registry
from ..recognizers.request import Request, RequestError
from . import transcript
from .links import LinkDialog, target_image
from .recognize_settings import RecognizerState, SettingsPane, load_state
from .transcript import FieldText, TranscriptError, TranscriptPrompt, offer_to_keep, read_beside

MODES = ("replace", "merge")


class RecognizeScreen(ModalScreen):
    """Choose, configure, link and run a recognizer (see the module docstring)."""

    BINDINGS = [
        Binding("escape", "close", "Close", id="recognize.close"),
        Binding("ctrl+l", "links", "Links", id="recognize.links"),
        Binding("ctrl+r", "run", "Run", id="recognize.run"),
    ]

    DEFAULT_CSS = """
    RecognizeScreen { align: center middle; background: $background; }
    RecognizeScreen > #box {
        width: 96; max-width: 100%; height: auto; max-height: 100%;
        border: thick $accent; background: $surface; padding: 0 1;
    }
    RecognizeScreen #main { height: auto; max-height: 16; }
    RecognizeScreen #recognizers { width: 18; height: auto; max-height: 14; }
    RecognizeScreen #right { width: 1fr; height: auto; padding: 0 0 0 1; }
    RecognizeScreen #description, RecognizeScreen #help { color: $text-muted; }
    RecognizeScreen #help { height: 2; }  /* focus moves must not move the buttons */
    RecognizeScreen #options { height: 1; }
    RecognizeScreen #options > Label { padding: 0 1 0 0; }
    RecognizeScreen #options > Select { width: 16; height: 1; margin: 0 2 0 0; }
    RecognizeScreen #options > Select > SelectCurrent { border: none; height: 1; padding: 0; }
    RecognizeScreen #options > Input { width: 1fr; height: 1; border: none; padding: 0; }
    RecognizeScreen #message { color: $warning; height: auto; max-height: 4; }
    RecognizeScreen #buttons { height: 1; width: auto; margin: 1 0 0 0; }
    RecognizeScreen Button { margin: 0 2 0 0; min-width: 8; }
    """
    # not DEFAULT_CSS: --ascii gives inputs a border in the app's CSS, which wins
    # over any DEFAULT_CSS; these one-line fields keep none (their text was hidden)
    CSS = "RecognizeScreen #options > Input, #settings .setting > NumberInput { border: none; }"

    def __init__(self, services, registry=None):
        super().__init__()
        self.services = services
        self.session = services.session
        self.registry = registry if registry is not None else default_registry()
        self.ascii = bool(services.ascii_only)
        self.states: dict[str, RecognizerState] = {}
        self.name_chosen: str | None = None
        self.worker: Worker | None = None
        self.job: Request | None = None  # the run going on (or last started)
        self.texts: dict[str, str] = {}  # its settings as the keyset file keeps them
        self.field_text = FieldText()  # the spoken-text field, and a file's raw text behind it
        self.beside_text: str | None = None  # the words of SOUND-STEM.txt, when offered
        self.cancel_event = threading.Event()
        self.fraction = 0.0
        self.message_text = Text()
        self.text_needed: set[str] = set()  # recognizers that said they need the text
        keysets = self.session.keysets
        configs = keysets.recognizers if keysets is not None else []
        path = keysets.path if keysets is not None else ""
        self.not_installed = uninstalled(configs, self.registry, path) + uninstalled(
            self.session.track.recognizers, self.registry, self.session.track.path
        )
        self.sound_frames = self.session.sound_frames or self._sound_frames() or self.session.length

    def _sound_frames(self) -> int:
        if self.services.sound_path is None:
            return 0
        try:
            with open_sound(self.services.sound_path) as src:
                return src.frames_at(self.session.fps)
        except (SoundError, OSError, ValueError):
            return 0

    # -- layout -----------------------------------------------------------------------
    def compose(self) -> ComposeResult:
        names = self.registry.names()
        with Vertical(id="box"):
            yield Label(Text(f"Recognize {self.range_text()}", style="bold"), id="title")
            with Horizontal(id="main"):
                yield OptionList(
                    *[Option(Text(shown(n, 16)), id=f"r{i}") for i, n in enumerate(names)],
                    id="recognizers",
                )
                with Vertical(id="right"):
                    yield Static("", id="description")
                    yield SettingsPane(ascii_only=self.ascii, id="settings")
                    yield Static(self.keys_hint(), id="help")
            yield Static("", id="links")
            with Horizontal(id="options"):
                yield Label("mode")
                yield Select([(m, m) for m in MODES], value="replace", allow_blank=False, id="mode")
                yield Label("spoken text")
                yield Input(
                    self._default_text(), placeholder="(for recognizers that align text)", id="text"
                )
            yield Static(self._notes_text(), id="message")
            yield ProgressBar(total=1.0, show_eta=False, id="progress")
            with Horizontal(id="buttons"):
                yield Button(
                    "Links..." if self.ascii else "Links…", id="links-button", compact=True
                )
                yield Button("Run", id="run", variant="primary", compact=True)
                yield Button("Cancel run", id="stop", disabled=True, compact=True)
                yield Button("Close", id="close", compact=True)

    def on_mount(self) -> None:
        names = self.registry.names()
        keysets = self.session.keysets
        stored = [r.name for r in keysets.recognizers] if keysets is not None else []
        stored += [r.name for r in self.session.track.recognizers]
        first = next((n for n in stored if n in names), names[0] if names else None)
        olist = self.query_one("#recognizers", OptionList)
        if first is None:
            self.say("no recognizers are installed")
            return
        olist.highlighted = names.index(first)
        olist.focus()
        self.set_interval(0.1, self._show_progress)

    def on_resize(self, event) -> None:
        # short terminals: the settings scroll, the buttons stay on the screen
        self.pane.styles.max_height = max(3, min(11, event.size.height - 17))

    def range_text(self) -> str:
        """``frames A..B (the selection)`` or ``(the whole sound)``."""
        start, end = self.frame_range()
        which = "the selection" if self.session.selection is not None else "the whole sound"
        return f"frames {start}..{end} ({which})"

    def frame_range(self) -> tuple[int, int]:
        """The selection, else every frame of the sound (else of the track)."""
        if self.session.selection is not None:
            return self.session.selection.normalized()
        return 0, max(self.sound_frames - 1, 0)

    def _default_text(self) -> str:
        """The text last given for the sound in this editor (typed or picked, here
        or in the prompt), else the transcript beside it (SOUND-STEM.txt), when
        there is one; as the field shows it (:meth:`spoken_text` gives it raw)."""
        path = self.services.sound_path
        if path is None:
            return ""
        text = transcript.remembered(path)
        if text is None:
            try:
                text = self.beside_text = read_beside(path)
            except TranscriptError:
                return ""
        return self.field_text.shown(text)

    def spoken_text(self) -> str | None:
        """The spoken-text field's words for the recognizer: a file's raw text
        while the field shows it unchanged (escaped only for display)."""
        return self.field_text.raw(self.query_one("#text", Input).value) or None

    def _notes_text(self) -> Text:
        return Text("\n".join(shown(n) for n in self.not_installed))

    def say(self, *lines: str) -> None:
        """Show ``lines`` (untrusted text) under the options, after the file notes."""
        text = [*(shown(n) for n in self.not_installed), *(shown(x) for x in lines)]
        self.message_text = Text("\n".join(text))
        self.query_one("#message", Static).update(self.message_text)

    # -- choosing a recognizer --------------------------------------------------------
    @property
    def pane(self) -> SettingsPane:
        return self.query_one("#settings", SettingsPane)

    def state(self, name: str) -> RecognizerState:
        """What the screen holds for recognizer ``name`` (read on first use)."""
        if name not in self.states:
            files = (self.session.keysets, self.session.track)
            self.states[name] = load_state(self.registry, files, name)
        return self.states[name]

    async def on_option_list_option_highlighted(self, event: OptionList.OptionHighlighted) -> None:
        names = self.registry.names()
        index = event.option_index
        if 0 <= index < len(names) and names[index] != self.name_chosen:
            await self.choose(names[index])

    async def choose(self, name: str) -> None:
        """Show recognizer ``name``'s settings (the current one's text is kept)."""
        if self.running:
            return
        self._keep_values()
        self.name_chosen = name
        state = self.state(name)
        await self.pane.show(state.spec, state.values)
        description = self.query_one("#description", Static)
        if state.spec is None:
            description.update(Text(shown(state.problem or ""), style="red"))
            self.query_one("#links", Static).update("")
            self.say()
            return
        description.update(Text(shown(state.spec.description)))
        self.show_links()
        self.say(*state.notes)

    def _keep_values(self) -> None:
        if self.name_chosen in self.states:
            self.states[self.name_chosen].values.update(self.pane.texts())

    def on_select_changed(self, event: Select.Changed) -> None:
        if self.pane.owns(event.select):
            self._keep_values()
            self.show_links()  # an option may change which targets apply

    def keys_hint(self) -> str:
        arrows = "up/down" if self.ascii else "↑↓"
        return f"tab: next  {arrows}: step a number  ctrl+l: links  ctrl+r: run  esc: close"

    def on_descendant_focus(self, event) -> None:
        help_text = self.pane.help_for(event.widget)
        self.query_one("#help", Static).update(
            Text(shown(help_text)) if help_text is not None else self.keys_hint()
        )

    def on_option_list_option_selected(self, event: OptionList.OptionSelected) -> None:
        if self.pane.rows:  # enter on a recognizer: on to its first setting
            self.pane.rows[0][1].focus()

    # -- settings and links -------------------------------------------------------------
    def settings(self) -> tuple[dict[str, object], dict[str, str], list[str]]:
        """The chosen recognizer's settings: (values, texts to store, problems)."""
        values, texts, problems = self.pane.read()
        if self.name_chosen in self.states:
            texts.update(self.states[self.name_chosen].extra)
        return values, texts, problems

    def active_targets(self) -> list:
        """The chosen recognizer's targets under the option settings shown now."""
        state = self.states.get(self.name_chosen)
        if state is None or state.spec is None:
            return []
        values, _, problems = self.settings()
        if problems:
            values = {
                k: v
                for k, v in values.items()
                if getattr(state.spec.setting(k), "kind", "") == "option"
            }
        return state.spec.active_targets(values)

    def show_links(self) -> None:
        """The links line: each target and its keyshape, unlinked or missing in red."""
        state = self.states.get(self.name_chosen)
        if state is None or state.spec is None:
            return
        by_target = {lk.target: lk for lk in state.links}
        text = Text("links: ", style="bold")
        arrow = " -> " if self.ascii else " → "
        for i, target in enumerate(self.active_targets()):
            if i:
                text.append(", ")
            text.append(shown(target.name))
            lk = by_target.get(target.name)
            keysets = self.session.keysets
            if lk is None:
                text.append(arrow + "(not linked)", style="red")
            elif keysets is None or keysets.find_key(lk.keyset, lk.key) is None:
                text.append(arrow + shown(f"{lk.keyset}.{lk.key}") + " (missing)", style="red")
            else:
                text.append(arrow + shown(f"{lk.keyset}.{lk.key}"), style="green")
        self.query_one("#links", Static).update(text)

    def action_links(self) -> None:
        """Open the link dialog for the targets that apply now."""
        state = self.states.get(self.name_chosen)
        if state is None or state.spec is None or self.running:
            return
        if self.session.keysets is None:
            self.say("there is no keyset file to link to: open the track with its keyset")
            return
        targets = [
            (t.name, target_image(self.registry, state.spec.name, t)) for t in self.active_targets()
        ]
        mode = "ascii" if self.ascii else "truecolor"

        def done(links):
            if links is None:
                return
            shown = {t for t, _ in targets}
            state.links = [lk for lk in state.links if lk.target not in shown] + links
            self.show_links()
            self.say("links changed: they are saved in the keyset file when the run is applied")

        self.app.push_screen(
            LinkDialog(
                state.spec.name,
                targets,
                state.links,
                self.session.keysets,
                self.session.project,
                mode=mode,
                images=self.services.images,
            ),
            done,
        )

    # -- running ------------------------------------------------------------------------
    @property
    def running(self) -> bool:
        """Whether a run is going on."""
        return self.worker is not None and self.worker.state in (
            WorkerState.PENDING,
            WorkerState.RUNNING,
        )

    def refusal(self) -> list[str]:
        """Why Run cannot start now (empty when it can)."""
        state = self.states.get(self.name_chosen)
        if state is None:
            return ["choose a recognizer first"]
        if state.spec is None:
            return [state.problem or "this recognizer cannot be used"]
        _, _, problems = self.settings()
        if problems:
            return problems
        keysets = self.session.keysets
        if keysets is None:
            return ["there is no keyset file: the targets cannot be linked"]
        request = self.request()
        try:
            request.check(keysets)
        except RequestError as exc:
            return ["Recognize refused: " + str(exc)]
        if request.sound is None:
            return [self.services.sound_problem or "this track has no sound to recognize"]
        try:
            request.plan(keysets)
        except RequestError as exc:
            return [str(exc)]
        return []

    def request(self) -> Request:
        """The run the screen shows now: the chosen recognizer with its settings and
        links over the range of the sound."""
        state = self.states[self.name_chosen]
        values, _, _ = self.settings()
        return Request(
            state.spec.name,
            values,
            state.links,
            self.services.sound_path,
            self.frame_range(),
            self.session.fps,
            self.spoken_text(),
            str(self.query_one("#mode", Select).value),
            registry=self.registry,
        )

    def action_run(self) -> None:
        """Run over the range in a thread, or say why not."""
        if self.running:
            return
        problems = self.refusal()
        if problems:
            self.say(*problems)
            return
        if (
            self.name_chosen in self.text_needed
            and not self.query_one("#text", Input).value.strip()
        ):
            self.ask_text()
            return
        _, self.texts, _ = self.settings()  # what the keyset file keeps of the run
        request = self.job = self.request()
        if request.text != self.beside_text:  # typed or picked, here or in the prompt
            transcript.remember(self.services.sound_path, request.text or "")
        start, end = request.span
        cancel = self.cancel_event = threading.Event()
        self.fraction = 0.0
        self.query_one("#progress", ProgressBar).update(progress=0.0)
        self._set_running(True)
        self.say(f"running {request.name} over frames {start}..{end}...")
        self.worker = self.run_worker(
            lambda: self._work(request, cancel),
            thread=True,
            exclusive=True,
            group="recognize",
            exit_on_error=False,
        )

    def _work(self, request: Request, cancel: threading.Event):
        """In the worker thread: the request's run (the range of the sound, loudness
        judged against the whole sound's loudest frame)."""

        def progress(fraction: float) -> None:
            self.fraction = fraction if math.isfinite(fraction) else 0.0

        return request.run(progress, cancel.is_set)

    def _show_progress(self) -> None:
        if self.running:
            self.query_one("#progress", ProgressBar).update(progress=self.fraction)

    def _set_running(self, on: bool) -> None:
        for ident in ("#run", "#links-button", "#recognizers", "#settings", "#mode", "#text"):
            self.query_one(ident).disabled = on
        self.query_one("#stop", Button).disabled = not on
        if on:
            self.query_one("#stop", Button).focus()

    def on_worker_state_changed(self, event: Worker.StateChanged) -> None:
        if event.worker is not self.worker or event.state in (
            WorkerState.PENDING,
            WorkerState.RUNNING,
        ):
            return
        self._set_running(False)
        self.query_one("#run", Button).focus()
        if self.cancel_event.is_set() or event.state == WorkerState.CANCELLED:
            self.say("cancelled: nothing was changed")
            return
        if event.state == WorkerState.ERROR:
            error = event.worker.error
            if isinstance(error, TextNeeded) and self.job is not None:
                self.text_needed.add(self.job.name)
                self.ask_text()
                return
            self.say(
                str(error)
                if isinstance(error, RecognizerError | SoundError | OSError)
                else f"the recognizer failed: {error!r}"
            )
            return
        self.query_one("#progress", ProgressBar).update(progress=1.0)
        self._finish(event.worker.result)

    def _finish(self, result) -> None:
        request = self.job
        start, end = request.span
        label = f"recognize {request.name} {start}..{end}: {len(result.matches)} matches"
        if result.notes:
            label += "; " + "; ".join(shown(n) for n in result.notes)
        try:
            events = request.edit(result, self.session.track, self.session.keysets, label=label)
            config = SetRecognizerConfig(
                self.session.keysets, request.name, self.texts, list(request.links)
            )
        except (RecognizerError, ValueError) as exc:  # EditError is a ValueError
            self.say(str(exc))
            return
        result = (Compound([config, events], label=label), True)
        # a typed or picked text: offer to keep it beside the sound (asked)
        offer_to_keep(self, self.services.sound_path, request.text, lambda: self.dismiss(result))

    def ask_text(self) -> None:
        """The chosen recognizer needs the spoken text: ask for it (typed or a
        file), put it in the spoken-text field and run; Escape runs nothing."""

        def done(text: str | None) -> None:
            field = self.query_one("#text", Input)
            if text is None:
                self.say("no spoken text: nothing was run")
                self.query_one("#run", Button).focus()
                return
            field.value = self.field_text.shown(text)
            field.cursor_position = 0
            self.action_run()

        self.say(f"{self.name_chosen} needs the spoken text")
        self.app.push_screen(
            TranscriptPrompt(
                self.name_chosen or "", self.services.sound_path, ascii_only=self.ascii
            ),
            done,
        )

    def action_cancel_run(self) -> None:
        """Ask the running recognizer to stop (it sees the flag at its next check)."""
        if self.running:
            self.cancel_event.set()
            self.say(
                "cancelling: the recognizer stops at its next check "
                "(Escape again closes this screen; nothing is applied)"
            )

    def action_close(self) -> None:
        """Close; while a run goes on, the first Escape cancels it and the second closes
        the screen (a recognizer that checks rarely then finishes unseen, unapplied)."""
        if self.running and not self.cancel_event.is_set():
            self.action_cancel_run()
            return
        self.cancel_event.set()
        self.dismiss(None)

    def on_button_pressed(self, event: Button.Pressed) -> None:
        actions = {
            "run": self.action_run,
            "stop": self.action_cancel_run,
            "links-button": self.action_links,
            "close": self.action_close,
        }
        action = actions.get(event.button.id or "")
        if action is not None:
            event.stop()
            action()
