"""Reference image sequences: ``name.N`` frames in the project's ``pix/``.

As in SoundSync's Reference window: the frames are loaded forward from a
chosen frame number until the sequence breaks (the next number is missing),
and the sequence is placed at a chosen start frame of the track.

:func:`parse_reference` reads what the animator types to choose one
(``NAME [FIRST [START]]``); :func:`find_sequence` collects its images.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from soundsync_tui.model.text import shown

MAX_FRAMES = 100_000
"""Longest sequence followed (a bound, not a limit a project should meet)."""


@dataclass(frozen=True)
class ReferenceSequence:
    """An image sequence placed on the track.

    Attributes
    ----------
    name : str
        The base name (``ref`` for ``ref.1``, ``ref.2`` ...).
    first : int
        The first image's number.
    start : float
        The track frame at which the first image shows.
    paths : tuple of Path
        The images, in order.
    """

    name: str
    first: int
    start: float
    paths: tuple[Path, ...]

    def __len__(self) -> int:
        return len(self.paths)

    def index_at(self, frame: float) -> int | None:
        """Index into :attr:`paths` shown at a track frame, or None outside."""
        i = math.floor(frame - self.start + 1e-9)
        if 0 <= i < len(self.paths):
            return i
        return None

    def path_at(self, frame: float) -> Path | None:
        """The image shown at a track frame, or None outside the sequence."""
        i = self.index_at(frame)
        return None if i is None else self.paths[i]

    @property
    def end(self) -> float:
        """The first track frame after the sequence."""
        return self.start + len(self.paths)


def find_sequence(
    folder: str | Path, name: str, first: int = 1, start: float | None = None
) -> ReferenceSequence:
    """Collect ``name.first``, ``name.first+1`` ... from ``folder`` until one is missing.

    Parameters
    ----------
    folder : str or Path
        The project's ``pix/`` folder.
    name : str
        Base name; must not contain a path separator.
    first : int
        The number to start from.
    start : float, optional
        Track frame of the first image (default: ``first``).

    Raises
    ------
    ValueError
        When ``name`` would leave the folder.
    """
    check_name(name)
    folder = Path(folder)
    paths = []
    n = first
    while len(paths) < MAX_FRAMES:
        path = folder / f"{name}.{n}"
        if not path.is_file():
            break
        paths.append(path)
        n += 1
    return ReferenceSequence(name, first, float(first if start is None else start), tuple(paths))


def check_name(name: str) -> None:
    """Raise ``ValueError`` unless ``name`` is a plain file name (it cannot leave ``pix/``)."""
    if not name or "/" in name or "\\" in name or name in (".", "..") or "\x00" in name:
        raise ValueError(f"reference name '{shown(name)}' must be a plain file name")


REFERENCE_USAGE = "NAME [FIRST [START]]"
"""What the reference prompt reads (see :func:`parse_reference`)."""


@dataclass(frozen=True)
class ReferenceRequest:
    """A reference sequence asked for: ``pix/name.first`` ... shown from ``start``."""

    name: str
    first: int
    start: float

    def message(self, found: int) -> str:
        """What to tell the animator once ``found`` images were collected."""
        name = shown(self.name)
        if found:
            return f"reference {name}: {found} images from frame {self.start:g}"
        return f"no pix/{name}.{self.first}"


def parse_reference(text: str, playhead: float) -> ReferenceRequest | None:
    """Read ``NAME [FIRST [START]]``: the images ``pix/NAME.FIRST``,
    ``NAME.FIRST+1`` ... with the first shown at track frame ``START``.

    Parameters
    ----------
    text : str
        What was typed; words are separated by spaces or tabs.
    playhead : float
        ``START`` when it is not given (``FIRST`` defaults to 1).

    Returns
    -------
    ReferenceRequest or None
        None for an empty text: no reference.

    Raises
    ------
    ValueError
        With a message for a person: too many words, a name that is not a
        plain file name, a ``FIRST`` that is not a whole number 0 or more, a
        ``START`` that is not a finite number.
    """
    words = text.replace("\t", " ").split(" ")
    words = [w for w in words if w]
    if not words:
        return None
    if len(words) > 3:
        raise ValueError(f"reference: {len(words)} words; expected {REFERENCE_USAGE}")
    name = words[0]
    check_name(name)
    first = 1
    if len(words) > 1:
        if not (words[1].isascii() and words[1].isdigit()):
            raise ValueError(
                f"reference FIRST must be a whole number 0 or more, not '{shown(words[1])}'"
            )
        first = int(words[1])
    start = float(playhead)
    if len(words) > 2:
        try:
            start = float(words[2]) if words[2].isascii() else math.nan
        except ValueError:
            start = math.nan
        if not math.isfinite(start):
            raise ValueError(f"reference START must be a frame number, not '{shown(words[2])}'")
    return ReferenceRequest(name, first, start)
