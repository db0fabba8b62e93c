"""ctrl+o, Discard and another file opened: the discarded session's recovery
copy and journal go (a later start does not offer the discarded edits back);
the opened file's copy is its own.  A short idle delay is injected through the
Recovery's parameters, as in test_recovery_periodic.py."""

from __future__ import annotations

import time

from soundsync_dev.settle import opened, started
from soundsync_tui.app import make_app
from soundsync_tui.journal import SUFFIX, track_key
from soundsync_tui.loading import load_session
from soundsync_tui.recovery import Recovery, recovery_dir
from soundsync_tui.screens.file_picker import FilePicker

OTHER = "fps 24\nbegin keytrack head\n\tevent 7 wide flat 1.0\nend\n"
EDIT = b"event 2 closed flat 1.0"  # l l 2: the 2nd key of head at frame 2


def _app(track, **delays):
    services = load_session([str(track), "--no-audio"])
    services.recovery = Recovery.for_session(services.session, **delays)
    return make_app(services), services


async def _until(pilot, predicate, timeout=10.0):
    end = time.monotonic() + timeout
    while not predicate() and time.monotonic() < end:
        await pilot.pause(0.02)
    return predicate()


def _journals(track) -> list:
    return sorted(recovery_dir().glob(f"{track_key(str(track))}.*{SUFFIX}"))


async def test_discard_and_open_another_file_drops_the_old_copy_and_journal(demo):
    other = demo.parent / "other.track"
    other.write_text(OTHER)
    old_copy, new_copy = Recovery(str(demo)).path, Recovery(str(other)).path
    app, services = _app(demo, idle=0.05)
    async with app.run_test(size=(120, 40)) as pilot:
        await started(pilot)
        await pilot.press("l", "l", "2")
        assert await _until(pilot, old_copy.exists), "no recovery copy after the idle delay"
        assert EDIT in old_copy.read_bytes() and _journals(demo)
        await pilot.press("ctrl+o")
        await started(pilot)
        picker = app.screen
        assert isinstance(picker, FilePicker)
        picker.entries.cursor = [e.name for e in picker.entries.entries].index("other.track")
        await pilot.press("enter")
        await started(pilot)
        await pilot.click("#discard")
        await opened(pilot, instead_of=services)
        assert app.services.session.track.path == str(other)
        assert not old_copy.exists(), "the discarded edits' recovery copy is still there"
        assert not _journals(demo)
        # the opened file's copy is its own, under its own name
        await pilot.press("l", "3")
        assert await _until(pilot, new_copy.exists)
        await started(pilot)
        assert not old_copy.exists() and not _journals(demo)
        assert b"event 7 wide" in new_copy.read_bytes()
    # the editor ends without a clean quit (as a kill would): the next start on
    # the discarded file offers nothing; the opened file's copy is still there
    assert not old_copy.exists() and new_copy.exists()
    app, services = _app(demo, idle=0.05)
    async with app.run_test(size=(120, 40)) as pilot:
        await started(pilot)
        assert type(app.screen).__name__ == "EditorScreen"
        assert services.recovery.pending() is None and services.pending_journals() == []
