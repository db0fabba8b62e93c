"""The editor's Import… and Export… dialogs (alt+i, alt+e, and the command
palette): the same jobs as the import and export commands."""

from soundsync_tui.cli import main
from soundsync_tui.screens.interop_dialog import ExportDialog, ImportDialog
from tests.editor.conftest import make


async def _type(pilot, selector, text, given=""):
    """Type ``text`` into the field, after ``given`` (a path's folder: the
    tests' temporary folders are long, and a key costs ~0.1 s under load)."""
    field = pilot.app.screen.query_one(selector)
    field.focus()
    await pilot.pause()  # (focus selects the whole text)
    field.value = given
    field.cursor_position = len(given)
    await pilot.press(*text)
    assert field.value == given + text


async def test_export_dialog_writes_what_the_command_writes(demo, tmp_path):
    ours = tmp_path / "ours.dat"
    cli = tmp_path / "cli.dat"
    assert main(["export", str(demo), "--keytrack", "head", "-o", str(cli)]) == 0
    app, services = make(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press("alt+e")
        await pilot.pause()
        dialog = app.screen
        assert isinstance(dialog, ExportDialog)
        assert dialog.query_one("#path").value.endswith("frog.dat")  # named after the track
        dialog.query_one("#keytrack").value = "head"
        await _type(pilot, "#path", ours.name, given=f"{ours.parent}/")
        await pilot.press("enter")
        await pilot.pause()
        assert not isinstance(app.screen, ExportDialog)
        assert "exported ours.dat" in services.session.message
    assert ours.read_bytes() == cli.read_bytes()


async def test_import_dialog_is_one_undoable_edit_and_names_unmapped_names(demo, tmp_path):
    src = tmp_path / "cues.tsv"
    src.write_text("0.50\tA\n0.75\tD\n1.00\tQ\n", encoding="utf-8")
    app, services = make(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        s = services.session
        before = [(e.frame, e.key) for e in s.track.keytrack("head").events]
        await pilot.press("alt+i")
        await pilot.pause()
        dialog = app.screen
        assert isinstance(dialog, ImportDialog)
        dialog.query_one("#keytrack").value = "head"
        await _type(pilot, "#path", src.name, given=f"{src.parent}/")
        await _type(pilot, "#map", "A=closed,D=wide")
        await pilot.press("enter")
        await pilot.pause()
        # Q maps to no key of head: the dialog stays and says so; nothing changed
        assert app.screen is dialog
        assert "Q" in str(dialog.query_one("#problem").render())
        assert [(e.frame, e.key) for e in s.track.keytrack("head").events] == before
        await _type(pilot, "#map", "A=closed,D=wide,Q=open")
        await pilot.press("enter")
        await pilot.pause()
        assert not isinstance(app.screen, ImportDialog)
        got = [(int(e.frame), e.key) for e in s.track.keytrack("head").events_between(12, 24)]
        assert got == [(12, "closed"), (18, "wide"), (24, "open")]
        assert s.dirty
        await pilot.press("u")  # one undo takes the whole import back
        assert [(e.frame, e.key) for e in s.track.keytrack("head").events] == before


async def test_the_command_palette_offers_import_and_export(demo):
    app, _ = make(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        titles = [c.title for c in app.get_system_commands(app.screen)]
        assert "Import…" in titles and "Export…" in titles
        await pilot.pause()
