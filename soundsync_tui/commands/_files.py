"""Shared by the quick-edit commands: reading a file as keyset or track (by
content, with the editor's rule: :mod:`soundsync_tui.model.sniff`), finding its
project and keyset, parsing frames, saving, and printing text from files safely."""

from __future__ import annotations

import sys
from pathlib import Path

from soundsync_tui.commands import UsageError
from soundsync_tui.model import timing
from soundsync_tui.model.blockfile import Document
from soundsync_tui.model.blockparse import parse
from soundsync_tui.model.diagnostics import Diagnostic
from soundsync_tui.model.keyset import KeysetFile, read_keyset
from soundsync_tui.model.numbers import parse_number
from soundsync_tui.model.project import Project
from soundsync_tui.model.sniff import KEYSET, SOUND, TRACK, Sniffed, sniff_bytes, sniff_path
from soundsync_tui.model.text import shown, shown_lines
from soundsync_tui.model.track import TrackFile, read_track
from soundsync_tui.model.validate import find_keyset_for


class FileProblem(Exception):
    """A file that cannot be read at all (missing, a folder, unreadable)."""


def say(text: str, *, err: bool = False) -> None:
    """Print ``text`` with anything unprintable escaped (text from files); its
    own line breaks are kept, so a text that quotes a file name goes through
    :func:`~soundsync_tui.model.text.shown` first (a newline in a name is then
    shown as ``\\x0a``, not as a line of its own)."""
    stream = sys.stderr if err else sys.stdout
    print(shown_lines(text), file=stream)


def fail(command: str, message: str) -> int:
    """Print ``soundsync-tui COMMAND: error: MESSAGE`` on stderr, as one line
    (the message names files); return 1."""
    say(shown(f"soundsync-tui {command}: error: {message}"), err=True)
    return 1


def kind_of(data: bytes) -> str:
    """``"track"``, ``"keyset"``, ``"sound"`` or ``"other"`` for a file's bytes:
    the editor's rule (:func:`~soundsync_tui.model.sniff.sniff_bytes`), so the
    commands and the editor never disagree about a file."""
    return sniff_bytes(data).kind


def _sniffed(path) -> Sniffed:
    """What the file at ``path`` is (:class:`FileProblem` when it cannot be read)."""
    try:
        return sniff_path(path)
    except FileNotFoundError:
        raise FileProblem(f"{path}: no such file") from None
    except OSError as exc:
        raise FileProblem(f"{path}: cannot be read ({exc.strerror or exc})") from None


def _read_bytes(path) -> bytes:
    p = Path(path)
    try:
        return p.read_bytes()
    except IsADirectoryError:
        raise FileProblem(f"{path}: is a folder, not a file") from None
    except FileNotFoundError:
        raise FileProblem(f"{path}: no such file") from None
    except OSError as exc:
        raise FileProblem(f"{path}: cannot be read ({exc.strerror or exc})") from None


def _block_file(path) -> Sniffed:
    """What the file at ``path`` is, when it is a track or keyset file;
    :class:`FileProblem` (one line) for a sound or anything else."""
    found = _sniffed(path)
    if found.kind == SOUND:
        raise FileProblem(f"{path}: {found.reason}, not a track or keyset file")
    if found.kind not in (TRACK, KEYSET):
        raise FileProblem(f"{path}: {found.reason}")
    return found


def read_doc(path) -> Document:
    """Parse the track or keyset file at ``path``; :class:`FileProblem` when it
    cannot be read or is a sound or other file (so ``fmt --write`` never
    rewrites one)."""
    _block_file(path)
    return parse(_read_bytes(path), str(path))


def read_any(path, *, nogeom: bool = True) -> KeysetFile | TrackFile:
    """The file at ``path`` as a keyset or track file, recognised by content;
    :class:`FileProblem` (one line) for a sound or anything else."""
    found = _block_file(path)
    doc = parse(_read_bytes(path), str(path))
    if found.kind == KEYSET:
        return read_keyset(doc, nogeom=nogeom)
    return read_track(doc)


def read_track_file(path) -> TrackFile:
    """The track file at ``path`` (:class:`FileProblem` when it is not one)."""
    found = _sniffed(path)
    if found.kind in (KEYSET, SOUND):
        raise FileProblem(f"{path}: is {found.reason}, not a track file")
    if found.kind != TRACK:
        raise FileProblem(f"{path}: {found.reason}")
    return read_track(parse(_read_bytes(path), str(path)))


def project_for(path, explicit=None) -> Project:
    return Project.find(path, explicit)


def keyset_for(
    track: TrackFile, keyset_path=None, project: Project | None = None, *, nogeom: bool = True
) -> KeysetFile | None:
    """The keyset file given with ``--keyset``, else the one found beside the
    track or in its project (:func:`~soundsync_tui.model.validate.find_keyset_for`)."""
    if keyset_path is not None:
        doc = read_doc(keyset_path)
        return read_keyset(doc, nogeom=nogeom)
    if project is None:
        project = project_for(track.path)
    return find_keyset_for(track, project, nogeom=nogeom)


def frame_arg(text: str, fps: float) -> float:
    """A frame given on the command line: a number (``24``, ``12.5``), a timecode
    (``00:00:01:00``) or seconds (``1.5s``).  ``ValueError`` otherwise."""
    value = parse_number(text)
    if value is not None:
        return value
    return float(timing.parse_time(text, fps))


def number_arg(text: str, what: str) -> float:
    value = parse_number(text)
    if value is None:
        raise ValueError(f"{what} '{text}' is not a number")
    return value


def format_diagnostic(d: Diagnostic) -> str:
    return shown(str(d))


def open_track(command: str, path):
    """The track at ``path``, or ``None`` after printing why it cannot be edited."""
    try:
        return read_track_file(path)
    except FileProblem as exc:
        fail(command, str(exc))
        return None


def add_force(parser) -> None:
    """``--force``: replace a read-only track, or one you may not write."""
    parser.add_argument(
        "--force",
        action="store_true",
        help="save even over a read-only file or one you may not write",
    )


def apply_and_save(
    command: str, track: TrackFile, make_edit, *, force: bool = False, hints=None
) -> int:
    """Build the edit (``make_edit()``), apply it, save the track atomically and
    say what was done; 1 (nothing written) when the edit cannot be made or the
    file is read-only or not yours to write (unless ``force``).  ``hints`` maps
    kinds of :class:`~soundsync_tui.model.edits.EditError` to the option that
    gets past them, added to the message (the model names no flag)."""
    from soundsync_tui.model.edits import EditError
    from soundsync_tui.model.save import save

    try:
        edit = make_edit()
        edit.apply()
    except EditError as exc:
        hint = next((h for kind, h in (hints or {}).items() if isinstance(exc, kind)), None)
        return fail(command, f"{track.path}: {exc}" + (f"; {hint}" if hint else ""))
    try:
        save(track, force=force)
    except OSError as exc:
        return fail(command, not_written(track.path, exc))
    say(shown(f"{track.path}: {edit.label}"))
    return 0


def not_written(path, exc: OSError) -> str:
    """Why ``path`` was not written, for a command that has ``--force``: a save
    refused to protect a read-only file names that option (the model's message
    also names the editor's "save anyway")."""
    from soundsync_tui.model.save import SaveRefused

    if isinstance(exc, SaveRefused):
        return f"{exc.path}: {exc.reason}; --force to replace it"
    return f"{path}: cannot be written ({exc.strerror or exc})"


def usage_value(parse, *args):
    """Call ``parse(*args)``; a ``ValueError`` becomes a usage error (exit 2)."""
    try:
        return parse(*args)
    except ValueError as exc:
        raise UsageError(shown(str(exc))) from None
