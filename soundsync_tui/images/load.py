"""Load keyshape images, identified by content, never by extension.

Alias projects name images like ``frog.10`` with no extension (FORMAT-NOTES
§14), so :func:`identify` looks at the first bytes: PNG, JPEG, TIFF, BMP,
SGI and PPM/PGM/PBM are decoded by Pillow (restricted to exactly those
plug-ins), Alias PIX -- which has no magic number and which Pillow does not
read -- by :mod:`soundsync_tui.images.pix`.  Anything else (GIF, EPS, PDF,
WebP, ...) is refused with a clear message, even when Pillow could read it.

Every failure is an :class:`ImageLoadError` naming the file and the reason;
:class:`ThumbnailCache` turns failures into a placeholder picture plus the
message so that a palette never crashes on a bad file.
"""

from __future__ import annotations

import io
import os
import threading
import warnings
from collections import OrderedDict
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from PIL import Image

from soundsync_tui.images import pix

PILLOW_FORMATS = ("PNG", "JPEG", "TIFF", "BMP", "SGI", "PPM")
"""Pillow plug-ins allowed to decode (by Pillow's format names)."""
SUPPORTED = ("PIX",) + PILLOW_FORMATS
MAX_FILE_BYTES = 64 * 1024 * 1024
"""Files larger than this are refused before reading."""
MAX_SIDE = pix.MAX_SIDE
MAX_PIXELS = pix.MAX_PIXELS

# Formats we recognise in order to refuse them by name.
_REFUSED_MAGIC = (
    (b"GIF87a", "GIF"),
    (b"GIF89a", "GIF"),
    (b"%!PS", "PostScript/EPS"),
    (b"\xc5\xd0\xd3\xc6", "EPS"),
    (b"%PDF", "PDF"),
    (b"8BPS", "Photoshop PSD"),
    (b"\x00\x00\x01\x00", "ICO"),
    (b"\x97JB2", "JBIG2"),
    (b"\xff\x4f\xff\x51", "JPEG 2000"),
    (b"\x00\x00\x00\x0cjP  ", "JPEG 2000"),
    (b"qoif", "QOI"),
    (b"DDS ", "DDS"),
    (b"<?xml", "XML/SVG"),
    (b"<svg", "SVG"),
)


class ImageLoadError(Exception):
    """An image that cannot be loaded.

    Attributes
    ----------
    path : str
        The file, as given.
    reason : str
        What went wrong, for a person.
    """

    def __init__(self, path: str | os.PathLike, reason: str):
        self.path = str(path)
        self.reason = reason
        super().__init__(f"{self.path}: {reason}")


@dataclass(frozen=True)
class Picture:
    """A decoded image.

    Attributes
    ----------
    rgb : numpy.ndarray
        ``uint8`` array ``(height, width, 3)``.
    format : str
        One of :data:`SUPPORTED`.
    """

    rgb: np.ndarray
    format: str

    @property
    def width(self) -> int:
        return int(self.rgb.shape[1])

    @property
    def height(self) -> int:
        return int(self.rgb.shape[0])


def identify(head: bytes) -> str | None:
    """Name the format of a file from its first bytes.

    Parameters
    ----------
    head : bytes
        At least the first 16 bytes of the file (fewer for a tiny file).

    Returns
    -------
    str or None
        A name from :data:`SUPPORTED`, the name of a known but refused format
        prefixed with ``"refused:"``, or None when nothing matches.
    """
    if head.startswith(b"\x89PNG\r\n\x1a\n"):
        return "PNG"
    if head.startswith(b"\xff\xd8\xff"):
        return "JPEG"
    if head[:4] in (b"II*\x00", b"MM\x00*"):
        return "TIFF"
    if head.startswith(b"BM"):
        return "BMP"
    if len(head) >= 2 and head[0:1] == b"P" and head[1:2] in b"123456":
        return "PPM"
    if _is_sgi(head):
        return "SGI"
    for magic, name in _REFUSED_MAGIC:
        if head.startswith(magic):
            return f"refused:{name}"
    if head.startswith(b"RIFF") and head[8:12] == b"WEBP":
        return "refused:WebP"
    if pix.looks_like_pix(head):
        return "PIX"
    return None


def _is_sgi(head: bytes) -> bool:
    # magic 474, storage 0/1, bytes per channel 1/2, dimension 1..3
    return (
        len(head) >= 6
        and head[:2] == b"\x01\xda"
        and head[2] in (0, 1)
        and head[3] in (1, 2)
        and head[4] == 0
        and head[5] in (1, 2, 3)
    )


def read_bytes(path: str | os.PathLike) -> bytes:
    """Read a file whole, refusing files over :data:`MAX_FILE_BYTES`."""
    try:
        with open(path, "rb") as fh:
            size = os.fstat(fh.fileno()).st_size
            if size > MAX_FILE_BYTES:
                raise ImageLoadError(path, f"file too large ({size} bytes)")
            return fh.read(MAX_FILE_BYTES + 1)
    except FileNotFoundError:
        raise ImageLoadError(path, "no such file") from None
    except IsADirectoryError:
        raise ImageLoadError(path, "is a directory, not an image") from None
    except OSError as exc:
        raise ImageLoadError(path, exc.strerror or str(exc)) from None


def decode(
    data: bytes, path: str | os.PathLike = "<bytes>", *, box: tuple[int, int] | None = None
) -> Picture:
    """Decode image bytes of any supported format.

    Parameters
    ----------
    data : bytes
        The file's content.
    path : str or PathLike
        Used in error messages only.
    box : (int, int), optional
        When given, the picture is reduced to fit ``box`` pixels (keeping its
        aspect ratio) as it is decoded, which is faster than decoding whole.

    Raises
    ------
    ImageLoadError
        Unknown or refused format, corrupt or truncated data, or an image
        over :data:`MAX_SIDE` / :data:`MAX_PIXELS` (a decompression bomb).
    """
    if not data:
        raise ImageLoadError(path, "empty file")
    fmt = identify(data[:32])
    if fmt is None:
        raise ImageLoadError(
            path, "not an image in a supported format (" + ", ".join(SUPPORTED) + ")"
        )
    if fmt.startswith("refused:"):
        raise ImageLoadError(
            path, f"{fmt[8:]} images are not supported (use " + ", ".join(SUPPORTED) + ")"
        )
    if fmt != "PIX":
        try:
            return Picture(_decode_pillow(data, fmt, path, box), fmt)
        except ImageLoadError:
            if not (fmt == "SGI" and pix.looks_like_pix(data)):  # a 474-pixel-wide PIX file
                raise
    rgb = _decode_pix(data, path)
    return Picture(rgb if box is None else resize_to_fit(rgb, *box), "PIX")


def load_image(path: str | os.PathLike, *, box: tuple[int, int] | None = None) -> Picture:
    """Load an image file, identified by its content (see :func:`decode`).

    Raises
    ------
    ImageLoadError
        See :func:`decode`; also for a missing or unreadable file.
    """
    return decode(read_bytes(path), path, box=box)


def _decode_pix(data: bytes, path) -> np.ndarray:
    try:
        return pix.decode_pix(data)
    except pix.PixError as exc:
        raise ImageLoadError(path, f"Alias PIX: {exc}") from None


def _decode_pillow(data: bytes, fmt: str, path, box) -> np.ndarray:
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error", Image.DecompressionBombWarning)
            with Image.open(io.BytesIO(data), formats=[fmt]) as im:
                w, h = im.size
                if w > MAX_SIDE or h > MAX_SIDE or w * h > MAX_PIXELS or w == 0 or h == 0:
                    raise ImageLoadError(path, f"{fmt}: image too large or empty ({w}x{h})")
                if box is not None and fmt == "JPEG":
                    im.draft("RGB", box)  # let the decoder scale down by 1/2..1/8
                im.load()
                rgb = _to_rgb_image(im)
                if box is not None:
                    rgb = _resize_image(rgb, *box)
                return np.asarray(rgb)
    except ImageLoadError:
        raise
    except (Image.DecompressionBombError, Image.DecompressionBombWarning) as exc:
        raise ImageLoadError(path, f"{fmt}: image too large ({exc})") from None
    except MemoryError:
        raise ImageLoadError(path, f"{fmt}: image too large to decode") from None
    except Exception as exc:  # Pillow raises many types on corrupt data
        reason = str(exc) or type(exc).__name__
        raise ImageLoadError(path, f"{fmt}: corrupt or truncated image ({reason})") from None


def _to_rgb_image(im: Image.Image) -> Image.Image:
    if im.mode in ("I", "I;16", "I;16B", "I;16L", "F"):
        arr = np.asarray(im, dtype=np.float64)
        hi = float(arr.max()) if arr.size else 0.0
        scale = 255.0 / (65535.0 if hi > 255 else 255.0)
        grey = np.clip(arr * scale, 0, 255).astype(np.uint8)
        return Image.fromarray(np.repeat(grey[:, :, None], 3, axis=2))
    if im.mode in ("RGBA", "LA", "PA") or (im.mode == "P" and "transparency" in im.info):
        rgba = np.asarray(im.convert("RGBA"), dtype=np.uint16)
        alpha = rgba[:, :, 3:4]
        return Image.fromarray(
            ((rgba[:, :, :3] * alpha + 127) // 255).astype(np.uint8)
        )  # over black
    return im if im.mode == "RGB" else im.convert("RGB")


def _resize_image(im: Image.Image, box_w: int, box_h: int) -> Image.Image:
    w, h = im.size
    tw, th = fit_size(w, h, box_w, box_h)
    if (tw, th) == (w, h):
        return im
    if tw < w and th < h:
        return im.resize((tw, th), Image.Resampling.BOX, reducing_gap=3.0)
    return im.resize((tw, th), Image.Resampling.BILINEAR)


def fit_size(width: int, height: int, box_w: int, box_h: int) -> tuple[int, int]:
    """The largest size with the aspect ratio of ``width x height`` within a box.

    Both results are at least 1 (for a non-empty box).
    """
    if width <= 0 or height <= 0 or box_w <= 0 or box_h <= 0:
        return (max(0, min(box_w, 1)), max(0, min(box_h, 1)))
    scale = min(box_w / width, box_h / height)
    return (max(1, min(box_w, round(width * scale))), max(1, min(box_h, round(height * scale))))


def resize_to_fit(rgb: np.ndarray, box_w: int, box_h: int) -> np.ndarray:
    """Resize an RGB array to fit a pixel box, keeping its aspect ratio."""
    h, w = rgb.shape[:2]
    if fit_size(w, h, box_w, box_h) == (w, h):
        return rgb
    return np.asarray(_resize_image(Image.fromarray(rgb), box_w, box_h))


def placeholder(size: int = 16) -> np.ndarray:
    """A square picture that says "no image": dark grey with a red cross."""
    size = max(2, size)
    img = np.full((size, size, 3), 48, dtype=np.uint8)
    idx = np.arange(size)
    for d in (-1, 0, 1):
        j = np.clip(idx + d, 0, size - 1)
        img[idx, j] = (200, 60, 60)
        img[idx, size - 1 - j] = (200, 60, 60)
    return img


@dataclass(frozen=True)
class Thumbnail:
    """A picture fitted to a pixel box, or a placeholder and the reason.

    Attributes
    ----------
    rgb : numpy.ndarray
        ``uint8`` ``(h, w, 3)``, within the requested box.
    error : str or None
        The load error (already a message for a person), None when fine.
    format : str or None
        The file's format when it loaded.
    """

    rgb: np.ndarray
    error: str | None = None
    format: str | None = None


class ThumbnailCache:
    """Decoded, resized pictures, keyed by file identity and box size.

    Safe to share between threads (palette and preview load in workers).
    A file is re-read when its modification time or size changes.

    Parameters
    ----------
    max_entries : int
        Thumbnails kept (least recently used are dropped).
    """

    def __init__(self, max_entries: int = 1024):
        self.max_entries = max_entries
        self._items: OrderedDict[tuple, Thumbnail] = OrderedDict()
        self._lock = threading.Lock()
        self.hits = 0
        self.misses = 0

    def thumbnail(self, path: str | os.PathLike, box_w: int, box_h: int) -> Thumbnail:
        """The image at ``path`` fitted in ``box_w x box_h`` pixels.

        Never raises for a bad file: the result then holds a placeholder and
        the error message.
        """
        key = self._key(path, box_w, box_h)
        with self._lock:
            hit = self._items.get(key)
            if hit is not None:
                self._items.move_to_end(key)
                self.hits += 1
                return hit
            self.misses += 1
        try:
            picture = load_image(path, box=(box_w, box_h))
            thumb = Thumbnail(picture.rgb, None, picture.format)
        except ImageLoadError as exc:
            side = max(2, min(box_w, box_h))
            thumb = Thumbnail(placeholder(side), str(exc), None)
        with self._lock:
            self._items[key] = thumb
            while len(self._items) > self.max_entries:
                self._items.popitem(last=False)
        return thumb

    def peek(self, path: str | os.PathLike, box_w: int, box_h: int) -> Thumbnail | None:
        """The cached thumbnail, or None when it would have to be loaded."""
        key = self._key(path, box_w, box_h)
        with self._lock:
            return self._items.get(key)

    def clear(self) -> None:
        """Forget every thumbnail."""
        with self._lock:
            self._items.clear()

    @staticmethod
    def _key(path, box_w: int, box_h: int) -> tuple:
        p = Path(path)
        try:
            st = p.stat()
            ident = (st.st_mtime_ns, st.st_size, st.st_ino)
        except OSError:
            ident = None
        return (str(p), ident, box_w, box_h)


DEFAULT_CACHE = ThumbnailCache()
"""The process-wide cache the widgets use unless handed another."""
