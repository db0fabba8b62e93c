"""The information bar's message uses the width of the screen: whole when it
fits, cut with an ellipsis (``...`` with --ascii) when it does not, never
wrapped into the lanes below; text in it is shown literally (no markup, no
control characters)."""

from __future__ import annotations

from rich.cells import cell_len
from textual.widgets import Input

from soundsync_dev.settle import started
from soundsync_tui.app import make_app
from soundsync_tui.loading import load_session
from soundsync_tui.widgets.infobar import InfoBar

BAD_TEXT = "n" * 88  # what the goto prompt is given: its error message is 150 characters


def _app(track, *extra):
    services = load_session([str(track), "--no-audio", *extra])
    return make_app(services), services


def _bar(app):
    """The bar's line as drawn: its text and its strip."""
    strip = app.screen.query_one(InfoBar).render_line(0)
    return strip.text, strip


async def _goto_error(pilot):
    """A real message: the goto prompt given something that is not a time."""
    await pilot.press("g")
    await pilot.pause()
    pilot.app.screen.query_one(Input).value = BAD_TEXT
    await pilot.press("enter")
    await pilot.pause()


def _below(app):
    """The row under the bar: the timeline's ruler."""
    timeline = app.screen.timeline
    assert timeline.region.y == 1
    return timeline.render_line(0).text


async def test_a_long_message_is_shown_whole_on_a_wide_screen(demo):
    app, services = _app(demo)
    async with app.run_test(size=(200, 50)) as pilot:
        await started(pilot)
        await _goto_error(pilot)
        message = services.session.message
        assert message.startswith(repr(BAD_TEXT)) and len(message) == 150
        text, strip = _bar(app)
        assert strip.cell_length == 200
        assert text.rstrip().endswith("│ " + message)
        assert text.startswith(" frog.track") and "00:00:00:00  frame 0" in text
        assert app.screen.query_one(InfoBar).region.height == 1
        assert "nnnn" not in _below(app)


async def test_a_long_message_is_cut_with_an_ellipsis_on_a_narrow_screen(demo):
    app, services = _app(demo)
    async with app.run_test(size=(100, 30)) as pilot:
        await started(pilot)
        await _goto_error(pilot)
        message = services.session.message
        text, strip = _bar(app)
        assert strip.cell_length == 100
        assert text.endswith("…")
        shown = text.split("│ ", 1)[1][:-1]
        assert len(shown) > 40 and message.startswith(shown)
        # the file, timecode and frame stay; zoom and audio give way
        assert text.startswith(" frog.track") and "00:00:00:00  frame 0" in text
        assert "zoom" not in text and "audio" not in text
        assert "nnnn" not in _below(app)
        assert _below(app).startswith("frame")


async def test_the_bar_follows_a_resize(demo):
    app, services = _app(demo)
    async with app.run_test(size=(200, 50)) as pilot:
        await started(pilot)
        await _goto_error(pilot)
        message = services.session.message
        assert _bar(app)[0].rstrip().endswith(message)
        await pilot.resize_terminal(120, 40)
        await started(pilot)
        text, strip = _bar(app)
        assert strip.cell_length == 120 and text.endswith("…")
        await pilot.resize_terminal(200, 50)
        await started(pilot)
        assert _bar(app)[0].rstrip().endswith(message)


async def test_a_short_message_leaves_the_whole_status(demo):
    app, services = _app(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        await started(pilot)
        await pilot.press("l", "l", "delete")  # nothing there: a message
        await pilot.pause()
        text = _bar(app)[0]
        assert "frame 2  zoom " in text and "audio off: --no-audio" in text
        assert text.rstrip().endswith("│ " + services.session.message)
        assert "…" not in text


async def test_ascii_mode_cuts_with_three_dots(demo):
    app, services = _app(demo, "--ascii", "--no-images")
    async with app.run_test(size=(100, 30)) as pilot:
        await started(pilot)
        await _goto_error(pilot)
        text, strip = _bar(app)
        assert strip.cell_length == 100
        assert text.isascii()
        assert text.endswith("...") and " | " + repr(BAD_TEXT)[:20] in text
        services.session.message = "sel 3-5… ▶ 口笛 e\u0301"
        app.screen.changed(follow=False)
        await pilot.pause()
        text = _bar(app)[0]
        assert text.isascii() and "| sel 3-5... > ?? e?" in text


async def test_a_hostile_message_is_shown_literally(demo):
    app, services = _app(demo)
    hostile = "frog.track:3:7: key '[/]' [@click=quit] [b]x\x1b[31mred\x07 \u202eevil\ntail"
    async with app.run_test(size=(160, 40)) as pilot:
        await started(pilot)
        services.session.message = hostile
        app.screen.changed(follow=False)
        await pilot.pause()
        text, strip = _bar(app)
        # every control and format character as a visible escape, the markup as text
        assert (
            "│ frog.track:3:7: key '[/]' [@click=quit] [b]x\\x1b[31mred\\x07 \\u202eevil\\x0atail"
            in text
        )
        for seg in strip:
            assert not any(ch in seg.text for ch in "\x1b\x07\n\u202e")
            if seg.style is not None:  # no action or link made of the text
                assert seg.style.link is None
                assert not any(str(k).startswith("@") for k in seg.style.meta)
        assert strip.cell_length <= 160
        # clicking on the words "[@click=quit]" does nothing
        x = text.index("[@click=quit]") + 2
        await pilot.click(InfoBar, offset=(x, 0))
        await pilot.pause()
        assert app.is_running
        assert services.session.message == hostile


async def test_no_width_is_ever_overrun(demo):
    """At every width, with wide and combining characters in the message, the
    bar is never longer than the screen, keeps a wide character whole or leaves
    it out, is whole when it fits and ends with an ellipsis when the message
    is cut."""
    app, services = _app(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        await started(pilot)
        bar = app.screen.query_one(InfoBar)
        for message in ("", "ok", "口笛 e\u0301" * 30, "x" * 300):
            services.session.message = message
            whole = bar.line(10_000).plain.rstrip()
            for width in range(0, 260):
                line = bar.line(width)
                assert line.cell_len <= width, (message, width)
                assert cell_len(line.plain) == line.cell_len
                if message and width >= 80:  # the file, timecode and frame stay
                    assert "│ " in line.plain and "frame 0" in line.plain
                if cell_len(whole) <= width:
                    assert line.plain == whole
                elif width >= 30 and message not in line.plain:  # the message was cut
                    assert line.plain.endswith("…") and "│ " + message[:5] in line.plain
