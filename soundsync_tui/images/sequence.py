"""Reference image sequences: ``name.N`` frames in the project's ``pix/``.

As in SoundSync's Reference window: the frames are loaded forward from a
chosen frame number until the sequence breaks (the next number is missing),
and the sequence is placed at a chosen start frame of the track.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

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
    if not name or "/" in name or "\\" in name or name in (".", "..") or "\x00" in name:
        raise ValueError(f"reference name {name!r} must be a plain file name")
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
