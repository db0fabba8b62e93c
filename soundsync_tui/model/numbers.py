"""Numbers as the files write them: ASCII numerals only (FORMAT-NOTES §6).

``12``, ``-3``, ``0.5``, ``.5``, ``1e3`` are numbers; ``１.０`` (full-width),
``١٢`` (Arabic-Indic), ``1_0``, ``nan``, ``inf`` and ``1e400`` (overflows) are not.
"""

from __future__ import annotations

import math
import re

_NUMBER_RE = re.compile(r"[+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?", re.ASCII)
_cache: dict[str, float] = {}

MAX_VALUE = 1e6
"""Event values are accepted from ``-MAX_VALUE`` to ``MAX_VALUE`` (weights are
usually 0..1; anything past a million is a mistake that would overflow)."""


def value_problem(value: float) -> str | None:
    """Why ``value`` is outside the accepted range of event values, or ``None``."""
    if -MAX_VALUE <= value <= MAX_VALUE:
        return None
    return f"value {value:g} is outside the accepted range {-MAX_VALUE:g} to {MAX_VALUE:g}"


def parse_number(token: str) -> float | None:
    """The value of ``token``, or ``None`` when it is not a finite ASCII number."""
    value = _cache.get(token)
    if value is not None:
        return value
    if token.isascii() and token.isdigit():
        return float(int(token)) if len(token) < 300 else _slow(token)
    return _slow(token)


def _slow(token: str) -> float | None:
    if not _NUMBER_RE.fullmatch(token):
        return None
    value = float(token)
    if not math.isfinite(value):
        return None
    if len(_cache) < 4096:
        _cache[token] = value
    return value


def number_problem(token: str) -> str:
    """Why ``token`` is not a number, in words a person understands."""
    if not token.isascii():
        if any(c.isdigit() or c.isnumeric() for c in token):
            return f"'{token}' is not a number: only ASCII digits 0-9 are accepted"
        return f"'{token}' is not a number"
    if "_" in token:
        return f"'{token}' is not a number: digits may not be separated by '_'"
    low = token.lower().lstrip("+-")
    if low in ("nan", "inf", "infinity"):
        return f"'{token}' is not a finite number"
    if _NUMBER_RE.fullmatch(token):
        return f"'{token}' is too large"
    return f"'{token}' is not a number"


def format_value(value: float) -> str:
    """A value as new lines write it: ``1.0``, ``0.5``, ``0.25``."""
    text = f"{value:.4f}".rstrip("0")
    if text.endswith("."):
        text += "0"
    if text in ("-0.0",):
        text = "0.0"
    return text
