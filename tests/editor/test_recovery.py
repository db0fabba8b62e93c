"""When the terminal goes away (SIGHUP) with unsaved edits, a recovery copy is
written; the next start on that file offers to restore it.  In tmux: killing
the session hangs up the editor, as a dropped SSH link does.  A copy is also
written a few seconds after the keys stop, so kill -9 keeps the edits; SIGTERM
writes one and leaves the terminal usable."""

from __future__ import annotations

import os
import shlex
import signal
import subprocess
import sys
import uuid

import pytest

from soundsync_dev.tmux_pane import Pane, wait
from soundsync_tui.recovery import IDLE_DELAY, recovery_file

pytestmark = pytest.mark.usefixtures("tmux")  # tests/conftest.py: fails under CI without it


def _wait(predicate, timeout=20.0):
    return bool(wait(predicate, timeout))


def _start(track, state) -> Pane:
    """The editor on ``track`` in tmux, its recovery copies and journals in ``state``."""
    return Pane(track.parent, [track.name, "--no-audio"], env={"SOUNDSYNC_TUI_STATE": state})


def _pane(target) -> Pane:
    """A Pane, or one for the tmux session named ``target`` (the SIGTERM test's shell)."""
    return target if isinstance(target, Pane) else Pane.of(target)


def _screen(target) -> str:
    return _pane(target).screen()


def test_sighup_writes_recovery_and_next_start_restores(demo, tmp_path):
    state = tmp_path / "state"
    original = demo.read_bytes()
    os.environ["SOUNDSYNC_TUI_STATE"] = str(state)
    rec = recovery_file(str(demo))
    pane = _start(demo, state)
    try:
        assert _wait(lambda: "frame 0" in _screen(pane)), _screen(pane)
        _keys(pane, "l", "l", "2")
        assert _wait(lambda: "[+]" in _screen(pane)), _screen(pane)
    finally:
        pane.close()
    assert _wait(rec.exists, 10), "no recovery copy after SIGHUP"
    assert demo.read_bytes() == original  # the file itself is untouched
    assert b"event 2 closed flat 1.0" in rec.read_bytes()

    pane = _start(demo, state)
    try:
        assert _wait(lambda: "recovery copy" in _screen(pane)), _screen(pane)
        _keys(pane, "Enter")  # Restore
        assert _wait(lambda: "restored the recovery copy" in _screen(pane)), _screen(pane)
        _keys(pane, "C-s")
        assert _wait(lambda: "saved frog.track" in _screen(pane)), _screen(pane)
    finally:
        pane.close()
    assert b"event 2 closed flat 1.0" in demo.read_bytes()
    assert not rec.exists()  # saving discards the recovery copy


def _keys(target, *keys):
    _pane(target).keys(*keys)


def _editor_pid(target):
    """The editor process: the child of the pane's shell running soundsync_tui."""
    shell = int(
        subprocess.run(
            ["tmux", "display-message", "-p", "-t", _pane(target).name, "#{pane_pid}"],
            capture_output=True,
            text=True,
            check=True,
        ).stdout
    )
    ps = subprocess.run(
        ["ps", "-A", "-o", "pid=,ppid=,args="], capture_output=True, text=True, check=True
    ).stdout
    for line in ps.splitlines():
        pid, ppid, args = line.split(None, 2)
        if int(ppid) == shell and "soundsync_tui" in args:
            return int(pid)
    raise AssertionError(f"no editor process under the pane's shell {shell}:\n{ps}")


def _gone(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    return False


def _restore_and_save(demo, state, rec):
    """A new start offers the copy; Restore, save: the edit reaches the track."""
    pane = _start(demo, state)
    try:
        assert _wait(lambda: "recovery copy" in _screen(pane)), _screen(pane)
        _keys(pane, "Enter")  # Restore
        assert _wait(lambda: "restored the recovery copy" in _screen(pane)), _screen(pane)
        assert "[+]" in _screen(pane)
        _keys(pane, "C-s")
        assert _wait(lambda: "saved frog.track" in _screen(pane)), _screen(pane)
    finally:
        pane.close()
    assert b"event 2 closed flat 1.0" in demo.read_bytes()
    assert not rec.exists()


def test_kill_9_after_the_idle_delay_keeps_the_edit(demo, tmp_path):
    state = tmp_path / "state"
    original = demo.read_bytes()
    rec = recovery_file(str(demo))
    pane = _start(demo, state)
    try:
        assert _wait(lambda: "frame 0" in _screen(pane)), _screen(pane)
        _keys(pane, "l", "l", "2")
        assert _wait(lambda: "[+]" in _screen(pane)), _screen(pane)
        # the real delay (no hook in the command line): the copy appears once the keys stop
        assert _wait(rec.exists, IDLE_DELAY + 15), "no recovery copy after the idle delay"
        assert b"event 2 closed flat 1.0" in rec.read_bytes()
        pid = _editor_pid(pane)
        os.kill(pid, signal.SIGKILL)  # no handler runs: only the periodic copy is left
        assert _wait(lambda: _gone(pid), 10)
    finally:
        pane.close()
    assert demo.read_bytes() == original
    _restore_and_save(demo, state, rec)


def test_sigterm_writes_the_copy_and_leaves_the_terminal_usable(demo, tmp_path):
    state = tmp_path / "state"
    rec = recovery_file(str(demo))
    name = f"sstui-{uuid.uuid4().hex[:8]}"
    shell = "env PS1='READY$ ' bash --norc --noprofile -i"
    subprocess.run(
        ["tmux", "new-session", "-d", "-s", name, "-x", "120", "-y", "40", shell],
        check=True,
        env=dict(os.environ, TERM="xterm-256color"),
    )

    def flags():
        return subprocess.run(
            [
                "tmux",
                "display-message",
                "-p",
                "-t",
                name,
                "#{alternate_on} #{mouse_any_flag} #{mouse_button_flag} #{mouse_sgr_flag}",
            ],
            capture_output=True,
            text=True,
            check=True,
        ).stdout.split()

    try:
        assert _wait(lambda: "READY$" in _screen(name)), _screen(name)
        _keys(
            name,
            f"cd {shlex.quote(str(demo.parent))} && "
            f"SOUNDSYNC_TUI_STATE={shlex.quote(str(state))} "
            f"{shlex.quote(sys.executable)} -m soundsync_tui frog.track --no-audio; "
            "echo EDITOR-EXIT $?",
            "Enter",
        )
        assert _wait(lambda: "frame 0" in _screen(name)), _screen(name)
        assert flags()[0] == "1"  # the editor is on the alternate screen
        _keys(name, "l", "l", "2")
        assert _wait(lambda: "[+]" in _screen(name)), _screen(name)
        pid = _editor_pid(name)
        os.kill(pid, signal.SIGTERM)
        assert _wait(lambda: "EDITOR-EXIT 143" in _screen(name)), _screen(name)
        assert flags() == ["0", "0", "0", "0"]  # alternate screen and mouse reporting off
        assert "frame 0" not in _screen(name)  # the shell's own screen, not the editor's
        assert rec.exists() and b"event 2 closed flat 1.0" in rec.read_bytes()
        _keys(name, "echo o''k", "Enter")
        assert _wait(lambda: "ok" in _screen(name).splitlines()), _screen(name)
    finally:
        subprocess.run(["tmux", "kill-session", "-t", name], capture_output=True)
    _restore_and_save(demo, state, rec)
