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

from soundsync_dev.settle import started
from soundsync_tui.screens.layout import POSE_SIZE
from soundsync_tui.widgets import preview as preview_mod
from soundsync_tui.widgets.infobar import InfoBar
from soundsync_tui.widgets.preview import PosePreview
from soundsync_tui.widgets.timeline_draw import GUTTER
from tests.editor.conftest import make


async def _ready(pilot):
    await started(pilot)
    await pilot.pause(preview_mod.MIN_INTERVAL * 3)  # a coalesced preview draw is due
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
        # the lanes grow with the rows to spare (80x24: two rows a lane, as before)
        curve = {(80, 24): 1, (120, 40): 4, (200, 50): 4}[size]
        assert tl.curve_rows == curve
        lane = ["events"] + ["curve"] * curve
        assert [r.kind for r in tl.rows()][-1 - 2 * len(lane) :] == ["marks"] + lane + lane
        band = screen.query_one("#strip")
        band_rows = band.region.height if band.display else 0
        # the bar, the timeline, the band of keys (narrow), the footer: every row
        assert 1 + tl.region.height + band_rows + 1 == height
        narrow = width < 110
        assert band_rows == (POSE_SIZE[1] if narrow else 0)
        assert screen.query_one("#side").display is not narrow
        # what the lanes leave goes to the waveform, which keeps at least half
        shared = height - 2 - band_rows - 3
        assert tl.wave_height == shared - 2 * (1 + curve)
        assert tl.wave_height >= shared / 2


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


def test_the_lanes_share_of_the_rows():
    """The curves grow (to 4 rows) while the waveform keeps half the rows it
    shares with the lanes and 14 at least; the waveform takes the rest."""
    from soundsync_tui.screens.layout import WAVE_MIN_ROWS
    from soundsync_tui.widgets.lane_curve import lane_heights

    assert WAVE_MIN_ROWS == 14
    assert lane_heights(16, 2, 14) == (1, 12)  # 80x24: as before
    assert lane_heights(19, 2, 14) == (1, 15)  # 80x24 without images (no band)
    assert lane_heights(22, 2, 14) == (3, 14)  # 80x30
    assert lane_heights(45, 2, 14) == (4, 35)  # 200x50
    assert lane_heights(35, 2, 14) == (4, 25)  # 120x40
    assert lane_heights(45, 6, 14) == (2, 27)  # half the rows for the waveform
    assert lane_heights(45, 20, 14) == (1, 5)  # no rows to spare: as before
    assert lane_heights(10, 20, 14) == (1, 2)  # scrolled: the waveform's two rows
    assert lane_heights(45, 0, 14) == (1, 45)


@pytest.mark.parametrize("rows", [1, 2, 4])
@pytest.mark.parametrize("g", ["UNICODE", "ASCII"])
def test_a_curve_of_a_known_value_fills_its_cells(rows, g):
    """A lane's curve over ``rows`` rows: full cells from the bottom, the
    eighth at the top; one row is the lane's curve without rows to spare."""
    from soundsync_tui.model.track import parse_track
    from soundsync_tui.viewport import Viewport
    from soundsync_tui.widgets import timeline_draw as D
    from soundsync_tui.widgets.lane_curve import curve_rows

    glyphs = getattr(D, g)
    levels = glyphs["levels"]
    text = "fps 24\nbegin keytrack k\n\tevent 0 a flat 0.3\n\tevent 10 b flat 0.5\nend\n"
    kt = parse_track(text.encode(), "<t>").keytrack("k")
    v = Viewport(40, 40)
    v.fit(0, 39)  # one column a frame
    drawn = curve_rows(v, kt, None, 40, glyphs, rows)
    assert len(drawn) == rows
    column = [r.chars[20] for r in drawn]  # frame 20, top first: "b" held at 0.5
    level = round(0.5 * 8 * rows)
    want = [levels[max(0, min(8, level - 8 * r))] for r in reversed(range(rows))]
    assert column == want
    assert column.count(levels[-1]) == level // 8  # rows == 1: none full (half a cell)
    assert all(st == "key0" for r in drawn for st in r.styles[11:40] if st != "bg")
    if rows == 1:  # one row: the curve of a lane without rows to spare, as it was
        assert drawn[0].chars[20] == levels[4] and drawn[0].chars[5] == levels[round(0.3 * 8)]


def _lane_rows(tl, lane):
    return [y for y, r in enumerate(tl.rows()) if r.lane == lane]


@pytest.mark.parametrize("ascii_only", [False, True], ids=["unicode", "ascii"])
async def test_taller_lanes_at_200x50_draw_the_value(demo, ascii_only):
    """The classic track's foot lane holds "lift" at 0.5 after frame 24, the
    head lane "closed" at 1.0 after frame 40: half the foot's four curve rows
    full, all of the head's."""
    from soundsync_tui.widgets.timeline_draw import ASCII, UNICODE

    full = (ASCII if ascii_only else UNICODE)["levels"][-1]
    app, services = make(demo, *(["--ascii"] if ascii_only else []))
    async with app.run_test(size=(200, 50)) as pilot:
        await _ready(pilot)
        tl, v = app.screen.timeline, services.viewport
        head, foot = _lane_rows(tl, 0), _lane_rows(tl, 1)
        assert len(head) == len(foot) == 5  # the events row and four curve rows
        assert tl.wave_height == 50 - 2 - 3 - 10

        def column(ys, frame):
            x = GUTTER + v.column_of(frame)
            return "".join(tl.render_line(y).text[x] for y in ys[1:])

        assert column(foot, 30) == "  " + full * 2
        assert column(head, 45) == full * 4


async def test_clicks_on_taller_lanes_pick_their_lane(demo):
    app, services = make(demo, "--no-images")
    s, v = services.session, services.viewport
    async with app.run_test(size=(200, 50)) as pilot:
        await _ready(pilot)
        tl = app.screen.timeline
        assert tl.curve_rows == 4
        x = GUTTER + v.column_of(20)
        for lane in (1, 0):
            for y in _lane_rows(tl, lane):  # the events row and every curve row
                s.lane = 1 - lane
                await pilot.click(tl, offset=(x, y))
                assert s.lane == lane, y
        marks = next(y for y, r in enumerate(tl.rows()) if r.kind == "marks")
        await pilot.click(tl, offset=(x, marks))
        assert s.lane == tl.rows()[marks].lane

        await pilot.resize_terminal(80, 24)  # no rows to spare: two rows a lane again
        await _ready(pilot)
        assert tl.curve_rows == 1 and tl.wave_height == 24 - 2 - 3 - 4  # no band
        x = GUTTER + v.column_of(20)
        for y in _lane_rows(tl, 1):
            s.lane = 0
            await pilot.click(tl, offset=(x, y))
            assert s.lane == 1, y
