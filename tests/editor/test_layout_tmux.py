"""The editor's layout in a real terminal (#12, 4): tmux at 80x24 and 200x50,
the screen read with capture-pane.  At 80x24 the band above the footer holds
the pose at the playhead (drawn in cells, its colours change as the playhead
moves) and the key lines; at both sizes the lanes end on the row above the
band or the footer (no empty rows under them)."""

from __future__ import annotations

import re

import pytest

from soundsync_dev.tmux_pane import Pane, wait
from soundsync_tui.widgets.timeline_draw import GUTTER

pytestmark = pytest.mark.usefixtures("tmux")  # tests/conftest.py: fails under CI without it


def _pose_colours(line: str, width: int = 8) -> list[str]:
    """The colour escapes of the first ``width`` cells of a captured line."""
    out, col = [], 0
    for esc, _char in re.findall(r"(\x1b\[[0-9;]*m)|(.)", line):
        if esc:
            out.append(esc)
        elif (col := col + 1) >= width:
            break
    return out


def test_80x24_band_with_pose_and_keys(demo):
    tmux = Pane(demo.parent, ["frog.track", "--no-audio"], 80, 24)
    try:

        def drawn():
            lines = tmux.lines()
            return len(lines) == 24 and "head:  1 open" in lines[20] and lines

        lines = wait(drawn)
        assert lines, "\n".join(tmux.lines())
        assert wait(lambda: all(set(line[:8]) <= set("▀▄█") for line in tmux.lines()[20:23]))
        lines = tmux.lines()
        assert lines[15].startswith("marks") and lines[16].startswith("head")
        assert lines[18].startswith("foot") and lines[19].strip()  # its curve, then the band
        assert lines[20][8:].startswith("  head:  1 open   2 closed")
        assert lines[21][8:].startswith("  foot:  stomp   lift")
        assert "Go to frame" in lines[23]
        assert all(len(set(_pose_colours(line))) > 2 for line in tmux.lines(escapes=True)[20:23])
        before = [_pose_colours(line) for line in tmux.lines(escapes=True)[20:23]]
        tmux.keys(*["l"] * 12)
        assert wait(lambda: "frame 12" in tmux.lines()[0]), "\n".join(tmux.lines())
        # the pose at frame 12 (head wide, foot stomp) is not the pose at frame 0
        assert wait(
            lambda: [_pose_colours(line) for line in tmux.lines(escapes=True)[20:23]] != before
        )
    finally:
        tmux.close()


def test_200x50_lanes_reach_the_footer(demo):
    tmux = Pane(demo.parent, ["frog.track", "--no-audio"], 200, 50)
    try:
        lines = wait(lambda: (lines := tmux.lines()) and "Keyset" in lines[1] and lines)
        assert lines, "\n".join(tmux.lines())
        # bar, ruler (2), waveform (35), marks, head and foot with four curve rows each, footer
        assert lines[38].startswith("marks") and lines[39].startswith("head")
        assert lines[44].startswith("foot") and "Go to frame" in lines[49]
        assert lines[48][: GUTTER - 1].strip() == "" and lines[48][GUTTER:140].strip()  # a curve
    finally:
        tmux.close()
