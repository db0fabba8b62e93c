"""The system tools some tests drive (tmux, ImageMagick): found on PATH, or the
test stops with the package to install.  Under CI (``CI`` set, as .ci/run's
callers do) a missing tool fails the test, since .ci/run installs them all;
elsewhere it is skipped with the same reason."""

from __future__ import annotations

import os
import shutil

import pytest

# tool: (the executables that will do, in order of preference; what to install)
TOOLS = {
    "tmux": (("tmux",), "tmux"),
    "ImageMagick": (("magick", "convert"), "imagemagick"),
}


def missing_reason(tool: str) -> str:
    return f"{tool} is required (apt-get install {TOOLS[tool][1]})"


def require_tool(tool: str) -> str:
    """The path of ``tool``'s executable; fails (under CI) or skips the
    running test when it is not installed."""
    for exe in TOOLS[tool][0]:
        path = shutil.which(exe)
        if path:
            return path
    if os.environ.get("CI"):
        pytest.fail(missing_reason(tool), pytrace=False)
    pytest.skip(missing_reason(tool))
