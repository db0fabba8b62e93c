"""``soundsync-tui export TRACK --format FORMAT [--keytrack NAME] [-o OUT]``.

Writes a track's keytracks (and marks) in another tool's format: Moho /
OpenToonz ``.dat``, Rhubarb TSV/JSON/XML, Papagayo ``.pgo``, Audacity labels,
TextGrid, per-frame weight curves (CSV, JSON), a Blender script, an image
sequence.  The format is also told by the output's extension.  Without ``-o``
the text goes to standard output.  Files are written atomically.  A format
that holds one keytrack writes one file per keytrack when there are several
(``OUT`` becomes ``STEM.KEYTRACK.EXT``).  The work is
:mod:`soundsync_tui.interop.jobs`, which the editor's Export… dialog runs too.
"""

from __future__ import annotations

import sys

from soundsync_tui.interop.cues import InteropError
from soundsync_tui.interop.formats import EXPORT_FORMATS
from soundsync_tui.interop.jobs import ExportRequest, export_files, export_images, write_files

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


def _size(text: str) -> tuple[int, int]:
    w, _, h = text.partition("x")
    size = (int(w), int(h))
    if not (1 <= size[0] <= 4096 and 1 <= size[1] <= 4096):
        raise ValueError
    return size


def run(args) -> int:
    """Export; 1 (nothing written) when the export cannot be made."""
    request = ExportRequest(
        args.format, args.output, args.keytrack, list(args.map), args.rest, args.opentoonz,
        args.end, args.force,
    )  # fmt: skip
    try:
        track = read_track_file(args.track)
        project = project_for(track.path)
        if args.format == "images":
            try:
                size = _size(args.size)
            except ValueError:
                return fail("export", f"--size '{args.size}' is not WxH (1-4096 pixels a side)")
            keyset = keyset_for(track, args.keyset)
            count, first, last = export_images(track, request, keyset, project, size, args.view)
            say(f"{track.path}: {count} images, {first} ... {last.name}")
            return 0
        keyset = keyset_for(track, args.keyset)
        fmt, files = export_files(track, request, keyset, project)
    except (InteropError, FileProblem, ValueError) as exc:
        return fail("export", str(exc))
    except OSError as exc:
        return fail("export", not_written(args.output, exc))
    if args.output is None:
        if len(files) > 1:
            return fail("export", f"{len(files)} keytracks: give -o OUT to write one file each")
        sys.stdout.write(files[0][1])
        return 0
    try:
        written = write_files(files, force=args.force)
    except OSError as exc:
        return fail("export", not_written(getattr(exc, "filename", None) or args.output, exc))
    say(f"{track.path}: exported to {', '.join(written)}")
    return 0
