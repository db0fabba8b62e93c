"""Fixtures shared by every test folder."""

from __future__ import annotations

import pytest

from tests.tools import require_tool


@pytest.fixture
def tmux() -> str:
    """The tmux executable (the test fails under CI, else is skipped, without it)."""
    return require_tool("tmux")


@pytest.fixture
def imagemagick() -> str:
    """ImageMagick's ``magick`` or ``convert`` (fails under CI, else skips, without it)."""
    return require_tool("ImageMagick")


@pytest.fixture(scope="session")
def demo_phoneme():
    """The phoneme recognizer's result (default settings, 24 fps) over the demo's
    whole shipped sound, run once for every test that reads it (read-only)."""
    from pathlib import Path

    import soundfile as sf

    from soundsync_tui.recognizers.registry import Registry

    wav = (
        Path(__file__).resolve().parents[1]
        / "soundsync_tui"
        / "demo"
        / "frog"
        / "sound"
        / "frog.wav"
    )
    pcm, rate = sf.read(wav, dtype="float32")
    return Registry().load("phoneme").analyse(pcm, rate, 24)
