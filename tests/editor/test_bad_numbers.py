"""Numbers outside the accepted ranges (fps, frames, values) are reported in the
problems panel and never reach the drawing: the editor opens, stays usable, and
the ruler and the waveform cope with any view."""

import asyncio
import time

import numpy as np
import pytest

from soundsync_dev.settle import started
from soundsync_tui.audio.peaks import Pyramid
from soundsync_tui.viewport import Viewport
from soundsync_tui.widgets.diagnostics_panel import DiagnosticsPanel
from soundsync_tui.widgets.timeline_draw import ruler_rows
from tests.editor.conftest import make

CASES = {
    "fps-tiny": (("fps 24", "fps 1e-300"), "bad-fps", 2),
    "fps-zero": (("fps 24", "fps 0"), "bad-fps", 2),
    "fps-negative": (("fps 24", "fps -24"), "bad-fps", 2),
    "fps-huge": (("fps 24", "fps 1e300"), "bad-fps", 2),
    "event-far": (
        ("event 0 closed flat 1.0", "event 0 closed flat 1.0\n        event 1e15 closed flat 1.0"),
        "frame-out-of-range",
        12,
    ),
    "mark-far": (("mark 2 R", "mark 2 R\n        mark 1e300 a"), "frame-out-of-range", 6),
    "value-huge": (
        ("event 0 closed flat 1.0", "event 0 closed flat 1e300"),
        "value-out-of-range",
        11,
    ),
}


async def _checked(pilot) -> DiagnosticsPanel:
    """The problems panel once the files' check (a worker, after the first frame) is in."""
    deadline = time.monotonic() + 10
    while True:
        await pilot.pause(0.05)
        panel = pilot.app.screen.query(DiagnosticsPanel)
        if (panel and panel.first().items) or time.monotonic() > deadline:
            return pilot.app.screen.query_one(DiagnosticsPanel)


@pytest.mark.parametrize("case", list(CASES))
async def test_editor_reports_and_survives(tones, case):
    (old, new), code, line = CASES[case]
    track = tones / "frog.track"
    text = track.read_text()
    assert old in text
    track.write_text(text.replace(old, new, 1))
    app, services = make(track)

    async def drive():
        async with app.run_test(size=(100, 34)) as pilot:
            await started(pilot)
            panel = await _checked(pilot)
            s = services.session
            found = [d for d in panel.items if d.code == code]
            assert found and found[0].line == line and found[0].column > 1
            assert s.playhead == 0
            await pilot.press("right", "right")
            await pilot.pause()
            assert s.playhead == 2
            await pilot.press("end")
            await pilot.pause()
            assert s.playhead < 24 * 3600 * s.fps
            app.exit()

    await asyncio.wait_for(drive(), 60)  # a spinning draw would never return


def test_ruler_is_bounded_at_any_zoom():
    """The ruler of a view spanning 1e15 frames is drawn in bounded time."""
    glyphs = {"base": "-", "second": "|", "tick10": "+", "tick1": "."}
    for length in (10**6, 10**9, 10**15, 10**300):
        view = Viewport(width=80, length=length)
        t0 = time.perf_counter()
        labels, ticks = ruler_rows(view, 24.0, length, glyphs)
        assert time.perf_counter() - t0 < 5
        text = "".join(labels.chars)
        assert text.strip() and len(text) == 80


def test_peaks_cope_with_any_sample_range():
    levels = [(np.zeros(4, np.int16), np.zeros(4, np.int16), np.zeros(4, np.float64))]
    pyramid = Pyramid(16000, 1, 1000, levels)
    for start, end in ((0, 10**30), (-(10**30), 10**30), (10**20, 10**20 + 5)):
        mins, maxs, rms = pyramid.columns(start, end, 80)
        assert len(mins) == 80 and np.isfinite(rms).all()
    with pytest.raises(ValueError):
        pyramid.columns(0, float("inf"), 80)


async def test_a_sound_name_too_long_for_any_file_system(tones):
    track = tones / "frog.track"
    text = track.read_text().replace("sound frog.wav", "sound " + "a" * 300 + ".wav", 1)
    track.write_text(text)
    app, services = make(track)
    async with app.run_test(size=(100, 34)) as pilot:
        await started(pilot)
        panel = await _checked(pilot)
        found = [d for d in panel.items if d.code == "name-too-long"]
        assert found and (found[0].line, found[0].column) == (1, 7)
        await pilot.press("right")
        await pilot.pause()
        assert services.session.playhead == 1
