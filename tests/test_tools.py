"""tests/tools.py: a missing system tool fails the test under CI and skips it
elsewhere, with the package to install."""

from __future__ import annotations

import shutil

import pytest

from tests import tools


def test_a_missing_tool_fails_under_ci(monkeypatch):
    monkeypatch.setattr(shutil, "which", lambda exe: None)
    monkeypatch.setenv("CI", "true")
    with pytest.raises(pytest.fail.Exception, match=r"^tmux is required \(apt-get install tmux\)$"):
        tools.require_tool("tmux")
    with pytest.raises(pytest.fail.Exception, match=r"apt-get install imagemagick"):
        tools.require_tool("ImageMagick")


def test_a_missing_tool_skips_outside_ci(monkeypatch):
    monkeypatch.setattr(shutil, "which", lambda exe: None)
    monkeypatch.delenv("CI", raising=False)
    with pytest.raises(pytest.skip.Exception, match=r"^tmux is required \(apt-get install tmux\)$"):
        tools.require_tool("tmux")


def test_a_present_tool_is_found_by_any_of_its_names(monkeypatch):
    monkeypatch.setenv("CI", "true")
    monkeypatch.setattr(shutil, "which", lambda exe: "/bin/convert" if exe == "convert" else None)
    assert tools.require_tool("ImageMagick") == "/bin/convert"


def test_test_folders_run_together_in_one_pytest_call():
    """Each folder has its own conftest.py; pytest imports the one of the folder
    it collects last under the bare name ``conftest``, so ``from conftest import``
    takes another folder's and ``pytest tests/interop tests/editor`` failed.
    Test files name a conftest by its package path (``tests.editor.conftest``),
    and no two test files share a name (rootdir imports without __init__.py)."""
    import re
    from pathlib import Path

    root = Path(__file__).resolve().parent
    bare = re.compile(r"^\s*(from conftest import|import conftest\b)", re.M)
    files = sorted(root.rglob("*.py"))
    assert [f for f in files if bare.search(f.read_text(encoding="utf-8"))] == []
    names = [f.name for f in files if f.name.startswith("test_")]
    assert sorted({n for n in names if names.count(n) > 1}) == []


def test_a_tmux_pane_starts_again_when_the_server_was_exiting(monkeypatch):
    """``tmux new-session`` can fail with "server exited unexpectedly" when the
    last session was just killed (seen once in CI): the pane tries again."""
    import subprocess

    from soundsync_dev import tmux_pane

    calls = []

    def run(cmd, **kwargs):
        calls.append(cmd)
        failed = len(calls) == 1
        return subprocess.CompletedProcess(
            cmd, 1 if failed else 0, "", "server exited unexpectedly\n" if failed else ""
        )

    monkeypatch.setattr(tmux_pane.subprocess, "run", run)
    monkeypatch.setattr(tmux_pane.time, "sleep", lambda s: None)
    tmux_pane.Pane("/tmp", ["x.track"])
    assert len(calls) == 2 and calls[0] == calls[1]

    calls.clear()
    monkeypatch.setattr(
        tmux_pane.subprocess,
        "run",
        lambda cmd, **kw: calls.append(cmd) or subprocess.CompletedProcess(cmd, 1, "", "no"),
    )
    with pytest.raises(subprocess.CalledProcessError):
        tmux_pane.Pane("/tmp", ["x.track"])
    assert len(calls) == tmux_pane.START_TRIES
