import shutil
from pathlib import Path

import numpy as np
import pytest
import soundfile as sf

from tests.snapshot_store import store_snapshots_in

DEMO = Path(__file__).resolve().parents[2] / "soundsync_tui" / "demo" / "frog"
# The demo's first, hand-made track: the editing tests' data (frames, keys, smoothing
# types and values they rely on), kept when the demo got a track made from its sound.
CLASSIC_TRACK = Path(__file__).resolve().parent / "classic_frog.track"


def copy_demo(target: Path, *, classic: bool = True) -> Path:
    """Copy the demo project to ``target``; with ``classic``, its track is the
    hand-made one of :data:`CLASSIC_TRACK`.  Returns the track path."""
    shutil.copytree(DEMO, target)
    if classic:
        shutil.copyfile(CLASSIC_TRACK, target / "frog.track")
    return target / "frog.track"


@pytest.fixture
def demo(tmp_path, monkeypatch):
    """A copy of the demo project with the classic track; its track path."""
    track = copy_demo(tmp_path / "frog")
    monkeypatch.setenv("SOUNDSYNC_TUI_STATE", str(tmp_path / "state"))
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path / "config"))
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    return track


@pytest.fixture
def shipped(tmp_path, monkeypatch):
    """A copy of the demo as it ships: its track (made from its sound by
    soundsync_tui/demo/make_frog.py) and its espeak-ng sound; its project folder."""
    track = copy_demo(tmp_path / "frog", classic=False)
    monkeypatch.setenv("SOUNDSYNC_TUI_STATE", str(tmp_path / "state"))
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path / "config"))
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    return track.parent


def make(track, *extra):
    from soundsync_tui.app import make_app
    from soundsync_tui.loading import load_session

    services = load_session([str(track), "--no-audio", *extra])
    return make_app(services), services


@pytest.fixture
def snapshot(snapshot):
    """Editor snapshots go under tests/snapshots/editor/."""
    return store_snapshots_in(snapshot, "editor")


@pytest.fixture
def tones(tmp_path, monkeypatch):
    """The demo with a synthetic sound (three tone bursts, the same on every
    machine) and the classic track; its project folder."""
    target = tmp_path / "frog"
    copy_demo(target)
    rate = 16000
    t = np.arange(int(rate * 2.2)) / rate
    tone = 0.8 * np.clip(np.sin(2 * np.pi * 1.3 * t), 0, None) ** 2 * np.sin(2 * np.pi * 220 * t)
    (target / "sound").mkdir(exist_ok=True)
    sf.write(target / "sound" / "frog.wav", tone.astype(np.float32), rate, subtype="PCM_16")
    (target / "sound" / "frog.txt").unlink(missing_ok=True)  # the tones say no words
    monkeypatch.setenv("SOUNDSYNC_TUI_STATE", str(tmp_path / "state"))
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path / "config"))
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    return target
