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
