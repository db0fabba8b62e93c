"""``soundsync-tui shift TRACK FRAMES [--from F] [--to F]``.

Shifts every event and mark with ``from <= frame <= to`` (default: all) by
``FRAMES`` (negative to move earlier), as one block.  Refused, with nothing
written (exit 1), when an event would land on or pass an event outside the
range (a shift never changes the order of a keytrack: the message says how
far it could go), before frame 0, or when there is nothing to shift.
"""

from __future__ import annotations

from soundsync_tui.commands import UsageError
from soundsync_tui.model.edits import ShiftRange

from ._files import add_force, apply_and_save, frame_arg, number_arg, open_track, usage_value


def add_arguments(parser) -> None:
    """Declare the command's arguments."""
    parser.add_argument("track", metavar="TRACK")
    parser.add_argument("frames", metavar="FRAMES", help="how many frames (negative: earlier)")
    parser.add_argument("--from", dest="start", metavar="F", help="first frame shifted")
    parser.add_argument("--to", dest="end", metavar="F", help="last frame shifted")
    add_force(parser)


def run(args) -> int:
    """Shift and save; 1 when the shift cannot be made."""
    track = open_track("shift", args.track)
    if track is None:
        return 1
    delta = usage_value(number_arg, args.frames, "FRAMES")
    start = None if args.start is None else usage_value(frame_arg, args.start, track.fps)
    end = None if args.end is None else usage_value(frame_arg, args.end, track.fps)
    if start is not None and end is not None and start > end:
        raise UsageError("--from must not be after --to")
    return apply_and_save(
        "shift", track, lambda: ShiftRange(track, delta, start, end, clamp=False), force=args.force
    )
