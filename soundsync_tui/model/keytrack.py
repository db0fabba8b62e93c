"""Events, marks and keytracks: the items of a track file, kept sorted by
frame with parallel frame lists for bisection; reading a ``keytrack`` block
(:func:`read_keytrack`, for :mod:`.track`)."""

from __future__ import annotations

import threading
from bisect import bisect_left, bisect_right

from .blockfile import Block, Line, gc_paused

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
