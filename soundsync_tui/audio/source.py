"""Sound files: open any format the installed libsndfile reads, refuse odd ones.

``open_sound(path)`` returns a :class:`SoundSource` that knows the file's rate,
channel count and length (in samples, seconds and frames at a given fps) and
reads any range of it as ``int16`` or ``float32``.  A file that libsndfile
cannot read, or whose header is hostile (no channels, more than
:data:`MAX_CHANNELS`, a rate of 0, an absurd length), raises
:class:`SoundError` with a message that names the file; nothing else escapes.

Vocabulary: a *sample index* counts sample frames (one value per channel), as
``soundsync_tui.model.timing`` does; ``SoundSource.frames`` is that count, and
``frames_at(fps)`` the number of animation frames the sound spans.
"""

from __future__ import annotations

import os
import threading
from pathlib import Path

import numpy as np
import soundfile as sf

from soundsync_tui.model import timing
from soundsync_tui.model.text import shown

MAX_CHANNELS = 32
MIN_RATE = 1_000
MAX_RATE = 768_000
MAX_SECONDS = 24 * 3600

# Subtypes libsndfile decodes through floating point: read those as float32 and
# convert in numpy with clipping (libsndfile's own float -> int16 may wrap).
_FLOAT_SUBTYPES = ("FLOAT", "DOUBLE", "VORBIS", "OPUS", "MPEG")

_OPEN_ERRORS = (sf.SoundFileError, RuntimeError, OSError, ValueError, TypeError)


class SoundError(Exception):
    """A sound file that cannot be used; ``str()`` names the file and the reason."""

    def __init__(self, path: str | os.PathLike, reason: str):
        self.path = str(path)
        self.reason = reason
        super().__init__(f"{self.path}: {reason}")


class SoundSource:
    """An open sound file.  Use :func:`open_sound` to make one.

    Attributes
    ----------
    path : Path
        The file.
    rate : int
        Sample rate in Hz.
    channels : int
        Channel count (1 to :data:`MAX_CHANNELS`).
    frames : int
        Length in sample frames (the project's "samples").
    format, subtype : str
        libsndfile's names, e.g. ``"WAV"`` and ``"PCM_16"``.
    """

    def __init__(self, path: Path, handle: sf.SoundFile):
        self.path = path
        self._file = handle
        self._lock = threading.Lock()
        self.rate = int(handle.samplerate)
        self.channels = int(handle.channels)
        self.frames = int(handle.frames)
        self.format = str(handle.format)
        self.subtype = str(handle.subtype)
        self.reads_as_float = self.subtype.startswith(_FLOAT_SUBTYPES)

    # -- lengths ---------------------------------------------------------
    @property
    def seconds(self) -> float:
        """Length in seconds."""
        return self.frames / self.rate

    def frames_at(self, fps: float) -> int:
        """How many animation frames (the last one possibly partial) the sound spans."""
        return timing.frames_in(self.frames, timing.check_fps(fps), self.rate)

    # -- reading ---------------------------------------------------------
    def read(self, start: int = 0, end: int | None = None, dtype: str = "float32") -> np.ndarray:
        """Read sample frames ``[start, end)`` as a ``(n, channels)`` array.

        Parameters
        ----------
        start, end : int
            Sample indices, clipped to the file; ``end=None`` reads to the end.
        dtype : {"float32", "int16"}
            ``float32`` in [-1, 1] or ``int16``.

        Returns
        -------
        numpy.ndarray
            Shape ``(n, channels)``; fewer rows than asked when the file's data
            is shorter than its header claims (a truncated file, or a decoder
            that fails part way: what decoded before the failure is returned).

        Raises
        ------
        SoundError
            When the data cannot be decoded.
        """
        if dtype not in ("float32", "int16"):
            raise ValueError(f"dtype must be 'float32' or 'int16', not {dtype!r}")
        end = self.frames if end is None else min(int(end), self.frames)
        start = max(0, int(start))
        n = max(0, end - start)
        out = np.zeros((n, self.channels), dtype=dtype)  # pages cost nothing until read
        if n == 0:
            return out
        try:
            got = self.read_into(start, out)
        except SoundError:
            # a decoder that fails past its real data: keep what decodes, in pieces
            got = 0
            while got < n:
                try:
                    k = self.read_into(start + got, out[got : got + 16384])
                except SoundError:
                    if got == 0:
                        raise
                    break
                got += k
                if k == 0:
                    break
        return out[:got]

    def read_into(self, start: int, out: np.ndarray) -> int:
        """Read ``len(out)`` frames from ``start`` into ``out`` (int16 or float32).

        Returns the number of frames read (less at the end of the data).  Used
        by the peak builder to stream through a file with one reused buffer.
        """
        want = out.dtype.name
        with self._lock:
            try:
                if self._file.tell() != start:  # sequential reads need no seek (a
                    self._file.seek(start)  # FLAC cannot seek to the end of its data)
                if want == "int16" and self.reads_as_float:
                    tmp = self._file.read(len(out), dtype="float32", always_2d=True)
                    got = len(tmp)
                    # NaN and infinite samples (a corrupt float file) are silence
                    # and full scale; the cast of a NaN to int16 is undefined
                    np.nan_to_num(tmp, copy=False, nan=0.0)
                    np.clip(tmp, -2.0, 2.0, out=tmp)
                    np.multiply(tmp, 32767.0, out=tmp)
                    np.clip(tmp, -32768.0, 32767.0, out=tmp)
                    np.rint(tmp, out=tmp)
                    out[:got] = tmp
                else:
                    got = len(self._file.read(len(out), dtype=want, out=out))
                    if self.reads_as_float and want == "float32":
                        np.nan_to_num(out[:got], copy=False, nan=0.0, posinf=1.0, neginf=-1.0)
            except _OPEN_ERRORS as exc:
                self._reopen()  # libsndfile's handle may be unusable after a failed read
                raise SoundError(self.path, f"cannot read samples: {shown(exc)}") from exc
        return got

    def _reopen(self) -> None:
        try:
            fresh = sf.SoundFile(str(self.path))
        except _OPEN_ERRORS:
            return
        old, self._file = self._file, fresh
        try:
            old.close()
        except _OPEN_ERRORS:
            pass

    # -- lifetime --------------------------------------------------------
    def close(self) -> None:
        """Close the file (reads after this raise :class:`SoundError`)."""
        with self._lock:
            self._file.close()

    def __enter__(self) -> SoundSource:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __repr__(self) -> str:
        return (
            f"SoundSource({str(self.path)!r}, rate={self.rate}, channels={self.channels}, "
            f"frames={self.frames}, {self.format}/{self.subtype})"
        )


def open_sound(path: str | os.PathLike) -> SoundSource:
    """Open a sound file that the installed libsndfile reads.

    Parameters
    ----------
    path : str or PathLike
        WAV, AIFF, FLAC, OGG, MP3 ... (see ``soundfile.available_formats()``).

    Returns
    -------
    SoundSource

    Raises
    ------
    SoundError
        When the file is missing, unreadable, not a sound, or has a header
        this program refuses (0 or more than 32 channels, a rate outside
        1 kHz .. 768 kHz, no samples, longer than 24 hours).
    """
    p = Path(path)
    if p.is_dir():
        raise SoundError(p, "is a folder, not a sound file")
    if not p.exists():
        raise SoundError(p, "no such file")
    try:
        handle = sf.SoundFile(str(p))
    except _OPEN_ERRORS as exc:
        reason = shown(exc)
        # soundfile prefixes "Error opening '<path>': "; keep libsndfile's part.
        if ": " in reason and reason.startswith("Error opening"):
            reason = reason.split("': ", 1)[-1]
        raise SoundError(p, f"not a sound file this program can read ({reason.strip()})") from exc
    try:
        _check_header(p, handle)
    except SoundError:
        handle.close()
        raise
    return SoundSource(p, handle)


def _check_header(p: Path, handle: sf.SoundFile) -> None:
    channels, rate, frames = int(handle.channels), int(handle.samplerate), int(handle.frames)
    if channels <= 0:
        raise SoundError(p, "has no channels")
    if channels > MAX_CHANNELS:
        raise SoundError(p, f"has {channels} channels; at most {MAX_CHANNELS} are supported")
    if rate <= 0:
        raise SoundError(p, f"has a sample rate of {rate} Hz")
    if not MIN_RATE <= rate <= MAX_RATE:
        raise SoundError(
            p, f"has a sample rate of {rate} Hz; {MIN_RATE} to {MAX_RATE} Hz are supported"
        )
    if frames <= 0:
        raise SoundError(p, "contains no samples")
    if frames > MAX_SECONDS * rate:
        raise SoundError(
            p, f"claims {frames} samples ({frames / rate / 3600:.0f} hours); at most 24 hours"
        )
