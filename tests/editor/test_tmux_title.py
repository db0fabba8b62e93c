"""Inside tmux the editor does not probe the terminal for a graphics protocol:
tmux does not pass the query through, and showed its bytes (``Gi=31,…;AAAA``)
as the pane's title (issue #10)."""

from __future__ import annotations

import os
import shlex
import subprocess
import sys
import time
import uuid

import pytest

from soundsync_tui.widgets.graphics import choose_protocol

pytestmark = pytest.mark.usefixtures("tmux")


def test_no_probe_inside_a_multiplexer(monkeypatch):
    from textual_image import _terminal

    def probe():
        raise AssertionError("the terminal was probed")

    monkeypatch.setattr(_terminal, "get_cell_size", probe)
    for env in ({"TMUX": "/tmp/tmux-0/default,1,0", "TERM": "xterm-256color"},
                {"TERM": "screen-256color"}, {"TERM": "tmux-256color"},
                {"STY": "1234.pts-0", "TERM": "xterm"}):  # fmt: skip
        assert choose_protocol(env, is_tty=True) == "cells"


def test_the_pane_title_is_not_the_graphics_query(demo):
    session = f"sstui-{uuid.uuid4().hex[:8]}"
    cmd = (
        f"cd {shlex.quote(str(demo.parent))} && {shlex.quote(sys.executable)} -m soundsync_tui "
        "frog.track --no-audio; sleep 30"
    )  # images on: the probe would run without the fix
    subprocess.run(
        ["tmux", "new-session", "-d", "-s", session, "-x", "120", "-y", "40", cmd],
        check=True,
        env=dict(os.environ, TERM="xterm-256color"),
    )
    try:
        end = time.monotonic() + 20
        screen = ""
        while time.monotonic() < end and "frame 0" not in screen:
            time.sleep(0.2)
            screen = subprocess.run(
                ["tmux", "capture-pane", "-p", "-t", session], capture_output=True, text=True
            ).stdout
        assert "frame 0" in screen, screen
        title = subprocess.run(
            ["tmux", "display", "-p", "-t", session, "#{pane_title}"],
            capture_output=True,
            text=True,
        ).stdout
        assert "Gi=" not in title and "AAAA" not in title, title
    finally:
        subprocess.run(["tmux", "kill-session", "-t", session], capture_output=True)
