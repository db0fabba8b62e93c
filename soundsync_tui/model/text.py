"""Untrusted text made safe to show: the one sanitiser of the project.

Everything read from a file, a file name, sound metadata, a plug-in or an
error message passes through here before it reaches a terminal.  Three
questions, one rule each:

- :func:`shown` -- how a text is shown in a line of text (messages, lists,
  titles, CLI output, JSON values meant for a terminal).  Every character
  that :meth:`str.isprintable` refuses becomes a *visible* escape: C0 and C1
  controls and DEL (``\\x1b``, ``\\x9b``, ``\\x7f``), format characters such as
  the bidi overrides and zero-width characters (``\\u202e``, ``\\u200b``),
  line and paragraph separators, private-use and unassigned code points, and
  every space other than U+0020 -- a non-breaking space is shown as
  ``\\xa0``, so two names that look alike on screen never are.  A byte that
  was not valid UTF-8 (kept by ``surrogateescape``) is shown as ``\\xNN``.
  The backslash itself is left alone: the escapes are for reading, not for
  decoding back.
- :func:`one_cell` -- what one terminal cell may hold (the timeline's lanes):
  one printable, narrow, non-combining character, else ``?``.
- :func:`mark_problem` -- what a valid mark character is (the model, the
  editor, the command line and the recognizers all ask this one function).

The results are plain strings.  Widgets must still show them as plain text
(``rich.text.Text``, never a markup string): this module knows nothing of
Rich or Textual.
"""

from __future__ import annotations

import unicodedata

ELLIPSIS = "\u2026"


def _escape(ch: str) -> str:
    n = ord(ch)
    if 0xDC80 <= n <= 0xDCFF:  # an invalid byte kept by surrogateescape
        return f"\\x{n - 0xDC00:02x}"
    if n < 0x100:
        return f"\\x{n:02x}"
    if n < 0x10000:
        return f"\\u{n:04x}"
    return f"\\U{n:08x}"


def shown(text: object, limit: int | None = None) -> str:
    """``text`` as it may be shown on a terminal: unprintable characters as
    visible escapes, cut to ``limit`` characters (ending in ``…``).

    Parameters
    ----------
    text : object
        Untrusted text; anything else is shown as its ``str()``.
    limit : int, optional
        Longest result, escapes included; a longer text is cut and ends
        with ``…`` (``limit`` 0 gives an empty string).

    Examples
    --------
    >>> shown("frog\\x1b]2;PWNED\\x07.aiff")
    'frog\\\\x1b]2;PWNED\\\\x07.aiff'
    >>> shown("a long name", 6)
    'a lon…'
    """
    text = text if isinstance(text, str) else str(text)
    if not text.isprintable():
        text = "".join(ch if ch.isprintable() else _escape(ch) for ch in text)
    if limit is not None and len(text) > limit:
        text = text[: max(0, limit - 1)] + ELLIPSIS if limit > 0 else ""
    return text


def shown_lines(text: object) -> str:
    """Like :func:`shown`, but the text's own line breaks (``\\n``) are kept
    as line breaks: for multi-line messages printed by the command line."""
    return "\n".join(shown(part) for part in str(text).split("\n"))


def one_cell(ch: str, ascii_only: bool = False) -> str:
    """What one terminal cell shows for ``ch``: the character itself when it
    is one printable, narrow, non-combining character (ASCII only when
    ``ascii_only``), else ``?``; an empty string is a blank cell."""
    if not ch:
        return " "
    if len(ch) != 1:
        return "?"
    if ch == " ":
        return ch
    cat = unicodedata.category(ch)
    if cat[0] in "CZ" or cat in ("Mn", "Me", "Mc"):
        return "?"
    if ascii_only and not ch.isascii():
        return "?"
    if unicodedata.east_asian_width(ch) in ("W", "F"):
        return "?"
    return ch


def cells(text: str, ascii_only: bool = False) -> str:
    """``text`` one cell per character (:func:`one_cell` on each)."""
    return "".join(one_cell(c, ascii_only) for c in text)


def mark_problem(char: str) -> str | None:
    """Why ``char`` cannot be a mark, or None when it can.

    A mark is one character that shows by itself: not a control, format,
    separator or space character, and not a combining mark (U+0301 alone
    would fuse with whatever is drawn before it).
    """
    if len(char) != 1:
        return f"a mark is one character, not '{shown(char, 20)}' ({len(char)} characters)"
    cat = unicodedata.category(char)
    if cat[0] in "CZ" or cat in ("Mn", "Me", "Mc"):
        return f"U+{ord(char):04X} is not a printable character"
    return None
