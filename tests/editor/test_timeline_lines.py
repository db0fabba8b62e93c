"""The timeline's lines skip Textual's per-line styling pass
(widgets/timeline_lines.py): after steps, zooms, edits and a selection, every
crop (whole, the playhead's columns, some rows) gives the strips Textual's own
``Widget.render_lines`` gives, segment for segment, from the same line cache."""

from __future__ import annotations

from textual.geometry import Region
from textual.widget import Widget

from soundsync_tui.widgets import timeline_draw as D
from soundsync_tui.widgets.timeline import Timeline
from soundsync_tui.widgets.timeline_lines import plain
from tests.editor.conftest import make


def _segments(strips) -> list:
    return [list(strip) for strip in strips]


async def test_the_lines_are_textuals_own(demo):
    app, services = make(demo, "--ascii")  # with a line filter (the ASCII one)
    async with app.run_test(size=(100, 30)) as pilot:
        await pilot.pause()
        tl = app.screen.query_one(Timeline)
        assert plain(tl) and tl.get_line_filters()
        s = services.session
        for step in range(6):
            keys = {1: "+++++", 2: "2", 4: "u"}.get(step, "")
            await pilot.press(*keys, "right")
            if step == 3:
                s.select(3, 9)
            await pilot.pause()
            width, height = tl.size
            play = tl._frame_cols(s.playhead, s.playhead)
            x = D.GUTTER + play.start
            crops = [Region(0, 0, width, height), Region(x, 0, len(play), height)]
            crops.append(Region(2, 3, 20, height - 5))
            sc = tl._styles_cache
            for crop in crops:  # from the same line cache and lines due
                before = (dict(sc._cache), set(sc._dirty_lines))
                ours = tl.render_lines(crop)
                after = (dict(sc._cache), set(sc._dirty_lines))
                sc._cache, sc._dirty_lines = dict(before[0]), set(before[1])
                theirs = Widget.render_lines(tl, crop)
                assert _segments(ours) == _segments(theirs)
                assert set(after[0]) == set(sc._cache) and after[1] == sc._dirty_lines
                assert _segments(after[0].values()) == _segments(sc._cache.values())
            for crop in crops:  # and drawn afresh
                sc.clear()
                ours = tl.render_lines(crop)
                sc.clear()
                assert _segments(ours) == _segments(Widget.render_lines(tl, crop))
    # a style Textual draws on the lines: its own pass again
    app, services = make(demo)
    async with app.run_test(size=(100, 30)) as pilot:
        await pilot.pause()
        tl = app.screen.query_one(Timeline)
        tl.styles.padding = (0, 1)
        await pilot.pause()
        assert not plain(tl)
        crop = Region(0, 0, *tl.size)
        assert _segments(tl.render_lines(crop)) == _segments(Widget.render_lines(tl, crop))
