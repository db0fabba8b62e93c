"""Reading the keytracks of a track file (:func:`~.track.read_track`): the
bulk path for plain well-formed keytracks, the line-by-line one with its
diagnostics, and the events and marks outside the accepted frame range.
``tf`` is the :class:`~.track.TrackFile` being read (not imported: no cycle)."""

from __future__ import annotations

from . import timing
from .blockfile import STATEMENT, Block, Line
from .columns import read_columns
from .diagnostics import Reporter
from .keytrack import _SMOOTH, Event, Keytrack
from .numbers import MAX_VALUE, number_problem, parse_number, value_problem


def _block_lines(block: Block, rep: Reporter, where: str):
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


def _read_keytrack(tf, block: Block, rep: Reporter) -> None:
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
    existing = tf.keytrack(name)
    if existing is not None:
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
        if columns is not None and all(
            -MAX_VALUE <= v <= MAX_VALUE for v in columns[3][1].values()
        ):
            kt.frames, kt._columns, kt._key_set = columns[0], columns[1:4], columns[4]
            tf.keytracks.append(kt)
            return
    events = kt.events
    smooth_ok = _SMOOTH
    for line in _block_lines(block, rep, f"keytrack '{name}'"):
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
            if (
                frame is not None
                and value is not None
                and smooth in smooth_ok
                and -MAX_VALUE <= value <= MAX_VALUE
            ):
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
    tf.keytracks.append(kt)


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
        problem = value_problem(v)
        if problem:
            rep.error(line.lineno, line.column(4), "value-out-of-range", f"{problem}; not loaded")
            return None
        value = v
    if n > 5:
        rep.warning(
            line.lineno, line.column(5), "bad-arguments", "extra words after the value are ignored"
        )
    return Event(frame, t[2], smooth, value, line)


def _drop_out_of_range(tf, rep: Reporter) -> None:
    """Report and leave out the events and marks more than 24 hours from frame
    0 at the file's fps (:func:`~.timing.frame_problem`), once the fps is known.
    The lists are sorted, so the usual file costs two comparisons per list."""
    limit = timing.frame_limit(tf.fps)

    def outside(frames: list) -> bool:
        return bool(frames) and (frames[0] < -limit or frames[-1] > limit)

    def report(items, what: str) -> list:
        kept = []
        for item in items:
            problem = timing.frame_problem(item.frame, tf.fps)
            if problem is None:
                kept.append(item)
            else:
                line = item.line
                rep.error(
                    line.lineno,
                    line.column(1),
                    "frame-out-of-range",
                    f"{what}: {problem}; not loaded",
                )
        return kept

    for kt in tf.keytracks:
        if outside(kt.frames):
            kt.events = report(kt.events, f"event of keytrack '{kt.name}'")
            kt.frames = [e.frame for e in kt.events]
    if outside(tf.mark_frames):
        tf.marks = report(tf.marks, "mark")
        tf.mark_frames = [m.frame for m in tf.marks]
