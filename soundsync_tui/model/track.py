"""Track files: ``sound``, ``fps``, ``marktrack``, ``keytrack`` and recognizer blocks.

Events of a keytrack are kept sorted by frame with a parallel list of frames,
so lookups are by bisection.  Each event and mark keeps the tree line it was
read from; edits (:mod:`.edits`) change the view and the tree together.
"""

from __future__ import annotations

import math
import re
import unicodedata
from bisect import bisect_left, bisect_right
from pathlib import Path

from . import timing
from .blockfile import STATEMENT, Block, Document, Line, parse
from .blockparse import gc_paused
from .diagnostics import Diagnostic, Reporter
from .names import name_problem
from .numbers import number_problem, parse_number
from .recognizer_links import RecognizerConfig, read_recognizer

SMOOTH_TYPES = ("flat", "linear", "smooth")
_SMOOTH = frozenset(SMOOTH_TYPES)


class Event:
    """``event <frame> <key> <smooth> <value>``."""

    __slots__ = ("frame", "key", "smooth", "value", "line")

    def __init__(self, frame: float, key: str, smooth: str = "flat", value: float = 1.0,
                 line: Line | None = None):
        self.frame = frame
        self.key = key
        self.smooth = smooth
        self.value = value
        self.line = line

    def __repr__(self) -> str:
        return f"Event({self.frame!r}, {self.key!r}, {self.smooth!r}, {self.value!r})"

    def as_tuple(self) -> tuple:
        return (self.frame, self.key, self.smooth, self.value)


class Mark:
    """``mark <frame> <character>``."""

    __slots__ = ("frame", "char", "line")

    def __init__(self, frame: float, char: str, line: Line | None = None):
        self.frame = frame
        self.char = char
        self.line = line

    def __repr__(self) -> str:
        return f"Mark({self.frame!r}, {self.char!r})"


class Keytrack:
    """The events of one keyset, sorted by frame.

    ``frames`` is always a list; ``events`` may be made on first use from
    columns read in bulk (see :func:`_read_columns`), bound to their lines.
    """

    def __init__(self, name: str, block: Block | None = None):
        self.name = name
        self.block = block
        self._events: list[Event] = []
        self._columns = None  # keys, smooths and values until events are made
        self.frames: list[float] = []

    @property
    def events(self) -> list[Event]:
        if self._columns is not None:
            self._make_events()
        return self._events

    @events.setter
    def events(self, events: list[Event]) -> None:
        self._events = events
        self._columns = None

    def key_set(self) -> set[str]:
        """The keys this keytrack's events use."""
        if self._columns is not None:
            return self._key_set
        return {e.key for e in self._events}

    def _make_events(self) -> None:
        keys, smooths, (raw_values, numbers) = self._columns
        lines = self.block.children
        with gc_paused():
            values = map(numbers.__getitem__, raw_values)
            self._events = list(map(Event, self.frames, keys, smooths, values, lines))
        self._columns = None

    def __repr__(self) -> str:
        return f"Keytrack({self.name!r}, {len(self.events)} events)"

    def event_at(self, frame: float) -> Event | None:
        i = bisect_left(self.frames, frame)
        if i < len(self.frames) and self.frames[i] == frame:
            return self.events[i]
        return None

    def index_before(self, frame: float) -> int:
        """Index of the last event at or before ``frame``; -1 when there is none."""
        return bisect_right(self.frames, frame) - 1

    def events_between(self, a: float, b: float) -> list[Event]:
        return self.events[bisect_left(self.frames, a): bisect_right(self.frames, b)]

    def next_after(self, frame: float) -> Event | None:
        i = bisect_right(self.frames, frame)
        return self.events[i] if i < len(self.events) else None

    def prev_before(self, frame: float) -> Event | None:
        i = bisect_left(self.frames, frame) - 1
        return self.events[i] if i >= 0 else None

    # -- used by edits: keep events and frames in step ---------------------
    def _insert(self, event: Event) -> int:
        i = bisect_right(self.frames, event.frame)
        self.events.insert(i, event)
        self.frames.insert(i, event.frame)
        return i

    def _remove(self, event: Event) -> int:
        i = bisect_left(self.frames, event.frame)
        while self.events[i] is not event:
            i += 1
        del self.events[i]
        del self.frames[i]
        return i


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
        return self.marks[bisect_left(self.mark_frames, frame): bisect_right(self.mark_frames, frame)]

    def marks_between(self, a: float, b: float) -> list[Mark]:
        return self.marks[bisect_left(self.mark_frames, a): bisect_right(self.mark_frames, b)]

    def recognizer(self, name: str) -> RecognizerConfig | None:
        return next((r for r in self.recognizers if r.name == name), None)

    def _insert_mark(self, mark: Mark) -> int:
        i = bisect_right(self.mark_frames, mark.frame)
        self.marks.insert(i, mark)
        self.mark_frames.insert(i, mark.frame)
        return i

    def _remove_mark(self, mark: Mark) -> int:
        i = bisect_left(self.mark_frames, mark.frame)
        while self.marks[i] is not mark:
            i += 1
        del self.marks[i]
        del self.mark_frames[i]
        return i


def parse_track(data: bytes | str, path: str = "<text>") -> TrackFile:
    return read_track(parse(data, path))


def load_track(path) -> TrackFile:
    path = Path(path)
    return parse_track(path.read_bytes(), str(path))


def new_track(fps: float = timing.DEFAULT_FPS, sound: str | None = None, path: str = "<new>",
              eol: str = "\n") -> TrackFile:
    """A new, empty track file (``sound`` line when given, then ``fps``)."""
    lines = []
    if sound:
        lines.append(f"sound {sound}")
    lines.append(f"fps {timing.format_frame(timing.check_fps(fps))}")
    return parse_track(eol.join(lines) + eol, path)


def read_track(doc: Document) -> TrackFile:
    """The typed view of ``doc``, with every problem reported."""
    tf = TrackFile(doc)
    rep = Reporter(doc.path)
    for node in doc.children:
        if isinstance(node, Block):
            kind = node.kind_name
            if kind == "keytrack":
                _read_keytrack(tf, node, rep)
            elif kind == "marktrack":
                _read_marktrack(tf, node, rep)
            elif kind == "recognizer":
                tf.recognizers.append(read_recognizer(node, rep))
            elif kind:
                rep.warning(node.begin.lineno, node.begin.column(1), "unknown-block",
                            f"unknown block '{kind}' is kept but not read")
            continue
        if node.kind != STATEMENT:
            continue
        _read_statement(tf, node, rep)
    if tf.fps_line is None:
        rep.warning(1, 1, "missing-fps",
                    f"no 'fps' line; {timing.format_frame(timing.DEFAULT_FPS)} frames per second assumed")
    tf.diagnostics = doc.diagnostics + rep.finish()
    tf.diagnostics.sort(key=lambda d: (d.line, d.column))
    return tf


def _read_statement(tf: TrackFile, line: Line, rep: Reporter) -> None:
    t = line.tokens
    cmd = t[0]
    if cmd == "sound":
        if tf.sound_line is not None:
            rep.error(line.lineno, 1, "duplicate-statement",
                      f"a second 'sound' line; the first (line {tf.sound_line.lineno}) is used")
            return
        if len(t) != 2:
            rep.error(line.lineno, 1, "bad-arguments",
                      "'sound' needs exactly one sound file name (names cannot hold spaces)")
            if len(t) < 2:
                return
        problem = name_problem(t[1])
        if problem:
            rep.error(line.lineno, line.column(1), "name-escapes-project", problem)
        tf.sound_line = line
        tf.sound = None if problem else t[1]
    elif cmd == "fps":
        if tf.fps_line is not None:
            rep.error(line.lineno, 1, "duplicate-statement",
                      f"a second 'fps' line; the first (line {tf.fps_line.lineno}) is used")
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
        rep.warning(line.lineno, 1, "unknown-statement",
                    f"unknown statement '{cmd}' is kept but not read")


def _block_lines(block: Block, rep: Reporter, where: str):
    """The statement lines of ``block``; nested blocks are reported and skipped."""
    for child in block.children:
        if child.__class__ is Line:
            if child.kind == STATEMENT:
                yield child
        elif child.__class__ is Block:
            rep.warning(child.begin.lineno, 1, "unknown-block",
                        f"block '{child.kind_name}' inside {where} is kept but not read")


def _read_keytrack(tf: TrackFile, block: Block, rep: Reporter) -> None:
    words = block.words
    if len(words) < 2:
        rep.error(block.begin.lineno, 1, "bad-arguments", "'begin keytrack' needs a keyset name")
        return
    name = words[1]
    if len(words) > 2:
        rep.warning(block.begin.lineno, block.begin.column(3), "bad-arguments",
                    "extra words after the keyset name are ignored")
    existing = tf.keytrack(name)
    if existing is not None:
        rep.error(block.begin.lineno, block.begin.column(2), "duplicate-keytrack",
                  f"a second keytrack '{name}' (the first is at line "
                  f"{existing.block.begin.lineno}); this one is kept but not loaded")
        return
    kt = Keytrack(name, block)
    if block._children is None:
        columns = _read_columns(block._lazy[0], block._lazy[2])
        if columns is not None:
            kt.frames, kt._columns, kt._key_set = columns[0], columns[1:4], columns[4]
            tf.keytracks.append(kt)
            return
    events = kt.events
    smooth_ok = _SMOOTH
    for line in _block_lines(block, rep, f"keytrack '{name}'"):
        t = line.tokens
        n = len(t)
        if t[0] != "event":
            rep.warning(line.lineno, 1, "unknown-statement",
                        f"unknown statement '{t[0]}' in keytrack '{name}' is kept but not read")
            continue
        if n == 5:
            frame = parse_number(t[1])
            value = parse_number(t[4])
            smooth = t[3]
            if frame is not None and value is not None and smooth in smooth_ok:
                events.append(Event(frame, t[2], smooth, value, line))
                continue
        event = _read_event_slow(line, name, rep)
        if event is not None:
            events.append(event)
    frames = [e.frame for e in events]
    if any(a > b for a, b in zip(frames, frames[1:], strict=False)):
        rep.warning(block.begin.lineno, 1, "events-unsorted",
                    f"events of keytrack '{name}' are not in frame order "
                    "('soundsync-tui fmt' sorts them)")
        events.sort(key=lambda e: e.frame)
        frames = [e.frame for e in events]
    kt.frames = frames
    for a, b in zip(events, events[1:], strict=False):
        if a.frame == b.frame:
            rep.error(b.line.lineno, b.line.column(1), "duplicate-frame",
                      f"two events on frame {timing.format_frame(b.frame)} of keytrack '{name}' "
                      f"(lines {a.line.lineno} and {b.line.lineno})")
    if frames and frames[0] < 0:
        first = events[0]
        rep.warning(first.line.lineno, first.line.column(1), "negative-frame",
                    f"keytrack '{name}' has events before frame 0")
    tf.keytracks.append(kt)


_NOT_EVENT_RE = re.compile(r"\n(?![ \t]*event[ \t]|\Z)")


def _all_lines_start_with_event(text: str, n: int) -> bool:
    """Whether each of the ``n`` lines of ``text`` has ``event`` as first token."""
    body = text.lstrip(" \t")
    head = text[: len(text) - len(body)] + "event" + body[5:6]
    if body.startswith("event") and body[5:6] in (" ", "\t"):
        if text.count("\n" + head) == n - 1:  # one indentation throughout: the usual case
            return True
    return _NOT_EVENT_RE.search("\n" + text[:-1]) is None


def _read_columns(text: str, n: int):
    """(frames, keys, smooths, (value tokens, their numbers), key set) of a keytrack's content ``text`` (plain
    text, see :mod:`.blockparse`) when every line is a well-formed event
    ``event <frame> <key> <smooth> <value>``, the frames ascending and
    distinct; else ``None`` and the lines are read one by one, with their
    diagnostics.  Checks whole columns at once: no object per line."""
    if n == 0 or not _all_lines_start_with_event(text, n):
        return None
    tokens = text.split()
    if len(tokens) != 5 * n:
        return None
    # Every line starts with the token 'event'.  The column checks below
    # prove that no token outside column 0 is 'event', so the n line starts
    # are the n positions 0, 5, 10...: every line has exactly five tokens.
    keys = tokens[2::5]
    key_set = set(keys)
    if "event" in key_set:
        return None
    smooths = tokens[3::5]
    if not _SMOOTH.issuperset(smooths):
        return None
    raw_frames = tokens[1::5]
    if "".join(raw_frames).isdigit():  # ASCII digits only: the text is plain
        frames = list(map(float, raw_frames))
    else:
        frames = list(map(parse_number, raw_frames))
        if None in frames or min(frames) < 0:
            return None
    if frames != sorted(frames) or len(set(frames)) != n or frames[-1] == math.inf:
        return None  # unsorted, a frame twice, or too many digits
    raw_values = tokens[4::5]
    distinct = {v: parse_number(v) for v in set(raw_values)}
    if None in distinct.values():
        return None
    return frames, keys, smooths, (raw_values, distinct), key_set


def _read_event_slow(line: Line, track: str, rep: Reporter) -> Event | None:
    t = line.tokens
    n = len(t)
    if n < 3:
        rep.error(line.lineno, 1, "bad-arguments",
                  "'event' needs a frame, a key name, a smooth type and a value")
        return None
    frame = parse_number(t[1])
    if frame is None:
        rep.error(line.lineno, line.column(1), "bad-number", f"event frame: {number_problem(t[1])}")
        return None
    smooth = "flat"
    if n >= 4:
        smooth = t[3]
        if smooth not in _SMOOTH:
            rep.error(line.lineno, line.column(3), "bad-smooth",
                      f"smooth type '{smooth}' is not one of flat, linear, smooth")
    else:
        rep.warning(line.lineno, len(line.raw.rstrip()) + 1, "missing-smooth",
                    "event without a smooth type; flat is assumed")
    value = 1.0
    if n >= 5:
        v = parse_number(t[4])
        if v is None:
            rep.error(line.lineno, line.column(4), "bad-number", f"event value: {number_problem(t[4])}")
            return None
        value = v
    if n > 5:
        rep.warning(line.lineno, line.column(5), "bad-arguments",
                    "extra words after the value are ignored")
    return Event(frame, t[2], smooth, value, line)


def mark_problem(char: str) -> str | None:
    """Why ``char`` cannot be a mark (one printable, non-space character), or None."""
    if len(char) != 1:
        return f"a mark is one character, not '{char}' ({len(char)} characters)"
    cat = unicodedata.category(char)
    if cat[0] in "CZ" or cat in ("Mn", "Me", "Mc"):
        return f"U+{ord(char):04X} is not a printable character"
    return None


def _read_marktrack(tf: TrackFile, block: Block, rep: Reporter) -> None:
    if tf.marktrack is not None:
        rep.error(block.begin.lineno, 1, "duplicate-marktrack",
                  f"a second marktrack (the first is at line {tf.marktrack.begin.lineno}); "
                  "this one is kept but not loaded")
        return
    tf.marktrack = block
    if len(block.words) > 1:
        rep.warning(block.begin.lineno, block.begin.column(2), "bad-arguments",
                    "a marktrack has no name; extra words are ignored")
    marks = []
    for line in _block_lines(block, rep, "the marktrack"):
        t = line.tokens
        if t[0] != "mark":
            rep.warning(line.lineno, 1, "unknown-statement",
                        f"unknown statement '{t[0]}' in the marktrack is kept but not read")
            continue
        if len(t) != 3:
            rep.error(line.lineno, 1, "bad-arguments",
                      "'mark' needs a frame and one character"
                      + (" (a mark cannot be a space)" if len(t) == 2 else ""))
            continue
        frame = parse_number(t[1])
        if frame is None:
            rep.error(line.lineno, line.column(1), "bad-number", f"mark frame: {number_problem(t[1])}")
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

