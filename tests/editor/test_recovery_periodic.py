"""Recovery copies written while editing (not only on SIGHUP/SIGTERM), so a
kill -9 or a crash keeps the unsaved edits: a short idle delay is injected
through the Recovery's parameters; the real ones are 5 s and 30 s."""

from __future__ import annotations

import time

from soundsync_tui.recovery import IDLE_DELAY, LONGEST_DELAY, Recovery
from tests.editor.conftest import make

EDIT = b"event 2 closed flat 1.0"  # l l 2: the 2nd key of head at frame 2


def _app(track, **delays):
    app, services = make(track)
    services.recovery = Recovery.for_session(services.session, **delays)
    return app, services, services.recovery


async def _until(pilot, predicate, timeout=10.0):
    end = time.monotonic() + timeout
    while not predicate() and time.monotonic() < end:
        await pilot.pause(0.02)
    return predicate()


async def _settle(app, pilot):
    """Timers due now have fired and the recovery workers have finished."""
    await pilot.pause(0.2)
    await app.workers.wait_for_complete()
    await pilot.pause()


def test_delays_after_the_keys_stop_and_at_most_the_longest():
    now = [100.0]
    rec = Recovery("x.track", idle=5.0, longest=30.0, clock=lambda: now[0])

    class S:
        dirty = True

    s = S()
    assert rec.changed(s) == 5.0
    now[0] = 104.0
    assert rec.changed(s) == 5.0  # another key: the idle delay starts again
    now[0] = 127.0
    assert rec.changed(s) == 3.0  # but the first unwritten edit was at 100
    now[0] = 131.0
    assert rec.changed(s) == 0.0  # overdue: at once
    s.dirty = False
    assert rec.changed(s) is None  # back at the saved state: nothing to write
    s.dirty = True
    assert rec.changed(s) == 5.0  # a new first unwritten edit
    assert (IDLE_DELAY, LONGEST_DELAY) == (5.0, 30.0)


async def test_copy_appears_after_the_idle_delay_and_goes_on_save(demo):
    original = demo.read_bytes()
    app, services, rec = _app(demo, idle=0.05)
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press("l", "l", "2")
        assert services.session.dirty
        assert await _until(pilot, rec.path.exists), "no recovery copy after the idle delay"
        assert EDIT in rec.path.read_bytes()
        assert demo.read_bytes() == original  # the track itself is untouched
        await pilot.press("ctrl+s")
        await _settle(app, pilot)
        assert not rec.path.exists()
        assert EDIT in demo.read_bytes()


async def test_no_copy_while_the_delays_have_not_passed(demo):
    app, services, rec = _app(demo, idle=3600, longest=3600)
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press("l", "l", "2", "t", "left_square_bracket")
        await _settle(app, pilot)
        assert services.session.dirty
        assert not rec.path.exists()  # not written on each key


async def test_continuous_editing_still_writes_a_copy(demo):
    app, services, rec = _app(demo, idle=3600, longest=0.05)
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press("l", "l", "2")
        for _ in range(200):  # keys keep coming: the idle delay never passes
            if rec.path.exists():
                break
            await pilot.press("left_square_bracket", "right_square_bracket")
            await pilot.pause(0.01)
        assert rec.path.exists(), "continuous editing postponed the copy forever"
        assert b"event 2 closed" in rec.path.read_bytes()


async def test_undo_back_to_the_saved_state_removes_the_copy(demo):
    app, services, rec = _app(demo, idle=0.05)
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press("l", "l", "2")
        assert await _until(pilot, rec.path.exists)
        await pilot.press("u")
        assert not services.session.dirty
        assert not rec.path.exists()
        await _settle(app, pilot)
        assert not rec.path.exists()  # and no late write brings it back
        await pilot.press("ctrl+r")  # redo: unsaved again, a copy again
        assert await _until(pilot, rec.path.exists)


async def test_quit_without_saving_removes_the_copy(demo):
    app, services, rec = _app(demo, idle=0.05)
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press("l", "l", "2")
        assert await _until(pilot, rec.path.exists)
        await pilot.press("q")
        assert app.screen.__class__.__name__ == "Choice"
        await pilot.click("#discard")
        await pilot.pause()
    assert not rec.path.exists()
    assert EDIT not in demo.read_bytes()


async def test_a_clean_quit_keeps_an_earlier_runs_copy_not_restored(demo):
    rec_path = Recovery(str(demo)).path
    rec_path.parent.mkdir(parents=True)
    earlier = demo.read_bytes().replace(b"event 0 closed flat 1.0", b"event 0 closed flat 0.5")
    assert earlier != demo.read_bytes()
    rec_path.write_bytes(earlier)
    app, services, rec = _app(demo, idle=0.05)
    async with app.run_test(size=(120, 40)) as pilot:
        assert await _until(pilot, lambda: app.screen.query("#later"))  # the restore offer
        await pilot.click("#later")
        await pilot.pause()
        await pilot.press("q")  # nothing edited: quits at once
        await pilot.pause()
    assert rec_path.read_bytes() == earlier


async def test_a_copy_that_cannot_be_written_is_reported_not_a_crash(demo, tmp_path, monkeypatch):
    blocker = tmp_path / "not-a-folder"
    blocker.write_text("a file where the state folder should be")
    monkeypatch.setenv("SOUNDSYNC_TUI_STATE", str(blocker))
    app, services, rec = _app(demo, idle=0.05)
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press("l", "l", "2")
        assert await _until(pilot, lambda: "recovery copy" in services.session.message)
        assert "cannot write" in services.session.message
        await pilot.press("ctrl+s")  # the editor goes on working
        await pilot.pause()
    assert EDIT in demo.read_bytes()
