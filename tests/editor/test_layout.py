"""The editor's layout for its size (#12, 4): no block of rows left empty at
80x24, 120x40 or 200x50 (the waveform takes what the lanes leave); below the
width where the palette fits, a band above the footer with a line of keys per
keytrack lane and a small picture of the pose at the playhead, which follows
the playhead; the information bar's "items left out" reads as an item."""

from __future__ import annotations

import numpy as np
import pytest
from textual.css.query import NoMatches
from textual.geometry import Region

from soundsync_tui.screens.layout import POSE_SIZE
from soundsync_tui.widgets import preview as preview_mod
from soundsync_tui.widgets.infobar import InfoBar
from soundsync_tui.widgets.preview import PosePreview
from soundsync_tui.widgets.timeline_draw import GUTTER
from tests.editor.conftest import make


async def _ready(pilot):
    for _ in range(3):
        await pilot.pause()
        await pilot.app.workers.wait_for_complete()
    await pilot.pause(preview_mod.MIN_INTERVAL * 3)
    await pilot.app.workers.wait_for_complete()
    await pilot.pause()


def _highlighted(strip) -> list[str]:
    """The text of the runs of a key line drawn in reverse (the key in effect)."""
    return [seg.text.strip() for seg in strip if seg.style is not None and seg.style.reverse]


def _band_lines(app):
    keys = app.screen.query_one("#keystrip")
    return [keys.render_line(y) for y in range(keys.region.height)]


@pytest.mark.parametrize("ascii_only", [False, True], ids=["unicode", "ascii"])
@pytest.mark.parametrize("size", [(80, 24), (120, 40), (200, 50)], ids=lambda s: f"{s[0]}x{s[1]}")
async def test_no_rows_are_left_empty(demo, size, ascii_only):
    app, services = make(demo, *(["--ascii"] if ascii_only else []))
    width, height = size
    async with app.run_test(size=size) as pilot:
        await _ready(pilot)
        screen = app.screen
        tl, lanes = screen.timeline, screen.query_one("#lanes")
        # the timeline fills the lanes' area to the last row, and all of it shows:
        # the ruler, the waveform, the mark lane and both keytrack lanes
        assert tl.region.height == len(tl.rows()) == lanes.region.height
        assert lanes.max_scroll_y == 0
        assert [r.kind for r in tl.rows()][-5:] == ["marks", "events", "curve", "events", "curve"]
        band = screen.query_one("#strip")
        band_rows = band.region.height if band.display else 0
        # the bar, the timeline, the band of keys (narrow), the footer: every row
        assert 1 + tl.region.height + band_rows + 1 == height
        narrow = width < 110
        assert band_rows == (POSE_SIZE[1] if narrow else 0)
        assert screen.query_one("#side").display is not narrow
        # what the lanes leave goes to the waveform
        assert tl.wave_height == height - 2 - band_rows - (3 + 2 * 2)


async def test_the_band_follows_the_playhead_with_keys_and_pose(demo):
    app, services = make(demo)
    s = services.session
    async with app.run_test(size=(80, 24)) as pilot:
        await _ready(pilot)
        screen = app.screen
        assert screen.query_one("#strip").region == Region(0, 20, 80, 3)
        pose = screen.query_one("#pose", PosePreview)
        # the Mixed picture alone, under the lane names' gutter; the key lines
        # start at the first time column
        assert pose.compact and pose.mixed_view.region == Region(0, 20, *POSE_SIZE)
        assert screen.query_one("#keystrip").region == Region(GUTTER, 20, 80 - GUTTER, 3)
        head, foot, rest = _band_lines(app)
        assert head.text.startswith(" head:  1 open   2 closed   3 wide ")
        assert foot.text.startswith(" foot:  stomp   lift ")
        assert rest.text.strip() == ""
        assert (_highlighted(head), _highlighted(foot)) == (["2 closed"], ["lift"])
        assert pose.frame == 0
        at_0 = pose.mixed_view.thumbnail
        assert at_0 is not None and np.array_equal(at_0.rgb, pose.mixed_image(0))
        drawn = [pose.mixed_view.render_line(y).text for y in range(POSE_SIZE[1])]
        assert all(line.strip() for line in drawn)  # a picture in every row

        hidden = screen.query_one("#preview")  # the side panel's, hidden at 80 columns
        redraws = hidden.redraws
        await pilot.press(*["l"] * 12)
        await _ready(pilot)
        assert s.playhead == 12
        head, foot, _ = _band_lines(app)
        assert (_highlighted(head), _highlighted(foot)) == (["3 wide"], ["stomp"])
        assert pose.frame == 12
        assert pose.mixed_view.thumbnail is not at_0
        assert np.array_equal(pose.mixed_view.thumbnail.rgb, pose.mixed_image(12))
        assert hidden.redraws == redraws  # a preview that does not show is not drawn

        await pilot.press("k")  # up to the mark lane: its line, then every keytrack
        await pilot.pause()
        marks, head, foot = _band_lines(app)
        assert marks.text.startswith(" marks: m then a character")
        assert head.text.startswith(" head:  open   closed   wide ")  # numbers: current lane only
        assert foot.text.startswith(" foot:  stomp   lift ")

        await pilot.resize_terminal(200, 50)  # the palette fits: the band goes, the preview shows
        await _ready(pilot)
        assert not screen.query_one("#strip").display
        assert hidden.frame == 12 and str(hidden.mixed_view.caption) == "frame 12"


async def test_the_pose_in_ascii(demo):
    app, _ = make(demo, "--ascii")
    async with app.run_test(size=(80, 24)) as pilot:
        await _ready(pilot)
        pose = app.screen.query_one("#pose", PosePreview)
        drawn = [pose.mixed_view.render_line(y).text for y in range(POSE_SIZE[1])]
        assert all(line.strip() and line.isascii() for line in drawn)
        assert all(line.text.isascii() for line in _band_lines(app))


@pytest.mark.parametrize("extra, size", [(["--no-images"], (60, 24)), ([], (80, 16))])
async def test_the_band_is_one_line_without_images_or_rows(demo, extra, size):
    """Without images (under 70 columns then), or under 18 rows, the band is the
    current lane's keys."""
    app, _ = make(demo, *extra)
    async with app.run_test(size=size) as pilot:
        await _ready(pilot)
        screen = app.screen
        assert screen.query_one("#strip").region.height == 1
        with pytest.raises(NoMatches):
            screen.query_one("#pose")
        (line,) = _band_lines(app)
        assert line.text.startswith(" head:  1 open") and _highlighted(line) == ["2 closed"]
        tl = screen.timeline
        assert tl.region.height == len(tl.rows()) == size[1] - 3


@pytest.mark.parametrize("ascii_only", [False, True])
async def test_items_left_out_read_as_an_item(demo, ascii_only):
    app, _ = make(demo, *(["--ascii"] if ascii_only else []))
    ellipsis = "..." if ascii_only else "\u2026"
    async with app.run_test(size=(200, 50)) as pilot:
        await _ready(pilot)
        bar = app.screen.query_one(InfoBar)
        whole = bar.line(1000).plain.rstrip()
        for width in range(45, len(whole)):  # from where the marker fits
            line = bar.line(width).plain
            assert line.endswith("  " + ellipsis), width  # set off as the items are
            assert not line[: -len(ellipsis) - 2].endswith(" "), width
            assert len(line) <= width
