"""Inside tmux the editor does not probe the terminal for a graphics protocol:
tmux does not pass the query through, and showed its bytes (``Gi=31,…;AAAA``)
as the pane's title (issue #10)."""

from __future__ import annotations

import os

import pytest

from soundsync_dev.tmux_pane import Pane, wait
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
    env = {k: os.environ[k] for k in ("SOUNDSYNC_TUI_STATE", "XDG_CONFIG_HOME", "XDG_CACHE_HOME")}
    # images on: the probe would run without the fix
    with Pane(demo.parent, ["frog.track", "--no-audio"], env=env) as pane:
        assert wait(lambda: "frame 0" in pane.screen()), pane.screen()
        title = pane.display("#{pane_title}")
        assert "Gi=" not in title and "AAAA" not in title, title
