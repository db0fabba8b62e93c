"""``soundsync-tui mark add TRACK FRAME CHAR`` and ``mark rm TRACK FRAME``.

``add`` puts a one-character mark on a frame (the marktrack is created when
absent); ``rm`` removes every mark on that frame.  Frames are numbers,
timecodes or seconds (``1.5s``).  Written atomically; only those lines change.
"""

from __future__ import annotations

from soundsync_tui.commands import UsageError
from soundsync_tui.model.edits import DeleteMarks, InsertMark
from soundsync_tui.model.text import mark_problem

from ._files import apply_and_save, fail, frame_arg, open_track, usage_value


def add_arguments(parser) -> None:
    """Declare the sub-actions and their arguments."""
    sub = parser.add_subparsers(dest="action", required=True, metavar="add|rm")
    add = sub.add_parser("add", help="add a mark")
    add.add_argument("track", metavar="TRACK")
    add.add_argument("frame", metavar="FRAME")
    add.add_argument("char", metavar="CHAR", help="one printable character")
    rm = sub.add_parser("rm", help="remove the marks on a frame")
    rm.add_argument("track", metavar="TRACK")
    rm.add_argument("frame", metavar="FRAME")


def run(args) -> int:
    """Make the edit and save; 1 when it cannot be made."""
    command = f"mark {args.action}"
    track = open_track(command, args.track)
    if track is None:
        return 1
    frame = usage_value(frame_arg, args.frame, track.fps)
    if args.action == "add":
        problem = mark_problem(args.char)
        if problem:
            raise UsageError(problem)
        return apply_and_save(command, track, lambda: InsertMark(track, frame, args.char))
    marks = track.marks_at(frame)
    if not marks:
        return fail(command, f"{args.track}: no mark on frame {args.frame}")
    return apply_and_save(command, track, lambda: DeleteMarks(track, marks))
