"""Reading a transcript: the words spoken in a sound, from a text file (the
command line's ``--text`` or ``SOUND-STEM.txt`` beside the sound, the editor's
prompt and recognizer screen).  One reader for both, with one set of messages;
no UI import.  The text returned is the file's own (its words on one line,
single-spaced): a caller that shows it escapes it for display
(:func:`~soundsync_tui.model.text.shown`), the recognizer gets it raw."""

from __future__ import annotations

import codecs
import os
from pathlib import Path

from ..model.text import shown

LONGEST = 65536
"""Characters the editor reads of a transcript: a transcript, not a book."""


class TranscriptError(ValueError):
    """A file that is not a transcript (unreadable, binary, not UTF-8); the
    message names the file, and the line and column of a byte that is not UTF-8."""


def beside(sound: str | os.PathLike) -> Path:
    """The transcript the command line and the editor look for: SOUND-STEM.txt."""
    return Path(sound).with_suffix(".txt")


def read_transcript(
    path: str | os.PathLike, *, name: str | None = None, longest: int | None = None
) -> str:
    """The words of the text file ``path`` on one line, single-spaced, as the
    file has them (a byte order mark dropped); the first ``longest`` characters
    when given.  ``name``: the file as the messages call it (default: ``path``).

    Raises :class:`TranscriptError` when the file cannot be read, holds NUL
    bytes (a sound, an image...) or bytes that are not UTF-8."""
    called = shown(str(path) if name is None else name)
    try:
        with open(path, "rb") as f:
            data = f.read(-1 if longest is None else longest * 4)
    except OSError as exc:
        raise TranscriptError(f"cannot read {called}: {shown(exc.strerror or exc)}") from exc
    if b"\0" in data:
        raise TranscriptError(f"{called} is not a text file")
    decoder = codecs.getincrementaldecoder("utf-8")()
    try:  # a cut read may end inside a character: not final then
        text = decoder.decode(data, final=longest is None or len(data) < longest * 4)
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        start = data.rfind(b"\n", 0, exc.start) + 1
        column = len(data[start : exc.start].decode("utf-8")) + 1
        bad = " ".join(f"{b:02x}" for b in data[exc.start : exc.end][:8])
        raise TranscriptError(
            f"{called}:{line}:{column}: bytes that are not UTF-8 ({bad}); save it as UTF-8"
        ) from None
    text = text.removeprefix("\ufeff")
    if longest is not None:
        text = text[:longest]
    return " ".join(text.split())
