"""``soundsync-tui fps TRACK RATE --keep-time|--keep-frames``.

``--keep-frames`` rewrites only the ``fps`` line (every event keeps its frame
number, so the sync with the sound moves); ``--keep-time`` also retimes every
event and mark to the frame at the same moment of the sound (rounded to whole
frames, refused when two events of a keytrack would share a frame; with
``--fractional``, not rounded).  Refused when the track is already at that rate.
"""

from __future__ import annotations

from soundsync_tui.commands import UsageError
from soundsync_tui.model.edits import ChangeFps, FramesCollide

from ._files import add_force, apply_and_save, number_arg, open_track, usage_value


def add_arguments(parser) -> None:
    """Declare the command's arguments."""
    parser.add_argument("track", metavar="TRACK")
    parser.add_argument("rate", metavar="RATE", help="frames per second, e.g. 24 or 30")
    add_force(parser)
    keep = parser.add_mutually_exclusive_group(required=True)
    keep.add_argument(
        "--keep-time",
        action="store_const",
        const="time",
        dest="keep",
        help="retime events to keep their moment in the sound",
    )
    keep.add_argument(
        "--keep-frames",
        action="store_const",
        const="frames",
        dest="keep",
        help="keep the frame numbers (the sync moves)",
    )
    parser.add_argument(
        "--fractional",
        action="store_true",
        help="with --keep-time: keep fractional frames instead of rounding to whole ones",
    )


def run(args) -> int:
    """Change the rate and save; 1 when it cannot be done."""
    from soundsync_tui.model.timing import check_fps

    track = open_track("fps", args.track)
    if track is None:
        return 1
    rate = usage_value(number_arg, args.rate, "RATE")
    try:
        check_fps(rate)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    if args.fractional and args.keep != "time":
        raise UsageError("--fractional goes with --keep-time (--keep-frames changes no frame)")
    return apply_and_save(
        "fps",
        track,
        lambda: ChangeFps(track, rate, args.keep, whole_frames=not args.fractional),
        force=args.force,
        hints={FramesCollide: "--fractional keeps fractional frames"},
    )
