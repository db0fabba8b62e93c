"""The recognizer screen (R): choose, configure, link, run over a range, undo, save.

The runs use the real volume recognizer on the demo's espeak-ng sound; the
cancel test uses a slow third-party plug-in installed through a registry entry
point (written to a temporary package), since it must still be running when
Cancel is pressed.
"""

from __future__ import annotations

import shutil
import sys
from importlib.metadata import EntryPoint

import pytest
import soundfile as sf
from textual.widgets import OptionList, Select

from soundsync_tui.model import Link
from soundsync_tui.model.timing import frame_to_sample
from soundsync_tui.recognizers.registry import GROUP, Registry
from tests.editor.conftest import DEMO, make

VOLUME_LINKS = [("head", "closed"), ("head", "open"), ("head", "wide")]  # closed, half, extreme


def events(track, name="head"):
    kt = track.keytrack(name)
    return [(e.frame, e.key, e.smooth, e.value) for e in kt.events] if kt else []


async def open_screen(pilot, name="volume"):
    """R, then highlight ``name`` in the recognizer list with the arrow keys."""
    await pilot.press("R")
    await pilot.pause()
    screen = pilot.app.screen
    assert type(screen).__name__ == "RecognizeScreen"
    names = screen.registry.names()
    olist = screen.query_one("#recognizers", OptionList)
    olist.focus()
    i = names.index(name)
    if i != olist.highlighted:
        await pilot.press(
            "end" if i == len(names) - 1 else "home", *["down"] * i * (i < len(names) - 1)
        )
    await pilot.pause()
    assert screen.name_chosen == name
    return screen


async def link(pilot, screen, choices):
    """Open the link dialog (ctrl+l) and choose ``choices`` row by row; the first
    with the keyboard, the others by setting the Select; then OK."""
    await pilot.press("ctrl+l")
    await pilot.pause()
    dialog = pilot.app.screen
    assert type(dialog).__name__ == "LinkDialog"
    first = dialog.query_one("#link-0", Select)
    first.focus()
    options = [v for _, v in first._options]
    steps = options.index(choices[0]) - options.index(first.value)
    await pilot.press("enter", *[("down" if steps > 0 else "up")] * abs(steps), "enter")
    await pilot.pause()
    assert first.value == choices[0]
    for i, value in enumerate(choices[1:], 1):
        dialog.query_one(f"#link-{i}", Select).value = value
    await pilot.pause()
    await pilot.click("#ok")
    await pilot.pause()
    assert pilot.app.screen is screen


async def run(pilot, screen):
    await pilot.click("#run")
    await pilot.pause()
    await pilot.app.workers.wait_for_complete()
    await pilot.pause()
    await pilot.pause()


def expected_volume(sound, start, end, fps=24.0):
    """What the volume recognizer proposes for frames start..end of ``sound``,
    read here with soundfile (not through the screen's reading code); loudness is
    judged against the whole sound's loudest frame."""
    from soundsync_tui.recognizers.registry import default_registry
    from soundsync_tui.recognizers.signal import as_mono, frame_rms

    data, rate = sf.read(sound, dtype="float32", always_2d=True)
    a, b = frame_to_sample(start, fps, rate), frame_to_sample(end + 1, fps, rate)
    reference = float(frame_rms(as_mono(data), rate, fps).max())
    result = default_registry().load("volume").analyse(data[a:b], rate, fps, reference=reference)
    keys = dict(zip(("closed", "half", "extreme"), ("closed", "open", "wide"), strict=True))
    out = []
    for m in result.matches:
        if m.frame + start <= end:
            out.append((float(m.frame + start), keys[m.target], "linear", round(m.strength, 4)))
    return out


async def test_volume_over_selection_one_undo(demo):
    sound = demo.parent / "sound" / "frog.wav"
    app, services = make(demo, "--no-images")
    s = services.session
    keyset_before = (demo.parent / "frog.keyset").read_bytes()
    async with app.run_test(size=(120, 40)) as pilot:
        head_before, foot_before = events(s.track), events(s.track, "foot")
        marks_before = [(m.frame, m.char) for m in s.track.marks]
        await pilot.press("w", "w", "v", "L", "L", *["l"] * 6, "v")  # frames 9..35
        assert s.selection.normalized() == (9, 35)
        screen = await open_screen(pilot)
        assert "frames 9..35 (the selection)" in str(screen.query_one("#title").render())
        await link(pilot, screen, VOLUME_LINKS)
        await run(pilot, screen)
        assert type(app.screen).__name__ == "EditorScreen"
        got = events(s.track)
        inside = [e for e in got if 9 <= e[0] <= 35]
        assert inside == expected_volume(sound, 9, 35)
        # the demo line has pauses and loud syllables: every level is used
        assert {e[1] for e in inside} == {"closed", "open", "wide"}
        assert inside[0][0] == 9  # the range starts recognized
        assert [e for e in got if not 9 <= e[0] <= 35] == [
            e for e in head_before if not 9 <= e[0] <= 35
        ]
        assert events(s.track, "foot") == foot_before
        assert [(m.frame, m.char) for m in s.track.marks] == marks_before  # volume has no marks
        assert s.keysets.recognizer("volume").links == [
            Link(t, ks, k)
            for t, (ks, k) in zip(("closed", "half", "extreme"), VOLUME_LINKS, strict=True)
        ]
        assert "recognize volume 9..35" in s.message
        await pilot.press("u")  # one undo takes back the events and the recognizer block
        assert events(s.track) == head_before
        assert s.keysets.recognizer("volume") is None
        await pilot.press("ctrl+s")
        await pilot.pause()
        assert (demo.parent / "frog.keyset").read_bytes() == keyset_before


async def test_whole_sound_saves_recognizer_block_and_reopens_with_it(demo):
    app, services = make(demo, "--no-images")
    s = services.session
    async with app.run_test(size=(120, 40)) as pilot:
        screen = await open_screen(pilot)
        assert "frames 0..91 (the whole sound)" in str(screen.query_one("#title").render())
        assert "ctrl+r: run" in str(screen.query_one("#help").render())
        await pilot.press("enter", "tab", "tab", "tab")  # to the fourth setting, min_hold
        hold = screen.pane.widget("min_hold")
        assert screen.focused is hold
        assert (
            str(screen.query_one("#help").render()) == "a level is held at least this many frames"
        )
        await pilot.press("up", "up")  # 2 -> 4
        assert hold.value == "4"
        smooth = screen.pane.widget("smooth")
        smooth.value = "smooth"
        await pilot.pause()
        await link(pilot, screen, VOLUME_LINKS)
        await run(pilot, screen)
        head = events(s.track)
        assert head and {e[2] for e in head} == {"smooth"}
        assert head[0][0] == 0 and head[-1][0] <= 91
        await pilot.press("ctrl+s")
        await pilot.pause()
    text = (demo.parent / "frog.keyset").read_text()
    block = text[text.index("begin recognizer volume") :].splitlines()
    assert [line.strip() for line in block] == [
        "begin recognizer volume",
        "set half_db -26",
        "set extreme_db -9",
        "set hysteresis_db 3",
        "set min_hold 4",
        "set min_value 0.3",
        "set smooth smooth",
        "set value 1",
        "link closed head closed",
        "link half head open",
        "link extreme head wide",
        "end recognizer volume",
    ]
    saved_track = demo.read_text()
    assert f"event {head[1][0]:g} {head[1][1]} smooth" in saved_track

    app, services = make(demo, "--no-images")  # opened again: the block gives settings and links
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press("R")
        await pilot.pause()
        screen = app.screen
        assert screen.name_chosen == "volume"  # the recognizer the file has a block for
        values = screen.pane.texts()
        assert values["min_hold"] == "4" and values["smooth"] == "smooth"
        shown = str(screen.query_one("#links").render())
        assert "extreme → head.wide" in shown and "not linked" not in shown


async def test_block_of_a_track_made_by_the_recognize_command_is_used(demo):
    """A track written by ``soundsync-tui recognize`` holds the recognizer block it
    was made with; the screen starts from it and the run stores it in the keyset file."""
    from soundsync_tui.cli import main

    folder = demo.parent
    made = folder / "made.track"
    assert (
        main(
            [
                "recognize",
                str(folder / "sound" / "frog.wav"),
                "-r",
                "volume",
                "-k",
                str(folder / "frog.keyset"),
                "-fps",
                "24",
                "-o",
                str(made),
                "--set",
                "min_hold=5",
                "--link",
                "closed=head.closed",
                "--link",
                "half=head.open2",
                "--link",
                "extreme=head.croak",
            ]
        )
        == 0
    )
    assert "link extreme head croak" in made.read_text()
    app, services = make(made, "--keyset", str(folder / "frog.keyset"), "--no-images")
    async with app.run_test(size=(120, 40)) as pilot:
        before = events(services.session.track)
        await pilot.press("R")
        await pilot.pause()
        screen = app.screen
        assert screen.name_chosen == "volume"
        assert screen.pane.texts()["min_hold"] == "5"
        assert str(screen.query_one("#links").render()) == (
            "links: closed → head.closed, half → head.open2, extreme → head.croak"
        )
        await run(pilot, screen)
        assert type(app.screen).__name__ == "EditorScreen"
        assert events(services.session.track) == before  # same settings, same sound
        await pilot.press("ctrl+s")
        await pilot.pause()
    text = (folder / "frog.keyset").read_text()
    assert "set min_hold 5" in text and "link half head open2" in text


async def test_run_refused_naming_unlinked_targets(demo):
    app, services = make(demo, "--no-images")
    s = services.session
    async with app.run_test(size=(120, 40)) as pilot:
        before = events(s.track)
        screen = await open_screen(pilot)
        await pilot.press("ctrl+r")  # Run
        await pilot.pause()
        assert "not linked: closed, half, extreme" in screen.message_text.plain
        await link(pilot, screen, VOLUME_LINKS[:2])  # extreme stays unlinked
        assert "extreme → (not linked)" in str(screen.query_one("#links").render())
        await run(pilot, screen)
        assert app.screen is screen and not screen.running
        assert "Recognize refused" in screen.message_text.plain
        assert "not linked: extreme" in screen.message_text.plain
        assert events(s.track) == before
        await pilot.press("escape")
        await pilot.pause()
        assert type(app.screen).__name__ == "EditorScreen"
        assert events(s.track) == before and not s.dirty


async def test_without_keyset_or_sound_run_is_refused_with_the_reason(tmp_path):
    alone = tmp_path / "alone"
    alone.mkdir()
    shutil.copy(DEMO / "sound" / "frog.wav", alone / "frog.wav")
    (alone / "a.track").write_text("sound frog.wav\nfps 24\n")
    other = tmp_path / "other"
    other.mkdir()
    (other / "b.track").write_text("fps 24\n")
    shutil.copy(DEMO / "frog.keyset", other / "b.keyset")
    app, services = make(alone / "a.track", "--no-images")
    assert services.session.keysets is None
    async with app.run_test(size=(120, 40)) as pilot:
        screen = await open_screen(pilot)
        await pilot.press("ctrl+l")
        await pilot.pause()
        assert app.screen is screen
        assert "no keyset file to link to" in screen.message_text.plain
        await pilot.press("ctrl+r")
        await pilot.pause()
        assert "there is no keyset file" in screen.message_text.plain
    app, services = make(other / "b.track", "--keyset", str(other / "b.keyset"), "--no-images")
    async with app.run_test(size=(120, 40)) as pilot:
        screen = await open_screen(pilot)
        await link(pilot, screen, VOLUME_LINKS)
        await pilot.press("ctrl+r")
        await pilot.pause()
        assert app.screen is screen and not screen.running
        assert "no sound" in screen.message_text.plain


async def test_ascii_mode_texts(demo):
    app, services = make(demo, "--ascii", "--no-images")
    async with app.run_test(size=(120, 40)) as pilot:
        screen = await open_screen(pilot)
        links = str(screen.query_one("#links").render())
        assert (
            links == "links: closed -> (not linked), half -> (not linked), extreme -> (not linked)"
        )
        ranges = [str(label.render()) for label in screen.query(".range")]
        assert "-80..0 +-" in ranges and all(r.isascii() for r in ranges)
        assert str(screen.query_one("#links-button").label) == "Links..."


async def test_bad_setting_refuses_run_and_up_down_stay_in_range(demo):
    app, services = make(demo, "--no-images")
    async with app.run_test(size=(120, 40)) as pilot:
        screen = await open_screen(pilot)
        await link(pilot, screen, VOLUME_LINKS)
        hold, error = next((w, e) for st, w, e in screen.pane.rows if st.name == "min_hold")
        hold.focus()
        await pilot.press("end", "backspace", "9", "9")
        await pilot.pause()
        assert "between 1 and 48, not 99" in str(error.render())
        await run(pilot, screen)
        assert app.screen is screen
        assert "min_hold must be between 1 and 48, not 99" in screen.message_text.plain
        hold.focus()
        await pilot.press("down")  # from a bad value: the default less one
        assert hold.value == "1"
        await pilot.press("down")
        assert hold.value == "1"  # never below the minimum
        assert str(error.render()) == ""
        value = screen.pane.widget("min_value")
        value.focus()
        await pilot.press("up")
        assert value.value == "0.31"


async def test_merge_keeps_old_events_in_range(demo):
    app, services = make(demo, "--no-images")
    s = services.session
    async with app.run_test(size=(120, 40)) as pilot:
        before = events(s.track)
        await pilot.press("v", "L", "L", "L", "L", "v")  # 0..40
        screen = await open_screen(pilot)
        screen.query_one("#mode", Select).value = "merge"
        await link(pilot, screen, VOLUME_LINKS)
        await run(pilot, screen)
        got = events(s.track)
        new_frames = {e[0] for e in expected_volume(demo.parent / "sound" / "frog.wav", 0, 40)}
        kept = [e for e in before if e[0] not in new_frames]
        assert kept and all(e in got for e in kept)
        await pilot.press("u")
        assert events(s.track) == before


KEYSET_EXTRA = """
begin recognizer \x1b[31mred
end

begin recognizer volume
    set min_hold 99
    set wobble 3
    link closed head closed
    link half head ajar
end

begin recognizer lipreader
    set depth 7
    link A head open
end
"""


async def test_stored_block_problems_are_shown_and_uninstalled_block_kept(demo):
    keyset = demo.parent / "frog.keyset"
    keyset.write_text(keyset.read_text() + KEYSET_EXTRA)
    app, services = make(demo, "--no-images")
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press("R")
        await pilot.pause()
        screen = app.screen
        message = screen.message_text.plain
        assert (
            "recognizer 'lipreader' is not installed" in message and "its block is kept" in message
        )
        assert f"{keyset}:" in message
        assert "recognizer '\\x1b[31mred' is not installed" in message and "\x1b" not in message
        assert "min_hold must be between 1 and 48, not 99" in message
        assert "has no setting 'wobble'; it is kept in the file" in message
        shown = str(screen.query_one("#links").render())
        assert "closed → head.closed, half → head.ajar (missing)" in shown
        hold = screen.pane.widget("min_hold")
        hold.value = "3"
        await run(pilot, screen)
        assert (
            "target 'half' is linked to head.ajar, but keyset 'head' has no key 'ajar'"
            in screen.message_text.plain
        )
        await link(pilot, screen, VOLUME_LINKS)
        await run(pilot, screen)
        assert type(app.screen).__name__ == "EditorScreen"
        await pilot.press("ctrl+s")
        await pilot.pause()
    text = keyset.read_text()
    assert "begin recognizer lipreader\n    set depth 7\n    link A head open\nend\n" in text
    volume = text[text.index("begin recognizer volume") : text.index("begin recognizer lipreader")]
    assert "set min_hold 3" in volume and "set wobble 3" in volume
    assert volume.count("link ") == 3


async def test_dialog_with_the_transcript_beside_the_sound_writes_marks(demo):
    """The dialog recognizer (PocketSphinx alignment) with SOUND-STEM.txt as the
    spoken text: the words' first letters replace the marks of the range, in order."""
    line = "Ribbit. I am the frog, and I sing all night long."
    (demo.parent / "sound" / "frog.txt").write_text(line + "\n")
    app, services = make(demo, "--no-images")
    s = services.session
    async with app.run_test(size=(120, 40)) as pilot:
        marks_before = [(m.frame, m.char) for m in s.track.marks]
        screen = await open_screen(pilot, "dialog")
        assert screen.query_one("#text").value == line
        keys = ["closed", "open", "open", "wide", "open2", "open2", "croak", "open", "closed"]
        await link(pilot, screen, [("head", k) for k in keys])  # A-H and X
        await run(pilot, screen)
        assert type(app.screen).__name__ == "EditorScreen"
        marks = [(m.frame, m.char) for m in s.track.marks]
        initials = iter("RIatfaIsanl")
        # the word initials, in order (kept old marks, such as R at 2, would break it)
        assert all(ch in initials for _, ch in marks)
        assert len(marks) >= 6 and marks[0] == (0, "R")
        frames = [f for f, _ in marks]
        assert frames == sorted(frames) and frames[-1] > 40  # spread over the line
        assert {e[1] for e in events(s.track)} <= set(keys)
        await pilot.press("u")
        assert [(m.frame, m.char) for m in s.track.marks] == marks_before


# -- plug-ins: a slow one (for Cancel) and broken ones -----------------------------------
SLOW = """
import time
from soundsync_tui.recognizers.base import Match, Recognizer, Result

STATE = {"steps": 0, "finished": False, "seen": None}


class SlowRecognizer(Recognizer):
    name = "slow"

    def run(self, mono, rate, fps, settings, job, *, text=None):
        STATE["seen"] = (len(mono), rate, fps)
        for i in range(2000):
            job.step(i / 2000)
            STATE["steps"] = i
            time.sleep(0.005)
        STATE["finished"] = True
        return Result([Match(0, "tick")])
"""

QUICK = """
from soundsync_tui.recognizers.base import Match, Recognizer, Result


class QuickRecognizer(Recognizer):
    name = "quick"

    def run(self, mono, rate, fps, settings, job, *, text=None):
        target = "one" if settings["shapes"] == "a" else "two"
        return Result([Match(0, target, 0.5), Match(3, target, 1.0)])
"""

QUICK_CONFIG = """begin recognizer quick
    description Two events, on the first and fourth frames of the range
    setting shapes option a a b
    begin targets shapes a
        target one
    end
    begin targets shapes b
        target two
    end
end
"""

STUBBORN = """
import time
from soundsync_tui.recognizers.base import Match, Recognizer, Result

STATE = {"release": False, "finished": False}


class StubbornRecognizer(Recognizer):
    name = "stubborn"

    def run(self, mono, rate, fps, settings, job, *, text=None):
        job.report(0.5)
        while not STATE["release"]:  # never checks for cancel
            time.sleep(0.01)
        STATE["finished"] = True
        return Result([Match(0, "tick")])
"""

SLOW_CONFIG = """begin recognizer slow
    description Ten seconds of work, checking for cancel at every step
    setting value float 0 2 1
    target tick tick.png
    target tock ../escape.png
end
"""


@pytest.fixture
def plugins(tmp_path, monkeypatch):
    """A registry with the volume recognizer, a slow plug-in, one that does not import
    and one whose config is missing; the screen is made to use it."""
    package = tmp_path / "plugs" / "soundsync_test_plugs"
    package.mkdir(parents=True)
    (package / "__init__.py").write_text("")
    (package / "slow.py").write_text(SLOW)
    (package / "slow.config").write_text(SLOW_CONFIG)
    (package / "broken.config").write_text(SLOW_CONFIG.replace("slow", "broken"))
    (package / "quick.py").write_text(QUICK)
    (package / "stubborn.py").write_text(STUBBORN)
    (package / "stubborn.config").write_text(SLOW_CONFIG.replace("slow", "stubborn"))
    (package / "quick.config").write_text(QUICK_CONFIG)
    from PIL import Image

    Image.new("RGB", (16, 16), (250, 20, 20)).save(package / "tick.png")
    (tmp_path / "plugs" / "escape.png").write_bytes((package / "tick.png").read_bytes())
    monkeypatch.syspath_prepend(str(tmp_path / "plugs"))
    eps = [
        EntryPoint("volume", "soundsync_tui.recognizers.volume:VolumeRecognizer", GROUP),
        EntryPoint("slow", "soundsync_test_plugs.slow:SlowRecognizer", GROUP),
        EntryPoint("broken", "soundsync_test_plugs.nowhere:Broken", GROUP),
        EntryPoint("noconfig", "soundsync_test_plugs.slow:SlowRecognizer", GROUP),
        EntryPoint("quick", "soundsync_test_plugs.quick:QuickRecognizer", GROUP),
        EntryPoint("stubborn", "soundsync_test_plugs.stubborn:StubbornRecognizer", GROUP),
    ]
    registry = Registry(eps)
    monkeypatch.setattr("soundsync_tui.screens.recognize.default_registry", lambda: registry)
    yield registry
    for name in ("slow", "quick", "stubborn"):
        sys.modules.pop(f"soundsync_test_plugs.{name}", None)
    sys.modules.pop("soundsync_test_plugs", None)


async def test_cancel_stops_a_running_recognizer(demo, plugins):
    app, services = make(demo, "--no-images")
    s = services.session
    async with app.run_test(size=(120, 40)) as pilot:
        before = events(s.track)
        screen = await open_screen(pilot, "slow")
        await link(pilot, screen, [("head", "croak"), ("foot", "lift")])
        await pilot.click("#run")
        for _ in range(200):  # until the progress bar has moved
            await pilot.pause(0.02)
            if screen.query_one("#progress").progress > 0:
                break
        assert screen.running and screen.query_one("#progress").progress > 0
        assert screen.query_one("#run").disabled
        await pilot.click("#stop")
        await app.workers.wait_for_complete()
        await pilot.pause()
        state = sys.modules["soundsync_test_plugs.slow"].STATE
        assert state["seen"] == (84279, 22050, 24.0)  # the whole demo sound
        assert not state["finished"] and state["steps"] < 1999
        assert app.screen is screen and not screen.running
        assert "cancelled: nothing was changed" in screen.message_text.plain
        assert events(s.track) == before and not s.dirty
        assert s.keysets.recognizer("slow") is None
        assert not screen.query_one("#run").disabled


async def test_escape_twice_leaves_a_recognizer_that_ignores_cancel(demo, plugins):
    app, services = make(demo, "--no-images")
    s = services.session
    async with app.run_test(size=(120, 40)) as pilot:
        before = events(s.track)
        screen = await open_screen(pilot, "stubborn")
        await link(pilot, screen, [("head", "croak"), ("foot", "lift")])
        await pilot.click("#run")
        await pilot.pause(0.2)
        await pilot.press("escape")  # cancel: asked, but this one never checks
        await pilot.pause(0.1)
        assert app.screen is screen and screen.running
        assert "Escape again closes" in screen.message_text.plain
        await pilot.press("escape")
        await pilot.pause()
        assert type(app.screen).__name__ == "EditorScreen"
        state = sys.modules["soundsync_test_plugs.stubborn"].STATE
        state["release"] = True  # now it finishes, unseen
        for _ in range(100):
            await pilot.pause(0.02)
            if state["finished"]:
                break
        await pilot.pause(0.1)
        assert state["finished"]
        assert events(s.track) == before and not s.dirty
        assert s.keysets.recognizer("stubborn") is None


async def test_broken_plugins_are_reported_not_fatal(demo, plugins):
    app, services = make(demo, "--no-images")
    async with app.run_test(size=(120, 40)) as pilot:
        screen = await open_screen(pilot, "noconfig")
        assert "cannot read noconfig.config" in str(screen.query_one("#description").render())
        await pilot.click("#run")
        await pilot.pause()
        assert "cannot read noconfig.config" in screen.message_text.plain
        olist = screen.query_one("#recognizers", OptionList)
        olist.focus()
        await pilot.press("home")  # broken: its config reads, its module does not import
        await pilot.pause()
        assert screen.name_chosen == "broken"
        await link(pilot, screen, [("head", "open"), ("foot", "lift")])
        await run(pilot, screen)
        assert app.screen is screen
        assert "recognizer 'broken' failed to import" in screen.message_text.plain


async def test_link_dialog_shows_target_and_keyshape_images(demo, plugins):
    from soundsync_tui.screens.links import ImageBox

    app, services = make(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        screen = await open_screen(pilot, "slow")
        await pilot.press("ctrl+l")
        await pilot.pause()
        dialog = app.screen
        boxes = list(dialog.query(ImageBox))
        tick, key, tock, _ = boxes  # target image, keyshape image per row
        assert tick.path is not None and tick.path.name == "tick.png"
        assert tock.path is None  # a name that leaves the plug-in's folder is not used
        assert key.path is None and key.empty == "not linked"
        dialog.query_one("#link-0", Select).value = ("head", "wide")
        await pilot.pause()
        await app.workers.wait_for_complete()
        await pilot.pause()
        assert key.path == services.session.project.image_path("frog.20")
        assert key._strips is not None and key.error is None
        assert tick._strips is not None
        # the tick image is pure red: its cells are drawn in red
        colors = {
            seg.style.bgcolor.triplet
            for seg in tick._strips[1]
            if seg.style and seg.style.bgcolor and seg.style.bgcolor.triplet
        }
        assert any(c.red > 200 and c.green < 60 for c in colors)
        await pilot.press("escape")
        await pilot.pause()
        assert app.screen is screen
        assert "tick → (not linked)" in str(screen.query_one("#links").render())


async def test_targets_follow_options_and_only_active_links_write(demo, plugins):
    """Targets under ``begin targets shapes a|b`` follow the option; a stored link of
    a target that does not apply is kept in the file but clears no keytrack."""
    keyset = demo.parent / "frog.keyset"
    keyset.write_text(
        keyset.read_text() + "\nbegin recognizer quick\n    link two foot stomp\nend\n"
    )
    app, services = make(demo, "--no-images")
    s = services.session
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.pause()  # the editor ready (sound read) before the keys
        await app.workers.wait_for_complete()
        await pilot.pause()
        foot = events(s.track, "foot")
        await pilot.press("v", "L", "L", "L", "v")  # 0..30, foot has events at 0, 12, 24
        await pilot.press("R")
        await pilot.pause()
        screen = app.screen
        assert screen.name_chosen == "quick"
        shapes = screen.pane.widget("shapes")
        assert str(screen.query_one("#links").render()) == "links: one → (not linked)"
        shapes.value = "b"
        await pilot.pause()
        assert str(screen.query_one("#links").render()) == "links: two → foot.stomp"
        shapes.value = "a"
        await pilot.pause()
        await link(pilot, screen, [("head", "open")])
        await run(pilot, screen)
        assert type(app.screen).__name__ == "EditorScreen"
        assert [e for e in events(s.track) if e[0] <= 30] == [
            (0.0, "open", "linear", 0.5),
            (3.0, "open", "linear", 1.0),
        ]
        assert events(s.track, "foot") == foot
        await pilot.press("ctrl+s")
        await pilot.pause()
    text = keyset.read_text()
    block = [line.strip() for line in text[text.index("begin recognizer quick") :].splitlines()]
    assert block[0] == "begin recognizer quick" and block[-1] == "end"
    assert sorted(block[1:-1]) == ["link one head open", "link two foot stomp", "set shapes a"]


# -- snapshots (stored under tests/snapshots/editor/ by tests/editor/conftest.py) -----
@pytest.fixture
def tones_track(tones):
    """The track of the demo with a synthetic sound (tests/editor/conftest.py)."""
    return tones / "frog.track"


async def _settle(pilot):
    await pilot.pause()
    await pilot.app.workers.wait_for_complete()
    await pilot.pause()


class TestRecognizeScreen:
    def test_volume_settings(self, tones_track, snap_compare):
        """The volume recognizer chosen over the selection 4..30: its description, one
        row per declared setting (number fields with their range, an option list for
        smooth), the links line with closed linked and half/extreme not, the mode
        and spoken-text row, the progress bar, and Links…/Run/Cancel run/Close."""

        async def run_before(pilot):
            await _settle(pilot)
            await pilot.press("w", "v", "L", "L", *["l"] * 6, "v")
            screen = await open_screen(pilot)
            screen.states["volume"].links = [Link("closed", "head", "closed")]
            screen.show_links()
            await _settle(pilot)

        app, _ = make(tones_track, "--no-images")
        assert snap_compare(app, terminal_size=(100, 34), run_before=run_before)


class TestRecognizeLinks:
    def test_link_dialog(self, tones_track, snap_compare):
        """The link dialog of the volume recognizer: closed → head.closed and
        half → head.open with the frog's closed and open mouths beside them,
        extreme not linked."""

        async def run_before(pilot):
            await _settle(pilot)
            screen = await open_screen(pilot)
            screen.states["volume"].links = [
                Link("closed", "head", "closed"),
                Link("half", "head", "open"),
            ]
            await pilot.press("ctrl+l")
            await _settle(pilot)
            await pilot.pause(0.2)
            await _settle(pilot)

        app, _ = make(tones_track)
        assert snap_compare(app, terminal_size=(100, 30), run_before=run_before)
