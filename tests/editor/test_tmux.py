"""End to end in a real terminal: the editor in tmux on a copy of the demo,
keys sent with send-keys, the screen read with capture-pane, the file on disk
checked after save and quit."""

from __future__ import annotations

import os
import shlex
import subprocess
import sys
import time
import uuid

import pytest

pytestmark = pytest.mark.usefixtures("tmux")  # tests/conftest.py: fails under CI without it


def _wait(predicate, timeout=20.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        value = predicate()
        if value:
            return value
        time.sleep(0.1)
    return predicate()


def test_move_insert_save_quit_in_tmux(demo, tmp_path):
    before = demo.read_text().splitlines()
    session = f"sstui-{uuid.uuid4().hex[:8]}"
    env = dict(os.environ, TERM="xterm-256color")
    cmd = (
        f"cd {shlex.quote(str(demo.parent))} && {shlex.quote(sys.executable)} -m soundsync_tui "
        f"frog.track --no-audio; echo EDITOR-EXIT $?; sleep 30"
    )
    subprocess.run(
        ["tmux", "new-session", "-d", "-s", session, "-x", "120", "-y", "40", cmd],
        check=True,
        env=env,
    )

    def screen():
        return subprocess.run(
            ["tmux", "capture-pane", "-p", "-t", session], capture_output=True, text=True
        ).stdout

    def keys(*k):
        subprocess.run(["tmux", "send-keys", "-t", session, *k], check=True)

    try:
        assert _wait(lambda: "frame 0" in screen() and "head" in screen()), screen()
        keys("l")
        keys("l")
        assert _wait(lambda: "frame 2" in screen()), screen()
        keys("3")
        assert _wait(lambda: "[+]" in screen()), screen()
        keys("C-s")
        assert _wait(lambda: "saved frog.track" in screen()), screen()
        keys("q")
        assert _wait(lambda: "EDITOR-EXIT 0" in screen()), screen()
    finally:
        subprocess.run(["tmux", "kill-session", "-t", session], capture_output=True)
    after = demo.read_text().splitlines()
    assert len(after) == len(before) + 1
    added = [line for line in after if line not in before]
    assert [a.strip() for a in added] == ["event 2 wide flat 1.0"]
    # the new line sits in frame order inside the head keytrack, in its neighbours' style
    i = after.index(added[0])
    assert after[i - 1].strip() == "event 0 closed flat 1.0"
    assert after[i].startswith("        event")
