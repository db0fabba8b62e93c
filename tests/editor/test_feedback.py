"""Every action shows its result (#12, 3): the new smoothing, value and frame;
every file a save wrote; the event at the playhead and the playback modes on
the information bar; old messages cleared; labels never cut into a wrong
number; the command palette's key names as the footer's."""

from __future__ import annotations

from soundsync_dev.settle import started
from soundsync_tui.viewport import Viewport
from soundsync_tui.widgets import timeline_draw as D
from soundsync_tui.widgets.infobar import InfoBar
from tests.editor.conftest import make


def _bar(app) -> str:
    return app.screen.query_one(InfoBar).line(200).plain


async def test_smoothing_value_and_moves_say_what_they_set(demo):
    app, services = make(demo, "--no-images")
    async with app.run_test(size=(120, 40)) as pilot:
        await started(pilot)
        s = services.session
        await pilot.press("w")  # the head event at frame 4: open flat 1.0
        assert s.playhead == 4
        assert "frame 4  open flat 1" in _bar(app)  # the event at the playhead, always
        await pilot.press("t")
        assert s.message == "smooth flat \u2192 linear"
        assert "open linear 1" in _bar(app)
        await pilot.press("left_square_bracket")
        assert s.message == "value 0.9"
        await pilot.press("right_square_bracket", "right_square_bracket")
        assert s.message == "value 1.1"
        await pilot.press("greater_than_sign")
        assert s.message == "moved open to frame 5" and s.playhead == 5
        assert "frame 5  open linear 1.1" in _bar(app)
        await pilot.press("v", "right", "right", "right", "right", "v")  # 5..9: two events
        await pilot.press("less_than_sign")
        assert s.message == "moved 2 events to frame 4"
        await pilot.press("escape", "k")  # the mark lane
        await pilot.press("home", "L")
        assert "mark" not in _bar(app).split("frame 10")[1]  # no mark at 10
        await pilot.press("left", "left", "left", "left", "left", "left", "left", "left")
        assert "frame 2  mark R" in _bar(app)


async def test_an_old_message_goes_with_the_next_action(demo):
    app, services = make(demo, "--no-images")
    async with app.run_test(size=(120, 40)) as pilot:
        await started(pilot)
        s = services.session
        await pilot.press("l", "x")
        assert s.message == "no event here"
        await pilot.press("l")  # moved on: the message is stale
        assert s.message == ""
        assert "no event here" not in _bar(app)
        await pilot.press("x")
        await pilot.press("plus")  # a zoom leaves it
        assert s.message == "no event here"


async def test_the_playback_modes_stay_on_the_bar(demo):
    app, services = make(demo, "--no-images")
    async with app.run_test(size=(160, 40)) as pilot:
        await started(pilot)
        await pilot.press("o", "r", "s", "l", "l")  # loop, reverse, scrub; then moves
        bar = _bar(app)
        assert "[loop rev scrub]" in bar, bar
        await pilot.press("o")
        assert "[rev scrub]" in _bar(app)


async def test_save_names_every_file_it_wrote(demo):
    app, services = make(demo, "--no-images")
    async with app.run_test(size=(120, 40)) as pilot:
        await started(pilot)
        s = services.session
        await pilot.press("2", "ctrl+s")
        assert s.message == "saved frog.track"
        s.keysets_dirty = True  # as after a recognizer's settings changed
        await pilot.press("3", "ctrl+s")
        assert s.message == "saved frog.track and frog.keyset"


def test_a_label_is_never_cut_into_a_wrong_number():
    """Room for part of "a×0.9" or "12": the glyph with the key alone, or alone."""
    from soundsync_tui.model.track import parse_track

    text = "fps 24\nbegin keytrack k\n\tevent 0 a flat 0.9\n\tevent 3 b flat 1\nend\n"
    kt = parse_track(text.encode(), "<t>").keytrack("k")
    v = Viewport(40, 40)
    v.fit(0, 39)  # one column a frame: room for 2 cells after frame 0's glyph
    row = D.event_rows(v, kt, None, 40, D.UNICODE, False)
    drawn = "".join(row.chars[:3])
    assert drawn == "┃a" + row.chars[2] and "×" not in drawn and "0" not in drawn
    v.fit(0, 9)  # four columns a frame: "a×0.9" fits in 11
    row = D.event_rows(v, kt, None, 40, D.UNICODE, False)
    assert "".join(row.chars[:6]) == "┃a×0.9"


async def test_the_command_palette_spells_keys_as_the_footer(demo):
    app, _ = make(demo, "--no-images")
    async with app.run_test(size=(120, 40)) as pilot:
        await started(pilot)
        commands = {c.title: c.help for c in app.get_system_commands(app.screen)}
        assert commands["Fit all"] == "="
        assert commands["Save"] == "^s"
        assert commands["Value -0.1"] == "["
        assert not any("_" in (h or "") for h in commands.values())
