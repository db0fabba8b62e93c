"""A float sound file holding NaN or infinite samples (found by fuzz/run.py
sound): the int16 read gave undefined values (NumPy's cast of NaN) with a
RuntimeWarning, and the float32 read handed NaN on to the player and the
peaks.  Now NaN reads as silence and an infinity as full scale."""

from __future__ import annotations

import warnings

import numpy as np
import soundfile as sf

from soundsync_tui.audio.source import open_sound

SAMPLES = [0.5, np.nan, np.inf, -np.inf, 3e38, -3e38, -2.0, 0.0]


def _write(tmp_path, subtype):
    path = tmp_path / f"bad_{subtype}.wav"
    sf.write(str(path), np.array(SAMPLES, np.float64), 8000, subtype=subtype)
    return path


def test_nan_and_infinity_read_as_silence_and_full_scale(tmp_path):
    for subtype in ("FLOAT", "DOUBLE"):
        with open_sound(_write(tmp_path, subtype)) as src, warnings.catch_warnings():
            warnings.simplefilter("error")  # no "invalid value encountered in cast"
            ints = src.read(0, 8, dtype="int16")[:, 0].tolist()
            floats = src.read(0, 8, dtype="float32")[:, 0]
        assert ints == [16384, 0, 32767, -32768, 32767, -32768, -32768, 0]
        assert np.isfinite(floats).all()
        assert floats[[0, 1, 2, 3, 7]].tolist() == [0.5, 0.0, 1.0, -1.0, 0.0]
