"""Reading a keytrack kept as text (see :mod:`.blockparse`) in bulk: whole
columns of tokens are checked at once, without an object per line."""

from __future__ import annotations

import math
import re
from itertools import islice
from operator import lt
from typing import cast

from .numbers import parse_number

_SMOOTH = frozenset(("flat", "linear", "smooth"))

_NOT_EVENT_RE = re.compile(r"\n(?![ \t]*event[ \t]|\Z)")


def _all_lines_start_with_event(text: str, n: int) -> bool:
    """Whether each of the ``n`` lines of ``text`` has ``event`` as first token."""
    body = text.lstrip(" \t")
    head = text[: len(text) - len(body)] + "event" + body[5:6]
    if body.startswith("event") and body[5:6] in (" ", "\t"):
        if text.count("\n" + head) == n - 1:  # one indentation throughout: the usual case
            return True
    return _NOT_EVENT_RE.search("\n" + text[:-1]) is None


def read_columns(text: str, n: int):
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
        parsed = list(map(parse_number, raw_frames))
        if None in parsed:
            return None
        frames = cast("list[float]", parsed)  # no None in it
        if min(frames) < 0:
            return None
    if not all(map(lt, frames, islice(frames, 1, None))) or frames[-1] == math.inf:
        return None  # not strictly ascending (unsorted, a frame twice), or too many digits
    raw_values = tokens[4::5]
    distinct = {v: parse_number(v) for v in set(raw_values)}
    if None in distinct.values():
        return None
    return frames, keys, smooths, (raw_values, distinct), key_set
