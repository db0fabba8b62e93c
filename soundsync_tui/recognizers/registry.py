"""Finding recognizers: the entry-point group ``soundsync_tui.recognizers``.

The built-in recognizers are found the same way as third-party plug-ins.  Names
are listed without importing anything; a recognizer's spec (settings, targets)
is read from its ``<name>.config`` without running its code; a plug-in that
fails to import, or raises while it runs, is reported and isolated.
"""

from __future__ import annotations

import importlib.resources
import inspect
import traceback
from collections.abc import Iterable
from importlib.metadata import EntryPoint, entry_points
from pathlib import Path

from .base import Cancelled, Recognizer, RecognizerError, Result, Spec
from .config import ConfigError, parse_config

GROUP = "soundsync_tui.recognizers"


class UnknownRecognizer(RecognizerError):
    """No recognizer of that name is installed."""


class RecognizerFailed(RecognizerError):
    """A plug-in failed to load or raised an unexpected error while running."""


class Registry:
    """The installed recognizers.

    Parameters
    ----------
    eps : iterable of EntryPoint, optional
        The entry points to use (default: the installed ``soundsync_tui.recognizers``).
    """

    def __init__(self, eps: Iterable[EntryPoint] | None = None) -> None:
        found = entry_points(group=GROUP) if eps is None else eps
        self._eps: dict[str, EntryPoint] = {}
        for ep in found:
            self._eps.setdefault(ep.name, ep)
        self._specs: dict[str, Spec] = {}
        self._loaded: dict[str, Recognizer] = {}

    def names(self) -> list[str]:
        """Installed recognizer names, sorted (nothing is imported)."""
        return sorted(self._eps)

    def __contains__(self, name: str) -> bool:
        return name in self._eps

    def _entry(self, name: str) -> EntryPoint:
        ep = self._eps.get(name)
        if ep is None:
            installed = ", ".join(self.names()) or "none"
            raise UnknownRecognizer(f"no recognizer named {name!r} (installed: {installed})")
        return ep

    @staticmethod
    def _package(ep: EntryPoint) -> str:
        """The package holding an entry point's module (its files sit beside it)."""
        module = ep.value.split(":")[0].strip()
        return module.rpartition(".")[0] or module

    def resource_path(self, name: str, filename: str) -> Path | None:
        """A file shipped beside recognizer ``name``'s module (a target's standard
        image, named in its ``.config``), found without importing the recognizer's
        module (only its package, as for reading the ``.config``).

        Parameters
        ----------
        name : str
            An installed recognizer.
        filename : str
            A plain file name: no folders, no ``..``.

        Returns
        -------
        Path or None
            The file, or None when the name is not a plain file name, the package
            cannot be found, or no such file is there (or it is not on disk, as in
            a zipped install).

        Raises
        ------
        UnknownRecognizer
        """
        ep = self._entry(name)
        if not filename or "/" in filename or "\\" in filename or filename in (".", ".."):
            return None
        try:
            path = Path(str(importlib.resources.files(self._package(ep)) / filename))
        except Exception:  # a broken plug-in must not crash us
            return None
        return path if path.is_file() else None

    def spec(self, name: str) -> Spec:
        """Settings and targets of ``name``, from its ``.config`` file.

        Raises
        ------
        UnknownRecognizer, RecognizerFailed
        """
        if name not in self._specs:
            ep = self._entry(name)
            module = ep.value.split(":")[0]
            try:
                res = importlib.resources.files(self._package(ep)) / f"{name}.config"
                text = res.read_text(encoding="utf-8")
            except Exception as exc:  # a broken plug-in must not crash us
                raise RecognizerFailed(
                    f"recognizer {name!r}: cannot read {name}.config beside {module}: {exc}"
                ) from exc
            try:
                spec = parse_config(text, str(res))
            except ConfigError as exc:
                raise RecognizerFailed(f"recognizer {name!r}: {exc}") from exc
            if spec.name != name:
                raise RecognizerFailed(
                    f"recognizer {name!r}: its {name}.config declares {spec.name!r}"
                )
            self._specs[name] = spec
        return self._specs[name]

    def load(self, name: str) -> Recognizer:
        """Import and instantiate recognizer ``name``.

        Raises
        ------
        UnknownRecognizer
            Naming the installed recognizers.
        RecognizerFailed
            When the plug-in cannot be imported or is not a recognizer.
        """
        if name in self._loaded:
            return self._loaded[name]
        ep = self._entry(name)
        spec = self.spec(name)
        try:
            cls = ep.load()
        except Exception as exc:
            raise RecognizerFailed(
                f"recognizer {name!r} failed to import ({ep.value}): {exc!r}"
            ) from exc
        if not (isinstance(cls, type) and issubclass(cls, Recognizer)):
            raise RecognizerFailed(f"recognizer {name!r}: {ep.value} is not a Recognizer class")
        try:
            instance = cls(spec)
        except Exception as exc:
            raise RecognizerFailed(f"recognizer {name!r} failed to start: {exc!r}") from exc
        self._loaded[name] = instance
        return instance


def run_isolated(
    recognizer: Recognizer,
    samples,
    rate,
    fps,
    settings=None,
    progress=None,
    cancel=None,
    *,
    text=None,
    reference=None,
) -> Result:
    """Run ``recognizer.analyse``; an unexpected exception becomes ``RecognizerFailed``
    naming the recognizer and the place it raised, so a broken plug-in cannot take the
    caller down.  ``reference`` (the whole sound's loudest frame RMS, for a run over
    part of it) is passed on unless the plug-in overrides ``analyse`` without it."""
    extra = (
        {"reference": reference} if reference is not None and _takes_reference(recognizer) else {}
    )
    try:
        return recognizer.analyse(
            samples, rate, fps, settings, progress, cancel, text=text, **extra
        )
    except (RecognizerError, Cancelled):
        raise
    except Exception as exc:
        where = traceback.extract_tb(exc.__traceback__)[-1]
        raise RecognizerFailed(
            f"recognizer {recognizer.spec.name!r} raised {exc!r} at {where.filename}:{where.lineno}"
        ) from exc


def _takes_reference(recognizer: Recognizer) -> bool:
    """Whether ``recognizer.analyse`` accepts ``reference=`` (a plug-in written
    before it existed may override ``analyse`` without it)."""
    analyse = getattr(type(recognizer), "analyse", None)
    if analyse is Recognizer.analyse:
        return True
    try:
        params = inspect.signature(recognizer.analyse).parameters.values()
    except (TypeError, ValueError):
        return False
    return any(p.name == "reference" or p.kind is p.VAR_KEYWORD for p in params)


_default: Registry | None = None


def default_registry() -> Registry:
    """The registry of installed recognizers (made once per process)."""
    global _default
    if _default is None:
        _default = Registry()
    return _default
