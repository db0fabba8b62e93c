"""Quitting with unsaved changes asks first, whichever way the quit comes: the
editor's quit key, ctrl+q (Textual's own quit binding) or the command palette."""

from soundsync_dev.settle import started
from soundsync_tui.screens.dialogs import Choice
from tests.editor.conftest import make


async def _edit(pilot, services):
    await pilot.press("L", "m", "z")  # a mark at frame 10
    await pilot.pause()
    assert services.session.dirty


async def test_ctrl_q_with_unsaved_changes_asks(demo):
    before = demo.read_bytes()
    app, services = make(demo)
    async with app.run_test(size=(100, 30)) as pilot:
        await started(pilot)
        await _edit(pilot, services)
        await pilot.press("ctrl+q")
        await pilot.pause()
        assert app.is_running and isinstance(app.screen, Choice)
        await pilot.press("escape")  # cancel: keep editing
        await pilot.pause()
        assert app.is_running and services.session.dirty
        await pilot.press("ctrl+q")
        await pilot.pause()
        assert isinstance(app.screen, Choice)
        await pilot.click("#save")
        await pilot.pause()
    assert not app.is_running
    after = demo.read_bytes()
    assert after != before and b"mark 10 z" in after


async def test_ctrl_q_on_a_saved_document_quits_at_once(demo):
    app, _ = make(demo)
    async with app.run_test(size=(100, 30)) as pilot:
        await started(pilot)
        await pilot.press("ctrl+q")
        await pilot.pause()
        assert not app.is_running


async def test_the_command_palette_quit_asks_too(demo):
    app, services = make(demo)
    async with app.run_test(size=(100, 30)) as pilot:
        await started(pilot)
        await _edit(pilot, services)
        await app.run_action("quit")
        await pilot.pause()
        assert app.is_running and isinstance(app.screen, Choice)
