"""The editor in a real terminal for the tests: a detached tmux session running
``python -m soundsync_tui ARGS`` in a folder, keys sent with ``send-keys``, the
screen read with ``capture-pane``.  After the editor ends the pane prints
``EDITOR-EXIT <status>`` and stays 30 s, so a test can read how it ended.
(The editor draws on stderr: it is never redirected here.)"""

from __future__ import annotations

import os
import shlex
import subprocess
import sys
import time
import uuid

START_TRIES = 3  # tmux new-session attempts


def wait(predicate, timeout: float = 20.0):
    """``predicate()`` once it is true (polled every 0.1 s), else its last value."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        value = predicate()
        if value:
            return value
        time.sleep(0.1)
    return predicate()


class Pane:
    def __init__(
        self, cwd, args: list[str], width: int = 120, height: int = 40, env: dict | None = None
    ):
        """``env``: variables set on the editor's command line (a tmux server that
        is already running gives a new session its own environment, not ours)."""
        self.name = f"sstui-{uuid.uuid4().hex[:8]}"
        editor = " ".join(shlex.quote(a) for a in [sys.executable, "-m", "soundsync_tui", *args])
        if env:
            editor = " ".join(f"{k}={shlex.quote(str(v))}" for k, v in env.items()) + " " + editor
        cmd = f"cd {shlex.quote(str(cwd))} && {editor}; echo EDITOR-EXIT $?; sleep 30"
        start = ["tmux", "new-session", "-d", "-s", self.name, "-x", str(width), "-y", str(height)]
        for _ in range(START_TRIES):
            done = subprocess.run(
                [*start, cmd],
                capture_output=True,
                text=True,
                env=dict(os.environ, TERM="xterm-256color"),
            )
            if done.returncode == 0:
                return
            # a server whose last session was just killed may still be exiting as
            # this one starts: "server exited unexpectedly" (seen once in CI)
            time.sleep(0.2)
        raise subprocess.CalledProcessError(done.returncode, start, done.stdout, done.stderr)

    @classmethod
    def of(cls, name: str) -> Pane:
        """The pane of the tmux session ``name``, started otherwise (a shell, say)."""
        pane = cls.__new__(cls)
        pane.name = name
        return pane

    def screen(self, escapes: bool = False) -> str:
        args = ["tmux", "capture-pane", "-p", "-t", self.name] + (["-e"] if escapes else [])
        return subprocess.run(args, capture_output=True, text=True).stdout

    def lines(self, escapes: bool = False) -> list[str]:
        return self.screen(escapes).splitlines()

    def display(self, fmt: str) -> str:
        """A tmux format of the pane (``#{pane_title}``), as tmux prints it."""
        args = ["tmux", "display-message", "-p", "-t", self.name, fmt]
        return subprocess.run(args, capture_output=True, text=True).stdout

    def keys(self, *k: str, literal: bool = False) -> None:
        flags = ["-l"] if literal else []
        subprocess.run(["tmux", "send-keys", "-t", self.name, *flags, *k], check=True)

    def close(self) -> None:
        subprocess.run(["tmux", "kill-session", "-t", self.name], capture_output=True)

    def __enter__(self) -> Pane:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
