"""One recognizer run over a sound: a :class:`Request` with plan -> run -> edit.

The recognizer screen, the ``recognize`` command and the demo builder each build
a request and call these three; nothing else orchestrates a run.

- :meth:`Request.plan` checks everything before any sample is read (the recognizer
  is installed, its settings are in range, every target that applies is linked, the
  sound opens and the span starts inside it) and says what will run; any problem
  raises :class:`RequestError` with a message a person understands.
- :meth:`Request.run` decodes the span a few seconds at a time (mixed to mono as it
  goes, so a long sound never sits in memory in all its channels), measures the
  whole sound's loudest frame when the span is only part of it (the ``reference``
  loudness-judging recognizers compare against), and runs the recognizer isolated;
  cancellable between any two blocks and at the recognizer's own checks.
- :meth:`Request.edit` turns the result into the one undoable model edit that
  replaces (or merges) the events of the span and writes the marks
  (:func:`~soundsync_tui.recognizers.apply.result_edit`).
"""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from soundsync_tui.audio.source import SoundError, SoundSource, open_sound
from soundsync_tui.model import Link, TrackFile
from soundsync_tui.model.timing import check_fps, frame_to_sample

from .apply import options_from, peak_frame_rms, result_edit
from .base import Cancelled, Recognizer, RecognizerError, Result, Spec
from .links import check_links
from .registry import Registry, default_registry, run_isolated
from .signal import as_mono

MODES = ("replace", "merge")
READ_SECONDS = 4.0  # how much sound is decoded at a time


class RequestError(RecognizerError):
    """A request that cannot run; ``problems`` lists each thing wrong (``str()`` joins
    them).  Raised from a sound problem, its ``__cause__`` is the ``SoundError``."""

    def __init__(self, *problems: str) -> None:
        self.problems = [str(p) for p in problems]
        super().__init__("; ".join(self.problems))


@dataclass(frozen=True)
class Plan:
    """What a request will run (see :meth:`Request.plan`)."""

    name: str
    spec: Spec
    settings: dict[str, object]  # resolved: every declared setting's value
    links: tuple[Link, ...]  # those of the targets that apply: what the edit writes
    warnings: tuple[str, ...]  # links to targets the recognizer does not have (unused)
    start: int  # first frame of the span
    end: int  # last frame of the span (may pass the end of the sound: silence)
    fps: float
    rate: int
    samples: tuple[int, int]  # the sample range read, [a, b) (clipped to the sound)
    sound_samples: int  # the whole sound's length in samples
    sound_frames: int  # and in animation frames

    @property
    def whole(self) -> bool:
        """Whether the span covers the whole sound (no reference level is needed)."""
        return self.samples[0] <= 0 and self.samples[1] >= self.sound_samples

    @property
    def seconds(self) -> float:
        """The length of the sound the recognizer hears."""
        return (self.samples[1] - self.samples[0]) / self.rate


@dataclass(frozen=True)
class Request:
    """One run of a recognizer over a span of a sound, and what to do with its result.

    Parameters
    ----------
    recognizer : str or Recognizer
        An installed recognizer's name (found in ``registry``), or a recognizer.
    settings : mapping
        Setting values or their texts as written in files; the others default.
    links : sequence of Link
        Target -> keyshape; links of targets that do not apply are kept but unused.
    sound : path or None
        The sound file (None: there is none, which :meth:`plan` refuses).
    span : (int, int) or None
        First and last frame (inclusive); None for the whole sound.
    fps : float
        Frames per second of the track the result goes to.
    text : str or None
        The spoken text, for recognizers that align it (dialog).
    mode : {"replace", "merge"}
        ``replace`` clears the span's events (and marks, when the result has marks)
        first; ``merge`` keeps them.
    registry : Registry, optional
        Where a named recognizer is found (default: the installed ones).
    """

    recognizer: str | Recognizer
    settings: Mapping[str, object] = field(default_factory=dict)
    links: tuple[Link, ...] = ()
    sound: str | os.PathLike | None = None
    span: tuple[int, int] | None = None
    fps: float = 24.0
    text: str | None = None
    mode: str = "replace"
    registry: Registry | None = field(default=None, compare=False, repr=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "settings", dict(self.settings or {}))
        object.__setattr__(self, "links", tuple(self.links))
        if self.sound is not None:
            object.__setattr__(self, "sound", Path(self.sound))
        if self.span is not None:
            object.__setattr__(self, "span", (int(self.span[0]), int(self.span[1])))

    @property
    def name(self) -> str:
        """The recognizer's name."""
        r = self.recognizer
        return r if isinstance(r, str) else r.spec.name

    # -- plan -------------------------------------------------------------------------
    def check(self, keysets=None) -> tuple[Spec, dict[str, object], tuple, tuple]:
        """What :meth:`plan` checks before it opens the sound: the recognizer, its
        settings, the mode and fps, and the links (against ``keysets``, a keyset file,
        when given: each link must name one of its keys).  Returns ``(spec, resolved
        settings, links used, warnings)``.

        Raises
        ------
        RequestError
        """
        try:
            spec = self._spec()
            values = spec.resolve(self.settings)
        except RecognizerError as exc:
            raise RequestError(str(exc)) from exc
        problems = []
        if self.mode not in MODES:
            problems.append(f"mode must be replace or merge, not {self.mode!r}")
        try:
            check_fps(self.fps)
        except ValueError as exc:
            problems.append(str(exc))
        check = check_links(spec, self.links, keysets.sets if keysets is not None else {}, values)
        if keysets is not None:
            problems += check.errors
        elif check.missing:  # without the keyset file only missing links can be told
            problems.append(check.errors[0])  # (check_links says that one first)
        if problems:
            raise RequestError(*problems)
        active = {t.name for t in spec.active_targets(values)}
        used = tuple(lk for lk in self.links if lk.target in active)
        return spec, values, used, tuple(check.warnings)

    def plan(self, keysets=None) -> Plan:
        """Check the request (see :meth:`check`) and the sound and span: what will run.

        Raises
        ------
        RequestError
            Naming what is wrong (the sound's problem names the file).
        """
        checked = self.check(keysets)
        with self._open() as src:
            return self._plan(src, checked)

    def _plan(self, src: SoundSource, checked) -> Plan:
        spec, values, used, warnings = checked
        fps = float(check_fps(self.fps))
        frames = src.frames_at(fps)
        start, end = self.span if self.span is not None else (0, max(frames - 1, 0))
        if start < 0:
            raise RequestError(f"frames {start}..{end}: frames start at 0")
        if end < start:
            raise RequestError(f"the range {start}..{end} is empty")
        if start >= frames:
            raise RequestError(
                f"frames {start}..{end} are past the end of the sound ({frames} frames)"
            )
        a = frame_to_sample(start, fps, src.rate)
        b = min(src.frames, max(a, frame_to_sample(end + 1, fps, src.rate)))
        return Plan(
            name=spec.name,
            spec=spec,
            settings=values,
            links=used,
            warnings=warnings,
            start=start,
            end=end,
            fps=fps,
            rate=src.rate,
            samples=(a, b),
            sound_samples=src.frames,
            sound_frames=frames,
        )

    # -- run --------------------------------------------------------------------------
    def run(
        self,
        progress: Callable[[float], None] | None = None,
        cancelled: Callable[[], bool] | None = None,
    ) -> Result:
        """Run the recognizer over the span (see the module docstring); frame 0 of the
        result is the span's first frame.

        Raises
        ------
        RequestError
            As :meth:`plan`, or when the sound's samples cannot be decoded.
        Cancelled
            When ``cancelled()`` turns true.
        RecognizerError
            When the recognizer fails (a plug-in's own exception is wrapped).
        """
        checked = self.check()
        recognizer = self._load()
        with self._open() as src:
            plan = self._plan(src, checked)
            a, b = plan.samples
            try:
                mono = read_mono(src, a, b, cancelled)
                reference = (
                    None
                    if plan.whole
                    else peak_frame_rms(src.read, src.frames, src.rate, plan.fps, cancelled)
                )
            except SoundError as exc:
                raise RequestError(str(exc)) from exc
        if cancelled is not None and cancelled():
            raise Cancelled("recognition cancelled")
        return run_isolated(
            recognizer,
            mono,
            plan.rate,
            plan.fps,
            self.settings,
            progress,
            cancelled,
            text=self.text,
            reference=reference,
        )

    # -- edit -------------------------------------------------------------------------
    def edit(self, result: Result, track: TrackFile, keysets=None, *, label: str | None = None):
        """The one undoable edit (not yet applied) writing ``result`` into ``track``:
        over the span, the events of the keytracks the applying targets are linked to
        are replaced (or merged, by :attr:`mode`) and the result's marks written, with
        the recognizer's ``smooth`` and ``value`` settings.  With ``keysets`` the links
        are checked against it first.

        Raises
        ------
        RequestError
            When the request does not check (see :meth:`check`), the track is at
            another fps, the result names an unlinked target, or a whole-sound span's
            sound cannot be opened.
        """
        _, values, used, _ = self.check(keysets)
        if float(track.fps) != float(self.fps):
            raise RequestError(f"the track is at {track.fps:g} fps, the run at {self.fps:g}")
        if self.span is not None:
            start, end = self.span
        else:
            with self._open() as src:
                start, end = 0, max(src.frames_at(self.fps) - 1, 0)
        try:
            return result_edit(
                track,
                result,
                used,
                start,
                end,
                mode=self.mode,
                offset=start,
                label=label or f"recognize {self.name}",
                **options_from(values),
            )
        except RecognizerError as exc:
            raise RequestError(str(exc)) from exc

    # -- helpers ----------------------------------------------------------------------
    def _registry(self) -> Registry:
        return self.registry if self.registry is not None else default_registry()

    def _spec(self) -> Spec:
        if isinstance(self.recognizer, str):
            return self._registry().spec(self.recognizer)
        return self.recognizer.spec

    def _load(self) -> Recognizer:
        if not isinstance(self.recognizer, str):
            return self.recognizer
        try:
            return self._registry().load(self.recognizer)
        except RecognizerError as exc:
            raise RequestError(str(exc)) from exc

    def _open(self) -> SoundSource:
        if self.sound is None:
            raise RequestError("there is no sound to recognize")
        try:
            return open_sound(self.sound)
        except SoundError as exc:
            raise RequestError(str(exc)) from exc
        except OSError as exc:
            raise RequestError(
                f"{self.sound}: cannot read the sound: {exc.strerror or exc}"
            ) from exc


def read_mono(
    src: SoundSource,
    start: int,
    end: int,
    cancelled: Callable[[], bool] | None = None,
    *,
    seconds: float = READ_SECONDS,
) -> np.ndarray:
    """Samples ``[start, end)`` of ``src`` mixed to float32 mono, decoded ``seconds``
    at a time (only one block of all channels is ever in memory); fewer when the data
    ends early or fails part way (what decoded is kept), as :meth:`SoundSource.read`.

    Raises
    ------
    Cancelled
        When ``cancelled()`` turns true between two blocks.
    SoundError
        When the data cannot be decoded.
    """
    start = max(0, start)
    end = min(end, src.frames)
    out = np.empty(max(0, end - start), np.float32)
    step = max(1, int(seconds * src.rate))
    got = 0
    while got < len(out):
        if cancelled is not None and cancelled():
            raise Cancelled("recognition cancelled")
        want = min(step, len(out) - got)
        try:
            block = src.read(start + got, start + got + want)
        except SoundError:
            if got == 0:
                raise
            break  # as SoundSource.read: what decoded before the failure is kept
        out[got : got + len(block)] = as_mono(block)
        got += len(block)
        if len(block) < want:  # the data ends before the header says
            break
    return out[:got]
