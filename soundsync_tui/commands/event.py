"""``soundsync-tui event add|rm|move TRACK KEYTRACK FRAME ...``: one event.

- ``event add TRACK KEYTRACK FRAME KEY [SMOOTH] [VALUE]`` (smooth ``flat`` and
  value ``1.0`` by default; the keytrack is created when absent).  An event
  already on that frame is named and kept (exit 1) unless ``--replace`` is
  given.  When a keyset file is found (``--keyset``, beside the track or in
  its project) the key must be in the keytrack's keyset.
- ``event rm TRACK KEYTRACK FRAME``
- ``event move TRACK KEYTRACK FRAME NEWFRAME``: refused (exit 1, naming the
  event in the way and how far it could go) when the event would land on or
  pass another event: a move never changes the order of a keytrack.

An edit that would change nothing (a move to the same frame, a replace by the
same event) is refused too.

Frames are numbers, timecodes ``HH:MM:SS:FF`` or seconds ``1.5s``.  The file
is written atomically; only the event's line changes (a new keytrack adds its
block).  Exit 1 when the edit cannot be made, 2 on bad usage.
"""

from __future__ import annotations

from soundsync_tui.commands import UsageError
from soundsync_tui.model.edit_base import describe
from soundsync_tui.model.edits import DeleteEvents, InsertEvent, MoveEvents
from soundsync_tui.model.numbers import format_value
from soundsync_tui.model.timing import format_frame
from soundsync_tui.model.track import SMOOTH_TYPES

from ._files import (
    FileProblem,
    add_force,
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
    add = sub.add_parser("add", help="add an event (--replace: replace one on that frame)")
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
    add.add_argument(
        "--replace", action="store_true", help="replace an event already on that frame"
    )
    add_force(add)
    rm = sub.add_parser("rm", help="remove the event on a frame")
    move = sub.add_parser("move", help="move the event on a frame to another frame")
    for p in (rm, move):
        p.add_argument("track", metavar="TRACK")
        p.add_argument("keytrack", metavar="KEYTRACK")
        add_force(p)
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
        kt = track.keytrack(args.keytrack)
        old = kt.event_at(frame) if kt is not None else None
        if old is not None:
            held = f"{args.track}: frame {format_frame(old.frame)} already holds {describe(old)}"
            if not args.replace:
                return fail(command, f"{held}; --replace to replace it")
            if old.as_tuple()[1:] == (args.key, args.smooth, float(format_value(value))):
                return fail(command, f"{held}: nothing to change")

        def insert():
            edit = InsertEvent(
                track, args.keytrack, frame, args.key, args.smooth, value, replace=args.replace
            )
            if old is not None:
                edit.label = f"replaced {old.key} at {format_frame(old.frame)} with {args.key}"
            return edit

        return apply_and_save(command, track, insert, force=args.force)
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
        return apply_and_save(
            command, track, lambda: DeleteEvents(track, kt.name, [event]), force=args.force
        )
    new = usage_value(frame_arg, args.newframe, track.fps)
    if float(format_frame(new)) == event.frame:
        return fail(command, f"{args.track}: the event is already on frame {args.newframe}")
    return apply_and_save(
        command,
        track,
        lambda: MoveEvents(track, kt.name, [event], new - event.frame, clamp=False),
        force=args.force,
    )
