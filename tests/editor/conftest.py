import shutil
from pathlib import Path

import pytest

DEMO = Path(__file__).resolve().parents[2] / "soundsync_tui" / "demo" / "frog"


@pytest.fixture
def demo(tmp_path, monkeypatch):
    """A copy of the demo project; its track path."""
    target = tmp_path / "frog"
    shutil.copytree(DEMO, target)
    monkeypatch.setenv("SOUNDSYNC_TUI_STATE", str(tmp_path / "state"))
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path / "config"))
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    return target / "frog.track"


def make(track, *extra):
    from soundsync_tui.app import make_app
    from soundsync_tui.loading import load_session

    services = load_session([str(track), "--no-audio", *extra])
    return make_app(services), services
