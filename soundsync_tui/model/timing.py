"""Time: frames <-> seconds <-> sample indices <-> timecode ``HH:MM:SS:FF``.

Frames are the unit of the files; ``fps`` relates them to the sound.  Frame
``f`` covers the sound from ``f / fps`` seconds to ``(f + 1) / fps`` seconds.
Everything in the project converts time through this module.

The accepted ranges (what ``check`` reports outside them, and what the
readers do not load, so no later arithmetic can overflow or spin):

- ``fps``: from :data:`MIN_FPS` (1) to :data:`MAX_FPS` (1000) frames per second;
- frames of events and marks: within :data:`MAX_SECONDS` (24 hours) of frame 0
  either way, at the file's fps (:func:`frame_limit`; 2,073,600 at 24 fps);
- values: see :data:`~.numbers.MAX_VALUE`.
"""

from __future__ import annotations

import math
import re

DEFAULT_FPS = 30.0
MIN_FPS = 1.0
MAX_FPS = 1000.0
MAX_SECONDS = 24 * 3600


def check_fps(fps: float) -> float:
    """Return ``fps`` as a float, or raise ``ValueError`` when it is unusable
    (outside :data:`MIN_FPS` .. :data:`MAX_FPS`)."""
    fps = float(fps)
    if not math.isfinite(fps) or not MIN_FPS <= fps <= MAX_FPS:
        raise ValueError(
            f"frame rate must be a number from {MIN_FPS:g} to {MAX_FPS:g}, not {fps:g}"
        )
    return fps


def frame_limit(fps: float) -> float:
    """The largest frame accepted at ``fps`` (24 hours); frames down to its
    negative are accepted too."""
    return MAX_SECONDS * fps


def frame_problem(frame: float, fps: float) -> str | None:
    """Why ``frame`` is outside the accepted range at ``fps``, or ``None``."""
    limit = frame_limit(fps)
    if -limit <= frame <= limit:
        return None
    return (
        f"frame {frame:g} is more than 24 hours from frame 0 "
        f"(frames from {-limit:.0f} to {limit:.0f} at {fps:g} fps are accepted)"
    )


def frame_to_seconds(frame: float, fps: float) -> float:
    return frame / fps


def seconds_to_frame(seconds: float, fps: float) -> int:
    """The frame that contains the moment ``seconds`` (floor)."""
    return math.floor(seconds * fps + 1e-9)


def frame_to_sample(frame: float, fps: float, rate: int) -> int:
    """Index of the first sample of ``frame``."""
    return int(round(frame * rate / fps))


def sample_to_frame(sample: int, fps: float, rate: int) -> int:
    """The frame that contains sample index ``sample``."""
    return math.floor(sample * fps / rate + 1e-9)


def frame_span(frame: int, fps: float, rate: int) -> tuple[int, int]:
    """The half-open sample range ``[start, end)`` that frame ``frame`` covers."""
    return frame_to_sample(frame, fps, rate), frame_to_sample(frame + 1, fps, rate)


def frames_in(samples: int, fps: float, rate: int) -> int:
    """How many frames (the last one possibly partial) ``samples`` samples span."""
    if samples <= 0 or rate <= 0:
        return 0
    return math.ceil(samples * fps / rate - 1e-9)


def nominal_fps(fps: float) -> int:
    """The whole number of frames a timecode second counts (non-drop-frame)."""
    return max(1, round(fps))


def timecode(frame: float, fps: float) -> str:
    """``HH:MM:SS:FF`` for ``frame`` (non-drop-frame; a negative frame gets a ``-``)."""
    n = nominal_fps(fps)
    f = int(math.floor(frame))
    sign = "-" if f < 0 else ""
    f = abs(f)
    ff = f % n
    s = f // n
    return f"{sign}{s // 3600:02d}:{s // 60 % 60:02d}:{s % 60:02d}:{ff:02d}"


_TC_RE = re.compile(r"(-)?(?:(?:(\d+):)?(\d+):)?(\d+):(\d+)", re.ASCII)
_FRAME_RE = re.compile(r"[+-]?\d+", re.ASCII)
_SECONDS_RE = re.compile(r"([+-]?\d+(?:\.\d*)?|[+-]?\.\d+)s", re.ASCII)


def parse_time(text: str, fps: float) -> int:
    """Read a frame number (``120``), a timecode (``00:00:04:00``, ``4:00``) or
    seconds (``4.5s``) and return a frame.  Raise ``ValueError`` otherwise."""
    text = text.strip()
    if _FRAME_RE.fullmatch(text):
        return int(text)
    m = _SECONDS_RE.fullmatch(text)
    if m:
        return seconds_to_frame(float(m.group(1)), fps)
    m = _TC_RE.fullmatch(text)
    if m:
        neg, hh, mm, ss, ff = m.groups()
        n = nominal_fps(fps)
        if int(ff) >= n:
            raise ValueError(f"frame {ff} is past the {n} frames of a timecode second")
        if mm is not None and int(ss) >= 60 or hh is not None and int(mm) >= 60:
            raise ValueError(f"{text!r} is not a valid timecode")
        total = ((int(hh or 0) * 60 + int(mm or 0)) * 60 + int(ss)) * n + int(ff)
        return -total if neg else total
    raise ValueError(f"{text!r} is not a frame, a timecode HH:MM:SS:FF or seconds like 2.5s")


def format_frame(frame: float) -> str:
    """A frame number as written in files: ``12`` for whole frames, else ``12.5``."""
    if float(frame).is_integer():
        return str(int(frame))
    return f"{frame:.3f}".rstrip("0").rstrip(".")
