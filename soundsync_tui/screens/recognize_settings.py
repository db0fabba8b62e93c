"""The settings part of the recognizer screen: one row per declared setting (a
number field with its range for float and integer sliders, a Select for option
lists), the values stored in the keyset file's ``begin recognizer`` block, and
what the screen keeps per recognizer while it is open.

Names, help and values come from plug-in configs and files: they are shown as
Rich ``Text`` with control characters replaced.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from rich.text import Text
from textual.binding import Binding
from textual.containers import Horizontal, VerticalScroll
from textual.widgets import Input, Label, Select

from ..model.recognizer_links import Link
from ..model.text import shown
from ..recognizers.base import RecognizerError, Spec


class NumberInput(Input):
    """The text of a float or integer setting; up and down step it within its range."""

    BINDINGS = [
        Binding("up", "step(1)", "More", show=False),
        Binding("down", "step(-1)", "Less", show=False),
    ]

    def __init__(self, setting, value: str):
        super().__init__(value=value, restrict=r"[-+0-9.eE]*")
        self.setting = setting

    def action_step(self, direction: int) -> None:
        """One step up (1) or down (-1): 1 for integers, a round 1/50th or less of
        the range for floats; a value that does not parse starts from the default."""
        s = self.setting
        span = float(s.max) - float(s.min)
        step = 1 if s.kind == "int" else 10 ** math.floor(math.log10(span / 50)) if span > 0 else 0
        try:
            now = s.parse(self.value)
        except ValueError:
            now = s.default
        new = min(s.max, max(s.min, now + direction * step))
        self.value = s.format(round(new, 6) if s.kind == "float" else int(new))


@dataclass
class RecognizerState:
    """What the screen keeps for one recognizer while it is open."""

    spec: Spec | None
    problem: str | None = None  # why the recognizer cannot be used
    values: dict[str, str] = field(default_factory=dict)  # text per setting, as typed
    extra: dict[str, str] = field(default_factory=dict)  # unknown settings, kept in the file
    links: list[Link] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)  # problems of the stored block


def load_state(registry, files, name: str) -> RecognizerState:
    """The spec of recognizer ``name`` (read from its config, nothing imported) and
    the settings and links of the first block for it in ``files`` (the keyset file,
    then the track file; None entries are skipped), with what is wrong there."""
    try:
        spec = registry.spec(name)
    except RecognizerError as exc:
        return RecognizerState(None, problem=str(exc))
    state = RecognizerState(spec, values={s.name: s.format(s.default) for s in spec.settings})
    found = ((f, f.recognizer(name)) for f in files if f is not None)
    source, stored = next(((f, r) for f, r in found if r is not None), (None, None))
    if stored is None:
        return state
    where = f"{source.path}:{stored.block.begin.lineno if stored.block else 0}"
    for key, text in stored.settings.items():
        setting = spec.setting(key)
        if setting is None:
            state.extra[key] = text
            state.notes.append(
                f"{where}: recognizer {name!r} has no setting {key!r}; it is kept in the file"
            )
            continue
        state.values[key] = text
        try:
            setting.parse(text)
        except ValueError as exc:
            state.notes.append(f"{where}: {exc}")
    state.links = list(stored.links)
    return state


class SettingsPane(VerticalScroll):
    """The rows of one recognizer's settings."""

    DEFAULT_CSS = """
    SettingsPane { height: auto; max-height: 11; }
    SettingsPane .setting { height: 1; width: 100%; }
    SettingsPane .setting > Label.name { width: 16; }
    SettingsPane .setting > NumberInput { width: 12; height: 1; border: none; padding: 0; }
    SettingsPane .setting > Select { width: 22; height: 1; }
    SettingsPane .setting > Select > SelectCurrent { border: none; height: 1; padding: 0; }
    SettingsPane .setting > Label.range { width: 14; color: $text-muted; padding: 0 1; }
    SettingsPane .setting > Label.problem { width: 1fr; color: $error; }
    """

    def __init__(self, *, ascii_only: bool = False, id: str | None = None):
        super().__init__(id=id)
        self.ascii = ascii_only
        self.rows: list[tuple[object, Input | Select, Label]] = []

    async def show(self, spec: Spec | None, values: dict[str, str]) -> None:
        """Rows for ``spec``'s settings holding ``values`` (texts); none without a spec."""
        await self.remove_children()
        self.rows = []
        if spec is None:
            return
        rows = []
        for setting in spec.settings:
            text = values.get(setting.name, setting.format(setting.default))
            if setting.kind == "option":
                options = [(Text(shown(o)), o) for o in setting.options]
                value = text if text in setting.options else setting.default
                widget = Select(options, value=value, allow_blank=False)
                hint = ""
            else:
                widget = NumberInput(setting, shown(text))  # the text may come from a file
                hint = f"{setting.min:g}..{setting.max:g} " + ("+-" if self.ascii else "↑↓")
            problem = Label("", classes="problem")
            widget.tooltip = Text(shown(setting.help)) if setting.help else None
            self.rows.append((setting, widget, problem))
            rows.append(
                Horizontal(
                    Label(Text(shown(setting.name, 15)), classes="name"),
                    widget,
                    Label(hint, classes="range"),
                    problem,
                    classes="setting",
                )
            )
        await self.mount_all(rows)
        for row in self.rows:
            self._validate(*row)

    def widget(self, name: str):
        """The field or Select of setting ``name`` (None when there is none)."""
        return next((w for s, w, _ in self.rows if s.name == name), None)

    def texts(self) -> dict[str, str]:
        """Every setting's text as it is now (valid or not)."""
        return {s.name: str(w.value) for s, w, _ in self.rows}

    def read(self) -> tuple[dict[str, object], dict[str, str], list[str]]:
        """(values, texts to store in the file, problems) of the rows now."""
        values, texts, problems = {}, {}, []
        for setting, widget, _ in self.rows:
            try:
                values[setting.name] = setting.parse(widget.value)
                texts[setting.name] = setting.format(values[setting.name])
            except ValueError as exc:
                problems.append(str(exc))
        return values, texts, problems

    def help_for(self, focused) -> str | None:
        """The help of the setting whose widget (or a part of it) has the focus."""
        for setting, widget, _ in self.rows:
            if widget is focused or focused in widget.walk_children():
                return setting.help
        return None

    def owns(self, widget) -> bool:
        return any(w is widget for _, w, _ in self.rows)

    @staticmethod
    def _validate(setting, widget, problem: Label) -> bool:
        if not isinstance(widget, Input):
            return True
        try:
            setting.parse(widget.value)
        except ValueError as exc:
            problem.update(Text(shown(str(exc))))
            return False
        problem.update("")
        return True

    def on_input_changed(self, event: Input.Changed) -> None:
        for row in self.rows:
            if row[1] is event.input:
                self._validate(*row)
