"""SVG snapshots of the editor's workflows (under tests/snapshots/editor/).

The demo opened is the demo as it ships (its espeak-ng sound and the track made
from it); the workflows use the demo's keyset, images and classic hand-made track
with a synthetic sound (tone bursts), so their data stay put when the demo is
regenerated."""

from __future__ import annotations

import pytest

from soundsync_dev.settle import started


@pytest.fixture
def project(tones):
    """The demo with a synthetic sound (``tones`` of tests/editor/conftest.py)."""
    return tones


def app_for(track, *extra):
    from soundsync_tui.app import make_app
    from soundsync_tui.loading import load_session

    return make_app(load_session([str(track), "--no-audio", *extra]))


async def settle(pilot):
    await started(pilot)
    await pilot.pause()


class TestOpenDemo:
    """The demo opened: information bar with file, fps, timecode 00:00:00:00 and
    frame 0; the ruler with frame numbers and seconds; the waveform of the spoken
    line; the mark lane with each word's initial at its start (R, I, a, t, f...);
    the head and foot lanes with their events, smoothing glyphs, values and curves;
    the playhead on frame 0; the footer.  At every size the waveform takes the
    rows the lanes leave: no empty rows under the lanes."""

    def test_80x24(self, shipped, snap_compare):
        """At 80x24 the palette does not fit: above the footer, the pose at the
        playhead (8x3 cells, the Mixed picture) under the lane names, beside
        it the head lane's keys numbered 1-5 ('1 open' highlighted) and the
        foot lane's ('lift' highlighted); the waveform 12 rows."""
        assert snap_compare(
            app_for(shipped / "frog.track"), terminal_size=(80, 24), run_before=settle
        )

    def test_200x50(self, shipped, snap_compare):
        """At 200x50 the palette and the pose preview show beside the lanes; the
        problems panel, empty, takes no rows: the waveform has them, down to
        the lanes at the bottom (41 rows)."""
        assert snap_compare(
            app_for(shipped / "frog.track"), terminal_size=(200, 50), run_before=settle
        )

    def test_120x40(self, shipped, snap_compare):
        """At 120x40 the palette and the preview fit beside the lanes (from 110
        columns); the waveform has the rows down to the lanes (31)."""
        assert snap_compare(
            app_for(shipped / "frog.track"), terminal_size=(120, 40), run_before=settle
        )

    @pytest.mark.parametrize("size", [(80, 24), (120, 40), (200, 50)])
    def test_ascii_at(self, shipped, snap_compare, size):
        """--ascii at each size, images included: no cell outside ASCII."""
        assert snap_compare(
            app_for(shipped / "frog.track", "--ascii"), terminal_size=size, run_before=settle
        )

    def test_ascii(self, shipped, snap_compare):
        """--ascii: the same screen drawn with ASCII characters only."""
        assert snap_compare(
            app_for(shipped / "frog.track", "--ascii", "--no-images"),
            terminal_size=(100, 30),
            run_before=settle,
        )


class TestZoomAndSelection:
    """Zoomed in twice around frame 20: the ruler labels every 5 frames, wider
    event labels; then a selection of frames 20-30 highlighted in the head lane."""

    def test_zoomed_selection(self, project, snap_compare):
        async def run(pilot):
            await settle(pilot)
            await pilot.press("L", "L", "plus", "plus", "v", "L", "v")
            await pilot.pause()

        assert snap_compare(
            app_for(project / "frog.track", "--no-images"), terminal_size=(100, 30), run_before=run
        )


class TestZoomOut:
    """Zoomed in three times then out once (past the old 4 columns a frame now): the visible span doubled from the
    closest zoom, the playhead (frame 30) still in view."""

    def test_zoom_out(self, project, snap_compare):
        async def run(pilot):
            await settle(pilot)
            await pilot.press("L", "L", "L", "plus", "plus", "plus", "minus")
            await pilot.pause()

        assert snap_compare(
            app_for(project / "frog.track", "--no-images"), terminal_size=(100, 30), run_before=run
        )


class TestDeleteRedo:
    """The events of frames 0 and 4 deleted (selection 0-4, x), undone, then
    redone: the head lane starts at frame 9, the selection 0-4 is still shown
    and the unsaved marker is on."""

    def test_delete_undo_redo(self, project, snap_compare):
        async def run(pilot):
            await settle(pilot)
            await pilot.press("v", "right", "right", "right", "right", "v", "x", "u", "ctrl+y")
            await pilot.pause()

        assert snap_compare(
            app_for(project / "frog.track", "--no-images"), terminal_size=(100, 30), run_before=run
        )


class TestEditing:
    """After inserting 'wide' at frame 2, moving the event of frame 4 to 6,
    cycling its smoothing to linear and lowering its value to 0.9: the head lane
    shows 'wide' at frame 2 and the moved event's ╱ glyph at frame 6 (its label
    cut to the room before the next event), the message 'value 0.9' and the [+]
    unsaved marker."""

    def test_insert_move_smooth_value(self, project, snap_compare):
        async def run(pilot):
            await settle(pilot)
            await pilot.press(
                "l",
                "l",
                "3",
                "w",
                "greater_than_sign",
                "greater_than_sign",
                "t",
                "left_square_bracket",
            )
            await pilot.pause()

        assert snap_compare(
            app_for(project / "frog.track", "--no-images"), terminal_size=(100, 30), run_before=run
        )

    def test_undo_everything(self, project, snap_compare):
        """The same edits, then undone: the lanes are as opened, the message says
        what the last undo undid and the unsaved marker is off."""

        async def run(pilot):
            await settle(pilot)
            await pilot.press("l", "l", "3", "w", "greater_than_sign", "t")
            await pilot.press("u", "u", "u", "u")
            await pilot.pause()

        assert snap_compare(
            app_for(project / "frog.track", "--no-images"), terminal_size=(100, 30), run_before=run
        )

    def test_mark(self, project, snap_compare):
        """A mark 'k' inserted at frame 8 in the mark lane (the current lane)."""

        async def run(pilot):
            await settle(pilot)
            await pilot.press(
                "k",
                "right",
                "right",
                "right",
                "right",
                "right",
                "right",
                "right",
                "right",
                "m",
                "k",
            )
            await pilot.pause()

        assert snap_compare(
            app_for(project / "frog.track", "--no-images"), terminal_size=(100, 30), run_before=run
        )


class TestScreens:
    def test_help(self, project, snap_compare):
        """The help screen lists every binding with its keys."""

        async def run(pilot):
            await settle(pilot)
            await pilot.press("question_mark")
            await pilot.pause()

        assert snap_compare(
            app_for(project / "frog.track", "--no-images"), terminal_size=(100, 40), run_before=run
        )

    def test_unsaved_quit_prompt(self, project, snap_compare):
        """q with an unsaved edit asks: Save / Quit without saving / Cancel."""

        async def run(pilot):
            await settle(pilot)
            await pilot.press("2", "q")
            await pilot.pause()

        assert snap_compare(
            app_for(project / "frog.track", "--no-images"), terminal_size=(100, 30), run_before=run
        )

    def test_broken_file(self, project, snap_compare):
        """A track with a bad smooth type, a key not in its keyset, two events on
        one frame and a control character: the lanes still show every loadable
        event and the diagnostics panel lists each problem with line and column."""
        track = project / "frog.track"
        text = track.read_text()
        text = text.replace("event 9 closed linear 1.0", "event 9 closed wobbly 1.0")
        text = text.replace(
            "event 14 wide smooth 0.8", "event 14 grin smooth 0.8\n        event 14 wide flat 1.0"
        )
        text = text.replace("mark 30 f", "mark 30 \x1b")
        track.write_text(text)
        assert snap_compare(
            app_for(track, "--no-images"), terminal_size=(100, 34), run_before=settle
        )
