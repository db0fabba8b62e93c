"""Which way to draw images: terminal graphics (Kitty, Sixel) or cells.

Call :func:`choose_protocol` once, *before* the Textual app starts: the
detection (through textual-image) asks the terminal and reads its answer on
standard input, which is impossible once Textual owns the terminal.

Half-block cells are used everywhere the terminal has not been found to speak
a graphics protocol, over SSH by default (graphics over a remote link
are slow and the terminal query may time out), and inside tmux or GNU screen
(they do not pass the query through: tmux showed it as the pane's title);
``SOUNDSYNC_TUI_GRAPHICS`` =
``cells``, ``sixel``, ``kitty`` or ``auto`` (the default) overrides.
"""

from __future__ import annotations

import os
import sys

PROTOCOLS = ("cells", "sixel", "kitty")
ENV = "SOUNDSYNC_TUI_GRAPHICS"


def choose_protocol(env: dict[str, str] | None = None, *, is_tty: bool | None = None) -> str:
    """Choose ``"cells"``, ``"sixel"`` or ``"kitty"``.

    Parameters
    ----------
    env : dict, optional
        Environment (default ``os.environ``).
    is_tty : bool, optional
        Whether standard output is a terminal (default: asked).
    """
    env = os.environ if env is None else env
    setting = env.get(ENV, "auto").strip().lower()
    if setting in PROTOCOLS:
        return setting
    if setting not in ("", "auto"):
        return "cells"
    if env.get("SSH_CONNECTION") or env.get("SSH_TTY") or env.get("SSH_CLIENT"):
        return "cells"
    if env.get("TMUX") or env.get("STY") or env.get("TERM", "").startswith(("screen", "tmux")):
        return "cells"  # no probe: the multiplexer would show the query's bytes
    if is_tty is None:
        is_tty = bool(sys.__stdout__ and sys.__stdout__.isatty())
    if not is_tty or env.get("TERM", "") in ("", "dumb"):
        return "cells"
    try:
        from textual_image import _terminal, renderable
    except Exception:  # textual-image missing or broken: cells always work
        return "cells"
    try:
        _terminal.get_cell_size()  # cached by textual-image for its widgets
    except Exception:
        return "cells"
    if renderable.Image is renderable.SixelImage:
        return "sixel"
    if renderable.Image is renderable.TGPImage:
        return "kitty"
    return "cells"
