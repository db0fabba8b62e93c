"""The editor's process exits non-zero when the app dies of an exception, and 0
after a clean quit: run for real in a pseudo-terminal."""

import fcntl
import os
import select
import shutil
import struct
import subprocess
import sys
import termios
import time
from pathlib import Path

import pytest

DEMO = Path(__file__).resolve().parents[2] / "soundsync_tui" / "demo" / "frog"

# The drawing of the ruler raising stands for any bug in the editor.
BROKEN = """
import sys
import soundsync_tui.widgets.timeline_draw as D
def ruler_rows(*args, **kwargs):
    raise RuntimeError("a bug in the drawing")
D.ruler_rows = ruler_rows
from soundsync_tui.cli import main
sys.exit(main(sys.argv[1:]))
"""
CLEAN = """
import sys
from soundsync_tui.cli import main
sys.exit(main(sys.argv[1:]))
"""


def run_in_pty(code: str, track: Path, tmp_path: Path, keys: bytes = b"", timeout: float = 60):
    master, slave = os.openpty()
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", 30, 100, 0, 0))
    env = dict(os.environ, TERM="xterm-256color", SOUNDSYNC_TUI_STATE=str(tmp_path / "state"))
    env["XDG_CONFIG_HOME"] = str(tmp_path / "config")
    env["XDG_CACHE_HOME"] = str(tmp_path / "cache")
    proc = subprocess.Popen(
        [sys.executable, "-c", code, str(track), "--no-audio"],
        stdin=slave,
        stdout=slave,
        stderr=slave,
        env=env,
        start_new_session=True,
    )
    os.close(slave)
    out = b""
    sent = False
    deadline = time.monotonic() + timeout
    try:
        while proc.poll() is None and time.monotonic() < deadline:
            ready, _, _ = select.select([master], [], [], 0.2)
            if ready:
                try:
                    out += os.read(master, 65536)
                except OSError:
                    break
            if keys and not sent and len(out) > 2000:
                time.sleep(1.0)
                os.write(master, keys)
                sent = True
        proc.wait(timeout=max(1, deadline - time.monotonic()))
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        os.close(master)
    return proc.returncode, out


@pytest.fixture
def track(tmp_path):
    shutil.copytree(DEMO, tmp_path / "frog")
    return tmp_path / "frog" / "frog.track"


def test_editor_dying_of_an_exception_exits_non_zero(track, tmp_path):
    code, out = run_in_pty(BROKEN, track, tmp_path)
    assert b"a bug in the drawing" in out
    assert code == 1


def test_editor_quit_exits_zero(track, tmp_path):
    code, out = run_in_pty(CLEAN, track, tmp_path, keys=b"\x11")  # ctrl+q, nothing edited
    assert code == 0, out[-2000:]
