"""The journal for real, in tmux: 40 edits over about 10 s of keys, then
``kill -9`` of the editor (no handler runs, no periodic copy is due yet): the
next start restores every edit older than a second.  Two editors on one file
each keep their own journal; one saving leaves the other's alone, and the
other's edits come back after it is killed."""

from __future__ import annotations

import os
import signal
import time

import pytest

from soundsync_tui.journal import journals_for, read_journal
from soundsync_tui.loading import load_session
from soundsync_tui.model.blockfile import dump_bytes
from soundsync_tui.recovery import recovery_dir
from tests.editor.test_recovery import _editor_pid, _gone, _keys, _screen, _start, _wait

pytestmark = pytest.mark.usefixtures("tmux")

EDITS = 40


def _expected(track, frames):
    """The track after inserting the 2nd key of head at each of ``frames``, and
    how many of those inserts changed its text (one over the same event does not)."""
    s = load_session([str(track), "--no-audio"]).session
    changed, before = 0, dump_bytes(s.track.doc)
    for frame in frames:
        s.move_to(frame)
        assert s.insert_key(2)
        now = dump_bytes(s.track.doc)
        changed += now != before
        before = now
    return before, changed


def _edits(count):
    return f"{count} unsaved edit{'s' if count != 1 else ''} of frog.track"


def _kill_9(pane):
    pid = _editor_pid(pane)
    os.kill(pid, signal.SIGKILL)
    assert _wait(lambda: _gone(pid), 10)
    return pid


def _restore_journal_and_save(track, state, count):
    pane = _start(track, state)
    try:
        assert _wait(lambda: "from an editor that stopped at" in _screen(pane)), _screen(pane)
        assert _edits(count) in _screen(pane)
        _keys(pane, "Enter")  # Restore
        restored = f"restored {count} edit{'s' if count != 1 else ''} "
        assert _wait(lambda: restored in _screen(pane)), _screen(pane)
        _keys(pane, "C-s")  # at once: the editor takes the restored session in place
        assert _wait(lambda: "saved frog.track" in _screen(pane)), _screen(pane)
    finally:
        pane.close()


def test_kill_9_after_40_edits_loses_at_most_the_last_second(demo, tmp_path):
    state = tmp_path / "state"
    os.environ["SOUNDSYNC_TUI_STATE"] = str(state)  # demo's monkeypatch undoes it
    original = demo.read_bytes()
    expected, changed = _expected_on(original, tmp_path / "expected", range(1, EDITS + 1))
    assert changed == EDITS - 2  # frames 9 and 40 hold that key already
    pane = _start(demo, state)
    try:
        assert _wait(lambda: "frame 0" in _screen(pane)), _screen(pane)
        for _ in range(EDITS):  # frame 1, 2, ... 40: insert the 2nd key at each
            _keys(pane, "l", "2")
            time.sleep(0.25)
        assert _wait(lambda: f"frame {EDITS}" in _screen(pane)), _screen(pane)
        time.sleep(1.0)  # the editor has had every key for a second
        _kill_9(pane)
    finally:
        pane.close()
    assert demo.read_bytes() == original
    [left] = journals_for(recovery_dir(), str(demo))
    assert len(left.hunks) == changed  # every edit is in the journal
    assert not list((state / "recovery").glob("*.track"))  # no periodic copy was due
    _restore_journal_and_save(demo, state, changed)
    assert demo.read_bytes() == expected  # byte for byte what the killed editor had


def _expected_on(original, folder, frames):
    from tests.editor.conftest import copy_demo

    track = copy_demo(folder)
    track.write_bytes(original)
    return _expected(track, frames)


def test_two_editors_keep_their_own_journals(demo, tmp_path):
    state = tmp_path / "state"
    os.environ["SOUNDSYNC_TUI_STATE"] = str(state)
    original = demo.read_bytes()
    first = _start(demo, state)
    second = None
    try:
        assert _wait(lambda: "frame 0" in _screen(first)), _screen(first)
        second = _start(demo, state)
        assert _wait(lambda: "open in another editor" in _screen(second)), _screen(second)
        _keys(second, "Enter")  # Edit anyway
        assert _wait(lambda: "open in another editor" not in _screen(second)), _screen(second)
        _keys(first, "l", "2")  # frame 1
        assert _wait(lambda: "[+]" in _screen(first)), _screen(first)
        _keys(second, "l", "l", "l", "2")  # frame 3
        assert _wait(lambda: "[+]" in _screen(second)), _screen(second)
        mine = [read_journal(p) for p in sorted((state / "recovery").glob("*.journal"))]
        assert len(mine) == 2 and {len(j.hunks) for j in mine} == {1}
        assert len({j.pid for j in mine}) == 2  # one journal per editor
        _keys(first, "C-s")
        assert _wait(lambda: "saved frog.track" in _screen(first)), _screen(first)
        # the second sees the first's save within a few seconds (its timer)
        assert _wait(lambda: "was changed on disk" in _screen(second), 15), _screen(second)
        # the first one's save removed its own journal only
        [left] = [read_journal(p) for p in (state / "recovery").glob("*.journal")]
        second_pid = _kill_9(second)
        assert left.pid == second_pid
    finally:
        for pane in (first, second):
            if pane:
                pane.close()
    assert demo.read_bytes() != original and b"event 1 closed flat 1.0" in demo.read_bytes()
    _restore_journal_and_save(demo, state, 1)
    data = demo.read_bytes()
    assert b"event 1 closed flat 1.0" in data and b"event 3 closed flat 1.0" in data
