"""Snapshot SVGs of the image widgets go under tests/snapshots/images/."""

from __future__ import annotations

from pathlib import Path

import pytest
from pytest_textual_snapshot import SVGImageExtension

SNAPSHOTS = Path(__file__).resolve().parents[1] / "snapshots" / "images"


class ImagesSVGExtension(SVGImageExtension):
    @classmethod
    def dirname(cls, *, test_location) -> str:
        return str(SNAPSHOTS)


@pytest.fixture
def snapshot(snapshot):
    """syrupy's snapshot, whose SVG extension (set by snap_compare) stores here."""
    original = type(snapshot).use_extension
    snapshot.use_extension = lambda extension_class=None: original(snapshot, ImagesSVGExtension)
    return snapshot
