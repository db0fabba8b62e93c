"""Text from files made safe to show: no control characters reach the terminal."""

from __future__ import annotations

import unicodedata


def printable(text: str, limit: int | None = None) -> str:
    """Replace control and format characters by ``?`` (and cut to ``limit``).

    Parameters
    ----------
    text : str
        Untrusted text (a key name, a file name).
    limit : int, optional
        Longest result; a longer text ends with ``…``.
    """
    out = "".join(
        "?" if unicodedata.category(ch) in ("Cc", "Cf", "Cs", "Zl", "Zp") else ch for ch in text
    )
    if limit is not None and len(out) > limit:
        out = out[: max(0, limit - 1)] + "\u2026"
    return out
