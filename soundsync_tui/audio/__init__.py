"""Sound: open files (``source``), the waveform pyramid (``peaks``, ``peaks_cache``)
and playback (``player``, with a silent fallback in ``silent``; the recording fake
for UI tests is ``soundsync_dev.fake_player``, outside the package).

This package never imports Textual, and importing it does not import
``sounddevice`` (that happens in :func:`make_player`), so it works where
PortAudio is missing.
"""

from __future__ import annotations

from .peaks import Cancelled, Pyramid
from .peaks_build import build_pyramid
from .peaks_cache import load_or_build_pyramid
from .player import Device, RealPlayer, list_devices, make_player
from .silent import SilentPlayer
from .source import SoundError, SoundSource, open_sound

__all__ = [
    "Cancelled",
    "Device",
    "Pyramid",
    "RealPlayer",
    "SilentPlayer",
    "SoundError",
    "SoundSource",
    "build_pyramid",
    "list_devices",
    "load_or_build_pyramid",
    "make_player",
    "open_sound",
]
