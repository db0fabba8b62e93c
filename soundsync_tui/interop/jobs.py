"""Import and export as whole jobs: what the ``import``/``export`` commands and
the editor's Import…/Export… dialog both run (one home, no Textual).

:func:`import_file` reads a file and returns the one undoable edit (not
applied) that writes it into a track; :func:`export_files` returns the files
an export writes, as ``(path, bytes)`` (or one text for standard output);
:func:`write_files` writes them atomically.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from ..model.save import atomic_write
from ..model.text import shown
from . import audacity, blender, moho, papagayo, rhubarb, textgrid, weights
from .convert import as_name, import_edit
from .cues import InteropError, in_seconds
from .formats import EXPORT_FORMATS, IMPORT_FORMATS, ONE_KEYTRACK, format_of, read
from .maps import NameMap
from .sheet import sheet_of


@dataclass
class ImportRequest:
    """What to import: ``path`` (format by name or extension) into ``keytrack``
    (None: chosen from the file and the track), names through ``maps``."""

    path: str
    format: str | None = None
    keytrack: str | None = None
    maps: list[str] = field(default_factory=list)
    drop_unmapped: bool = False
    marks: bool = True
    fps: float | None = None  # the rate of a .dat (which stores none)
    pgo_base: int = 0


def targets_for(cues, track, keysets, wanted: str | None) -> dict[str, str]:
    """The source's track name -> the keytrack it goes to."""
    names = list(cues.tracks)
    if wanted:
        if len(names) > 1:
            raise InteropError(
                f"the file holds {len(names)} tracks ({', '.join(shown(n) for n in names)}): "
                "a keytrack name picks one; leave it out to import each under its own name"
            )
        return {n: wanted for n in names}
    if len(names) > 1:
        return {n: as_name(n) for n in names}
    if not names:
        return {}
    if cues.named and (track.keytrack(as_name(names[0])) is not None or not track.keytracks):
        return {names[0]: as_name(names[0])}
    if len(track.keytracks) == 1:
        return {names[0]: track.keytracks[0].name}
    sets = [s.name for s in keysets.sets.values() if s.kind == "keyset"] if keysets else []
    if not track.keytracks and len(sets) == 1:
        return {names[0]: sets[0]}
    raise InteropError("name the keytrack to write (--keytrack)")


def import_file(track, request: ImportRequest, keysets=None):
    """``(edit, notes)``: the edit (not applied) that imports ``request`` into
    ``track``; :class:`InteropError` when it cannot (nothing is changed)."""
    fmt = format_of(request.path, request.format, IMPORT_FORMATS)
    cues = read(request.path, fmt, pgo_base=request.pgo_base)
    targets = targets_for(cues, track, keysets, request.keytrack)
    keys = {}
    for kt in set(targets.values()):
        ks = keysets.sets.get(kt) if keysets else None
        keys[kt] = {k.name for k in ks.keys} if ks else None
    source_fps = cues.fps or (request.fps if fmt == "dat" else None)
    if cues.unit == "frames" and source_fps and source_fps != track.fps:
        cues = in_seconds(cues, source_fps)  # retimed to the track's rate
    return import_edit(
        track, cues, track.fps, targets, NameMap(request.maps), keys,
        drop_unmapped=request.drop_unmapped, marks=request.marks,
        source=f"import {Path(request.path).name}",
    )  # fmt: skip


@dataclass
class ExportRequest:
    """What to export: ``format`` (None: from ``output``'s extension) of the
    ``keytracks`` (None: all) to ``output`` (None: one text, for stdout)."""

    format: str | None = None
    output: str | None = None
    keytracks: list[str] | None = None
    maps: list[str] = field(default_factory=list)
    rest: str | None = None
    opentoonz: bool = False
    end: int | None = None  # the last frame (default: the sound's, else the events')
    force: bool = False  # replace read-only files


def sound_end(track, project) -> int | None:
    """The sound's length in frames, when its file can be found and read."""
    if not track.sound:
        return None
    try:
        import soundfile

        info = soundfile.info(str(project.sound_path(track.sound, track.path)))
    except Exception:  # no sound: the end comes from the events
        return None
    return int(info.frames * track.fps / info.samplerate)


def _keys(keysets, names) -> dict[str, list[str] | None]:
    out = {}
    for name in names:
        ks = keysets.sets.get(name) if keysets else None
        out[name] = [k.name for k in ks.keys] if ks else None
    return out


def _out_path(out: Path, keytrack: str | None, several: bool) -> Path:
    if not several or keytrack is None:
        return out
    return out.with_name(f"{out.stem}.{keytrack}{out.suffix}")


def export_files(track, request: ExportRequest, keysets=None, project=None):
    """``(format, [(path or None, text)])``: the files the export writes."""
    fmt = format_of(request.output or "", request.format, EXPORT_FORMATS)
    if fmt == "images":
        raise InteropError("an image sequence is written by export_images")
    names = request.keytracks or [kt.name for kt in track.keytracks]
    end = request.end if request.end is not None else sound_end(track, project)
    sheet = sheet_of(track, names, end=end, name_map=NameMap(request.maps))
    keys = _keys(keysets, names)
    rest = request.rest or ("rest" if fmt == "dat" else "X")
    if fmt in ONE_KEYTRACK:
        writer = {
            "tsv": lambda n: rhubarb.write_tsv(sheet, n, rest),
            "json": lambda n: rhubarb.write_json(sheet, n, rest),
            "xml": lambda n: rhubarb.write_xml(sheet, n, rest),
            "dat": lambda n: moho.write_dat(sheet, n, rest=rest, opentoonz=request.opentoonz),
            "labels": lambda n: audacity.write_labels(sheet, n),
        }[fmt]
        texts = [(n, writer(n)) for n in names]
    elif fmt == "pgo":
        texts = [(None, papagayo.write_pgo(sheet, names))]
    elif fmt == "textgrid":
        texts = [(None, textgrid.write_textgrid(sheet, names))]
    elif fmt == "blender":
        texts = [(None, blender.write_script(track, names, sheet.end, keys))]
    elif fmt == "csv":
        texts = [(None, weights.write_csv(track, names, sheet.end, keys))]
    else:
        texts = [(None, weights.write_json(track, names, sheet.end, keys))]
    if request.output is None:
        return fmt, [(None, text) for _, text in texts]
    out = Path(request.output)
    several = len(texts) > 1
    return fmt, [(_out_path(out, kt, several), text) for kt, text in texts]


def write_files(files, *, force: bool = False) -> list[str]:
    """Write each ``(path, text)`` atomically; the paths written."""
    written = []
    for path, text in files:
        atomic_write(path, text.encode("utf-8"), force=force)
        written.append(str(path))
    return written


def export_images(track, request: ExportRequest, keysets, project, size, view: str):
    """Write the pose at every frame as ``OUTPUT.0001.png`` ...; ``(count, first, last)``."""
    from .image_sequence import file_name, render_sequence

    if request.output is None:
        raise InteropError("images need an output name (files NAME.0001.png ...)")
    if keysets is None:
        raise InteropError(f"{track.path}: no keyset file found (give --keyset)")
    names = request.keytracks or [kt.name for kt in track.keytracks if kt.name in keysets.sets]
    if view == "keyset" and len(names) != 1:
        raise InteropError("the Keyset view draws one keyset: name its keytrack")
    end = request.end if request.end is not None else sound_end(track, project)
    if end is None:
        end = int(track.last_frame())

    def image_path(name):
        try:
            return project.image_path(name)
        except ValueError:
            return None

    stem = Path(request.output)
    count = 0
    for frame, png in render_sequence(keysets, track, names, end, image_path, size):
        atomic_write(file_name(stem, frame), png, force=request.force)
        count += 1
    return count, file_name(stem, 0), file_name(stem, end)
