"""The project folder (FORMAT-NOTES §13): where wire, image and sound names resolve.

An Alias project is a folder with subfolders; it is ``--project`` when given,
else the first folder, walking up from the opened file, that has ``pix/`` or
``wire/``, else the opened file's own folder.  Names written in files never
leave their folder.
"""

from __future__ import annotations

from pathlib import Path

from .names import name_problem
from .sniff import KEYSET, sniff_path


class NameEscapes(ValueError):
    """A file name from a file that would leave its project folder."""


class Project:
    def __init__(self, root: Path):
        self.root = Path(root)

    def __repr__(self) -> str:
        return f"Project({str(self.root)!r})"

    @classmethod
    def find(cls, start, explicit=None) -> Project:
        """The project of the file or folder ``start``.

        Parameters
        ----------
        start : str or Path
            The opened file (or a folder).
        explicit : str or Path, optional
            ``--project``: used as it is (the user's own choice).

        Returns
        -------
        Project
            ``explicit``, else the first folder from ``start`` upwards that
            has ``pix/`` or ``wire/``, else the folder of ``start``.
        """
        if explicit is not None:
            return cls(Path(explicit).resolve())
        start = Path(start).resolve()
        folder = start if start.is_dir() else start.parent
        for candidate in (folder, *folder.parents):
            if (candidate / "pix").is_dir() or (candidate / "wire").is_dir():
                return cls(candidate)
        return cls(folder)

    @staticmethod
    def _inside(folder: Path, name: str) -> Path:
        problem = name_problem(name)
        if problem:
            raise NameEscapes(problem)
        return folder / name

    @property
    def pix(self) -> Path:
        return self.root / "pix"

    def image_path(self, name: str) -> Path:
        return self._inside(self.pix, name)

    def wire_path(self, name: str) -> Path:
        return self._inside(self.root / "wire", name)

    def sound_path(self, name: str, track_path=None) -> Path:
        """Next to the track file, then in the project's ``sound/`` folder.  Returns
        the first that exists, else the one next to the track."""
        candidates = []
        if track_path is not None:
            candidates.append(self._inside(Path(track_path).resolve().parent, name))
        candidates.append(self._inside(self.root / "sound", name))
        for path in candidates:
            if is_file(path):
                return path
        return candidates[0]

    def keyset_candidates(self, near=None) -> list[Path]:
        """Keyset files beside ``near`` and in the project folder, by content
        (:func:`~.sniff.sniff_path`): ``*.keyset`` and ``*.ks`` first, then the
        other files that read as keysets."""
        folders = []
        if near is not None:
            folders.append(Path(near).resolve().parent)
        folders.append(self.root)
        seen: set[Path] = set()
        first: list[Path] = []
        rest: list[Path] = []
        for folder in folders:
            try:
                entries = sorted(folder.iterdir())
            except OSError:
                continue
            for p in entries:
                if p in seen or not is_file(p):
                    continue
                seen.add(p)
                if not _is_keyset(p):
                    continue
                (first if p.suffix in (".keyset", ".ks") else rest).append(p)
        return first + rest


def is_file(path: Path) -> bool:
    """Whether ``path`` is a file; ``False`` for names the system refuses
    (too long, a NUL byte, no permission) instead of an exception."""
    try:
        return path.is_file()
    except (OSError, ValueError):
        return False


def _is_keyset(path: Path) -> bool:
    try:
        return sniff_path(path).kind == KEYSET
    except (OSError, ValueError):
        return False
