"""Events, marks and keytracks: the items of a track file, kept sorted by
frame with parallel frame lists for bisection; reading a ``keytrack`` block
(:func:`read_keytrack`, for :mod:`.track`)."""

from __future__ import annotations

import threading
from bisect import bisect_left, bisect_right

from . import timing
from .blockfile import STATEMENT, Block, Line, gc_paused
from .columns import read_columns
from .diagnostics import Reporter
from .numbers import number_problem, parse_number

_MAKING = threading.Lock()

SMOOTH_TYPES = ("flat", "linear", "smooth")
_SMOOTH = frozenset(SMOOTH_TYPES)


class Event:
    """``event <frame> <key> <smooth> <value>``."""

    __slots__ = ("frame", "key", "smooth", "value", "line")

    def __init__(
        self,
        frame: float,
        key: str,
        smooth: str = "flat",
        value: float = 1.0,
        line: Line | None = None,
    ):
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
        # keys, smooths and values until events are made, and the set of the keys
        self._columns: tuple | None = None
        self._key_set: set[str] = set()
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
        with _MAKING:  # two threads reading events at once make them once
            if self._columns is None:
                return
            keys, smooths, (raw_values, numbers) = self._columns
            assert self.block is not None  # columns are read from a block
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
        return self.events[bisect_left(self.frames, a) : bisect_right(self.frames, b)]

    def next_after(self, frame: float) -> Event | None:
        i = bisect_right(self.frames, frame)
        return self.events[i] if i < len(self.events) else None

    def prev_before(self, frame: float) -> Event | None:
        i = bisect_left(self.frames, frame) - 1
        return self.events[i] if i >= 0 else None


def block_lines(block: Block, rep: Reporter, where: str):
    """The statement lines of ``block``; nested blocks are reported and skipped."""
    for child in block.children:
        if child.__class__ is Line:
            if child.kind == STATEMENT:
                yield child
        elif child.__class__ is Block:
            rep.warning(
                child.begin.lineno,
                1,
                "unknown-block",
                f"block '{child.kind_name}' inside {where} is kept but not read",
            )


def read_keytrack(keytracks: list[Keytrack], block: Block, rep: Reporter) -> None:
    """Read a ``keytrack`` block into a :class:`Keytrack` appended to ``keytracks``
    (which holds those read before it), its problems reported to ``rep``."""
    words = block.words
    if len(words) < 2:
        rep.error(block.begin.lineno, 1, "bad-arguments", "'begin keytrack' needs a keyset name")
        return
    name = words[1]
    if len(words) > 2:
        rep.warning(
            block.begin.lineno,
            block.begin.column(3),
            "bad-arguments",
            "extra words after the keyset name are ignored",
        )
    existing = next((kt for kt in keytracks if kt.name == name), None)
    if existing is not None:
        assert existing.block is not None  # read from the file
        rep.error(
            block.begin.lineno,
            block.begin.column(2),
            "duplicate-keytrack",
            f"a second keytrack '{name}' (the first is at line "
            f"{existing.block.begin.lineno}); this one is kept but not loaded",
        )
        return
    kt = Keytrack(name, block)
    if block._lazy is not None:  # content kept as text (no children yet)
        columns = read_columns(block._lazy[0], block._lazy[2])
        if columns is not None:
            kt.frames, kt._columns, kt._key_set = columns[0], columns[1:4], columns[4]
            keytracks.append(kt)
            return
    events = kt.events
    smooth_ok = _SMOOTH
    for line in block_lines(block, rep, f"keytrack '{name}'"):
        t = line.tokens
        n = len(t)
        if t[0] != "event":
            rep.warning(
                line.lineno,
                1,
                "unknown-statement",
                f"unknown statement '{t[0]}' in keytrack '{name}' is kept but not read",
            )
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
        rep.warning(
            block.begin.lineno,
            1,
            "events-unsorted",
            f"events of keytrack '{name}' are not in frame order ('soundsync-tui fmt' sorts them)",
        )
        events.sort(key=lambda e: e.frame)
        frames = [e.frame for e in events]
    kt.frames = frames
    for a, b in zip(events, events[1:], strict=False):
        if a.frame == b.frame:
            assert a.line is not None and b.line is not None  # events read from the file
            rep.error(
                b.line.lineno,
                b.line.column(1),
                "duplicate-frame",
                f"two events on frame {timing.format_frame(b.frame)} of keytrack '{name}' "
                f"(lines {a.line.lineno} and {b.line.lineno})",
            )
    if frames and frames[0] < 0:
        first = events[0]
        assert first.line is not None  # read from the file
        rep.warning(
            first.line.lineno,
            first.line.column(1),
            "negative-frame",
            f"keytrack '{name}' has events before frame 0",
        )
    keytracks.append(kt)


def _read_event_slow(line: Line, track: str, rep: Reporter) -> Event | None:
    t = line.tokens
    n = len(t)
    if n < 3:
        rep.error(
            line.lineno,
            1,
            "bad-arguments",
            "'event' needs a frame, a key name, a smooth type and a value",
        )
        return None
    frame = parse_number(t[1])
    if frame is None:
        rep.error(line.lineno, line.column(1), "bad-number", f"event frame: {number_problem(t[1])}")
        return None
    smooth = "flat"
    if n >= 4:
        smooth = t[3]
        if smooth not in _SMOOTH:
            rep.error(
                line.lineno,
                line.column(3),
                "bad-smooth",
                f"smooth type '{smooth}' is not one of flat, linear, smooth",
            )
    else:
        rep.warning(
            line.lineno,
            len(line.raw.rstrip()) + 1,
            "missing-smooth",
            "event without a smooth type; flat is assumed",
        )
    value = 1.0
    if n >= 5:
        v = parse_number(t[4])
        if v is None:
            rep.error(
                line.lineno, line.column(4), "bad-number", f"event value: {number_problem(t[4])}"
            )
            return None
        value = v
    if n > 5:
        rep.warning(
            line.lineno, line.column(5), "bad-arguments", "extra words after the value are ignored"
        )
    return Event(frame, t[2], smooth, value, line)
