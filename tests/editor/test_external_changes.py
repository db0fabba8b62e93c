"""Changes behind the editor's back are never overwritten: another process
(``soundsync-tui event add``, run for real) changes the track while the editor
holds edits; ctrl+s asks (compare / overwrite / reload and re-apply); a deleted
file is written again with its mode; a read-only one asks "save anyway"; a
lock held by a live process warns at open, a stale one is taken over."""

from __future__ import annotations

import json
import os
import socket
import stat
import subprocess
import sys
import time

from soundsync_tui.lockfile import lock_path
from soundsync_tui.screens.conflict import ConflictDialog, check_disk
from tests.editor.conftest import make

OURS = b"event 2 closed flat 1.0"  # l l 2: the 2nd key of head at frame 2
THEIRS = b"event 30 stomp flat 1.0"  # added in foot by the other process


def _event_add(track, *args):
    subprocess.run(
        [sys.executable, "-m", "soundsync_tui", "event", "add", "--replace", str(track), *args],
        check=True,
        capture_output=True,
    )


async def _until(pilot, predicate, timeout=10.0):
    end = time.monotonic() + timeout
    while not predicate() and time.monotonic() < end:
        await pilot.pause(0.02)
    return predicate()


async def _edited_then_changed(pilot, demo):
    await pilot.pause()
    await pilot.press("l", "l", "2")
    _event_add(demo, "foot", "30", "stomp")
    assert THEIRS in demo.read_bytes()
    await pilot.press("ctrl+s")
    assert await _until(pilot, lambda: isinstance(pilot.app.screen, ConflictDialog))
    await pilot.pause(0.1)


async def test_save_over_a_change_on_disk_asks_and_overwrite_writes_ours(demo):
    app, services = make(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        await _edited_then_changed(pilot, demo)
        assert OURS not in demo.read_bytes()  # nothing written yet
        assert "changed on disk" in services.session.message
        await pilot.click("#overwrite")
        assert await _until(pilot, lambda: OURS in demo.read_bytes())
        assert not services.session.dirty
    data = demo.read_bytes()
    assert OURS in data and THEIRS not in data  # overwrite: ours, as it says


async def test_reload_re_applies_our_edits_on_theirs(demo):
    app, services = make(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        await _edited_then_changed(pilot, demo)
        await pilot.click("#reload")
        assert await _until(pilot, lambda: "re-applied" in services.session.message)
        assert "1 of your edits re-applied" in services.session.message
        assert services.session.dirty  # ours is not saved yet
        await pilot.pause(0.2)
        await pilot.press("ctrl+s")
        assert await _until(pilot, lambda: OURS in demo.read_bytes())
    data = demo.read_bytes()
    assert OURS in data and THEIRS in data  # both changes
    assert data.count(b"event 2 closed") == 1


async def test_compare_shows_both_changes(demo):
    app, services = make(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        await _edited_then_changed(pilot, demo)
        await pilot.click("#compare")
        await pilot.pause()
        dialog = app.screen
        assert isinstance(dialog, ConflictDialog)
        lines = dialog.diff.splitlines()
        assert "+        event 2 closed flat 1.0" in lines  # ours, not on disk
        assert "-        event 30 stomp flat 1.0" in lines  # theirs, a save would drop it
        assert str(dialog.query_one("#diff-text").render()).count("event 30 stomp") == 1
        await pilot.press("escape")  # cancel: nothing written
        await pilot.pause()
    assert OURS not in demo.read_bytes() and THEIRS in demo.read_bytes()


async def test_reload_names_the_edits_that_no_longer_apply(demo):
    app, services = make(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.pause()
        await pilot.press("left_square_bracket")  # value of head's event 0: 1.0 -> 0.9
        await pilot.press("l", "l", "2")
        assert b"event 0 closed flat 0.9" in services.keeper.text().encode()
        # theirs changes the same event
        _event_add(demo, "head", "0", "wide")
        await pilot.press("ctrl+s")
        assert await _until(pilot, lambda: isinstance(app.screen, ConflictDialog))
        await pilot.pause(0.1)
        await pilot.click("#reload")
        assert await _until(pilot, lambda: "conflict" in services.session.message)
        message = services.session.message
        assert "1 of your edits re-applied" in message
        assert "conflict): value 0.9" in message  # the nudge, by its label
        await pilot.pause(0.2)
        await pilot.press("ctrl+s")
        await pilot.pause(0.2)
    data = demo.read_bytes()
    assert b"event 0 wide" in data and OURS in data


async def test_a_deleted_track_is_written_again_with_its_mode(demo):
    demo.chmod(0o640)
    app, services = make(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.pause()
        await pilot.press("l", "l", "2")
        demo.unlink()
        await pilot.press("ctrl+s")
        assert await _until(pilot, demo.exists)
        assert "again" in services.session.message
    assert OURS in demo.read_bytes()
    assert stat.S_IMODE(demo.stat().st_mode) == 0o640


async def test_a_read_only_track_asks_save_anyway(demo):
    app, services = make(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.pause()
        await pilot.press("l", "l", "2")
        demo.chmod(0o444)
        await pilot.press("ctrl+s")
        assert await _until(pilot, lambda: app.screen.query("#force"))
        assert OURS not in demo.read_bytes()
        assert "read-only" in services.session.message
        await pilot.pause(0.1)
        await pilot.click("#force")
        assert await _until(pilot, lambda: OURS in demo.read_bytes())
    assert stat.S_IMODE(demo.stat().st_mode) == 0o444  # still read-only


async def test_focus_back_finds_a_change_on_disk(demo):
    app, services = make(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.pause()
        await pilot.press("l", "l", "2")
        _event_add(demo, "foot", "30", "stomp")
        app.app_focus = False
        await pilot.pause()
        app.app_focus = True  # the terminal got the focus back
        assert await _until(pilot, lambda: isinstance(app.screen, ConflictDialog))
        await pilot.pause(0.1)
        await pilot.click("#cancel")  # "not now": not asked again for this version
        await pilot.pause()
        check_disk(app.screen)
        await pilot.pause()
        assert not isinstance(app.screen, ConflictDialog)


def _write_lock(track, pid, started=None):
    started = time.time() if started is None else started
    data = {"pid": pid, "host": socket.gethostname(), "started": started}
    lock_path(track).write_text(json.dumps(data))


async def test_a_lock_of_a_live_editor_warns_at_open(demo):
    other = subprocess.Popen(["sleep", "60"])
    try:
        _write_lock(demo, other.pid)
        app, services = make(demo)
        async with app.run_test(size=(120, 40)) as pilot:
            assert await _until(pilot, lambda: app.screen.query("#edit"))
            question = str(app.screen.query_one("Label").render())
            assert f"frog.track is open in another editor (pid {other.pid} on" in question
            assert "edit anyway?" in question
            await pilot.pause(0.1)
            await pilot.click("#edit")
            assert await _until(pilot, lambda: not app.screen.query("#edit"))
            await pilot.press("l", "l", "2")
            assert services.session.dirty
            # its lock is left to it
            assert json.loads(lock_path(demo).read_text())["pid"] == other.pid
    finally:
        other.kill()
        other.wait()


async def test_a_stale_lock_is_taken_over_silently_and_removed_on_quit(demo):
    gone = subprocess.Popen(["true"])
    gone.wait()
    _write_lock(demo, gone.pid)
    app, services = make(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        # the file guards start after the first frame: wait for the lock to be ours
        await _until(pilot, lambda: json.loads(lock_path(demo).read_text())["pid"] == os.getpid())
        await pilot.pause(0.3)
        assert not app.screen.query("#edit")  # no warning
        held = json.loads(lock_path(demo).read_text())
        assert held["pid"] == os.getpid() and held["host"] == socket.gethostname()
        await pilot.press("q")
        await pilot.pause()
    assert not lock_path(demo).exists()


async def test_a_lock_whose_pid_a_later_process_has_is_taken_over(demo):
    """The pid is alive, but its process started after the lock was written:
    the editor that wrote it is gone (its pid was reused)."""
    other = subprocess.Popen(["sleep", "60"])
    try:
        _write_lock(demo, other.pid, started=time.time() - 3600)
        app, services = make(demo)
        async with app.run_test(size=(120, 40)) as pilot:
            mine = lambda: json.loads(lock_path(demo).read_text())["pid"] == os.getpid()  # noqa: E731
            await _until(pilot, mine)  # the file guards start after the first frame
            await pilot.pause(0.3)
            assert not app.screen.query("#edit")
            assert mine()
    finally:
        other.kill()
        other.wait()


async def test_a_track_opened_through_a_symlink_finds_the_same_lock(demo):
    other = subprocess.Popen(["sleep", "60"])
    try:
        link = demo.parent / "link.track"
        link.symlink_to(demo.name)
        _write_lock(demo, other.pid)
        assert lock_path(link) == lock_path(demo)
        app, services = make(link)
        async with app.run_test(size=(120, 40)) as pilot:
            assert await _until(pilot, lambda: app.screen.query("#edit"))
    finally:
        other.kill()
        other.wait()


def test_a_keyset_file_changed_on_disk_is_not_overwritten_either(demo):
    """The keyset file is written with the track when its recognizer settings
    changed: a change of it behind the editor's back stops the save too."""
    from soundsync_tui.external import CHANGED
    from soundsync_tui.loading import load_session

    services = load_session([str(demo), "--no-audio"])
    s = services.session
    keyset = demo.parent / "frog.keyset"
    assert s.keysets is not None and s.keysets.path == str(keyset)
    s.keysets_dirty = True  # as after a recognizer's settings were changed
    theirs = keyset.read_bytes() + b"# theirs\n"
    subprocess.run(
        [sys.executable, "-c", f"open({str(keyset)!r}, 'ab').write(b'# theirs\\n')"], check=True
    )
    assert not services.save()
    assert services.conflict == CHANGED and keyset.read_bytes() == theirs
    assert "-# theirs" in services.compare().splitlines()
    assert services.save(overwrite=True)
    assert b"# theirs" not in keyset.read_bytes()
