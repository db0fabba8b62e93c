"""Another session in the editor (a restored recovery copy or journal, another
file opened with ctrl+o) is taken by the widgets in place, never recomposed: a
key typed as the dialog goes reaches the new session.  While the editor was
recomposed, a ctrl+s sent then was lost, or the app died of NoMatches
'InfoBar'/'Timeline' (6 of 21 runs of the first test before the change).  The
keys go straight to the driver, as a terminal sends them, without waiting for
the app to be idle; the tmux tests (test_recovery.py, test_journal_tmux.py)
send ctrl+s as soon as the restore's message shows."""

from __future__ import annotations

import time

import pytest
from textual import events

from soundsync_tui.recovery import Recovery
from soundsync_tui.screens.editor import EditorScreen
from tests.editor.conftest import make

EDIT = b"event 2 closed flat 1.0"  # the 2nd key of head at frame 2
OTHER = "fps 24\nbegin keytrack head\n\tevent 7 wide flat 1.0\nend\n"


async def _until(pilot, predicate, timeout=10.0, step=0.02):
    end = time.monotonic() + timeout
    while not predicate() and time.monotonic() < end:
        await pilot.pause(step)
    return predicate()


def _type(app, *keys):
    """Keys as a terminal sends them: to the driver, one after the other."""
    for key in keys:
        event = events.Key(key, key if len(key) == 1 else None)
        event.set_sender(app)
        app._driver.send_message(event)


async def _editor_back(pilot):
    """The dialog is gone (polled without waiting for the app to be idle)."""
    assert await _until(pilot, lambda: isinstance(pilot.app.screen, EditorScreen), step=0)


async def _done(pilot):
    await pilot.app.workers.wait_for_complete()
    await pilot.pause()


def _with_copy(demo):
    """The app, with a recovery copy of ``demo`` holding :data:`EDIT` pending."""
    app, services = make(demo)
    recovery = Recovery.for_session(services.session, idle=3600, longest=3600)
    data = demo.read_bytes().replace(b"keytrack head\n", b"keytrack head\n\t" + EDIT + b"\n", 1)
    assert EDIT in data and EDIT not in demo.read_bytes()
    recovery.path.parent.mkdir(parents=True, exist_ok=True)
    recovery.path.write_bytes(data)
    services.recovery = recovery
    return app, services


@pytest.mark.parametrize("delay", [0, 0.005, 0.02])
async def test_ctrl_s_right_after_restore_saves_the_restored_copy(demo, delay):
    app, services = _with_copy(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        assert await _until(pilot, lambda: app.screen.query("#restore"))
        editor = app.screen_stack[0]
        timeline, info = editor.timeline, editor.query_one("InfoBar")
        await pilot.pause(0.1)
        _type(app, "enter")  # Restore
        await _editor_back(pilot)
        await pilot.pause(delay)
        _type(app, "ctrl+s")
        assert await _until(pilot, lambda: EDIT in demo.read_bytes(), 5), services.session.message
        assert "saved frog.track" in services.session.message
        assert not services.session.dirty
        # the same widgets, showing the restored session
        assert editor.timeline is timeline and editor.query_one("InfoBar") is info
        assert timeline.session is services.session and info.session is services.session
        await _done(pilot)
        assert len(editor.query("#palette")) == 1 and len(editor.query("#preview")) == 1


async def test_keys_right_after_ctrl_o_edit_the_opened_file(demo):
    other = demo.parent / "other.track"
    other.write_text(OTHER)
    app, services = make(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        await _done(pilot)
        editor = app.screen
        old_palette = editor.query_one("#palette")
        await pilot.press("ctrl+o")
        await _done(pilot)
        picker = app.screen
        picker.entries.cursor = [e.name for e in picker.entries.entries].index("other.track")
        _type(app, "enter")
        await _editor_back(pilot)
        _type(app, "l", "l", "2")  # frame 2, the 2nd key of head
        opened = app.services.session
        assert await _until(pilot, lambda: opened.playhead == 2 and opened.dirty, 5)
        assert opened is not services.session and opened.track.path == str(other)
        assert opened.track.keytrack("head").frames == [2.0, 7.0]
        assert services.session.track.keytrack("head").frames != [2.0, 7.0]
        assert editor.timeline.session is opened and editor.timeline.view is app.services.viewport
        await _done(pilot)
        # the palette and preview were mounted again, for the opened session
        palette = editor.query_one("#palette")
        assert palette is not old_palette and len(editor.query("#palette")) == 1
        assert editor.images_mounted and editor.query_one("#side").has_class("-images")


async def test_another_file_without_a_keyset_gets_the_key_list_and_back(demo, tmp_path):
    alone = tmp_path / "alone" / "alone.track"
    alone.parent.mkdir()
    alone.write_text("fps 24\nbegin keytrack jaw\n\tevent 3 open flat 1.0\nend\n")
    app, services = make(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        await _done(pilot)
        editor = app.screen
        editor._open(str(alone))
        await _done(pilot)
        assert app.services.session.keysets is None
        assert not editor.query("#palette") and not editor.query("#preview")
        assert "no keyset" in str(editor.query_one("#keys").render())
        assert not editor.query_one("#side").has_class("-images")
        editor._open(str(demo))
        await _done(pilot)
        assert not editor.query("#keys") and len(editor.query("#palette")) == 1
        assert editor.query_one("#side").has_class("-images")
