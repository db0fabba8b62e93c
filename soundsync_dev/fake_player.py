"""A recording fake player for the editor's unit tests.

It has the players' interface and validation, plays nothing, and records
every call in ``calls`` as tuples::

    ("load", frames, channels, rate)
    ("play", start, end, loop, speed, reverse)
    ("scrub", frame, fps, start_sample, end_sample)
    ("stop",)

``playing`` and ``position`` are plain attributes a test may set; ``play``
and ``scrub`` set them as a real player would at the start of playback.  The
real player is proven by the tests that run it through PortAudio; use this
one only to check what the UI asks for.
"""

from __future__ import annotations

from soundsync_tui.audio.silent import as_playable
from soundsync_tui.audio.voice import make_play_voice, make_scrub_voice


class FakePlayer:
    """Records calls; ``available`` and ``reason`` are whatever the test says."""

    def __init__(self, available: bool = True, reason: str = "fake player"):
        self.available = available
        self.reason = reason
        self.calls: list[tuple] = []
        self.playing = False
        self.position = 0
        self.rate = 0
        self.length = 0
        self.channels = 0

    def load(self, samples, rate) -> None:
        buf, self.rate = as_playable(samples, rate)
        self.length, self.channels = buf.shape
        self.calls.append(("load", self.length, self.channels, self.rate))
        self.playing, self.position = False, 0

    def play(self, start_sample=0, end_sample=None, loop=False, speed=1.0, reverse=False) -> None:
        self._require()
        v = make_play_voice(self.length, start_sample, end_sample, loop, speed, reverse)
        self.calls.append(("play", v.start, v.end, bool(loop), float(speed), bool(reverse)))
        self.playing = True
        self.position = int(v.begin)

    def scrub(self, frame: int, fps: float) -> None:
        self._require()
        v = make_scrub_voice(self.length, self.rate, frame, fps)
        span = (v.start, v.end) if v is not None else (None, None)
        self.calls.append(("scrub", int(frame), float(fps), *span))
        self.playing = v is not None
        if v is not None:
            self.position = v.start

    def stop(self) -> None:
        self.calls.append(("stop",))
        self.playing = False

    def close(self) -> None:
        self.playing = False

    def names(self) -> list[str]:
        """The names of the calls made, in order (``["load", "play", "stop"]``)."""
        return [c[0] for c in self.calls]

    def _require(self) -> None:
        if self.length == 0:
            raise RuntimeError("load() a sound before playing")
