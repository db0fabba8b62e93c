"""End to end in a real terminal: the editor in tmux on a copy of the demo,
keys sent with send-keys, the screen read with capture-pane, the file on disk
checked after save and quit."""

from __future__ import annotations

import pytest

from soundsync_dev.tmux_pane import Pane, wait

pytestmark = pytest.mark.usefixtures("tmux")  # tests/conftest.py: fails under CI without it


def test_move_insert_save_quit_in_tmux(demo, tmp_path):
    before = demo.read_text().splitlines()
    pane = Pane(demo.parent, ["frog.track", "--no-audio"])
    screen, keys = pane.screen, pane.keys

    try:
        assert wait(lambda: "frame 0" in screen() and "head" in screen()), screen()
        keys("l")
        keys("l")
        assert wait(lambda: "frame 2" in screen()), screen()
        keys("3")
        assert wait(lambda: "[+]" in screen()), screen()
        keys("C-s")
        assert wait(lambda: "saved frog.track" in screen()), screen()
        keys("q")
        assert wait(lambda: "EDITOR-EXIT 0" in screen()), screen()
    finally:
        pane.close()
    after = demo.read_text().splitlines()
    assert len(after) == len(before) + 1
    added = [line for line in after if line not in before]
    assert [a.strip() for a in added] == ["event 2 wide flat 1.0"]
    # the new line sits in frame order inside the head keytrack, in its neighbours' style
    i = after.index(added[0])
    assert after[i - 1].strip() == "event 0 closed flat 1.0"
    assert after[i].startswith("        event")
