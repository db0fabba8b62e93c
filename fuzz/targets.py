"""The fuzz targets: each takes the bytes of one input and either returns, or
raises :class:`RoundTripFailure` (a property broken: a file that does not dump
back byte for byte, a format that is not idempotent, an edit that does not
read back as made), or lets any other exception out (a crash: an exception the
code under test does not document).  The documented errors (``EditError``,
``SoundError``, ``ImageLoadError``) are caught here and are not findings.

Used by ``fuzz/run.py`` (with atheris, coverage-guided; or with the
Python-side mutator of :mod:`fuzz.mutate`) and by ``tests/test_fuzz_short.py``.
"""

from __future__ import annotations

import atexit
import os
import random
import shutil
import tempfile
from pathlib import Path

import numpy as np

from soundsync_tui.audio.source import SoundError, open_sound
from soundsync_tui.images.load import ImageLoadError, decode, load_image
from soundsync_tui.model import (
    DeleteEvents,
    DeleteMarks,
    EditError,
    InsertEvent,
    InsertMark,
    MoveEvents,
    MoveMarks,
    dump_bytes,
    parse,
    parse_keyset,
    parse_track,
)
from soundsync_tui.model.fmt import format_text


class RoundTripFailure(AssertionError):
    """A property of the target does not hold for this input."""


# -- parser ---------------------------------------------------------------------
def parser(data: bytes) -> None:
    """``parse`` then ``dump_bytes`` gives back the input byte for byte, and
    parsing the text form (str) dumps the same text."""
    doc = parse(data)
    out = dump_bytes(doc)
    if out != data:
        raise RoundTripFailure(f"dump differs from the input ({len(out)} vs {len(data)} bytes)")
    text = data.decode("utf-8", "surrogateescape")
    if parse(text).dump() != doc.dump():
        raise RoundTripFailure("parsing the text and the bytes dump differently")


# -- views ------------------------------------------------------------------------
def _state(tf) -> tuple:
    events = {kt.name: sorted(e.as_tuple() for e in kt.events) for kt in tf.keytracks}
    marks = sorted((m.frame, m.char) for m in tf.marks)
    return events, marks


def views(data: bytes) -> None:
    """``parse_track`` and ``parse_keyset`` never raise (problems are
    diagnostics); every diagnostic has a line within the file; ``fmt`` is
    idempotent and keeps the track's events and marks."""
    tf = parse_track(data)
    ks = parse_keyset(data)
    parse_keyset(data, nogeom=False)
    n_lines = data.count(b"\n") + 2
    for d in list(tf.diagnostics) + list(ks.diagnostics):
        if not 1 <= d.line <= n_lines or d.column < 1:
            raise RoundTripFailure(f"diagnostic outside the file: {d}")
        str(d)
    tf.fps  # noqa: B018 - reading the view's fields must not raise
    once = format_text(parse(data))
    twice = format_text(parse(once))
    if twice != once:
        raise RoundTripFailure("fmt is not idempotent")
    if _state(parse_track(once)) != _state(tf):
        raise RoundTripFailure("fmt changed the track's events or marks")


# -- edits ------------------------------------------------------------------------
NAMES = ("head", "jaw", "a", "mouth")


def _one_edit(tf, rng: random.Random):
    kind = rng.randrange(6)
    keytracks = [kt for kt in tf.keytracks if kt.events]
    if kind == 0 or (kind in (1, 2) and not keytracks):
        names = [kt.name for kt in tf.keytracks] + list(NAMES)
        frame = rng.choice([rng.randrange(-2, 60), rng.randrange(0, 600) / 4])
        key = rng.choice(["closed", "open", "a", "e"])
        return InsertEvent(tf, rng.choice(names), frame, key, rng.choice(["flat", "linear"]))
    if kind in (1, 2):
        kt = rng.choice(keytracks)
        ev = rng.choice(kt.events)
        if kind == 1:
            return MoveEvents(tf, kt.name, [ev], rng.choice([-3, -1, 1, 2, 7, 0.5]))
        return DeleteEvents(tf, kt.name, [ev])
    if kind == 3 or not tf.marks:
        return InsertMark(tf, rng.randrange(0, 80), rng.choice("abcRI"))
    m = rng.choice(tf.marks)
    if kind == 4:
        return MoveMarks(tf, [m], rng.choice([-2, 1, 3]))
    return DeleteMarks(tf, [m])


def edits(data: bytes) -> None:
    """On a parsed input (broken files included): up to four edits (insert,
    move, delete an event; insert, move, delete a mark), each either refused
    with ``EditError`` leaving the file as it was, or dumped, parsed again and
    found to hold the same events and marks; undoing restores the bytes."""
    seed, body = data[:4], data[4:]
    rng = random.Random(int.from_bytes(seed.ljust(4, b"\0"), "little"))
    tf = parse_track(body)
    start = before = dump_bytes(tf.doc)
    done = []
    for _ in range(1 + rng.randrange(4)):
        try:
            edit = _one_edit(tf, rng)
            edit.apply()
        except EditError as exc:
            if not str(exc):
                raise RoundTripFailure("an EditError that says nothing") from None
            if dump_bytes(tf.doc) != before:
                raise RoundTripFailure(f"a refused edit changed the file ({exc})") from None
            continue
        done.append(edit)
        before = dump_bytes(tf.doc)
        again = parse_track(before)
        if _state(again) != _state(tf):
            raise RoundTripFailure(f"'{edit.label}' does not read back as made")
    for edit in reversed(done):
        edit.revert()
    if dump_bytes(tf.doc) != start:
        raise RoundTripFailure("undoing every edit does not restore the file")


# -- loaders ------------------------------------------------------------------------
_TMP: Path | None = None


def _scratch(name: str) -> Path:
    """A path in one private temporary folder, reused for the whole run."""
    global _TMP
    if _TMP is None or not _TMP.exists():
        _TMP = Path(tempfile.mkdtemp(prefix="soundsync-fuzz-"))
        atexit.register(cleanup)
    return _TMP / name


def cleanup() -> None:
    """Remove the temporary folder of the loaders' targets."""
    if _TMP is not None:
        shutil.rmtree(_TMP, ignore_errors=True)


def sound(data: bytes) -> None:
    """``open_sound`` on the bytes written to a file, then reading some samples
    as int16 and float32: only ``SoundError`` may come out, and what is read
    has the header's shape."""
    path = _scratch("input.wav")
    path.write_bytes(data)
    try:
        with open_sound(path) as src:
            for dtype in ("int16", "float32"):
                got = src.read(0, min(src.frames, 4096), dtype=dtype)
                if got.ndim != 2 or got.shape[1] != src.channels or got.dtype.name != dtype:
                    raise RoundTripFailure(f"read gave {got.shape} {got.dtype}")
                if dtype == "float32" and not np.isfinite(got).all():
                    raise RoundTripFailure("samples read that are NaN or infinite")
            if src.frames > 8:
                src.read(src.frames - 8, src.frames + 8)
    except SoundError as exc:
        if not str(exc):
            raise RoundTripFailure("a SoundError that says nothing") from None
    finally:
        try:
            os.unlink(path)
        except OSError:
            pass


def image(data: bytes) -> None:
    """``decode`` (whole and into a box) and ``load_image`` from a file: only
    ``ImageLoadError`` may come out, and a picture is an (h, w, 3) uint8 array."""
    for box in (None, (16, 8)):
        try:
            pic = decode(data, "fuzz.pix", box=box)
        except ImageLoadError as exc:
            if not str(exc):
                raise RoundTripFailure("an ImageLoadError that says nothing") from None
            continue
        rgb = pic.rgb
        if rgb.ndim != 3 or rgb.shape[2] != 3 or rgb.dtype.name != "uint8" or 0 in rgb.shape:
            raise RoundTripFailure(f"a picture of shape {rgb.shape} {rgb.dtype}")
        if box is not None and (rgb.shape[1] > box[0] or rgb.shape[0] > box[1]):
            raise RoundTripFailure(f"a picture of {rgb.shape} does not fit {box}")
    if data[:1] in (b"\x89", b"\x00"):  # now and then through a real file too
        path = _scratch("input.img")
        path.write_bytes(data)
        try:
            load_image(path)
        except ImageLoadError:
            pass


TARGETS = {
    "parser": parser,
    "views": views,
    "edits": edits,
    "sound": sound,
    "image": image,
}
