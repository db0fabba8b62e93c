"""The ctrl+o file picker: keys only, names shown literally, big and unreadable
folders, Esc, typed paths and the unsaved-changes rule of opening."""

from __future__ import annotations

import os

from soundsync_dev.settle import opened, started
from soundsync_tui.model.blockfile import dump_bytes
from soundsync_tui.screens.dialogs import Choice
from soundsync_tui.screens.file_picker import FilePicker, read_folder
from tests.editor.conftest import make

OTHER = "fps 24\nbegin keytrack head\n\tevent 7 wide flat 1.0\nend\n"


def screen_segments(app) -> list[str]:
    """The text of every segment the app would write for the whole screen."""
    update = app.screen._compositor.render_update(full=True, screen_stack=app._background_screens)
    return [seg.text for strip in update.strips for seg in strip]


def screen_text(app) -> str:
    update = app.screen._compositor.render_update(full=True, screen_stack=app._background_screens)
    return "\n".join("".join(seg.text for seg in strip) for strip in update.strips)


async def _open_picker(pilot) -> FilePicker:
    await pilot.press("ctrl+o")
    await started(pilot)
    picker = pilot.app.screen
    assert isinstance(picker, FilePicker)
    return picker


def _names(picker) -> list[str]:
    return [e.name for e in picker.entries.entries]


async def test_keys_only_into_a_folder_and_open_a_track(demo):
    scenes = demo.parent / "scenes"
    scenes.mkdir()
    (scenes / "other.track").write_text(OTHER)
    (scenes / "notes.txt").write_text("not a track")
    app, services = make(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        await started(pilot)
        picker = await _open_picker(pilot)
        assert _names(picker) == ["..", "pix", "scenes", "sound", "frog.keyset", "frog.track"]
        assert picker.entries.current.name == "frog.track"  # starts on the opened track
        text = screen_text(app)
        assert "frog.keyset" in text and "keyset" in text.split("frog.keyset", 1)[1].split("\n")[0]
        await pilot.press("up", "up", "up")
        assert picker.entries.current.name == "scenes"
        await pilot.press("enter")
        await started(pilot)
        assert picker.folder == scenes
        assert _names(picker) == ["..", "other.track"]  # notes.txt hidden
        assert picker.entries.current.name == "other.track"
        await pilot.press("enter")
        await opened(pilot, instead_of=services)
        s = app.services.session
        assert s.track.path == str(scenes / "other.track")
        assert s.track.keytrack("head").frames == [7.0]


async def test_backspace_and_dotdot_go_up_and_ctrl_t_shows_all(demo):
    (demo.parent / "notes.txt").write_text("x")
    app, services = make(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        await started(pilot)
        picker = await _open_picker(pilot)
        assert "notes.txt" not in _names(picker)
        await pilot.press("ctrl+t")
        await started(pilot)
        assert "notes.txt" in _names(picker)
        assert picker.entries.current.name == "frog.track"  # the highlight stays
        await pilot.press("backspace")
        await started(pilot)
        assert picker.folder == demo.parent.parent
        assert picker.entries.current.name == "frog"  # the folder it came from
        await pilot.press("enter")
        await started(pilot)
        assert picker.folder == demo.parent
        picker.entries.cursor = 0  # ".."
        await pilot.press("enter")
        await started(pilot)
        assert picker.folder == demo.parent.parent
        assert services.session.track.path == str(demo)  # nothing opened


async def test_hostile_file_names_are_listed_literally(demo):
    folder = demo.parent
    # a name cannot hold "/": "[b]x[/b]\x1b[31m.track" is the folder "[b]x[" and its file
    (folder / "[b]x[").mkdir()
    (folder / "[b]x[" / "b]\x1b[31m.track").write_text(OTHER)
    (folder / "[b]x[red]y\x1b[31m.track").write_text(OTHER)
    (folder / "[@click=app.quit]x.track").write_text(OTHER)
    app, services = make(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        await started(pilot)
        picker = await _open_picker(pilot)
        text = screen_text(app)
        assert "[@click=app.quit]x.track" in text
        assert "[b]x[red]y\\x1b[31m.track" in text  # the ESC as a visible escape
        assert "[b]x[/" in text  # the folder
        assert not any("\x1b" in seg for seg in screen_segments(app))
        # click the @click entry twice (highlight, then open): nothing quits
        row = _names(picker).index("[@click=app.quit]x.track")
        await pilot.click("#entries", offset=(5, row))
        await pilot.click("#entries", offset=(5, row))
        await opened(pilot, instead_of=services)
        assert app.is_running and app.return_code is None
        assert app.services.session.track.path == str(folder / "[@click=app.quit]x.track")
        picker = await _open_picker(pilot)
        await pilot.press("up")  # past the tracks to the folder
        while picker.entries.current.name != "[b]x[":
            await pilot.press("up")
        await pilot.press("enter")
        await started(pilot)
        text = screen_text(app)
        assert "[b]x[" in text and "b]\\x1b[31m.track" in text
        assert not any("\x1b" in seg for seg in screen_segments(app))
        # Tab does not put the control character into the path field: it highlights
        await pilot.press("b", "tab")
        field = picker.query_one("#path")
        assert "\x1b" not in field.value
        assert picker.entries.current.name == "b]\x1b[31m.track"
        assert not any("\x1b" in seg for seg in screen_segments(app))
        await pilot.press("enter")
        await opened(pilot, instead_of=services)
        assert app.services.session.track.path == str(folder / "[b]x[" / "b]\x1b[31m.track")


async def test_a_folder_of_10000_files_opens(demo):
    big = demo.parent / "big"
    big.mkdir()
    for i in range(10_000):
        (big / f"f{i:05d}.track").touch()
    (big / "f09999.track").write_text("wire 2\nbegin keyset mouth\nend\n")
    app, services = make(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        await started(pilot)
        picker = await _open_picker(pilot)
        for ch in "big":
            await pilot.press(ch)
        await pilot.press("enter")
        await started(pilot)
        assert picker.folder == big
        assert len(picker.entries.entries) == 10_001
        assert "f00000.track" in screen_text(app)
        for ch in "f09999":  # typing highlights the first name that starts so
            await pilot.press(ch)
        await started(pilot)
        assert picker.entries.current.name == "f09999.track"
        await pilot.pause()
        row = [line for line in screen_text(app).splitlines() if "f09999.track" in line]
        assert row and "keyset" in row[0]  # read as a keyset, by its head
        await pilot.press("enter")
        await opened(pilot, instead_of=services)
        assert app.services.session.keysets is not None
        assert app.services.session.keysets.path == str(big / "f09999.track")


async def test_escape_leaves_the_document_untouched(demo):
    app, services = make(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        await started(pilot)
        s = services.session
        await pilot.press("l", "l", "2")  # an unsaved edit
        before = dump_bytes(s.track.doc)
        assert s.dirty
        picker = await _open_picker(pilot)
        await pilot.press("up", "up", "enter")  # into sound/
        await started(pilot)
        assert picker.folder == demo.parent / "sound"
        await pilot.press("escape")
        await started(pilot)
        assert not isinstance(app.screen, FilePicker)
        assert app.services.session is s and s.track.path == str(demo)
        assert s.dirty and dump_bytes(s.track.doc) == before


async def test_unsaved_changes_are_not_given_up(demo):
    (demo.parent / "other.track").write_text(OTHER)
    app, services = make(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        await started(pilot)
        s = services.session
        await pilot.press("l", "2")
        picker = await _open_picker(pilot)
        picker.entries.cursor = _names(picker).index("other.track")
        await pilot.press("enter")
        await started(pilot)
        # not opened: a Save / Discard / Cancel question first (test_open_alone.py)
        assert isinstance(app.screen, Choice)
        await pilot.press("escape")
        await started(pilot)
        assert app.services.session is s and s.track.path == str(demo)
        assert "save first" in s.message


async def test_typed_relative_path_with_tab_completion(demo):
    scenes = demo.parent / "scenes"
    scenes.mkdir()
    (scenes / "other.track").write_text(OTHER)
    app, services = make(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        await started(pilot)
        picker = await _open_picker(pilot)
        field = picker.query_one("#path")
        await pilot.press("s", "c", "tab")
        assert field.value == "scenes/"
        await pilot.press("o", "tab")
        assert field.value == "scenes/other.track"
        await pilot.press("enter")
        await opened(pilot, instead_of=services)
        assert app.services.session.track.path == str(scenes / "other.track")


async def test_typed_missing_path_says_so(demo):
    app, services = make(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        await started(pilot)
        picker = await _open_picker(pilot)
        for ch in "zz.track":
            await pilot.press(ch)
        await pilot.press("enter")
        await started(pilot)
        assert app.screen is picker
        assert "no such file" in screen_text(app)
        assert services.session.track.path == str(demo)


async def test_unreadable_folder_gives_a_message(demo, monkeypatch):
    locked = demo.parent / "locked"
    locked.mkdir()
    real = os.scandir

    def scandir(path="."):
        if os.fspath(path) == str(locked):
            raise PermissionError(13, "Permission denied", str(path))
        return real(path)

    monkeypatch.setattr(os, "scandir", scandir)
    app, _ = make(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        await started(pilot)
        picker = await _open_picker(pilot)
        picker.entries.cursor = _names(picker).index("locked")
        await pilot.press("enter")
        await started(pilot)
        assert picker.folder == locked
        assert "cannot read this folder: Permission denied" in screen_text(app)
        await pilot.press("backspace")
        await started(pilot)
        assert picker.folder == demo.parent and "frog.track" in _names(picker)


def test_read_folder_order_and_links(tmp_path):
    (tmp_path / "b.track").touch()
    (tmp_path / "A.keyset").touch()
    (tmp_path / "c.wav").touch()
    (tmp_path / "z").mkdir()
    (tmp_path / ".dot.track").touch()
    (tmp_path / "x.txt").touch()
    (tmp_path / "link").symlink_to(tmp_path / "z")
    (tmp_path / "dangling.track").symlink_to(tmp_path / "gone")
    entries, hidden = read_folder(tmp_path)
    assert [(e.name, e.group, e.link) for e in entries] == [
        ("..", "up", False),
        ("link", "folder", True),
        ("z", "folder", False),
        ("A.keyset", "keyset", False),
        ("b.track", "track", False),
        ("c.wav", "sound", False),
        ("dangling.track", "track", True),
    ]
    assert hidden == 2
    everything, hidden = read_folder(tmp_path, show_all=True)
    assert hidden == 0 and {".dot.track", "x.txt"} <= {e.name for e in everything}


def test_snapshot_of_the_picker(tmp_path, monkeypatch, snap_compare):
    """ctrl+o in a folder of its own: title, the folder as ~/scene with its
    counts, the empty path field, the entries (.., pix/, sound/, then a hostile
    name shown literally, the opened track, a keyset named .track said to be a
    keyset), the opened track highlighted, the keys on the last line."""
    from tests.editor.conftest import DEMO

    monkeypatch.setenv("HOME", str(tmp_path))
    monkeypatch.setenv("SOUNDSYNC_TUI_STATE", str(tmp_path / "state"))
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path / "config"))
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    scene = tmp_path / "scene"
    (scene / "pix").mkdir(parents=True)
    (scene / "sound").mkdir()
    (scene / "a.track").write_text(OTHER)
    (scene / "shapes.track").write_bytes((DEMO / "frog.keyset").read_bytes())
    (scene / "[b]x[red]y\x1b[31m.track").write_text(OTHER)
    (scene / "notes.txt").write_text("hidden")
    app, _ = make(scene / "a.track")

    async def run(pilot):
        await started(pilot)
        await pilot.press("ctrl+o")
        await started(pilot)
        await pilot.pause()

    assert snap_compare(app, terminal_size=(100, 30), run_before=run)


async def test_a_fifo_is_named_and_not_opened(demo):
    os.mkfifo(demo.parent / "pipe.track")  # reading it would block
    app, services = make(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        await started(pilot)
        picker = await _open_picker(pilot)
        picker.entries.cursor = _names(picker).index("pipe.track")
        await started(pilot)
        row = [line for line in screen_text(app).splitlines() if "pipe.track" in line]
        assert "not a file" in row[0]
        await pilot.press("enter")
        await started(pilot)
        assert app.screen is picker and "not a regular file" in screen_text(app)
        assert services.session.track.path == str(demo)


async def test_each_track_says_what_it_reads_as_and_odd_ones_are_refused(demo):
    """The kind column comes from the one content rule (``model.sniff``): a
    track saved as UTF-16 and a file of binary bytes named ``.track`` say so,
    and opening one gives a one-line refusal, not a new track beside it."""
    folder = demo.parent
    (folder / "wide.track").write_bytes(OTHER.encode("utf-16"))
    (folder / "noise.track").write_bytes(bytes(range(256)) * 4)
    app, services = make(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        await started(pilot)
        picker = await _open_picker(pilot)
        await started(pilot)
        rows = {
            name: line
            for line in screen_text(app).splitlines()
            for name in ("wide.track", "noise.track", "frog.keyset")
            if f" {name} " in line
        }
        assert "UTF-16 text" in rows["wide.track"]
        assert "binary" in rows["noise.track"]
        assert "keyset" in rows["frog.keyset"]
        before = sorted(p.name for p in folder.iterdir())
        picker.entries.cursor = _names(picker).index("noise.track")
        await pilot.press("enter")
        await started(pilot)
        s = services.session
        assert s.track.path == str(demo)  # nothing else opened
        assert s.message == f"{folder / 'noise.track'}: not a track, keyset or sound file"
        assert sorted(p.name for p in folder.iterdir()) == before


async def test_the_list_is_an_option_list_moved_from_the_path_field(demo):
    from textual.widgets import OptionList

    app, _ = make(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        await started(pilot)
        picker = await _open_picker(pilot)
        view = picker.entries
        assert isinstance(view, OptionList) and view.option_count == len(view.entries)
        assert app.focused is picker.query_one("#path")  # the field keeps the focus
        start = view.highlighted
        await pilot.press("up")
        assert view.highlighted == start - 1 and view.current.name == _names(picker)[start - 1]
        await pilot.press("pagedown")
        assert view.highlighted == len(view.entries) - 1  # a short list: to its end
        assert app.focused is picker.query_one("#path")
