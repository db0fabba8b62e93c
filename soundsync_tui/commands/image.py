"""``soundsync-tui image FILE [--width N] [--ascii]``: print a keyshape image as cells.

The quick way to look at a ``pix/`` file over SSH: any supported format
(identified by content, so ``frog.10`` with no extension works), drawn with
half blocks in truecolor by default, ``--colors 256`` for 256-colour
terminals, ``--ascii`` (or ``NO_COLOR`` set) for a pure-ASCII luminance ramp.
"""

from __future__ import annotations

import os
import shutil
import sys

from soundsync_tui.commands import UsageError
from soundsync_tui.images.load import ImageLoadError, load_image
from soundsync_tui.images.render import image_cells, render_cells, to_ansi
from soundsync_tui.model.text import shown


def add_arguments(parser) -> None:
    """Declare the command's options."""
    parser.add_argument(
        "file", metavar="FILE", help="an image file (PIX, SGI, PNG, JPEG, TIFF, BMP, PPM)"
    )
    parser.add_argument(
        "--width",
        type=int,
        default=None,
        metavar="N",
        help="width in cells (default: the terminal's width, at most 80)",
    )
    parser.add_argument(
        "--height",
        type=int,
        default=None,
        metavar="N",
        help="height limit in cells (default: from the image's aspect ratio)",
    )
    parser.add_argument("--ascii", action="store_true", help="pure ASCII, no colour")
    parser.add_argument(
        "--colors",
        choices=("truecolor", "256"),
        default="truecolor",
        help="colour depth of the half-block cells (default truecolor)",
    )


def run(args) -> int:
    """Print the image; 1 when it cannot be loaded, 2 on bad sizes."""
    if args.width is not None and not 1 <= args.width <= 1000:
        raise UsageError("--width must be between 1 and 1000")
    if args.height is not None and not 1 <= args.height <= 1000:
        raise UsageError("--height must be between 1 and 1000")
    try:
        picture = load_image(args.file)
    except ImageLoadError as exc:
        print(f"soundsync-tui image: error: {shown(str(exc))}", file=sys.stderr)
        return 1
    width = args.width
    if width is None:  # the terminal's width, never enlarging past a cell per pixel
        width = min(80, shutil.get_terminal_size((80, 24)).columns, picture.width)
    height = image_cells(picture.width, picture.height, width)
    if args.height is not None:
        height = min(height, args.height)
    mode = "ascii" if args.ascii or os.environ.get("NO_COLOR") else args.colors
    sys.stdout.write(to_ansi(render_cells(picture.rgb, width, height, mode)))
    sys.stdout.flush()
    return 0
