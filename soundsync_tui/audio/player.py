"""Playback through PortAudio (sounddevice), or silently when there is none.

:func:`make_player` returns a :class:`RealPlayer` when ``sounddevice`` imports
(it needs the system's PortAudio, ``apt-get install libportaudio2``) and an
output device exists, else a :class:`~soundsync_tui.audio.silent.SilentPlayer`
with the same interface; ``player.available`` and ``player.reason`` tell which.

The real player keeps one ``sounddevice.OutputStream`` running while a sound
is loaded.  Its callback only copies slices of the preloaded buffer (see
:class:`~soundsync_tui.audio.voice.Renderer`); requests reach it by one
attribute assignment, so a new scrub replaces one still playing and rapid
steps never queue up.
"""

from __future__ import annotations

import contextlib
from dataclasses import dataclass
from typing import Any

import numpy as np

from .silent import SilentPlayer, as_playable
from .voice import Renderer, make_play_voice, make_scrub_voice


@dataclass(frozen=True)
class Device:
    """An output device as PortAudio lists it."""

    index: int
    name: str
    hostapi: str
    channels: int
    default_rate: float
    is_default: bool

    def __str__(self) -> str:
        mark = "*" if self.is_default else " "
        return f"{mark} {self.index:>3}  {self.name} ({self.hostapi}, {self.channels} ch, {self.default_rate:g} Hz)"


def _import_sounddevice():
    """``(module, None)`` or ``(None, reason)``: importing it loads PortAudio."""
    # PortAudio installs silent ALSA and JACK error handlers itself, so nothing
    # reaches stderr (where Textual draws): no file descriptors are touched here.
    try:
        import sounddevice
    except OSError as exc:  # the PortAudio library is missing
        return None, f"PortAudio not found ({exc}); install it with: apt-get install libportaudio2"
    except Exception as exc:  # any failure means no sound, never a crash
        return None, f"sounddevice failed to load: {exc}"
    return sounddevice, None


def list_devices() -> list[Device]:
    """The output devices PortAudio sees (empty when it is missing)."""
    sd, _ = _import_sounddevice()
    if sd is None:
        return []
    try:
        devices = sd.query_devices()
        apis = sd.query_hostapis()
        default = sd.default.device[1]
    except Exception:
        return []
    out = []
    for i, d in enumerate(devices):
        if d["max_output_channels"] > 0:
            out.append(
                Device(
                    i,
                    str(d["name"]),
                    str(apis[d["hostapi"]]["name"]),
                    int(d["max_output_channels"]),
                    float(d["default_samplerate"]),
                    i == default,
                )
            )
    return out


def find_device(device, devices: list[Device]) -> Device | str:
    """The device meant by ``device`` (None: the default; an index; part of a name),
    or a reason string when there is none."""
    if not devices:
        return "no audio output device"
    if device is None or device == "":
        for d in devices:
            if d.is_default:
                return d
        return devices[0]
    text = str(device).strip()
    if text.isdigit():
        for d in devices:
            if d.index == int(text):
                return d
        return f"no output device number {text}"
    matches = [d for d in devices if text.lower() in d.name.lower()]
    if len(matches) == 1 or (matches and matches[0].name.lower() == text.lower()):
        return matches[0]
    names = ", ".join(repr(d.name) for d in devices)
    if not matches:
        return f"no output device named {text!r} (there are: {names})"
    return f"{text!r} names several devices: {', '.join(repr(d.name) for d in matches)}"


def make_player(device=None):
    """A real player on ``device``, or a silent one that says why.

    Parameters
    ----------
    device : int or str, optional
        A device index or part of its name (``--audio-device``); default: the system's.

    Returns
    -------
    RealPlayer or SilentPlayer
        Check ``.available`` and ``.reason``.
    """
    sd, reason = _import_sounddevice()
    if sd is None:
        return SilentPlayer(reason)
    found = find_device(device, list_devices())
    if isinstance(found, str):
        return SilentPlayer(found)
    return RealPlayer(sd, found)


class RealPlayer:
    """Plays through a ``sounddevice.OutputStream``.  Make one with :func:`make_player`.

    If the stream cannot be opened for a loaded sound, the player turns
    silent (``available`` becomes False, ``reason`` says why) and goes on
    keeping time.
    """

    BLOCK_SECONDS = 0.005

    def __init__(self, sd, device: Device):
        self._sd = sd
        self.device = device
        self.available = True
        self.reason = f"playing on {device.name}"
        self._stream: Any = None  # a sounddevice.OutputStream (no type information)
        self._renderer: Renderer | None = None
        self._silent: SilentPlayer | None = None
        self.rate = 0
        self.length = 0
        self.channels = 0
        self.blocksize = 0
        self.callback_errors = 0
        self.underflows = 0
        self._last = 0

    # -- loading -----------------------------------------------------------
    def load(self, samples, rate) -> None:
        """Take the sound (mono or stereo, float32 or int16 — half the memory) and
        open a stream at its rate."""
        buf, rate = as_playable(samples, rate)
        if buf.shape[1] > self.device.channels:
            scale = 1 / 32768 if buf.dtype == np.int16 else 1.0
            buf = np.ascontiguousarray(buf.mean(axis=1, keepdims=True) * scale, dtype=np.float32)
        self.close()
        self.rate, (self.length, self.channels) = rate, buf.shape
        self.blocksize = max(64, 1 << round(np.log2(rate * self.BLOCK_SECONDS)))
        self._renderer = Renderer(buf, rate)
        try:
            self._stream = self._sd.OutputStream(
                samplerate=rate,
                channels=self.channels,
                dtype="float32",
                blocksize=self.blocksize,
                latency="low",
                device=self.device.index,
                callback=self._callback,
            )
            self._stream.start()
        except Exception as exc:  # a device that refuses means silence, not a crash
            self._stream = None
            self._go_silent(f"cannot open {self.device.name} at {rate} Hz: {exc}", buf, rate)

    def _go_silent(self, reason, buf, rate):
        self.available = False
        self.reason = reason
        self._silent = SilentPlayer(reason)
        self._silent.load(buf, rate)

    def _callback(self, outdata, frames, time_info, status):
        # Runs in PortAudio's thread: copy slices only, never raise.
        try:
            if status.output_underflow:
                self.underflows += 1
            self._renderer.render(outdata)
        except Exception:
            self.callback_errors += 1
            outdata.fill(0)

    # -- the shared interface ------------------------------------------------
    def play(self, start_sample=0, end_sample=None, loop=False, speed=1.0, reverse=False) -> None:
        """Play ``[start_sample, end_sample)`` once or looping, at ``speed`` (1 or 1.25), maybe reversed."""
        if self._silent is not None:
            return self._silent.play(start_sample, end_sample, loop, speed, reverse)
        r = self._require()
        r.pending = make_play_voice(self.length, start_sample, end_sample, loop, speed, reverse)

    def scrub(self, frame: int, fps: float) -> None:
        """Play exactly frame ``frame``'s span (1/fps s) with short fades; replaces a scrub still playing."""
        if self._silent is not None:
            return self._silent.scrub(frame, fps)
        r = self._require()
        r.pending = make_scrub_voice(self.length, self.rate, frame, fps)

    def stop(self) -> None:
        """Stop (with a few milliseconds' fade)."""
        if self._silent is not None:
            return self._silent.stop()
        if self._renderer is not None:
            self._last = self.position
            self._renderer.pending = None

    @property
    def playing(self) -> bool:
        """True until a one-shot play or scrub has been output, or stop()."""
        if self._silent is not None:
            return self._silent.playing
        v = self._renderer.pending if self._renderer is not None else None
        if v is None or v.done:
            return False
        return self._stream is not None and bool(self._stream.active)  # a dead stream plays nothing

    @property
    def position(self) -> int:
        """The sample index being heard (the stream's latency taken into account)."""
        if self._silent is not None:
            return self._silent.position
        r = self._renderer
        if r is None or r.pending is None:
            return self._last
        latency = float(self._stream.latency) if self._stream is not None else 0.0
        return r.position(latency)

    @property
    def last_voice(self):
        """The request the callback is working on (for benchmarks: ``first_output``)."""
        return self._renderer.pending if self._renderer is not None else None

    def close(self) -> None:
        """Stop and close the stream."""
        if self._stream is not None:
            stream, self._stream = self._stream, None
            with contextlib.suppress(Exception):
                stream.stop()
                stream.close()
        if self._silent is not None:
            self._silent.close()

    def _require(self) -> Renderer:
        if self._renderer is None:
            raise RuntimeError("load() a sound before playing")
        return self._renderer

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
