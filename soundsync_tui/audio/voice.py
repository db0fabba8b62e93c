"""What the players play: a :class:`Voice` (one play or scrub request) and the
:class:`Renderer` that turns the current voice into output blocks.

A voice is made in the caller's thread, fully prepared (range, direction,
speed, fade envelope), and handed over by one attribute assignment; the audio
callback only reads it and copies slices of the preloaded buffer through
preallocated work arrays.  No allocation of sample buffers, no I/O and no
lock happen in :meth:`Renderer.render`.
"""

from __future__ import annotations

import math
import time

import numpy as np

from soundsync_tui.model import timing

SCRUB_FADE_S = 0.002  # fade in/out of a scrubbed frame
STOP_FADE_S = 0.003  # fade-out of a voice that is cut off (stop, or replaced)
MAX_BLOCK = 8192


class Voice:
    """One request: play ``[start, end)`` (once or looping, at ``step`` samples
    per output sample; negative for reverse), with an optional gain envelope.

    The callback sets ``done`` when a one-shot voice has been fully output
    and ``first_output`` (a ``time.perf_counter()`` value) when it first
    writes the voice's samples.
    """

    __slots__ = (
        "start",
        "end",
        "loop",
        "step",
        "envelope",
        "kind",
        "frame",
        "done",
        "first_output",
        "requested",
    )

    def __init__(self, start, end, loop=False, step=1.0, envelope=None, kind="play", frame=None):
        self.start = int(start)
        self.end = int(end)
        self.loop = bool(loop)
        self.step = float(step)
        self.envelope = envelope
        self.kind = kind
        self.frame = frame
        self.done = False
        self.first_output = None
        self.requested = time.perf_counter()

    @property
    def begin(self) -> float:
        """Where the read position starts: ``start``, or ``end - 1`` in reverse."""
        return float(self.start) if self.step > 0 else float(self.end - 1)

    def __repr__(self) -> str:
        return f"Voice({self.kind}, {self.start}..{self.end}, step={self.step}, loop={self.loop})"


def make_play_voice(length, start, end, loop=False, speed=1.0, reverse=False) -> Voice:
    """Validate a play request against a buffer of ``length`` frames.

    Raises ``ValueError`` for a speed other than 0.25 .. 4 or an empty range.
    """
    speed = float(speed)
    if not math.isfinite(speed) or not 0.25 <= speed <= 4.0:
        raise ValueError(f"speed must be between 0.25 and 4, not {speed!r}")
    start = max(0, int(start))
    end = length if end is None else min(int(end), length)
    if end <= start:
        raise ValueError(f"nothing to play between samples {start} and {end}")
    return Voice(start, end, loop=loop, step=-speed if reverse else speed)


def make_scrub_voice(length, rate, frame, fps) -> Voice | None:
    """The voice that plays exactly frame ``frame``'s span (1/fps s) with short fades.

    Returns ``None`` when the frame lies outside the sound.
    """
    fps = timing.check_fps(fps)
    start, end = timing.frame_span(int(frame), fps, rate)
    start, end = max(0, start), min(end, length)
    if end <= start:
        return None
    n = end - start
    fade = max(1, min(int(round(rate * SCRUB_FADE_S)), n // 4))
    env = np.ones(n, np.float32)
    ramp = (0.5 - 0.5 * np.cos(np.pi * (np.arange(fade) + 0.5) / fade)).astype(np.float32)
    env[:fade] = ramp
    env[n - fade :] = np.minimum(env[n - fade :], ramp[::-1])
    return Voice(start, end, envelope=env, kind="scrub", frame=int(frame))


class _Cursor:
    """The callback's own state for one voice."""

    __slots__ = ("voice", "pos", "fade_left")

    def __init__(self):
        self.voice = None
        self.pos = 0.0
        self.fade_left = 0


class Renderer:
    """Renders the current voice of a preloaded ``(n, channels)`` float32 or int16 buffer.

    ``pending`` is the voice wanted (``None``: silence); the audio thread's
    :meth:`render` notices a new one at its next block, and fades out the one
    it replaces instead of cutting it.
    """

    def __init__(self, buffer: np.ndarray, rate: int):
        if buffer.dtype not in (np.float32, np.int16) or buffer.ndim != 2:
            raise ValueError("the buffer must be (frames, channels) float32 or int16")
        self.buffer = buffer
        # int16 buffers (half the memory of float32) are scaled block by block
        self.scale = np.float32(1 / 32768) if buffer.dtype == np.int16 else None
        self.rate = int(rate)
        self.length = len(buffer)
        ch = buffer.shape[1]
        self.pending: Voice | None = None
        self._cur = _Cursor()
        self._old = _Cursor()
        self.fade_len = max(1, int(round(rate * STOP_FADE_S)))
        self._fade_out = np.linspace(1.0, 0.0, self.fade_len + 2, dtype=np.float32)[1:-1]
        self._ramp = np.arange(MAX_BLOCK, dtype=np.float64)
        self._pp = np.empty(MAX_BLOCK, np.float64)
        self._fl = np.empty(MAX_BLOCK, np.float64)
        self._i0 = np.empty(MAX_BLOCK, np.intp)
        self._i1 = np.empty(MAX_BLOCK, np.intp)
        self._frac = np.empty(MAX_BLOCK, np.float32)
        self._raw = np.empty((MAX_BLOCK, ch), buffer.dtype)
        self._tmp = np.empty((MAX_BLOCK, ch), np.float32)
        self._tmp2 = np.empty((MAX_BLOCK, ch), np.float32)
        # for the playhead: read position at the start of the last block, and when
        self.block_pos = 0.0
        self.block_time = 0.0

    # -- the audio thread ------------------------------------------------
    def render(self, out: np.ndarray) -> None:
        """Fill ``out`` (``(frames, channels)`` float32) with the next block."""
        n = len(out)
        start = 0
        while start < n:  # PortAudio may ask for more than MAX_BLOCK frames
            stop = min(n, start + MAX_BLOCK)
            self._render_block(out[start:stop])
            start = stop

    def _render_block(self, out):
        want = self.pending
        cur = self._cur
        if want is not cur.voice:
            if cur.voice is not None and not cur.voice.done:
                old = self._old  # fade out what was sounding instead of clicking
                old.voice, old.pos, old.fade_left = cur.voice, cur.pos, self.fade_len
            cur.voice = want
            if want is not None:
                cur.pos = want.begin
        self.block_time = time.perf_counter()
        self.block_pos = cur.pos
        v = cur.voice
        if v is None or v.done:
            out.fill(0.0)
        else:
            self._voice_into(cur, out)
            if v.first_output is None:
                v.first_output = self.block_time
        old = self._old
        if old.fade_left > 0 and old.voice is not None:
            m = min(len(out), old.fade_left)
            tmp = self._tmp2[:m]
            k = self.fade_len - old.fade_left
            self._voice_into(old, tmp)
            gain = self._fade_out[k : k + m]
            for ch in range(tmp.shape[1]):
                np.multiply(tmp[:, ch], gain, out=tmp[:, ch])
            np.add(out[:m], tmp, out=out[:m])
            old.fade_left -= m
            if old.fade_left <= 0:
                old.voice = None

    def _voice_into(self, cur, out):
        """Write ``len(out)`` frames of ``cur``'s voice; zero-fill after a one-shot's end."""
        v = cur.voice
        n = len(out)
        if v.step == 1.0 and cur.pos.is_integer():
            self._forward(cur, v, out, n)
        else:
            self._resample(cur, v, out, n)

    def _forward(self, cur, v, out, n):
        k = 0
        buf = self.buffer
        while k < n:
            p = int(cur.pos)
            avail = v.end - p
            if avail <= 0:
                if v.loop:
                    cur.pos = float(v.start)
                    continue
                if cur is self._cur:
                    v.done = True
                out[k:].fill(0.0)
                return
            c = min(n - k, avail)
            seg = out[k : k + c]
            self._load(seg, buf[p : p + c])
            if v.envelope is not None:
                o = p - v.start
                env = v.envelope[o : o + c]
                for ch in range(seg.shape[1]):
                    np.multiply(seg[:, ch], env, out=seg[:, ch])
            k += c
            cur.pos = float(p + c)

    def _load(self, dst, src):
        """Copy frames into float32 ``dst``, scaling int16 ones to [-1, 1)."""
        if self.scale is None:
            dst[...] = src
        else:
            np.copyto(dst, src, casting="unsafe")
            np.multiply(dst, self.scale, out=dst)

    def _resample(self, cur, v, out, n):
        """Any speed or direction: linear interpolation between neighbouring frames."""
        pp = self._pp[:n]
        np.multiply(self._ramp[:n], v.step, out=pp)
        pp += cur.pos
        lo, hi = float(v.start), float(v.end)
        if v.loop:
            pp -= lo
            np.mod(pp, hi - lo, out=pp)
            pp += lo
            c = n
        elif v.step > 0:
            c = max(0, min(n, math.ceil((hi - cur.pos) / v.step)))
        else:
            c = max(0, min(n, math.floor((cur.pos - lo) / -v.step) + 1))
        if c:
            fl = self._fl[:c]
            np.floor(pp[:c], out=fl)
            i0, i1 = self._i0[:c], self._i1[:c]
            np.copyto(i0, fl, casting="unsafe")
            np.clip(i0, v.start, v.end - 1, out=i0)
            np.add(i0, 1, out=i1)
            np.clip(i1, v.start, v.end - 1, out=i1)
            seg = out[:c]
            tmp = self._tmp[:c]
            if self.scale is None:
                np.take(self.buffer, i0, axis=0, out=seg, mode="clip")  # 'raise' would buffer
                np.take(self.buffer, i1, axis=0, out=tmp, mode="clip")
            else:
                raw = self._raw[:c]
                np.take(self.buffer, i0, axis=0, out=raw, mode="clip")
                self._load(seg, raw)
                np.take(self.buffer, i1, axis=0, out=raw, mode="clip")
                self._load(tmp, raw)
            np.subtract(tmp, seg, out=tmp)
            np.subtract(pp[:c], fl, out=fl)  # the fractions
            frac = self._frac[:c]
            np.copyto(frac, fl, casting="same_kind")
            # one channel at a time: same dtypes, no broadcasting, so no ufunc buffers
            for ch in range(tmp.shape[1]):
                np.multiply(tmp[:, ch], frac, out=tmp[:, ch])
            np.add(seg, tmp, out=seg)
        if c < n:
            out[c:].fill(0.0)
            if cur is self._cur:
                v.done = True
        next_pos = cur.pos + n * v.step
        if v.loop:
            next_pos = lo + math.fmod(next_pos - lo, hi - lo)
            if next_pos < lo:
                next_pos += hi - lo
        cur.pos = next_pos

    # -- the caller's thread ---------------------------------------------
    def position(self, latency: float = 0.0) -> int:
        """The sample index being heard, from the last block and the time since."""
        v = self._cur.voice
        want = self.pending
        if want is not v:  # the callback has not started the new request yet
            return int(want.begin) if want is not None else int(self.block_pos)
        if v is None:
            return int(self.block_pos)
        elapsed = time.perf_counter() - self.block_time - latency
        p = self.block_pos + elapsed * self.rate * v.step
        if v.loop:
            span = v.end - v.start
            p = v.start + (p - v.start) % span
        return int(min(max(p, v.start), v.end - 1 if v.step < 0 else v.end))
