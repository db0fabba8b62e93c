"""Hostile text from files never reaches the terminal raw, and is never read as
markup (issue 13 deliverable 1, issue 10 item 5).

A keyset and a track are built whose names hold escape sequences (the window
title, OSC 8 links, OSC 52 clipboard writes, clear screen), a C1 control, NUL, a
bidi override and Rich markup; the track's file name and its sound line hold
them too.  Every widget that shows file text is put on the screen: the info bar
(file name, message), the timeline (lane names, event labels, marks, the
waveform's status naming the missing sound), the palette and the preview
(key and keyset names), the diagnostics panel, the key and event dialogs and
the recognizer screen with a plug-in whose names and description are hostile.
The screen is then exported as Textual exports it (the SVG of
``export_screenshot`` and the same render as text and as the terminal output)
and must hold no raw control character, only the visible escapes of
``model.text.shown``; clicking on ``[@click=app.quit]`` does nothing.

The last test runs the editor in tmux: the window title stays the pane's own.
"""

from __future__ import annotations

import io
import re
import shutil
import time
from importlib.metadata import EntryPoint

import pytest
from rich.console import Console
from textual import events
from textual.app import _character_to_key
from textual.widgets import OptionList

from soundsync_dev.tmux_pane import Pane, wait
from soundsync_tui.model.text import shown
from soundsync_tui.recognizers.base import FloatSetting, OptionSetting, Spec, Target
from soundsync_tui.recognizers.registry import GROUP, Registry
from soundsync_tui.widgets.diagnostics_panel import DiagnosticsPanel
from tests.editor.conftest import CLASSIC_TRACK, DEMO, copy_demo, make

TITLE = "\x1b]2;PWNED\x07"  # sets the terminal's window title
OSC8 = "\x1b]8;;http://x\x1b\\"  # a hyperlink
OSC52 = "\x1b]52;c;SGVsbG8=\x07"  # writes the clipboard
CLEAR = "\x1b[2J"  # clears the screen
C1 = "\x9b"  # the one-byte CSI
NUL = "a\x00b"
BIDI = "\u202eevil"  # right-to-left override
BOLD = "[bold]x[/bold]"  # Rich markup
CLICK = "[@click=app.quit]q[/]"  # Textual action markup
HOSTILE = [TITLE, OSC8, OSC52, CLEAR, C1, NUL, BIDI, BOLD, CLICK]
UNKNOWN_KEY = "[@click=app.quit]zz[/]"  # in the track, not in the keyset: a diagnostic quotes it

RAW = ("\x1b", "\x9b", "\x00", "\x07", "\x7f", "\u202e")
# what Textual itself writes: colours and styles (SGR) and cursor moves, nothing else
OWN_SEQUENCES = re.compile(r"\x1b\[[0-9;]*[mH]")

TRACK_NAME = f"t{TITLE}{C1}\u202e[bold]b.track"  # no "/" in a file name
PIX = ["frog.0", "frog.10", "frog.20", "frog.30", "frog.40", "stomp.60", "stomp.70"]


@pytest.fixture
def hostile(tmp_path, monkeypatch):
    """A project whose keyset, track, file name and sound line are hostile;
    returns (track path, keyset path)."""
    monkeypatch.setenv("SOUNDSYNC_TUI_STATE", str(tmp_path / "state"))
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path / "config"))
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    root = tmp_path / "p"
    root.mkdir()
    shutil.copytree(DEMO / "pix", root / "pix")
    keys = "".join(f"    key {h} {10 * i} {PIX[i % len(PIX)]}\n" for i, h in enumerate(HOSTILE))
    keyset = root / "h.keyset"
    recognizer = (  # the stored settings and links of the recognizer screen's plug-in
        f"begin recognizer rec{TITLE}\n    set s{CLEAR} {TITLE}\n    set u{C1} 1\n"
        f"    link t{OSC52} {TITLE} {BOLD}\nend\n"
    )
    keyset.write_text(f"wire w 0\n\nbegin keyset {TITLE}\n{keys}end keyset {TITLE}\n\n{recognizer}")
    # no NUL in the track: a NUL near its start makes the editor take it for a sound
    events = "".join(
        f"    event {4 * i} {h} flat 1.0\n" for i, h in enumerate(HOSTILE) if "\x00" not in h
    )
    track = root / TRACK_NAME
    track.write_text(
        f"sound {TITLE}.aiff\nfps 24\n\n"
        f"begin marktrack\n    mark 2 [\n    mark 5 \u202e\nend marktrack\n\n"
        f"begin keytrack {TITLE}\n{events}    event 44 {UNKNOWN_KEY} flat 1.0\n"
        f"end keytrack {TITLE}\n"
    )
    return track, keyset


def _app(hostile, *extra):
    track, keyset = hostile
    return make(track, "--keyset", str(keyset), *extra)


async def _ready(pilot):
    await pilot.pause()
    await pilot.app.workers.wait_for_complete()
    await pilot.pause()


def _screen(app) -> tuple[str, str, str]:
    """The screen as Textual exports it: (SVG, plain text, terminal output)."""
    svg = app.export_screenshot()
    width, height = app.size
    console = Console(
        width=width,
        height=height,
        file=io.StringIO(),
        force_terminal=True,
        color_system="truecolor",
        record=True,
        legacy_windows=False,
        safe_box=False,
    )
    # what export_screenshot renders, kept as text and as the bytes a terminal gets
    console.print(
        app.screen._compositor.render_update(full=True, screen_stack=app._background_screens)
    )
    return svg, console.export_text(styles=False), console.file.getvalue()


def assert_clean(app, *visible: str) -> str:
    """No raw control character anywhere on the screen, the ``visible`` texts
    shown (escaped by ``shown``); returns the screen's text."""
    svg, text, output = _screen(app)
    for ch in RAW:
        assert ch not in svg, f"{ch!r} in the SVG"
        assert ch not in text, f"{ch!r} in the screen text"
    assert "\x1b" not in OWN_SEQUENCES.sub("", output)
    for ch in RAW[1:]:
        assert ch not in output, f"{ch!r} written to the terminal"
    for v in visible:
        assert shown(v) in text, f"{shown(v)!r} is not on the screen:\n{text}"
    return text


async def _click_every(pilot, text: str, word: str) -> int:
    """Click on each place the screen shows ``word``; how many there were."""
    places = [
        (m.start() + 2, y)
        for y, line in enumerate(text.splitlines())
        for m in re.finditer(re.escape(word), line)
    ]
    for x, y in places:
        await pilot.click(offset=(x, y))
        await pilot.pause()
    return len(places)


async def test_every_widget_shows_hostile_file_text_escaped(hostile):
    app, services = _app(hostile)
    async with app.run_test(size=(200, 50)) as pilot:
        await _ready(pilot)
        assert type(app.screen).__name__ == "EditorScreen"
        text = assert_clean(
            app,
            f" {TRACK_NAME}  ",  # the info bar: the file name
            f"sound file {TITLE}.aiff not found",  # the waveform's status
            f"{TITLE}  keyset, 9 keys",  # the palette's keyset
            f"6 {NUL}",  # a palette card
            f"5 {C1}",
            "control character U+001B in the text",  # the diagnostics panel
        )
        lines = text.splitlines()
        lane = next(line for line in lines if line.startswith("?]2;PWNE"))  # the lane's gutter
        # one cell per character in the lanes; the markup is drawn as written
        assert "?]2;PWNED?" in lane and "[bold]x[/bo" in lane and CLICK in lane
        marks = next(line for line in lines if line.startswith("marks"))
        assert "[" in marks  # the mark '[' is drawn; U+202E was refused by the model
        # a click on the words "[@click=app.quit]" (lane, palette) runs nothing
        assert await _click_every(pilot, text, "[@cli") >= 2
        assert app.return_code is None and type(app.screen).__name__ == "EditorScreen"
        assert_clean(app)


async def test_a_diagnostic_quoting_markup_is_listed_and_shown_literally(hostile):
    app, services = _app(hostile)
    async with app.run_test(size=(200, 50)) as pilot:
        await _ready(pilot)
        panel = app.screen.query_one(DiagnosticsPanel)
        index = next(i for i, d in enumerate(panel.items) if d.code == "unknown-key")
        panel.focus()
        panel.highlighted = index
        await pilot.pause()
        await pilot.press("enter")  # jump: the info bar shows the diagnostic
        await pilot.pause()
        assert UNKNOWN_KEY in services.session.message
        text = assert_clean(app, f"key '{UNKNOWN_KEY}' is not in keyset '{TITLE}'")
        bar = text.splitlines()[0]
        # the jump went to the event, and the message names the file escaped too
        assert "frame 44" in bar and bar.count(shown(TRACK_NAME)) == 2, bar
        assert await _click_every(pilot, text, "[@click=app.quit]zz") >= 1  # the panel
        assert app.return_code is None


async def test_key_and_event_dialogs_show_names_escaped(hostile):
    app, services = _app(hostile)
    async with app.run_test(size=(200, 50)) as pilot:
        await _ready(pilot)
        assert services.session.lane_name() == TITLE
        await pilot.press("i")
        await pilot.pause()
        assert type(app.screen).__name__ == "KeyChooser"
        assert_clean(app, f"key of {TITLE}", f"1 {TITLE}", f"3 {OSC52}", f"6 {NUL}", f"7 {BIDI}")
        await pilot.press("escape")
        await pilot.pause()
        await pilot.press("e")  # the event on frame 0: key TITLE
        await pilot.pause()
        assert type(app.screen).__name__ == "EventDialog"
        assert_clean(app, TITLE)
        await pilot.press("escape")
        await pilot.pause()
        assert app.return_code is None


@pytest.mark.parametrize("extra", [("--no-images",), ("--no-images", "--ascii")])
async def test_the_key_list_without_images_shows_names_escaped(hostile, extra):
    app, services = _app(hostile, *extra)
    async with app.run_test(size=(160, 45)) as pilot:
        await _ready(pilot)
        visible = [f"2 {OSC8}", f"4 {CLEAR}", f"9 {CLICK}"]
        if "--ascii" not in extra:
            visible += [f"sound file {TITLE}.aiff not found", f" {TRACK_NAME}"]
        assert_clean(app, *visible)


class HostileRegistry(Registry):
    """One plug-in whose name, description, settings and targets are hostile."""

    NAME = f"rec{TITLE}"

    def __init__(self):
        super().__init__(
            [EntryPoint(self.NAME, "soundsync_tui.recognizers.volume:VolumeRecognizer", GROUP)]
        )

    def spec(self, name):
        return Spec(
            name,
            f"listens {OSC8} for {CLICK} {BIDI}",
            (
                FloatSetting(f"s{CLEAR}", 0.0, 1.0, 0.5, help=f"help {TITLE}"),
                OptionSetting(f"o{C1}", (BOLD, NUL), BOLD),
            ),
            (Target(f"t{OSC52}"), Target(BOLD)),
        )


async def test_the_recognizer_screen_shows_plugin_text_escaped(hostile, monkeypatch):
    registry = HostileRegistry()
    monkeypatch.setattr("soundsync_tui.screens.recognize.default_registry", lambda: registry)
    app, services = _app(hostile, "--no-images")
    async with app.run_test(size=(160, 45)) as pilot:
        await _ready(pilot)
        await pilot.press("R")
        await pilot.pause()
        screen = app.screen
        assert type(screen).__name__ == "RecognizeScreen"
        screen.query_one("#recognizers", OptionList).focus()
        await pilot.pause()
        assert screen.name_chosen == HostileRegistry.NAME
        text = assert_clean(app, f"listens {OSC8} for {CLICK} {BIDI}", f"s{CLEAR}", f"o{C1}")
        assert shown(f"t{OSC52}") in text and BOLD in text
        assert await _click_every(pilot, text, "[@click=app.quit]q") >= 1
        assert app.return_code is None
        await pilot.press("ctrl+l")  # the link dialog: targets and keys
        await pilot.pause()
        assert type(app.screen).__name__ == "LinkDialog"
        text = assert_clean(app, f"Links of recognizer {HostileRegistry.NAME}")
        assert shown(f"t{OSC52}", 12) in text and shown(BOLD, 12) in text  # the targets


# -- the one mark rule in the editor --------------------------------------------------


async def test_the_m_key_refuses_a_combining_accent_with_the_models_message(demo):
    """The editor asks the model's rule (``text.mark_problem``) before it tries
    the edit: U+0301 and a no-break space are refused with the model's words."""
    app, services = make(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        s = services.session
        tried = []
        insert_mark = s.insert_mark
        s.insert_mark = lambda char: tried.append(char) or insert_mark(char)
        await pilot.press("k")  # the mark lane
        before = list(s.track.marks)
        for char in ("\u0301", "\xa0"):
            await pilot.press("m")
            # as the terminal's input parser makes it (pilot.press cannot type these)
            app.post_message(events.Key(_character_to_key(char), char))
            await pilot.pause()
            assert s.message == f"U+{ord(char):04X} is not a printable character", s.message
        assert tried == [] and s.track.marks == before and not s.dirty
        await pilot.press("m", "z")  # an ordinary character is still a mark
        assert tried == ["z"] and [m.char for m in s.track.marks_at(s.playhead)] == ["z"]


# -- a real terminal -------------------------------------------------------------------


@pytest.mark.skipif(shutil.which("tmux") is None, reason="tmux is not installed")
def test_a_hostile_sound_line_does_not_retitle_the_terminal(tmp_path, monkeypatch):
    """In tmux, the track whose sound line sets the window title: the pane keeps
    its title and shows the escaped name in the waveform's status.  (Without
    images: the graphics-protocol probe retitles a tmux pane by itself, issue 10.)"""
    track = copy_demo(tmp_path / "frog")
    track.write_text(CLASSIC_TRACK.read_text().replace("sound frog.wav", f"sound {TITLE}.aiff"))
    env = {
        "SOUNDSYNC_TUI_STATE": tmp_path / "state",
        "XDG_CONFIG_HOME": tmp_path / "config",
        "XDG_CACHE_HOME": tmp_path / "cache",
    }
    args = ["frog.track", "--no-audio", "--no-images"]
    with Pane(track.parent, args, 160, 45, env=env) as pane:
        title = pane.display("#{pane_title}")
        status = f"sound file {shown(TITLE)}.aiff not found"
        assert wait(lambda: status in pane.screen() and "frame 0" in pane.screen()), pane.screen()
        time.sleep(0.5)  # anything the editor still writes reaches the pane
        after = pane.display("#{pane_title}")
        assert "PWNED" not in after and after == title
        pane.keys("q")
        assert wait(lambda: "EDITOR-EXIT 0" in pane.screen()), pane.screen()
        assert "PWNED" not in pane.display("#{pane_title}")
