"""Shared helpers for the audio tests: synthetic sounds written to temporary files."""

from __future__ import annotations

import numpy as np
import pytest
from audio_testutil import write_wav


@pytest.fixture
def noise_wav(tmp_path):
    """A 2-channel 16-bit WAV of random samples with an odd length; returns (path, data)."""
    rng = np.random.default_rng(7)
    data = rng.integers(-32768, 32768, size=(100_003, 2), dtype=np.int16)
    return write_wav(tmp_path / "noise.wav", data), data
