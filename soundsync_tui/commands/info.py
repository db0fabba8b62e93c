"""``soundsync-tui info FILE``: what a keyset or track file holds.

A keyset file: its wire line, every keyset and shapeset with its keys.  A
track file: its keyset file (``--keyset``, else found beside it or in its
project), sound, fps, length in frames and timecode, marks, and the events of
each keytrack with the keys of its keyset it does not use.  Exit 1 when the file has errors (``check`` lists them).
"""

from __future__ import annotations

import math

from soundsync_tui.model import timing
from soundsync_tui.model.diagnostics import ERROR
from soundsync_tui.model.keyset import KeysetFile
from soundsync_tui.model.text import shown
from soundsync_tui.model.track import TrackFile

from ._files import FileProblem, fail, keyset_for, read_any, say


def add_arguments(parser) -> None:
    """Declare the command's options."""
    parser.add_argument("file", metavar="FILE", help="a keyset or track file")
    parser.add_argument(
        "--keyset",
        metavar="F",
        help="a track's keyset file (default: found beside it or in its project)",
    )


def keyset_summary(ks: KeysetFile) -> list[str]:
    """The lines ``info`` prints for a keyset file."""
    out = [f"{ks.path}: keyset file"]
    if ks.wire is not None:
        out.append(
            f"wire {ks.wire.name}, neutral frame {timing.format_frame(ks.wire.neutral_frame)}"
        )
    else:
        out.append("no wire line")
    for s in ks.sets.values():
        head = f"{s.kind} {s.name}: {len(s.keys)} key{'s' if len(s.keys) != 1 else ''}"
        if s.kind == "shapeset":
            head += f" (control {s.dag} {s.channel})"
        out.append(head)
        for k in s.keys:
            number = k.frame if s.kind == "keyset" else k.value
            where = "frame" if s.kind == "keyset" else "value"
            image = k.image if k.image is not None else "(no image)"
            out.append(f"  {k.name:<12} {where} {timing.format_frame(number):<6} {image}")
    for name, lines in ks.rejected.items():
        out.append(
            f"not loaded: '{name}' is defined more than once (lines {', '.join(map(str, lines))})"
        )
    for r in ks.recognizers:
        out.append(f"recognizer {r.name}: {len(r.settings)} settings, {len(r.links)} links")
    return out


def track_summary(tf: TrackFile, keysets: KeysetFile | None = None) -> list[str]:
    """The lines ``info`` prints for a track file (``keysets``: its keyset file)."""
    fps = tf.fps
    last = tf.last_frame()
    out = [f"{tf.path}: track file"]
    if keysets is not None:
        out.append(f"keyset file {keysets.path}")
    out.append(f"sound {tf.sound}" if tf.sound else "no sound")
    seconds = _sound_seconds(tf)
    if seconds is not None:
        out.append(
            f"sound length {math.ceil(seconds * fps - 1e-9)} frames "
            f"({timing.timecode(seconds * fps, fps)}, {seconds:.2f} s)"
        )
    out.append(
        f"fps {timing.format_frame(fps)}" + ("" if tf.fps_line else " (no fps line: default)")
    )
    out.append(
        f"length {last + 1} frames ({timing.timecode(last, fps)} at the last event or mark, "
        f"{timing.frame_to_seconds(last, fps):.2f} s)"
    )
    if tf.marks:
        chars = "".join(m.char for m in tf.marks[:40])
        out.append(
            f"marktrack: {len(tf.marks)} marks ({chars}{'...' if len(tf.marks) > 40 else ''})"
        )
    else:
        out.append("marktrack: no marks")
    for kt in tf.keytracks:
        n = len(kt.events)
        line = f"keytrack {kt.name}: {n} event{'s' if n != 1 else ''}"
        if n:
            a, b = kt.frames[0], kt.frames[-1]
            keys = sorted(kt.key_set())
            line += (
                f", frames {timing.format_frame(a)}-{timing.format_frame(b)} "
                f"({timing.timecode(a, fps)}-{timing.timecode(b, fps)}), "
                f"keys {', '.join(keys)}"
            )
        out.append(line)
        ks = keysets.sets.get(kt.name) if keysets is not None else None
        if ks is not None:
            unused = [k for k in ks.key_names if k not in kt.key_set()]
            out.append(
                f"  {ks.kind} {ks.name}: {len(ks.keys)} keys"
                + (f", unused {', '.join(unused)}" if unused else "")
            )
    for r in tf.recognizers:
        out.append(f"recognizer {r.name}: {len(r.settings)} settings, {len(r.links)} links")
    return out


def _sound_seconds(tf: TrackFile) -> float | None:
    """The length of the track's sound when it can be found and read, else None."""
    if not tf.sound or tf.path.startswith("<"):
        return None
    try:
        import soundfile

        from ..model.project import Project

        path = Project.find(tf.path).sound_path(tf.sound, tf.path)
        if not path.is_file():
            return None
        info = soundfile.info(str(path))
        return info.frames / info.samplerate if info.samplerate > 0 else None
    except Exception:  # an unreadable sound just goes unmentioned here
        return None


def summary(file, keysets: KeysetFile | None = None) -> list[str]:
    """Every line ``info`` prints for ``file``."""
    if isinstance(file, KeysetFile):
        lines = keyset_summary(file)
    else:
        lines = track_summary(file, keysets)
    errors = sum(d.severity == ERROR for d in file.diagnostics)
    warnings = len(file.diagnostics) - errors
    if errors or warnings:
        lines.append(
            f"{errors} error(s), {warnings} warning(s): "
            f"run 'soundsync-tui check {file.path}' to list them"
        )
    return lines


def run(args) -> int:
    """Print the summary; 1 when the file cannot be read or has errors."""
    try:
        file = read_any(args.file)
    except FileProblem as exc:
        return fail("info", str(exc))
    keysets = None
    if isinstance(file, TrackFile):
        try:
            keysets = keyset_for(file, args.keyset)
        except FileProblem as exc:
            return fail("info", str(exc))
    say("\n".join(shown(line) for line in summary(file, keysets)))  # one line each
    return 1 if any(d.severity == ERROR for d in file.diagnostics) else 0
