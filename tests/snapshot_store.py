"""Where snapshot SVGs are stored: ``tests/snapshots/<area>/``."""

from __future__ import annotations

from pathlib import Path

from pytest_textual_snapshot import SVGImageExtension

SNAPSHOTS = Path(__file__).resolve().parent / "snapshots"


def store_snapshots_in(snapshot, area: str):
    """syrupy's ``snapshot`` fixture, storing the SVGs of ``snap_compare`` under
    ``tests/snapshots/<area>/``."""
    folder = str(SNAPSHOTS / area)

    class _SVG(SVGImageExtension):
        @classmethod
        def dirname(cls, *, test_location) -> str:
            return folder

    original = type(snapshot).use_extension
    snapshot.use_extension = lambda extension_class=None: original(snapshot, _SVG)
    return snapshot
