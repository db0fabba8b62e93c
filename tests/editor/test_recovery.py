"""When the terminal goes away (SIGHUP) with unsaved edits, a recovery copy is
written; the next start on that file offers to restore it.  In tmux: killing
the session hangs up the editor, as a dropped SSH link does."""

from __future__ import annotations

import os
import shlex
import shutil
import subprocess
import sys
import time
import uuid

import pytest

from soundsync_tui.recovery import recovery_file

pytestmark = pytest.mark.skipif(shutil.which("tmux") is None, reason="tmux is not installed")


def _wait(predicate, timeout=20.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if predicate():
            return True
        time.sleep(0.1)
    return bool(predicate())


def _start(track, state):
    name = f"sstui-{uuid.uuid4().hex[:8]}"
    cmd = (f"cd {shlex.quote(str(track.parent))} && SOUNDSYNC_TUI_STATE={shlex.quote(str(state))} "
           f"{shlex.quote(sys.executable)} -m soundsync_tui {track.name} --no-audio; sleep 30")
    subprocess.run(["tmux", "new-session", "-d", "-s", name, "-x", "120", "-y", "40", cmd],
                   check=True, env=dict(os.environ, TERM="xterm-256color"))
    return name


def _screen(name):
    return subprocess.run(["tmux", "capture-pane", "-p", "-t", name], capture_output=True,
                          text=True).stdout


def test_sighup_writes_recovery_and_next_start_restores(demo, tmp_path):
    state = tmp_path / "state"
    original = demo.read_bytes()
    os.environ["SOUNDSYNC_TUI_STATE"] = str(state)
    rec = recovery_file(str(demo))
    name = _start(demo, state)
    try:
        assert _wait(lambda: "frame 0" in _screen(name)), _screen(name)
        subprocess.run(["tmux", "send-keys", "-t", name, "l", "l", "2"], check=True)
        assert _wait(lambda: "[+]" in _screen(name)), _screen(name)
    finally:
        subprocess.run(["tmux", "kill-session", "-t", name], capture_output=True)
    assert _wait(rec.exists, 10), "no recovery copy after SIGHUP"
    assert demo.read_bytes() == original  # the file itself is untouched
    assert b"event 2 closed flat 1.0" in rec.read_bytes()

    name = _start(demo, state)
    try:
        assert _wait(lambda: "recovery copy" in _screen(name)), _screen(name)
        subprocess.run(["tmux", "send-keys", "-t", name, "Enter"], check=True)  # Restore
        assert _wait(lambda: "restored the recovery copy" in _screen(name)), _screen(name)
        subprocess.run(["tmux", "send-keys", "-t", name, "C-s"], check=True)
        assert _wait(lambda: "saved frog.track" in _screen(name)), _screen(name)
    finally:
        subprocess.run(["tmux", "kill-session", "-t", name], capture_output=True)
    assert b"event 2 closed flat 1.0" in demo.read_bytes()
    assert not rec.exists()  # saving discards the recovery copy
