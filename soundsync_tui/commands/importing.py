"""``soundsync-tui import FILE --to TRACK [--keytrack NAME] [--map ...] [--fps N]``.

Reads another tool's lip-sync file (Rhubarb TSV/JSON/XML, Moho/OpenToonz
``.dat``, Papagayo ``.pgo``, Audacity labels, Praat TextGrid) into a track's
keytrack (and its marks): in the imported span the events are replaced, as
one edit; nothing is written when a name maps to no key (every such name is
listed) or the file cannot be read (``FILE:LINE: message``).
"""

from __future__ import annotations

from pathlib import Path

from soundsync_tui.interop.convert import as_name, import_edit
from soundsync_tui.interop.cues import InteropError, in_seconds
from soundsync_tui.interop.formats import IMPORT_FORMATS, format_of, read
from soundsync_tui.interop.maps import NameMap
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


def _targets(cues, track, keyset, wanted: str | None) -> dict[str, str]:
    names = list(cues.tracks)
    if wanted:
        if len(names) > 1:
            raise InteropError(
                f"the file holds {len(names)} tracks ({', '.join(names)}): "
                "--keytrack names one keytrack; leave it out to import each under its own name"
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
    sets = [s.name for s in keyset.sets.values() if s.kind == "keyset"] if keyset else []
    if not track.keytracks and len(sets) == 1:
        return {names[0]: sets[0]}
    raise InteropError("name the keytrack to write with --keytrack")


def run(args) -> int:
    """Import and save; 1 (nothing written) when the import cannot be made."""
    from soundsync_tui.model.edits import EditError

    target = Path(args.to)
    try:
        fmt = format_of(args.file, args.format, IMPORT_FORMATS)
        cues = read(args.file, fmt, pgo_base=args.pgo_base)
        if target.exists():
            track = read_track_file(target)
        else:
            fps = args.fps or cues.fps or timing.DEFAULT_FPS
            track = new_track(timing.check_fps(fps), path=str(target))
        keyset = keyset_for(track, args.keyset)
        targets = _targets(cues, track, keyset, args.keytrack)
        keys = {}
        for kt in set(targets.values()):
            ks = keyset.sets.get(kt) if keyset else None
            keys[kt] = {k.name for k in ks.keys} if ks else None
        source_fps = cues.fps or (args.fps if fmt == "dat" else None)
        if cues.unit == "frames" and source_fps and source_fps != track.fps:
            cues = in_seconds(cues, source_fps)  # retimed to the track's rate
        edit, notes = import_edit(
            track, cues, track.fps, targets, NameMap(args.map), keys,
            drop_unmapped=args.drop_unmapped, marks=not args.no_marks,
            source=f"import {Path(args.file).name}",
        )  # fmt: skip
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
