"""Opening anything works (#12, 1): a sound alone shows its waveform and fits
the view without a key, on every start; a keyset alone gets a span the
playhead can move in and that grows; ctrl+o with unsaved changes asks
Save / Discard / Cancel."""

from __future__ import annotations

import shutil

from soundsync_dev.settle import opened, started
from soundsync_tui.app import make_app
from soundsync_tui.loading import DEFAULT_SPAN_SECONDS, load_session
from soundsync_tui.model.blockfile import dump_bytes
from soundsync_tui.screens.dialogs import Choice
from soundsync_tui.screens.file_picker import FilePicker
from soundsync_tui.widgets.infobar import InfoBar
from soundsync_tui.widgets.timeline import Timeline

OTHER = "fps 24\nbegin keytrack head\n\tevent 7 wide flat 1.0\nend\n"


def _screen_text(app) -> str:
    update = app.screen._compositor.render_update(full=True, screen_stack=app._background_screens)
    return "\n".join("".join(seg.text for seg in strip) for strip in update.strips)


async def test_a_sound_alone_is_drawn_and_fitted_on_every_start(demo, tmp_path):
    """Twenty starts, three sizes, half of them with the waveform cached: each
    shows the waveform and the whole sound with no key pressed."""
    sounds = tmp_path / "sounds"
    sounds.mkdir()
    wav = sounds / "frog.wav"
    shutil.copyfile(demo.parent / "sound" / "frog.wav", wav)
    sizes = [(80, 24), (120, 40), (200, 50)]
    for start in range(20):
        services = load_session([str(wav), "--no-audio"])
        app = make_app(services)
        async with app.run_test(size=sizes[start % 3]) as pilot:
            await started(pilot)
            s, v = services.session, services.viewport
            tl = app.screen.query_one(Timeline)
            assert s.sound_frames > 60, start
            assert tl.wave_status is None and tl.wave_columns is not None, (start, tl.wave_status)
            assert len(tl.wave_columns[0]) == v.width == tl.time_width(), start
            assert v.whole and v.first == 0 and abs(v.fpc - v.whole_fpc()) < 1e-9, start
            assert v.length == s.length == s.sound_frames, start
            text = _screen_text(app)
            assert "reading the sound" not in text and "computing the waveform" not in text
            assert "█" in text  # the waveform is drawn
            assert f"zoom {v.describe()}" in app.screen.query_one(InfoBar).line(200).plain


async def test_the_info_bar_zoom_follows_the_side_panel(demo):
    """The side panel widens after the first frame (the images): the lanes get
    narrower, the view is fitted again and the bar says the new zoom."""
    from tests.editor.conftest import make

    app, services = make(demo)
    async with app.run_test(size=(200, 50)) as pilot:
        await started(pilot)
        await pilot.pause(0.1)
        v = services.viewport
        assert v.width == app.screen.query_one(Timeline).time_width()
        assert abs(v.fpc - v.whole_fpc()) < 1e-9
        assert f"zoom {v.describe()}" in app.screen.query_one(InfoBar).render().plain


async def test_a_keyset_alone_has_a_span_to_edit_in_that_grows(demo):
    ks = demo.parent / "frog.keyset"
    services = load_session([str(ks), "--no-audio", "-fps", "24"])
    s = services.session
    span = DEFAULT_SPAN_SECONDS * 24
    assert s.length == span
    app = make_app(services)
    async with app.run_test(size=(100, 30)) as pilot:
        await started(pilot)
        assert services.viewport.length == span
        await pilot.press("right", "right", "2")
        assert s.playhead == 2 and s.keytrack().frames == [2]
        await pilot.press("end")
        assert s.playhead == span - 1
        await pilot.press("right", "right")  # past the span: it grows
        assert s.playhead == span + 1 and s.length > span + 1
        assert services.viewport.length == s.length
        await pilot.press("3")
        assert s.keytrack().frames == [2, span + 1]


async def test_a_keyset_alone_with_a_sound_takes_the_sound_length(demo):
    ks = demo.parent / "frog.keyset"
    wav = demo.parent / "sound" / "frog.wav"
    services = load_session([str(ks), "--no-audio", "-fps", "24", "--sound", str(wav)])
    app = make_app(services)
    async with app.run_test(size=(100, 30)) as pilot:
        await started(pilot)
        s = services.session
        assert s.sound_frames > 0 and s.length == s.sound_frames
        await pilot.press("end", "right")
        assert s.playhead == s.length - 1  # a sound's end is the end


async def _pick_other(pilot, demo):
    await pilot.press("ctrl+o")
    await started(pilot)
    picker = pilot.app.screen
    assert isinstance(picker, FilePicker)
    picker.entries.cursor = [e.name for e in picker.entries.entries].index("other.track")
    await pilot.press("enter")
    await started(pilot)


async def test_ctrl_o_with_unsaved_changes_asks_save_discard_cancel(demo):
    from tests.editor.conftest import make

    (demo.parent / "other.track").write_text(OTHER)
    original = demo.read_bytes()
    # Cancel: nothing changes
    app, services = make(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        await started(pilot)
        s = services.session
        await pilot.press("l", "2")
        before = dump_bytes(s.track.doc)
        await _pick_other(pilot, demo)
        assert isinstance(app.screen, Choice)
        assert "unsaved changes" in _screen_text(app)
        await pilot.click("#cancel")
        await started(pilot)
        assert app.services.session is s and s.dirty and dump_bytes(s.track.doc) == before
        assert "save first" in s.message
        assert demo.read_bytes() == original
        # Discard (the same editor, its edit still unsaved): the other file opens,
        # this one is left as it was on disk
        await _pick_other(pilot, demo)
        await pilot.click("#discard")
        await opened(pilot, instead_of=services)
        assert app.services.session.track.path == str(demo.parent / "other.track")
    assert demo.read_bytes() == original
    # Save: saved, then the other file opens
    app, services = make(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        await started(pilot)
        await pilot.press("l", "2")
        edited = dump_bytes(services.session.track.doc)
        await _pick_other(pilot, demo)
        await pilot.click("#save")
        await opened(pilot, instead_of=services)
        assert app.services.session.track.path == str(demo.parent / "other.track")
    assert demo.read_bytes() == edited


def test_the_whole_stays_fitted_whatever_the_order_of_width_and_length():
    """The first layout may give the lanes one column, then their width, before
    or after the sound's length is known: the view ends fitted either way."""
    from soundsync_tui.viewport import Viewport

    for steps in (
        [("w", 1), ("w", 87), ("l", 115)],
        [("l", 115), ("w", 1), ("w", 87)],
        [("w", 87), ("l", 115), ("w", 57)],
        [("w", 0), ("l", 115), ("w", 87)],
    ):
        v = Viewport()
        for what, n in steps:
            v.resize(n) if what == "w" else v.set_length(n)
        assert v.first == 0 and abs(v.fpc - v.whole_fpc()) < 1e-9, steps
    v = Viewport(87, 115)
    v.zoom_in(50)
    v.resize(57)
    assert v.fpc < v.whole_fpc()  # a zoom the user chose stays


def test_zoom_goes_to_sixteen_columns_a_frame():
    from soundsync_tui.viewport import Viewport

    v = Viewport(100, 1000)
    for _ in range(40):
        v.zoom_in(500)
    assert v.describe() == "16 col/fr"
    assert v.column_of(500) is not None  # the frame zoomed around stays in view
