"""``soundsync-tui export TRACK --format FORMAT [--keytrack NAME] [-o OUT]``.

Writes a track's keytracks (and marks) in another tool's format: Moho /
OpenToonz ``.dat``, Rhubarb TSV/JSON/XML, Papagayo ``.pgo``, Audacity labels,
TextGrid, per-frame weight curves (CSV, JSON).  The format is also told by
the output's extension.  Without ``-o`` the text goes to standard output.
Files are written atomically.  A format that holds one keytrack writes one
file per keytrack when there are several (``OUT`` becomes ``STEM.KEYTRACK.EXT``).
"""

from __future__ import annotations

import sys
from pathlib import Path

from soundsync_tui.interop import audacity, blender, moho, papagayo, rhubarb, textgrid, weights
from soundsync_tui.interop.cues import InteropError
from soundsync_tui.interop.formats import EXPORT_FORMATS, ONE_KEYTRACK, format_of
from soundsync_tui.interop.maps import NameMap
from soundsync_tui.interop.sheet import sheet_of
from soundsync_tui.model.save import atomic_write

from ._files import (
    FileProblem,
    add_force,
    fail,
    keyset_for,
    not_written,
    project_for,
    read_track_file,
    say,
)


def add_arguments(parser) -> None:
    """Declare the command's arguments."""
    parser.add_argument("track", metavar="TRACK")
    parser.add_argument("--format", choices=EXPORT_FORMATS, help="default: from -o's extension")
    parser.add_argument("--keytrack", action="append", metavar="NAME", help="default: all")
    parser.add_argument("-o", "--output", metavar="OUT", help="default: standard output")
    parser.add_argument(
        "--map", action="append", default=[], metavar="MAP",
        help="key -> name written: KEY=NAME pairs, a map file or a built-in map (repeatable)",
    )  # fmt: skip
    parser.add_argument("--rest", help="the rest shape's name (default X, or rest for .dat)")
    parser.add_argument(
        "--opentoonz", action="store_true", help=".dat with OpenToonz's lowercase names"
    )
    parser.add_argument("--keyset", metavar="F", help="the keyset file (default: found)")
    parser.add_argument(
        "--end", type=int, metavar="FRAME", help="last frame (default: the sound's)"
    )
    parser.add_argument(
        "--size", default="256x256", metavar="WxH", help="images: the picture size (256x256)"
    )
    parser.add_argument(
        "--view", choices=("mixed", "keyset"), default="mixed",
        help="images: the Mixed window (every keyset) or one keyset's pose (--keytrack)",
    )  # fmt: skip
    add_force(parser)


def _sound_end(track) -> int | None:
    """The sound's length in frames, when its file can be found and read."""
    if not track.sound:
        return None
    try:
        import soundfile

        path = project_for(track.path).sound_path(track.sound, track.path)
        info = soundfile.info(str(path))
    except Exception:  # no sound: the end comes from the events
        return None
    return int(info.frames * track.fps / info.samplerate)


def _keys(track, keyset, names) -> dict[str, list[str] | None]:
    out = {}
    for name in names:
        ks = keyset.sets.get(name) if keyset else None
        out[name] = [k.name for k in ks.keys] if ks else None
    return out


def _render(fmt, track, sheet, names, args, keys) -> list[tuple[str | None, str]]:
    """(keytrack or None, text) for each file to write."""
    rest = args.rest or ("rest" if fmt == "dat" else "X")
    if fmt in ONE_KEYTRACK:
        writer = {
            "tsv": lambda n: rhubarb.write_tsv(sheet, n, rest),
            "json": lambda n: rhubarb.write_json(sheet, n, rest),
            "xml": lambda n: rhubarb.write_xml(sheet, n, rest),
            "dat": lambda n: moho.write_dat(sheet, n, rest=rest, opentoonz=args.opentoonz),
            "labels": lambda n: audacity.write_labels(sheet, n),
        }[fmt]
        return [(n, writer(n)) for n in names]
    if fmt == "pgo":
        return [(None, papagayo.write_pgo(sheet, names))]
    if fmt == "textgrid":
        return [(None, textgrid.write_textgrid(sheet, names))]
    if fmt == "blender":
        return [(None, blender.write_script(track, names, sheet.end, keys))]
    if fmt == "csv":
        return [(None, weights.write_csv(track, names, sheet.end, keys))]
    return [(None, weights.write_json(track, names, sheet.end, keys))]


def _out_path(out: Path, keytrack: str | None, several: bool) -> Path:
    if not several or keytrack is None:
        return out
    return out.with_name(f"{out.stem}.{keytrack}{out.suffix}")


def _images(args, track) -> int:
    """The pose at every frame as PNG files ``OUT.0001.png`` ..."""
    from soundsync_tui.interop.image_sequence import file_name, render_sequence

    if args.output is None:
        return fail("export", "images need -o NAME (files NAME.0001.png ...)")
    try:
        w, _, h = args.size.partition("x")
        size = (int(w), int(h))
        if not (1 <= size[0] <= 4096 and 1 <= size[1] <= 4096):
            raise ValueError
    except ValueError:
        return fail("export", f"--size '{args.size}' is not WxH (1-4096 pixels a side)")
    keyset = keyset_for(track, args.keyset)
    if keyset is None:
        return fail("export", f"{track.path}: no keyset file found (give --keyset)")
    project = project_for(track.path)
    names = args.keytrack or [kt.name for kt in track.keytracks if kt.name in keyset.sets]
    if args.view == "keyset" and len(names) != 1:
        return fail("export", "--view keyset draws one keyset: name it with --keytrack")
    end = args.end if args.end is not None else _sound_end(track)
    if end is None:
        end = int(track.last_frame())

    def image_path(name):
        try:
            return project.image_path(name)
        except ValueError:
            return None

    stem = Path(args.output)
    count, path = 0, stem
    try:
        for frame, png in render_sequence(keyset, track, names, end, image_path, size):
            path = file_name(stem, frame)
            atomic_write(path, png, force=args.force)
            count += 1
    except InteropError as exc:
        return fail("export", str(exc))
    except OSError as exc:
        return fail("export", not_written(path, exc))
    first, last = file_name(stem, 0), file_name(stem, end)
    say(f"{track.path}: {count} images, {first} ... {last.name}")
    return 0


def run(args) -> int:
    """Export; 1 (nothing written) when the export cannot be made."""
    if args.format == "images":
        try:
            return _images(args, read_track_file(args.track))
        except FileProblem as exc:
            return fail("export", str(exc))
    try:
        fmt = format_of(args.output or "", args.format, EXPORT_FORMATS)
        track = read_track_file(args.track)
        names = args.keytrack or [kt.name for kt in track.keytracks]
        keyset = (
            keyset_for(track, args.keyset) if fmt in ("csv", "curves-json", "blender") else None
        )
        end = args.end if args.end is not None else _sound_end(track)
        sheet = sheet_of(track, names, end=end, name_map=NameMap(args.map))
        files = _render(fmt, track, sheet, names, args, _keys(track, keyset, names))
    except (InteropError, FileProblem, ValueError) as exc:
        return fail("export", str(exc))
    if args.output is None:
        if len(files) > 1:
            return fail("export", f"{len(files)} keytracks: give -o OUT to write one file each")
        sys.stdout.write(files[0][1])
        return 0
    written = []
    for keytrack, text in files:
        path = _out_path(Path(args.output), keytrack, len(files) > 1)
        try:
            atomic_write(path, text.encode("utf-8"), force=args.force)
        except OSError as exc:
            return fail("export", not_written(path, exc))
        written.append(str(path))
    say(f"{track.path}: exported to {', '.join(written)}")
    return 0
