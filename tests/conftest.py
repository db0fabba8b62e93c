"""Fixtures shared by every test folder."""

from __future__ import annotations

import pytest

from tests.tools import require_tool


@pytest.fixture
def tmux() -> str:
    """The tmux executable (the test fails under CI, else is skipped, without it)."""
    return require_tool("tmux")


@pytest.fixture
def imagemagick() -> str:
    """ImageMagick's ``magick`` or ``convert`` (fails under CI, else skips, without it)."""
    return require_tool("ImageMagick")
