"""Helpers for the audio tests (a module name of its own: test folders have no __init__)."""

from __future__ import annotations

import soundfile as sf


def write_wav(path, data, rate=48000, subtype="PCM_16"):
    """Write an int16 ``(n, ch)`` or ``(n,)`` array as a sound file and return its path."""
    sf.write(str(path), data, rate, subtype=subtype)
    return path
