"""``soundsync-tui import FILE --to TRACK [--keytrack NAME] [--map ...] [--fps N]``.

Reads another tool's lip-sync file (Rhubarb TSV/JSON/XML, Moho/OpenToonz
``.dat``, Papagayo ``.pgo``, Audacity labels, Praat TextGrid) into a track's
keytrack (and its marks): in the imported span the events are replaced, as
one edit; nothing is written when a name maps to no key (every such name is
listed) or the file cannot be read (``FILE:LINE: message``).  The work is
:func:`soundsync_tui.interop.jobs.import_file`, which the editor's Import…
dialog runs too.
"""

from __future__ import annotations

from pathlib import Path

from soundsync_tui.interop.cues import InteropError
from soundsync_tui.interop.formats import IMPORT_FORMATS, format_of, read
from soundsync_tui.interop.jobs import ImportRequest, import_file
from soundsync_tui.model import timing
from soundsync_tui.model.save import save
from soundsync_tui.model.track import new_track

from ._files import FileProblem, add_force, fail, keyset_for, not_written, read_track_file, say


def add_arguments(parser) -> None:
    """Declare the command's arguments."""
    parser.add_argument("file", metavar="FILE", help="the file to import")
    parser.add_argument("--to", required=True, metavar="TRACK", help="the track (made if absent)")
    parser.add_argument("--keytrack", metavar="NAME", help="the keytrack written")
    parser.add_argument("--format", choices=IMPORT_FORMATS, help="default: from the extension")
    parser.add_argument(
        "--map",
        action="append",
        default=[],
        metavar="MAP",
        help="NAME=KEY,... pairs, a map file, or a built-in map (rhubarb:preston, "
        "preston:rhubarb, arpabet:rhubarb, arpabet:preston); repeatable, applied in order",
    )
    parser.add_argument("--drop-unmapped", action="store_true", help="leave out unmapped cues")
    parser.add_argument("--fps", type=float, help="frame rate of a new track and of a .dat file")
    parser.add_argument("--keyset", metavar="F", help="the keyset file (default: found)")
    parser.add_argument("--no-marks", action="store_true", help="do not import words as marks")
    add_force(parser)
    parser.add_argument(
        "--pgo-base", type=int, choices=(0, 1), default=0,
        help="first frame number of a .pgo (Papagayo writes 0; openfacefx writes 1)",
    )  # fmt: skip


def run(args) -> int:
    """Import and save; 1 (nothing written) when the import cannot be made."""
    from soundsync_tui.model.edits import EditError

    target = Path(args.to)
    request = ImportRequest(
        args.file, args.format, args.keytrack, list(args.map), args.drop_unmapped,
        not args.no_marks, args.fps, args.pgo_base,
    )  # fmt: skip
    try:
        if target.exists():
            track = read_track_file(target)
        else:
            fps = args.fps
            if fps is None:  # a new track takes a Papagayo file's own rate
                fmt = format_of(args.file, args.format, IMPORT_FORMATS)
                fps = read(args.file, fmt, pgo_base=args.pgo_base).fps
            track = new_track(timing.check_fps(fps or timing.DEFAULT_FPS), path=str(target))
        keyset = keyset_for(track, args.keyset)
        edit, notes = import_file(track, request, keyset)
        edit.apply()
    except (InteropError, FileProblem, EditError, ValueError) as exc:
        return fail("import", str(exc))
    try:
        save(track, force=args.force)
    except OSError as exc:
        return fail("import", not_written(track.path, exc))
    for note in notes:
        say(f"soundsync-tui import: note: {note}", err=True)
    say(f"{track.path}: {edit.label}")
    return 0
