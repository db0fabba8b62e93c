"""The silent player: the real player's interface, a clock instead of a sound card.

It takes over when PortAudio is missing or there is no output device (normal
over SSH).  ``position`` advances with a clock (the wall clock unless one is
handed in) exactly as playback would, so the editor's playhead, loop and scrub
keep working; nothing sounds.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import numpy as np

from .voice import Voice, make_play_voice, make_scrub_voice


def as_playable(samples, rate) -> tuple[np.ndarray, int]:
    """Check and shape ``samples`` for playback: ``(n, 1)`` or ``(n, 2)``, float32 or int16.

    A 1-D array is mono; more than two channels are mixed down to mono.
    ``int16`` stays ``int16`` (half the memory; scaled as it plays), other
    integer types and floats become ``float32``.  Raises ``ValueError`` for an
    empty buffer or a rate that is not positive.
    """
    rate = int(rate)
    if rate <= 0:
        raise ValueError(f"sample rate must be positive, not {rate}")
    a = np.asarray(samples)
    if a.ndim == 1:
        a = a[:, None]
    if a.ndim != 2 or a.shape[0] == 0 or a.shape[1] == 0:
        raise ValueError(f"expected (frames,) or (frames, channels) samples, not shape {a.shape}")
    if a.shape[1] > 2:
        if a.dtype.kind in "iu":
            a = a / float(np.iinfo(a.dtype).max + 1)
        a = a.mean(axis=1, keepdims=True)
    if a.dtype == np.int16:
        return np.ascontiguousarray(a), rate
    if a.dtype.kind in "iu":
        a = a.astype(np.float32) / float(np.iinfo(a.dtype).max + 1)
    return np.ascontiguousarray(a, dtype=np.float32), rate


class SilentPlayer:
    """A player that plays nothing and keeps time.

    Parameters
    ----------
    reason : str
        Why there is no sound; the editor shows ``"audio off: <reason>"``.
    clock : callable, optional
        Seconds from a monotonic clock (default :func:`time.perf_counter`); a
        test hands in its own to move time by hand.
    """

    available = False

    def __init__(
        self, reason: str = "no audio output", *, clock: Callable[[], float] = time.perf_counter
    ):
        self.reason = reason
        self._clock = clock
        self.rate = 0
        self.length = 0
        self.channels = 0
        self._voice: Voice | None = None
        self._t0 = 0.0
        self._last = 0

    # -- the interface shared with the real player ------------------------
    def load(self, samples, rate) -> None:
        """Take the sound to play (1-D mono or ``(n, channels)``, float32 or int)."""
        buf, self.rate = as_playable(samples, rate)
        self.length, self.channels = buf.shape
        self.stop()
        self._last = 0

    def play(self, start_sample=0, end_sample=None, loop=False, speed=1.0, reverse=False) -> None:
        """Play ``[start_sample, end_sample)`` once or looping, at ``speed``, maybe reversed."""
        self._require()
        self._start(make_play_voice(self.length, start_sample, end_sample, loop, speed, reverse))

    def scrub(self, frame: int, fps: float) -> None:
        """Play exactly frame ``frame``'s span (1/fps s), replacing any scrub still playing."""
        self._require()
        voice = make_scrub_voice(self.length, self.rate, frame, fps)
        if voice is None:
            self.stop()
            return
        self._start(voice)

    def stop(self) -> None:
        """Stop at the current position."""
        if self._voice is not None:
            self._last = self.position
        self._voice = None

    @property
    def playing(self) -> bool:
        """True until a one-shot play or scrub has reached its end (or stop)."""
        v = self._voice
        if v is None:
            return False
        return v.loop or self._elapsed_samples(v) < (v.end - v.start)

    @property
    def position(self) -> int:
        """The sample index under the playhead."""
        v = self._voice
        if v is None:
            return self._last
        travelled = self._elapsed_samples(v)
        span = v.end - v.start
        if v.loop:
            travelled %= span
        travelled = min(travelled, span)
        if v.step > 0:
            return int(v.start + travelled)
        return int(max(v.start, v.end - 1 - travelled))

    def close(self) -> None:
        """Nothing to release."""
        self._voice = None

    # -- internals ---------------------------------------------------------
    def _require(self) -> None:
        if self.length == 0:
            raise RuntimeError("load() a sound before playing")

    def _start(self, voice: Voice) -> None:
        self._voice = voice
        self._t0 = self._clock()

    def _elapsed_samples(self, v: Voice) -> float:
        """Samples travelled since voice ``v`` (the one playing) started."""
        return (self._clock() - self._t0) * self.rate * abs(v.step)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
