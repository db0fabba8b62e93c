"""Spoken text for the dialog recognizer: words as the pronouncing dictionary spells them."""

from __future__ import annotations

import re

_ONES = (
    "zero one two three four five six seven eight nine ten eleven twelve thirteen fourteen "
    "fifteen sixteen seventeen eighteen nineteen"
).split()
_TENS = "_ _ twenty thirty forty fifty sixty seventy eighty ninety".split()
_WORD = re.compile(r"[0-9]+|[^\W\d_]+(?:['’][^\W\d_]+)*", re.UNICODE)


def number_words(n: int) -> list[str]:
    """English words for ``0 <= n < 10**9`` (larger numbers are read digit by digit)."""
    if n >= 10**9:
        return [_ONES[int(d)] for d in str(n)]
    if n < 20:
        return [_ONES[n]]
    if n < 100:
        return [_TENS[n // 10]] + (number_words(n % 10) if n % 10 else [])
    for size, name in ((10**6, "million"), (1000, "thousand"), (100, "hundred")):
        if n >= size:
            rest = number_words(n % size) if n % size else []
            return number_words(n // size) + [name] + rest
    raise AssertionError(n)


def words_of(text: str) -> list[tuple[str, str]]:
    """The words of ``text`` as ``(written, spoken)`` pairs; ``spoken`` is lower case
    with straight apostrophes, and numbers are spelled out (each number word keeps
    the written number)."""
    out = []
    for m in _WORD.finditer(text):
        w = m.group(0)
        if w.isdigit():
            out += [(w, x) for x in number_words(int(w))]
        else:
            out.append((w, w.lower().replace("’", "'")))
    return out
