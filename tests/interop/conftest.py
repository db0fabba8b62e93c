import shutil
import subprocess
from pathlib import Path

import pytest

DEMO = Path(__file__).resolve().parents[2] / "soundsync_tui" / "demo" / "frog"


@pytest.fixture
def frog(tmp_path):
    """A copy of the demo project (track, keyset, sound, images)."""
    shutil.copytree(DEMO, tmp_path / "frog")
    return tmp_path / "frog"


def run_openfacefx(*args, cwd):
    """Run the peer's own command line (openfacefx, from PyPI)."""
    exe = shutil.which("openfacefx") or str(
        Path(__import__("sys").executable).parent / "openfacefx"
    )
    out = subprocess.run([exe, *args], cwd=cwd, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    return out


@pytest.fixture(scope="session")
def openfacefx():
    return run_openfacefx
