"""The recognizer screen asks for the spoken text when a recognizer that needs it
(dialog) runs without it (#12, 7): type the words, or pick a transcript file;
Escape runs nothing.  Real speech: the demo's espeak-ng sound with its own
transcript removed, and the real dialog recognizer (PocketSphinx); the shipped
demo track carries the dialog links, so nothing needs linking."""

from __future__ import annotations

from textual.widgets import Input

from soundsync_tui.screens.file_picker import FilePicker
from soundsync_tui.screens.transcript import TranscriptPrompt
from tests.editor.conftest import make
from tests.editor.test_recognize_screen import events, open_screen

LINE = "Ribbit. I am the frog, and I sing all night long."
KEYS = {" ": "space", ".": "full_stop", ",": "comma"}


async def _settle(pilot):
    await pilot.pause()
    await pilot.app.workers.wait_for_complete()
    await pilot.pause()
    await pilot.pause()


def _screen_text(app) -> str:
    update = app.screen._compositor.render_update(full=True, screen_stack=app._background_screens)
    return "\n".join("".join(seg.text for seg in strip) for strip in update.strips)


async def _run_to_prompt(pilot):
    """R, dialog, ctrl+r with the spoken-text field empty: the prompt."""
    await _settle(pilot)
    screen = await open_screen(pilot, "dialog")
    assert screen.query_one("#text", Input).value == ""
    await pilot.press("ctrl+r")
    await _settle(pilot)
    prompt = pilot.app.screen
    assert isinstance(prompt, TranscriptPrompt)
    return screen, prompt


def _result(track):
    return events(track), [(m.frame, m.char) for m in track.marks]


def _check_applied(app, s, before):
    """Back in the editor with the dialog run applied: the word initials in the
    marktrack, in order and spread over the line, shapes through the demo links."""
    assert type(app.screen).__name__ == "EditorScreen"
    assert s.dirty
    got, marks = _result(s.track)
    assert got != before[0] and {e[1] for e in got} <= {"closed", "open", "wide", "open2"}
    initials = iter("RIatfaIsanl")
    assert all(ch in initials for _, ch in marks)
    assert len(marks) >= 6 and marks[0][1] == "R" and marks[-1][0] > 40


def _offered(app, question):
    """The question that offers to keep the run's text beside the sound."""
    assert type(app.screen).__name__ == "Choice", type(app.screen).__name__
    assert question in str(app.screen.query_one("Label").render())


async def _beside(shipped):
    """What the screen proposes with frog.txt beside the sound (no prompt)."""
    app, services = make(shipped / "frog.track", "--no-images")
    async with app.run_test(size=(120, 40)) as pilot:
        await _settle(pilot)
        screen = await open_screen(pilot, "dialog")
        assert screen.query_one("#text", Input).value == LINE
        await pilot.press("ctrl+r")
        await _settle(pilot)
        assert type(app.screen).__name__ == "EditorScreen"
        return _result(services.session.track)


async def test_typed_text_runs_the_dialog_recognizer(shipped):
    expected = await _beside(shipped)
    (shipped / "sound" / "frog.txt").unlink()
    app, services = make(shipped / "frog.track", "--no-images")
    s = services.session
    async with app.run_test(size=(120, 40)) as pilot:
        before = _result(s.track)
        screen, prompt = await _run_to_prompt(pilot)
        assert "frog.wav has no frog.txt beside it" in _screen_text(app)
        assert s.track.marks and _result(s.track) == before  # nothing applied yet
        await pilot.press("enter")  # nothing typed: it says so and stays
        await pilot.pause()
        assert app.screen is prompt and "type the words first" in _screen_text(app)
        await pilot.press(*[KEYS.get(c, c) for c in LINE], "enter")
        await _settle(pilot)
        beside = shipped / "sound" / "frog.txt"
        _offered(app, "Save this run's spoken text as frog.txt beside frog.wav?")
        assert not beside.exists()  # asked first
        await pilot.press("enter")  # Save frog.txt
        await _settle(pilot)
        assert beside.read_text() == LINE + "\n"  # where the command line looks
        _check_applied(app, s, before)
        assert _result(s.track) == expected  # the same run as with frog.txt beside it
        await pilot.press("u")  # one undo
        assert _result(s.track) == before
        # the text given is the spoken text of the next run on this sound
        again = await open_screen(pilot, "dialog")
        assert again.query_one("#text", Input).value == LINE
        await pilot.press("ctrl+r")
        await _settle(pilot)
        assert _result(s.track) == expected  # no prompt: run at once


async def test_picked_file_runs_the_dialog_recognizer(shipped, tmp_path):
    expected = await _beside(shipped)
    (shipped / "sound" / "frog.txt").unlink()
    words = tmp_path / "words"
    words.mkdir()
    (words / "the frog line.txt").write_text(LINE.replace(" night", "\n  night") + "\n")
    app, services = make(shipped / "frog.track", "--no-images")
    s = services.session
    async with app.run_test(size=(120, 40)) as pilot:
        before = _result(s.track)
        _, prompt = await _run_to_prompt(pilot)
        await pilot.press("ctrl+o")
        await _settle(pilot)
        picker = app.screen
        assert isinstance(picker, FilePicker)
        assert picker.folder == shipped / "sound"  # the sound's folder, every file shown
        assert "frog.wav" in [e.name for e in picker.entries.entries]
        await pilot.press(*str(words / "the frog line.txt"), "enter")
        await _settle(pilot)
        assert app.screen is prompt  # the text is shown before it runs
        assert prompt.query_one("#transcript", Input).value == LINE
        assert "read 11 words from the frog line.txt: enter runs" in _screen_text(app)
        assert _result(s.track) == before
        await pilot.press("enter")
        await _settle(pilot)
        _offered(app, "Save this run's spoken text as frog.txt beside frog.wav?")
        await pilot.click("#keep")  # Don't save
        await _settle(pilot)
        assert not (shipped / "sound" / "frog.txt").exists()
        _check_applied(app, s, before)
        assert _result(s.track) == expected
        # the picked text is the spoken text of the next run on this sound
        again = await open_screen(pilot, "dialog")
        assert again.query_one("#text", Input).value == LINE


async def test_escape_runs_nothing_and_a_sound_picked_is_refused(shipped):
    (shipped / "sound" / "frog.txt").unlink()
    app, services = make(shipped / "frog.track", "--no-images")
    s = services.session
    async with app.run_test(size=(120, 40)) as pilot:
        before = _result(s.track)
        screen, prompt = await _run_to_prompt(pilot)
        await pilot.press("ctrl+o")
        await _settle(pilot)
        await pilot.press(*"frog.wav", "enter")  # not a transcript
        await _settle(pilot)
        assert app.screen is prompt and "frog.wav is not a text file" in _screen_text(app)
        assert prompt.query_one("#transcript", Input).value == ""
        await pilot.press("escape")
        await _settle(pilot)
        assert app.screen is screen  # back on the recognizer screen, nothing run
        assert "no spoken text: nothing was run" in _screen_text(app)
        assert _result(s.track) == before and not s.dirty
        # the screen knows now: ctrl+r asks again at once, Escape closes the prompt
        await pilot.press("ctrl+r")
        await pilot.pause()
        assert isinstance(app.screen, TranscriptPrompt)
        await pilot.press("escape", "escape")
        await _settle(pilot)
        assert type(app.screen).__name__ == "EditorScreen" and not s.dirty


async def test_the_transcript_beside_the_sound_is_offered_in_the_prompt(shipped):
    """The spoken-text field cleared: the prompt holds frog.txt's words to edit;
    an empty frog.txt is said to be empty."""
    beside = shipped / "sound" / "frog.txt"
    for content, field, why in [
        (LINE + "\n", LINE, "The words of frog.txt beside the sound: edit them"),
        ("\n", "", "frog.txt beside frog.wav is empty"),
    ]:
        beside.write_text(content)
        app, services = make(shipped / "frog.track", "--no-images")
        async with app.run_test(size=(120, 40)) as pilot:
            await _settle(pilot)
            screen = await open_screen(pilot, "dialog")
            screen.query_one("#text", Input).value = ""
            await pilot.press("ctrl+r")
            await _settle(pilot)
            prompt = app.screen
            assert isinstance(prompt, TranscriptPrompt)
            assert prompt.query_one("#transcript", Input).value == field
            assert why in _screen_text(app)
            await pilot.press("escape")
            await _settle(pilot)
            assert app.screen is screen and not services.session.dirty


HOSTILE = "Ribbit. I am the \x1b]2;frog\x07 frog"  # a title-setting escape in the words


async def test_the_recognizer_gets_the_raw_text_and_the_field_shows_it_escaped(shipped):
    """frog.txt's words go to the recognizer as the file has them (the reader is
    tests/recognizers/test_transcript_reader.py's); the field shows them escaped.
    Text typed over them is what is run."""
    (shipped / "sound" / "frog.txt").write_bytes(b"  Ribbit. I am\tthe \x1b]2;frog\x07 frog\n")
    app, _ = make(shipped / "frog.track", "--no-images")
    async with app.run_test(size=(120, 40)) as pilot:
        await _settle(pilot)
        screen = await open_screen(pilot, "dialog")
        field = screen.query_one("#text", Input)
        assert field.value == "Ribbit. I am the \\x1b]2;frog\\x07 frog"  # shown escaped
        assert "\x1b" not in _screen_text(app)
        assert screen.request().text == HOSTILE  # raw to the recognizer
        field.value = "Ribbit x1b"  # typed: taken as typed
        assert screen.request().text == "Ribbit x1b"


async def test_a_picked_file_that_is_not_utf8_is_named_with_line_and_column(shipped, tmp_path):
    (shipped / "sound" / "frog.txt").unlink()
    bad = tmp_path / "words.txt"
    bad.write_bytes(b"Ribbit.\nI am \xff the frog\n")
    good = tmp_path / "good.txt"
    good.write_bytes(HOSTILE.encode() + b"\n")
    app, _ = make(shipped / "frog.track", "--no-images")
    async with app.run_test(size=(120, 40)) as pilot:
        _, prompt = await _run_to_prompt(pilot)
        prompt._picked(str(bad))
        await pilot.pause()
        message = "words.txt:2:6: bytes that are not UTF-8 (ff); save it as UTF-8"
        assert message in str(prompt.query_one("#status").render())
        assert prompt.spoken() == ""
        prompt._picked(str(good))
        await pilot.pause()
        assert prompt.query_one("#transcript", Input).value == HOSTILE.replace(
            "\x1b", "\\x1b"
        ).replace("\x07", "\\x07")
        assert prompt.spoken() == HOSTILE  # what Run hands on
        await pilot.press("escape")
        await _settle(pilot)


# -- snapshots (stored under tests/snapshots/editor/ by tests/editor/conftest.py) -----
DIALOG_LINKS = ["closed", "open", "open", "wide", "open2", "open2", "croak", "open", "closed"]


def _prompt_app(tones, *extra):
    """The demo with its synthetic sound (no transcript): R, dialog linked, ctrl+r."""
    app, _ = make(tones / "frog.track", "--no-images", *extra)

    async def run_before(pilot):
        from soundsync_tui.model import Link

        await _settle(pilot)
        screen = await open_screen(pilot, "dialog")
        targets = [t.name for t in screen.active_targets()]
        screen.states["dialog"].links = [
            Link(t, "head", k) for t, k in zip(targets, DIALOG_LINKS, strict=True)
        ]
        screen.show_links()
        await pilot.press("ctrl+r")
        await _settle(pilot)
        assert isinstance(pilot.app.screen, TranscriptPrompt)

    return app, run_before


class TestTranscriptPrompt:
    def test_prompt(self, tones, snap_compare):
        """The prompt over the recognizer screen: the dialog recognizer needs the
        words spoken; frog.wav has no frog.txt beside it; the empty field with
        its placeholder; Run / Pick a file… / Cancel and the keys."""
        app, run_before = _prompt_app(tones)
        assert snap_compare(app, terminal_size=(100, 34), run_before=run_before)

    def test_prompt_ascii(self, tones, snap_compare):
        """The same in --ascii: "Pick a file...", ASCII borders."""
        app, run_before = _prompt_app(tones, "--ascii")
        assert snap_compare(app, terminal_size=(100, 34), run_before=run_before)


async def test_the_prompt_is_all_ascii_in_ascii_mode(tones):
    from tests.editor.test_ascii_screens import _not_ascii

    app, run_before = _prompt_app(tones, "--ascii")
    async with app.run_test(size=(80, 24)) as pilot:
        await run_before(pilot)
        assert not _not_ascii(app)


async def test_ascii_one_line_fields_show_their_text(demo):
    """--ascii gives inputs an ASCII border; the recognizer screen's one-line
    fields keep none, or the border hid their text (the settings' numbers, the
    spoken text)."""
    app, _ = make(demo, "--no-images", "--ascii")
    async with app.run_test(size=(100, 34)) as pilot:
        await _settle(pilot)
        screen = await open_screen(pilot, "dialog")
        await _settle(pilot)
        text = _screen_text(app)
        assert f"spoken text {LINE}" in text
        assert "silence_db      -38" in text and "language_weight 0.8" in text
        assert screen.query_one("#text", Input).size.height == 1


async def test_text_typed_in_the_field_is_remembered_and_replaces_frog_txt_only_if_asked(
    shipped,
):
    """The recognizer screen's own spoken-text field: the text typed there is the
    next runs' text (as the prompt's is), and frog.txt with other words beside
    the sound is replaced only when the answer says so."""
    beside = shipped / "sound" / "frog.txt"
    beside.write_text("Ribbit.\n")
    app, services = make(shipped / "frog.track", "--no-images")
    async with app.run_test(size=(120, 40)) as pilot:
        await _settle(pilot)
        screen = await open_screen(pilot, "dialog")
        field = screen.query_one("#text", Input)
        assert field.value == "Ribbit."
        field.value = LINE  # typed over frog.txt's words
        await pilot.press("ctrl+r")
        await _settle(pilot)
        _offered(app, "frog.txt beside frog.wav holds other words. Replace it")
        assert beside.read_text() == "Ribbit.\n"  # never replaced without asking
        await pilot.click("#save")  # Replace frog.txt
        await _settle(pilot)
        assert beside.read_text() == LINE + "\n"
        assert type(app.screen).__name__ == "EditorScreen" and services.session.dirty
        beside.write_text("Ribbit.\n")  # changed again behind the editor's back
        again = await open_screen(pilot, "dialog")
        assert again.query_one("#text", Input).value == LINE  # the text typed, remembered
