"""``soundsync-tui event add|rm|move TRACK KEYTRACK FRAME ...``: one event.

- ``event add TRACK KEYTRACK FRAME KEY [SMOOTH] [VALUE]`` (smooth ``flat`` and
  value ``1.0`` by default; an event already on that frame is replaced; the
  keytrack is created when absent).  When a keyset file is found (``--keyset``,
  beside the track or in its project) the key must be in the keytrack's keyset.
- ``event rm TRACK KEYTRACK FRAME``
- ``event move TRACK KEYTRACK FRAME NEWFRAME``

Frames are numbers, timecodes ``HH:MM:SS:FF`` or seconds ``1.5s``.  The file
is written atomically; only the event's line changes (a new keytrack adds its
block).  Exit 1 when the edit cannot be made, 2 on bad usage.
"""

from __future__ import annotations

from soundsync_tui.commands import UsageError
from soundsync_tui.model.edits import DeleteEvents, InsertEvent, MoveEvents
from soundsync_tui.model.track import SMOOTH_TYPES

from ._files import (
    FileProblem,
    apply_and_save,
    fail,
    frame_arg,
    keyset_for,
    number_arg,
    open_track,
    usage_value,
)


def add_arguments(parser) -> None:
    """Declare the sub-actions and their arguments."""
    sub = parser.add_subparsers(dest="action", required=True, metavar="add|rm|move")
    add = sub.add_parser("add", help="add (or replace) an event")
    add.add_argument("track", metavar="TRACK")
    add.add_argument("keytrack", metavar="KEYTRACK")
    add.add_argument("frame", metavar="FRAME")
    add.add_argument("key", metavar="KEY")
    add.add_argument(
        "smooth",
        metavar="SMOOTH",
        nargs="?",
        default="flat",
        help="flat (default), linear or smooth",
    )
    add.add_argument(
        "value",
        metavar="VALUE",
        nargs="?",
        default="1.0",
        help="the key's weight at the event (default 1.0)",
    )
    add.add_argument("--keyset", metavar="F", help="check the key against this keyset file")
    add.add_argument("--project", metavar="DIR", help="the project folder")
    rm = sub.add_parser("rm", help="remove the event on a frame")
    move = sub.add_parser("move", help="move the event on a frame to another frame")
    for p in (rm, move):
        p.add_argument("track", metavar="TRACK")
        p.add_argument("keytrack", metavar="KEYTRACK")
        p.add_argument("frame", metavar="FRAME")
    move.add_argument("newframe", metavar="NEWFRAME")


def _check_key(args, track) -> str | None:
    """Why the key cannot be used (a keyset file was found and lacks it), or None."""
    from soundsync_tui.model.project import Project

    project = Project.find(args.track, args.project)
    keysets = keyset_for(track, args.keyset, project)
    if keysets is None:
        return None
    ks = keysets.sets.get(args.keytrack)
    if ks is None:
        known = ", ".join(keysets.sets) or "none"
        return f"keyset file {keysets.path} has no keyset '{args.keytrack}' (it has: {known})"
    if ks.key(args.key) is None:
        return (
            f"key '{args.key}' is not in {ks.kind} '{ks.name}' of {keysets.path} "
            f"(its keys: {', '.join(ks.key_names)})"
        )
    return None


def run(args) -> int:
    """Make the edit and save; 1 when it cannot be made."""
    command = f"event {args.action}"
    track = open_track(command, args.track)
    if track is None:
        return 1
    frame = usage_value(frame_arg, args.frame, track.fps)
    if args.action == "add":
        if args.smooth not in SMOOTH_TYPES:
            raise UsageError(
                f"smooth type must be one of {', '.join(SMOOTH_TYPES)}, not '{args.smooth}'"
            )
        value = usage_value(number_arg, args.value, "value")
        try:
            problem = _check_key(args, track)
        except FileProblem as exc:
            return fail(command, str(exc))
        if problem:
            return fail(command, problem)
        return apply_and_save(
            command,
            track,
            lambda: InsertEvent(track, args.keytrack, frame, args.key, args.smooth, value),
        )
    kt = track.keytrack(args.keytrack)
    if kt is None:
        names = ", ".join(k.name for k in track.keytracks) or "none"
        return fail(command, f"{args.track}: no keytrack '{args.keytrack}' (it has: {names})")
    event = kt.event_at(frame)
    if event is None:
        return fail(
            command, f"{args.track}: keytrack '{args.keytrack}' has no event on frame {args.frame}"
        )
    if args.action == "rm":
        return apply_and_save(command, track, lambda: DeleteEvents(track, kt.name, [event]))
    new = usage_value(frame_arg, args.newframe, track.fps)
    return apply_and_save(
        command, track, lambda: MoveEvents(track, kt.name, [event], new - event.frame)
    )
