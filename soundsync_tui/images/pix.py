"""Alias/Wavefront PIX images: a bounded numpy decoder and a small encoder.

The format (as ImageMagick's ``pix`` reader, the reference, reads it): a
big-endian header of five unsigned 16-bit values -- width, height, x offset,
y offset, bits per pixel (24 for colour, 8 for greyscale) -- then, for each
scanline from the top, runs of one count byte (1..255) followed by one pixel:
three bytes *blue, green, red* at 24 bits, one grey byte at 8 bits.

The decoder is strict where the format is well defined: a run count of 0, a
run that crosses the end of its scanline, a truncated file or dimensions over
the limits are errors (:class:`PixError`), never a crash and never a huge
allocation.  Every size is checked before anything is allocated.

The encoder exists for the project's fixtures (the demo images and tests).
"""

from __future__ import annotations

import struct

import numpy as np

HEADER = struct.Struct(">5H")
MAX_SIDE = 16384
"""Largest width or height accepted."""
MAX_PIXELS = 40_000_000
"""Largest pixel count accepted (a decompression-bomb bound)."""


class PixError(ValueError):
    """A PIX file that cannot be decoded; the message says why."""


def parse_header(data: bytes) -> tuple[int, int, int, int, int]:
    """Read and check a PIX header.

    Parameters
    ----------
    data : bytes
        The file's bytes (at least the first 10).

    Returns
    -------
    tuple of int
        ``(width, height, x_offset, y_offset, bits_per_pixel)``.

    Raises
    ------
    PixError
        When the header is short, a side is 0 or over :data:`MAX_SIDE`, the
        pixel count is over :data:`MAX_PIXELS`, or the depth is not 8 or 24.
    """
    if len(data) < HEADER.size:
        raise PixError(f"truncated header ({len(data)} of {HEADER.size} bytes)")
    width, height, x_off, y_off, bpp = HEADER.unpack_from(data)
    if bpp not in (8, 24):
        raise PixError(f"unsupported bits per pixel {bpp} (expected 8 or 24)")
    if width == 0 or height == 0:
        raise PixError(f"empty image ({width}x{height})")
    if width > MAX_SIDE or height > MAX_SIDE:
        raise PixError(f"image too large ({width}x{height}; the limit is {MAX_SIDE} a side)")
    if width * height > MAX_PIXELS:
        raise PixError(f"image too large ({width}x{height} = {width * height} pixels)")
    return width, height, x_off, y_off, bpp


def looks_like_pix(data: bytes) -> bool:
    """Tell whether bytes start like a plausible PIX file.

    The header has no magic number, so this checks that the header is valid
    (see :func:`parse_header`) and that the first run count is nonzero.
    """
    try:
        parse_header(data)
    except PixError:
        return False
    return len(data) > HEADER.size and data[HEADER.size] != 0


def decode_pix(data: bytes) -> np.ndarray:
    """Decode a PIX file.

    Parameters
    ----------
    data : bytes
        The whole file.

    Returns
    -------
    numpy.ndarray
        ``uint8`` array of shape ``(height, width, 3)`` in RGB order (an 8-bit
        file gives grey in all three channels).

    Raises
    ------
    PixError
        For any malformed, truncated or oversized file.
    """
    width, height, _x, _y, bpp = parse_header(data)
    channels = 3 if bpp == 24 else 1
    record = 1 + channels
    total = width * height
    body = memoryview(data)[HEADER.size :]
    # No valid file needs more records than pixels: read at most that many.
    n_records = min(len(body) // record, total)
    if n_records == 0:
        raise PixError("truncated: no pixel data after the header")
    records = np.frombuffer(body[: n_records * record], dtype=np.uint8).reshape(n_records, record)
    counts = records[:, 0].astype(np.int64)
    ends = np.cumsum(counts)
    # The image ends with the run that reaches the last pixel.
    last = int(np.searchsorted(ends, total))
    if last < n_records:
        counts = counts[: last + 1]
        ends = ends[: last + 1]
    zero = np.flatnonzero(counts == 0)
    if zero.size:
        i = int(zero[0])
        raise PixError(f"run count 0 at byte {HEADER.size + i * record}")
    if last >= n_records:
        rows_done = int(ends[-1]) // width
        raise PixError(f"truncated: {rows_done} of {height} scanlines decoded")
    starts = ends - counts
    crossing = np.flatnonzero(starts // width != (ends - 1) // width)
    if crossing.size:
        i = int(crossing[0])
        row = int(starts[i]) // width
        raise PixError(
            f"run at byte {HEADER.size + i * record} crosses the end of scanline {row} "
            f"(starts at column {int(starts[i]) % width}, {int(counts[i])} pixels)"
        )
    if channels == 3:
        runs = records[: last + 1, 3:0:-1]  # stored blue, green, red
    else:
        runs = np.repeat(records[: last + 1, 1:], 3, axis=1)
    # reorder the (few) runs, not the (many) pixels; repeat gives a fresh array
    return np.repeat(runs, counts, axis=0).reshape(height, width, 3)


def encode_pix(rgb: np.ndarray, *, bits: int = 24, x_offset: int = 0, y_offset: int = 0) -> bytes:
    """Encode an image as PIX (for fixtures and the demo project).

    Parameters
    ----------
    rgb : numpy.ndarray
        ``uint8`` array ``(height, width, 3)``; for ``bits=8`` a ``(height,
        width)`` grey array (or RGB, whose mean is taken).
    bits : {24, 8}
        Bits per pixel.
    x_offset, y_offset : int
        Written into the header as they are.

    Returns
    -------
    bytes
        The file's content, runs never crossing a scanline.
    """
    img = np.asarray(rgb, dtype=np.uint8)
    if bits == 8:
        if img.ndim == 3:
            img = img.mean(axis=2).round().astype(np.uint8)
        img = img[:, :, None]
    elif bits == 24:
        img = img[:, :, ::-1]  # to blue, green, red
    else:
        raise ValueError("bits must be 8 or 24")
    height, width = img.shape[:2]
    parse_header(HEADER.pack(width, height, x_offset, y_offset, bits))
    out = bytearray(HEADER.pack(width, height, x_offset, y_offset, bits))
    for row in img:
        change = np.flatnonzero(np.any(row[1:] != row[:-1], axis=1)) + 1
        bounds = np.concatenate(([0], change, [width]))
        for a, b in zip(bounds[:-1], bounds[1:], strict=True):
            pixel = bytes(row[a])
            n = int(b - a)
            while n > 0:
                run = min(n, 255)
                out.append(run)
                out += pixel
                n -= run
    return bytes(out)
