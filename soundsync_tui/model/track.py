"""Track files: ``sound``, ``fps``, ``marktrack``, ``keytrack`` and recognizer blocks.

Events of a keytrack are kept sorted by frame with a parallel list of frames,
so lookups are by bisection.  Each event and mark keeps the tree line it was
read from; edits (:mod:`.edits`) change the view and the tree together.
"""

from __future__ import annotations

from bisect import bisect_left, bisect_right
from pathlib import Path

from . import timing
from .blockfile import STATEMENT, Block, Document, Line
from .blockparse import parse
from .diagnostics import Diagnostic, Reporter
from .keytrack import SMOOTH_TYPES, Event, Keytrack, Mark, block_lines, read_keytrack
from .names import name_problem
from .numbers import number_problem, parse_number
from .recognizer_links import RecognizerConfig, read_recognizer
from .text import mark_problem

__all__ = [
    "SMOOTH_TYPES",
    "Event",
    "Mark",
    "Keytrack",
    "TrackFile",
    "parse_track",
    "load_track",
    "new_track",
    "read_track",
]


class TrackFile:
    """A track file: its tree, sound, fps, marks, keytracks and diagnostics."""

    def __init__(self, doc: Document):
        self.doc = doc
        self.path = doc.path
        self.sound: str | None = None
        self.sound_line: Line | None = None
        self.fps: float = timing.DEFAULT_FPS
        self.fps_line: Line | None = None
        self.marktrack: Block | None = None
        self.marks: list[Mark] = []
        self.mark_frames: list[float] = []
        self.keytracks: list[Keytrack] = []
        self.recognizers: list[RecognizerConfig] = []
        self.diagnostics: list[Diagnostic] = []

    def keytrack(self, name: str) -> Keytrack | None:
        for kt in self.keytracks:
            if kt.name == name:
                return kt
        return None

    def last_frame(self) -> int:
        last = 0.0
        for kt in self.keytracks:
            if kt.frames:
                last = max(last, kt.frames[-1])
        if self.mark_frames:
            last = max(last, self.mark_frames[-1])
        return int(last)

    def marks_at(self, frame: float) -> list[Mark]:
        return self.marks[
            bisect_left(self.mark_frames, frame) : bisect_right(self.mark_frames, frame)
        ]

    def marks_between(self, a: float, b: float) -> list[Mark]:
        return self.marks[bisect_left(self.mark_frames, a) : bisect_right(self.mark_frames, b)]

    def recognizer(self, name: str) -> RecognizerConfig | None:
        return next((r for r in self.recognizers if r.name == name), None)


def parse_track(data: bytes | str, path: str = "<text>") -> TrackFile:
    """The track file held in ``data`` (see :func:`read_track`)."""
    return read_track(parse(data, path))


def load_track(path) -> TrackFile:
    """Read the track file at ``path`` (``OSError`` when it cannot be read)."""
    path = Path(path)
    return parse_track(path.read_bytes(), str(path))


def new_track(
    fps: float = timing.DEFAULT_FPS, sound: str | None = None, path: str = "<new>", eol: str = "\n"
) -> TrackFile:
    """A new, empty track file (``sound`` line when given, then ``fps``)."""
    lines = []
    if sound:
        lines.append(f"sound {sound}")
    lines.append(f"fps {timing.format_frame(timing.check_fps(fps))}")
    return parse_track(eol.join(lines) + eol, path)


def read_track(doc: Document) -> TrackFile:
    """The typed view of a parsed track file.

    Parameters
    ----------
    doc : Document
        A tree from :func:`~.blockparse.parse`.

    Returns
    -------
    TrackFile
        Sound, fps, marks and keytracks (events sorted by frame), and in
        ``diagnostics`` every problem of the file in one pass (those of the
        tree first); what is wrong is reported and skipped, the rest loaded.
        Checks against the keyset are :func:`~.validate.check_track_against`.
    """
    tf = TrackFile(doc)
    rep = Reporter(doc.path)
    for node in doc.children:
        if isinstance(node, Block):
            kind = node.kind_name
            if kind == "keytrack":
                read_keytrack(tf.keytracks, node, rep)
            elif kind == "marktrack":
                _read_marktrack(tf, node, rep)
            elif kind == "recognizer":
                tf.recognizers.append(read_recognizer(node, rep))
            elif kind:
                rep.warning(
                    node.begin.lineno,
                    node.begin.column(1),
                    "unknown-block",
                    f"unknown block '{kind}' is kept but not read",
                )
            continue
        if node.kind != STATEMENT:
            continue
        _read_statement(tf, node, rep)
    if tf.fps_line is None:
        rep.warning(
            1,
            1,
            "missing-fps",
            f"no 'fps' line; {timing.format_frame(timing.DEFAULT_FPS)} frames per second assumed",
        )
    tf.diagnostics = doc.diagnostics + rep.finish()
    tf.diagnostics.sort(key=lambda d: (d.line, d.column))
    return tf


def _read_statement(tf: TrackFile, line: Line, rep: Reporter) -> None:
    t = line.tokens
    cmd = t[0]
    if cmd == "sound":
        if tf.sound_line is not None:
            rep.error(
                line.lineno,
                1,
                "duplicate-statement",
                f"a second 'sound' line; the first (line {tf.sound_line.lineno}) is used",
            )
            return
        if len(t) != 2:
            rep.error(
                line.lineno,
                1,
                "bad-arguments",
                "'sound' needs exactly one sound file name (names cannot hold spaces)",
            )
            if len(t) < 2:
                return
        problem = name_problem(t[1])
        if problem:
            rep.error(line.lineno, line.column(1), "name-escapes-project", problem)
        tf.sound_line = line
        tf.sound = None if problem else t[1]
    elif cmd == "fps":
        if tf.fps_line is not None:
            rep.error(
                line.lineno,
                1,
                "duplicate-statement",
                f"a second 'fps' line; the first (line {tf.fps_line.lineno}) is used",
            )
            return
        if len(t) != 2:
            rep.error(line.lineno, 1, "bad-arguments", "'fps' needs exactly one number")
            if len(t) < 2:
                return
        value = parse_number(t[1])
        if value is None:
            rep.error(line.lineno, line.column(1), "bad-number", f"fps: {number_problem(t[1])}")
            return
        try:
            tf.fps = timing.check_fps(value)
        except ValueError as exc:
            rep.error(line.lineno, line.column(1), "bad-fps", str(exc))
            return
        tf.fps_line = line
    else:
        rep.warning(
            line.lineno, 1, "unknown-statement", f"unknown statement '{cmd}' is kept but not read"
        )


def _read_marktrack(tf: TrackFile, block: Block, rep: Reporter) -> None:
    if tf.marktrack is not None:
        rep.error(
            block.begin.lineno,
            1,
            "duplicate-marktrack",
            f"a second marktrack (the first is at line {tf.marktrack.begin.lineno}); "
            "this one is kept but not loaded",
        )
        return
    tf.marktrack = block
    if len(block.words) > 1:
        rep.warning(
            block.begin.lineno,
            block.begin.column(2),
            "bad-arguments",
            "a marktrack has no name; extra words are ignored",
        )
    marks = []
    for line in block_lines(block, rep, "the marktrack"):
        t = line.tokens
        if t[0] != "mark":
            rep.warning(
                line.lineno,
                1,
                "unknown-statement",
                f"unknown statement '{t[0]}' in the marktrack is kept but not read",
            )
            continue
        if len(t) != 3:
            rep.error(
                line.lineno,
                1,
                "bad-arguments",
                "'mark' needs a frame and one character"
                + (" (a mark cannot be a space)" if len(t) == 2 else ""),
            )
            continue
        frame = parse_number(t[1])
        if frame is None:
            rep.error(
                line.lineno, line.column(1), "bad-number", f"mark frame: {number_problem(t[1])}"
            )
            continue
        problem = mark_problem(t[2])
        if problem:
            rep.error(line.lineno, line.column(2), "bad-mark", problem)
            continue
        if frame < 0:
            rep.warning(line.lineno, line.column(1), "negative-frame", "a mark before frame 0")
        marks.append(Mark(frame, t[2], line))
    marks.sort(key=lambda m: m.frame)  # stable: marks on one frame keep their order
    tf.marks = marks
    tf.mark_frames = [m.frame for m in marks]
