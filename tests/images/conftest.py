"""Snapshot SVGs of the image widgets go under tests/snapshots/images/."""

from __future__ import annotations

import pytest

from tests.snapshot_store import store_snapshots_in


@pytest.fixture
def snapshot(snapshot):
    """syrupy's snapshot, whose SVG extension (set by snap_compare) stores here."""
    return store_snapshots_in(snapshot, "images")
