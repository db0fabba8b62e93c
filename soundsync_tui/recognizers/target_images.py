"""The standard images of the built-in mouth-shape targets, drawn with Pillow.

Each is a 32 x 24 PNG beside the recognizers' ``.config`` files (which name
them): a mouth on skin, the opening dark, teeth white, the tongue red.  The
committed images are this module's output; run it to draw them again::

    python -m soundsync_tui.recognizers.target_images
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

SIZE = (32, 24)
SKIN = (236, 196, 164)
LIP = (170, 70, 70)
DARK = (60, 20, 30)
TOOTH = (250, 250, 245)
TONGUE = (215, 90, 100)


@dataclass(frozen=True)
class Mouth:
    """A mouth: an opening ``width`` x ``height`` pixels (height 0: closed lips),
    teeth showing at the top and/or bottom, a raised tongue, the lower lip under
    the upper teeth (F, V)."""

    width: int
    height: int
    upper_teeth: bool = False
    lower_teeth: bool = False
    tongue: bool = False
    bite: bool = False


# Rhubarb Lip Sync's shapes (its documentation describes each), Preston Blair's
# set as Papagayo draws it, and the volume recognizer's three openings.
MOUTHS: dict[str, Mouth] = {
    "rhubarb-A": Mouth(18, 0),  # M B P: lips pressed
    "rhubarb-B": Mouth(20, 4, upper_teeth=True, lower_teeth=True),  # most consonants
    "rhubarb-C": Mouth(20, 8, upper_teeth=True),  # EH AE: open
    "rhubarb-D": Mouth(22, 14, upper_teeth=True, lower_teeth=True),  # AA: wide open
    "rhubarb-E": Mouth(14, 9),  # AO ER: slightly rounded
    "rhubarb-F": Mouth(8, 7),  # UW OW W: puckered
    "rhubarb-G": Mouth(18, 4, upper_teeth=True, bite=True),  # F V
    "rhubarb-H": Mouth(20, 10, upper_teeth=True, tongue=True),  # L
    "rhubarb-X": Mouth(16, 0),  # rest
    "preston-AI": Mouth(22, 14, upper_teeth=True, lower_teeth=True),
    "preston-E": Mouth(20, 6, upper_teeth=True, lower_teeth=True),
    "preston-O": Mouth(14, 10),
    "preston-U": Mouth(9, 7),
    "preston-etc": Mouth(20, 4, upper_teeth=True, lower_teeth=True),
    "preston-FV": Mouth(18, 4, upper_teeth=True, bite=True),
    "preston-L": Mouth(20, 10, upper_teeth=True, tongue=True),
    "preston-MBP": Mouth(18, 0),
    "preston-WQ": Mouth(7, 6),
    "preston-rest": Mouth(16, 0),
    "volume-closed": Mouth(18, 0),
    "volume-half": Mouth(20, 7, upper_teeth=True),
    "volume-extreme": Mouth(22, 14, upper_teeth=True, lower_teeth=True),
}


def draw(mouth: Mouth):
    """The picture of ``mouth`` (a Pillow RGB image of :data:`SIZE`)."""
    from PIL import Image, ImageDraw

    w, h = SIZE
    img = Image.new("RGB", SIZE, SKIN)
    d = ImageDraw.Draw(img)
    cx, cy = w // 2, h // 2
    half = mouth.width // 2
    if mouth.height == 0:
        d.rectangle([cx - half, cy - 1, cx + half, cy + 1], fill=LIP)
        d.line([cx - half, cy, cx + half, cy], fill=DARK)
        return img
    top, bottom = cy - (mouth.height + 1) // 2, cy + mouth.height // 2
    d.ellipse([cx - half - 2, top - 2, cx + half + 2, bottom + 2], fill=LIP)
    d.ellipse([cx - half, top, cx + half, bottom], fill=DARK)
    inner = max(1, half - 2)
    if mouth.tongue:
        d.ellipse([cx - inner + 2, top + 1, cx + inner - 2, bottom], fill=TONGUE)
    if mouth.upper_teeth:
        d.rectangle([cx - inner, top, cx + inner, top + 1], fill=TOOTH)
    if mouth.lower_teeth:
        d.rectangle([cx - inner, bottom - 1, cx + inner, bottom], fill=TOOTH)
    if mouth.bite:
        d.rectangle([cx - half, bottom - 1, cx + half, bottom + 2], fill=LIP)
    return img


def filename(name: str) -> str:
    """The file of the image called ``name`` (``rhubarb-A`` -> ``rhubarb-A.png``)."""
    return f"{name}.png"


def main(folder: Path | None = None) -> list[Path]:
    """Draw every image into ``folder`` (default: beside this module)."""
    folder = Path(__file__).parent if folder is None else Path(folder)
    out = []
    for name, mouth in MOUTHS.items():
        path = folder / filename(name)
        draw(mouth).save(path, optimize=True)
        out.append(path)
    return out


if __name__ == "__main__":  # pragma: no cover
    for p in main():
        print(p)
