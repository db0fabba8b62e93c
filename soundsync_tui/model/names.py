"""File names written in files: names, not paths (FORMAT-NOTES §13)."""

from __future__ import annotations

import re

_DRIVE_RE = re.compile(r"^[A-Za-z]:")


def name_problem(name: str) -> str | None:
    """Why ``name`` may not be used as a file name inside the project, or None."""
    if not name:
        return "an empty file name"
    if name.startswith(("/", "\\", "~")) or _DRIVE_RE.match(name):
        return f"'{name}' is an absolute path; only names inside the project are allowed"
    parts = re.split(r"[/\\]", name)
    if ".." in parts:
        return f"'{name}' would leave the project folder ('..')"
    if "\x00" in name:
        return f"'{name}' contains a NUL character"
    return None
