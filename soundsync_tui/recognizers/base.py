"""The recognizer contract.

A recognizer analyses a sound and proposes key events.  It has a ``name``,
settings declared as data (float and integer sliders, option lists, as
SoundSync's panels had), named targets that the animator links to keyshapes,
and ``recognize(samples, rate, fps, settings, progress, cancel)`` returning
matches ``(frame, target, strength)``.  It may also propose marks.

Settings and targets are declared in ``<name>.config`` beside the recognizer's
module (see :mod:`soundsync_tui.recognizers.config`); a recognizer class points
at that file and the registry reads it without running any recognizer code.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

import numpy as np

from soundsync_tui.model.timing import check_fps

from ..model.text import mark_problem
from .errors import Cancelled as Cancelled  # re-exported: the contract's errors
from .errors import RecognizerError
from .errors import TextNeeded as TextNeeded  # re-exported: the contract's errors
from .signal import as_mono

Progress = Callable[[float], None]
Cancel = Callable[[], bool]


@dataclass(frozen=True)
class FloatSetting:
    """A float slider from ``min`` to ``max``."""

    name: str
    min: float
    max: float
    default: float
    help: str = ""
    kind = "float"

    def parse(self, text: str | float) -> float:
        try:
            value = float(text)
        except (TypeError, ValueError):
            raise ValueError(f"{self.name} must be a number, not {text!r}") from None
        if not math.isfinite(value) or not self.min <= value <= self.max:
            raise ValueError(
                f"{self.name} must be between {self.min:g} and {self.max:g}, not {text}"
            )
        return value

    def format(self, value: float) -> str:
        return f"{value:g}"


@dataclass(frozen=True)
class IntSetting:
    """An integer slider from ``min`` to ``max``."""

    name: str
    min: int
    max: int
    default: int
    help: str = ""
    kind = "int"

    def parse(self, text: str | int) -> int:
        try:
            value = int(str(text).strip())
        except ValueError:
            raise ValueError(f"{self.name} must be a whole number, not {text!r}") from None
        if not self.min <= value <= self.max:
            raise ValueError(f"{self.name} must be between {self.min} and {self.max}, not {text}")
        return value

    def format(self, value: int) -> str:
        return str(value)


@dataclass(frozen=True)
class OptionSetting:
    """A choice among ``options``."""

    name: str
    options: tuple[str, ...]
    default: str
    help: str = ""
    kind = "option"

    def parse(self, text: str) -> str:
        text = str(text).strip()
        if text not in self.options:
            raise ValueError(f"{self.name} must be one of {', '.join(self.options)}, not {text!r}")
        return text

    def format(self, value: str) -> str:
        return value


Setting = FloatSetting | IntSetting | OptionSetting


@dataclass(frozen=True)
class Target:
    """A named target; ``image`` is an optional standard image file beside the config;
    ``when`` restricts it to one value of an option setting (``("shapes", "preston")``)."""

    name: str
    image: str | None = None
    when: tuple[str, str] | None = None


@dataclass(frozen=True)
class Match:
    """A proposed event: at ``frame`` the ``target`` weighs ``strength``."""

    frame: int
    target: str
    strength: float = 1.0


@dataclass(frozen=True)
class MarkMatch:
    """A proposed mark: ``char`` at ``frame``."""

    frame: int
    char: str


@dataclass
class Result:
    """What a run proposes: events and, for some recognizers, marks."""

    matches: list[Match] = field(default_factory=list)
    marks: list[MarkMatch] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)  # things the user should know


@dataclass(frozen=True)
class Spec:
    """A recognizer's declared interface, read from its ``.config`` file."""

    name: str
    description: str
    settings: tuple[Setting, ...]
    targets: tuple[Target, ...]

    def setting(self, name: str) -> Setting | None:
        return next((s for s in self.settings if s.name == name), None)

    def defaults(self) -> dict[str, object]:
        return {s.name: s.default for s in self.settings}

    def resolve(self, given: Mapping[str, object] | None = None) -> dict[str, object]:
        """Defaults overridden by ``given`` (strings as written in files, or values).

        Raises
        ------
        RecognizerError
            Naming every unknown setting or bad value.
        """
        values = self.defaults()
        problems = []
        for key, text in (given or {}).items():
            setting = self.setting(key)
            if setting is None:
                known = ", ".join(s.name for s in self.settings) or "none"
                problems.append(f"{self.name} has no setting {key!r} (settings: {known})")
                continue
            try:
                values[key] = setting.parse(text)
            except ValueError as exc:
                problems.append(str(exc))
        if problems:
            raise RecognizerError("; ".join(problems))
        return values

    def active_targets(self, settings: Mapping[str, object] | None = None) -> list[Target]:
        """The targets that apply under ``settings`` (raw or resolved)."""
        values = self.resolve({k: v for k, v in (settings or {}).items() if self.setting(k)})
        return [t for t in self.targets if t.when is None or values.get(t.when[0]) == t.when[1]]


class Recognizer:
    """Base class of recognizers.

    Subclasses set ``name`` and implement :meth:`run`; the registry fills
    ``spec`` from the ``.config`` file beside the subclass's module.
    """

    name: str = ""
    spec: Spec

    def __init__(self, spec: Spec) -> None:
        self.spec = spec

    @property
    def settings(self) -> tuple[Setting, ...]:
        return self.spec.settings

    def targets(self, settings: Mapping[str, object] | None = None) -> list[Target]:
        return self.spec.active_targets(settings)

    def recognize(
        self,
        samples: np.ndarray,
        rate: int,
        fps: float,
        settings: Mapping[str, object] | None = None,
        progress: Progress | None = None,
        cancel: Cancel | None = None,
        *,
        text: str | None = None,
        reference: float | None = None,
    ) -> list[Match]:
        """Analyse ``samples`` (any channel count, ``(n,)`` or ``(n, channels)``) at
        ``rate`` Hz and return matches at ``fps``.  See :meth:`analyse` for marks
        and ``reference``."""
        extra = {} if reference is None else {"reference": reference}  # old overrides
        return self.analyse(
            samples, rate, fps, settings, progress, cancel, text=text, **extra
        ).matches

    def analyse(
        self,
        samples: np.ndarray,
        rate: int,
        fps: float,
        settings: Mapping[str, object] | None = None,
        progress: Progress | None = None,
        cancel: Cancel | None = None,
        *,
        text: str | None = None,
        reference: float | None = None,
    ) -> Result:
        """Like :meth:`recognize` but returns the full :class:`Result` (events and marks).

        ``reference`` is the RMS of the loudest frame (at ``fps``, channels mixed, in
        [-1, 1] units) of the whole sound when ``samples`` are only part of it (a
        selection); recognizers that judge loudness read it as ``job.reference`` so a
        quiet selection is not measured against its own loudest frame.  None: the
        samples are the whole sound.
        """
        try:
            fps = check_fps(fps)
        except ValueError as exc:
            raise RecognizerError(str(exc)) from None
        if not isinstance(rate, int | np.integer) or rate <= 0:
            raise RecognizerError(f"sample rate must be a positive whole number, not {rate!r}")
        if reference is not None:
            try:
                reference = float(reference)
            except (TypeError, ValueError):
                raise RecognizerError(f"reference must be a number, not {reference!r}") from None
            if not math.isfinite(reference) or reference < 0:
                raise RecognizerError(f"reference must be a level >= 0, not {reference!r}")
        values = self.spec.resolve(settings)
        mono = as_mono(samples)
        job = _Job(progress, cancel, reference)
        result = self.run(mono, int(rate), fps, values, job, text=text)
        _check_result(self.spec.name, result, {t.name for t in self.spec.active_targets(values)})
        job.report(1.0)
        return result

    def run(self, mono, rate, fps, settings, job, *, text=None) -> Result:  # pragma: no cover
        raise NotImplementedError


def _check_result(name: str, result, targets: set[str]) -> None:
    """Refuse output a recognizer should not produce, naming the first bad item."""
    if not isinstance(result, Result):
        raise RecognizerError(f"recognizer {name!r} returned {type(result).__name__}, not a Result")
    for m in result.matches:
        ok = (
            isinstance(m, Match)
            and isinstance(m.frame, int | np.integer)
            and m.frame >= 0
            and m.target in targets
            and isinstance(m.strength, int | float | np.number)
            and math.isfinite(m.strength)
        )
        if not ok:
            raise RecognizerError(f"recognizer {name!r} proposed an unusable match: {m!r}"[:300])
    for mk in result.marks:
        ok = isinstance(mk, MarkMatch) and isinstance(mk.frame, int | np.integer) and mk.frame >= 0
        problem = mark_problem(mk.char) if ok and isinstance(mk.char, str) else "not a mark"
        if problem:
            raise RecognizerError(
                f"recognizer {name!r} proposed an unusable mark ({problem}): {mk!r}"[:300]
            )


class _Job:
    """Progress and cancellation for one run; ``reference`` is the whole sound's
    loudest frame RMS when the run covers only part of it (else None)."""

    def __init__(
        self, progress: Progress | None, cancel: Cancel | None, reference: float | None = None
    ) -> None:
        self._progress = progress
        self._cancel = cancel
        self.reference = reference

    def report(self, fraction: float) -> None:
        if self._progress is not None:
            self._progress(min(1.0, max(0.0, fraction)))

    def check(self) -> None:
        if self._cancel is not None and self._cancel():
            raise Cancelled("recognition cancelled")

    def step(self, fraction: float) -> None:
        self.check()
        self.report(fraction)
