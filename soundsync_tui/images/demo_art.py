"""Generate the demo project's keyshape images (fixtures, not runtime code).

The frog keyset of the manual names ``frog.0`` (open), ``frog.10`` (closed),
``frog.20`` (wide), ``frog.30`` (open2), ``frog.40`` (croak), ``stomp.60``
(stomp) and ``stomp.70`` (lift).  This draws a distinct mouth or foot for each,
plus a short reference sequence ``ref.1`` ... ``ref.12`` (a frog hopping
across, as reference footage), and writes some as PNG and some as Alias PIX
(24-bit and 8-bit) with the project's own encoder, all without extensions,
as an Alias project would.

Regenerate the committed files with ``python -m soundsync_tui.images.demo_art``.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw

from soundsync_tui.images.pix import encode_pix

DEMO_PIX = Path(__file__).resolve().parents[1] / "demo" / "frog" / "pix"
SIZE = (96, 72)
SKY = (168, 200, 224)
GREEN = (70, 160, 60)
DARK_GREEN = (30, 90, 30)
MOUTH = (120, 20, 40)
TONGUE = (220, 90, 110)
SAC = (236, 220, 120)
GROUND = (120, 84, 50)

# name -> (drawing function, format: "png" | "pix24" | "pix8")
KEYSHAPES: dict[str, tuple[str, str]] = {
    "frog.0": ("open", "png"),
    "frog.10": ("closed", "pix24"),
    "frog.20": ("wide", "png"),
    "frog.30": ("open2", "pix24"),
    "frog.40": ("croak", "png"),
    "stomp.60": ("stomp", "pix24"),
    "stomp.70": ("lift", "png"),
}
REFERENCE = ("ref", 1, 12, "pix8")


def _head(draw: ImageDraw.ImageDraw) -> None:
    draw.ellipse((10, 14, 86, 66), fill=GREEN, outline=DARK_GREEN)
    for cx in (30, 66):
        draw.ellipse((cx - 11, 4, cx + 11, 26), fill=GREEN, outline=DARK_GREEN)
        draw.ellipse((cx - 7, 8, cx + 7, 22), fill=(250, 250, 240))
        draw.ellipse((cx - 3, 12, cx + 3, 20), fill=(10, 10, 10))


def draw_keyshape(shape: str) -> np.ndarray:
    """Draw one keyshape ("open", "closed", "wide", "open2", "croak", "stomp", "lift")."""
    im = Image.new("RGB", SIZE, SKY)
    d = ImageDraw.Draw(im)
    if shape in ("stomp", "lift"):
        d.rectangle((0, 58, 95, 71), fill=GROUND)
        lift = 0 if shape == "stomp" else 22
        if lift:
            d.ellipse((22, 54, 74, 62), fill=(90, 70, 45))  # shadow
        d.rectangle((40, 0, 56, 44 - lift), fill=GREEN, outline=DARK_GREEN)  # leg
        toes = [(18, 58 - lift), (34, 50 - lift), (48, 58 - lift), (62, 50 - lift), (78, 58 - lift)]
        d.polygon([(36, 40 - lift), (60, 40 - lift)] + toes[::-1], fill=GREEN, outline=DARK_GREEN)
        for x, y in toes[::2]:
            d.ellipse((x - 4, y - 4, x + 4, y + 4), fill=DARK_GREEN)
        return np.asarray(im).copy()
    _head(d)
    if shape == "closed":
        d.line((28, 46, 48, 50, 68, 46), fill=MOUTH, width=3)
    elif shape == "open":
        d.ellipse((32, 38, 64, 58), fill=MOUTH)
        d.ellipse((40, 50, 56, 58), fill=TONGUE)
    elif shape == "wide":
        d.chord((16, 30, 80, 60), 0, 180, fill=MOUTH)
        d.rectangle((24, 45, 72, 48), fill=(250, 250, 240))
    elif shape == "open2":
        d.ellipse((36, 32, 60, 62), fill=MOUTH)
        d.ellipse((42, 52, 54, 60), fill=TONGUE)
    elif shape == "croak":
        d.line((30, 42, 66, 42), fill=MOUTH, width=2)
        d.ellipse((24, 46, 72, 71), fill=SAC, outline=(180, 160, 70))
    else:
        raise ValueError(f"unknown keyshape {shape!r}")
    return np.asarray(im).copy()


def draw_reference(i: int, count: int) -> np.ndarray:
    """Frame ``i`` (1-based) of the reference: a frog silhouette hopping right."""
    im = Image.new("RGB", SIZE, (200, 200, 200))
    d = ImageDraw.Draw(im)
    d.rectangle((0, 60, 95, 71), fill=(90, 90, 90))
    t = (i - 1) / max(1, count - 1)
    x = 8 + t * 64
    y = 40 - 30 * abs(np.sin(t * np.pi * 2))
    d.ellipse((x, y, x + 24, y + 18), fill=(40, 40, 40))
    d.ellipse((x + 14, y - 6, x + 22, y + 2), fill=(40, 40, 40))
    return np.asarray(im).copy()


def _write(path: Path, rgb: np.ndarray, fmt: str) -> None:
    if fmt == "png":
        Image.fromarray(rgb).save(path, format="PNG", optimize=True)
    elif fmt == "pix24":
        path.write_bytes(encode_pix(rgb, bits=24))
    elif fmt == "pix8":
        path.write_bytes(encode_pix(rgb, bits=8))
    else:
        raise ValueError(fmt)


def generate(dest: Path = DEMO_PIX) -> list[Path]:
    """Write every demo image into ``dest`` and return their paths."""
    dest.mkdir(parents=True, exist_ok=True)
    written = []
    for name, (shape, fmt) in KEYSHAPES.items():
        _write(dest / name, draw_keyshape(shape), fmt)
        written.append(dest / name)
    base, first, last, fmt = REFERENCE
    for i in range(first, last + 1):
        _write(dest / f"{base}.{i}", draw_reference(i, last - first + 1), fmt)
        written.append(dest / f"{base}.{i}")
    return written


def main(argv: list[str] | None = None) -> int:
    """Regenerate the images (into the folder given, else the demo's ``pix/``)."""
    argv = sys.argv[1:] if argv is None else argv
    dest = Path(argv[0]) if argv else DEMO_PIX
    for path in generate(dest):
        print(path)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
