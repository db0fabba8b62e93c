"""The demo as shipped carries the links of its mouth shapes, so the recognizer
screen runs phoneme (and dialog) on it at once, through the real recognizer."""

from __future__ import annotations

from soundsync_dev.settle import started
from soundsync_tui.recognizers.apply import plan_events
from tests.editor.conftest import DEMO, make
from tests.editor.test_recognize_screen import events, open_screen, run

DEMO_WAV = DEMO / "sound" / "frog.wav"


async def test_phoneme_runs_on_the_demo_without_linking(shipped, demo_phoneme):
    app, services = make(shipped / "frog.track")
    s = services.session
    before = events(s.track, "foot")
    async with app.run_test(size=(140, 45)) as pilot:
        await started(pilot)
        screen = await open_screen(pilot, "phoneme")
        assert "(not linked)" not in str(screen.query_one("#links").render())
        await run(pilot, screen)
        assert type(app.screen).__name__ == "EditorScreen"
        head = events(s.track, "head")
        assert s.dirty and head
    # what the screen wrote is the phoneme recognizer's own result for the sound,
    # through the demo's links (the whole sound, nothing selected)
    from soundsync_tui.model import Link

    assert (shipped / "sound" / "frog.wav").read_bytes() == DEMO_WAV.read_bytes()
    result = demo_phoneme  # the recognizer's own analyse() of that sound (tests/conftest.py)
    links = [Link(t, "head", k) for t, k in _demo_links(s.track).items()]
    n = s.sound_frames
    want = plan_events(result, links, 0, n - 1)["head"]
    assert [(float(f), k) for f, k, _, _ in want] == [(f, k) for f, k, _, _ in head]
    assert {k for _, k, _, _ in head} <= {"closed", "open", "wide", "open2"}
    assert events(s.track, "foot") == before  # another keytrack is left alone


def _demo_links(track):
    block = next(r for r in track.recognizers if r.name == "phoneme")
    return {lk.target: lk.key for lk in block.links}
