"""Opening what the command line names: a track, a keyset alone (a new track),
a sound alone (marks only); -fps against a track's own rate; ctrl+o; small and
resized terminals; text from files shown literally."""

from soundsync_dev.settle import opened, started, until
from soundsync_tui.app import make_app
from soundsync_tui.loading import load_session
from soundsync_tui.widgets.infobar import InfoBar
from soundsync_tui.widgets.timeline import GUTTER, PLAYHEAD


async def test_keyset_alone_starts_a_new_track(demo):
    ks = demo.parent / "frog.keyset"
    services = load_session([str(ks), "--no-audio", "-fps", "24"])
    s = services.session
    assert s.lane_names == ["head", "foot"] and s.track.keytracks == []
    assert s.fps == 24 and s.dirty
    app = make_app(services)
    async with app.run_test(size=(100, 30)) as pilot:
        await started(pilot)
        await pilot.press("2", "ctrl+s")
        await pilot.pause()
    saved = (demo.parent / "frog-2.track").read_text()  # frog.track exists already
    assert saved.splitlines() == [
        "fps 24",
        "",
        "begin keytrack head",
        "\tevent 0 closed flat 1.0",
        "end",
    ]


async def test_sound_alone_starts_with_marks(demo):
    wav = demo.parent / "sound" / "frog.wav"
    services = load_session([str(wav), "--no-audio"])
    s = services.session
    assert s.lane_names == [] and s.lane == -1 and s.fps == 30
    app = make_app(services)
    async with app.run_test(size=(100, 30)) as pilot:
        await started(pilot)
        assert s.sound_frames > 60  # the sound was read
        await pilot.press("L", "m", "a", "ctrl+s")
        await pilot.pause()
    text = (wav.parent / "frog.track").read_text()
    assert text.splitlines() == [
        "sound frog.wav",
        "fps 30",
        "",
        "begin marktrack",
        "\tmark 10 a",
        "end",
    ]


async def test_fps_differs_asks_and_retimes(demo):
    services = load_session([str(demo), "--no-audio", "-fps", "30"])
    app = make_app(services)
    async with app.run_test(size=(120, 40)) as pilot:
        await started(pilot)
        assert app.screen.__class__.__name__ == "Choice"
        await pilot.click("#time")
        await pilot.pause()
        s = services.session
        assert s.fps == 30
        assert s.track.keytrack("head").frames[:3] == [0.0, 5.0, 11.0]  # 4 and 9 at 24 fps


async def test_ctrl_o_opens_another_file(demo, tmp_path):
    other = tmp_path / "other.track"
    other.write_text("fps 24\nbegin keytrack head\n\tevent 7 wide flat 1.0\nend\n")
    services = load_session([str(demo), "--no-audio"])
    app = make_app(services)
    async with app.run_test(size=(120, 40)) as pilot:
        await started(pilot)
        await pilot.press("ctrl+o")
        await pilot.pause()
        # an absolute path: its folder given, the name typed (a key costs ~0.1 s under load)
        app.screen.query_one("#path").value = f"{tmp_path}/"
        for ch in "other.track":
            await pilot.press(ch)
        assert app.screen.query_one("#path").value == str(other)
        await pilot.press("enter")
        await opened(pilot, instead_of=services)
        s = app.services.session
        assert s.track.path == str(other)
        assert s.track.keytrack("head").frames == [7.0]


def _screen_state(app):
    """What the editor shows: the info bar's line, the timeline's lines (as
    strips), and whether the side panel is hidden."""
    bar = app.screen.query_one(InfoBar)
    tl = app.screen.timeline
    lines = [tl.render_line(y) for y in range(len(tl.rows()))]
    return bar, bar.render_line(0), tl, lines


def _playhead_cells(strip):
    """The columns of ``strip`` drawn in the playhead's colours, and their text."""
    cols, text, x = [], "", 0
    for seg in strip:
        for ch in seg.text:
            if seg.style is not None and seg.style.bgcolor == PLAYHEAD.bgcolor:
                cols.append(x)
                text += ch
            x += 1
    return cols, text


def _assert_fits(app, width):
    """The bar and the lanes are no wider than the screen, the lanes are drawn
    at the width they are given, and the playhead shows on each lane's row."""
    assert app.size.width == width
    bar, bar_line, tl, lines = _screen_state(app)
    assert bar.region.x == 0 and bar.region.width == width
    assert bar_line.cell_length <= width
    assert 0 < tl.region.width <= width and tl.region.right <= width
    assert lines and {line.cell_length for line in lines} == {tl.region.width}
    for line in lines:
        cols, _ = _playhead_cells(line)
        assert cols and cols[0] >= GUTTER and cols == list(range(cols[0], cols[-1] + 1))
    return bar_line.text, tl, lines


async def test_tiny_and_resized_terminal(demo):
    services = load_session([str(demo), "--no-audio"])
    s = services.session
    app = make_app(services)
    head_before = list(s.track.keytrack("head").frames)
    async with app.run_test(size=(20, 6)) as pilot:
        await started(pilot)
        bar, _, _ = _assert_fits(app, 20)
        assert bar.startswith(" frog.track") and bar.endswith("…")  # cut, not wrapped
        assert app.screen.query_one("#side").has_class("-hidden")
        await pilot.press("l", "3", "plus", "minus", "j")
        await pilot.pause()
        # the keys did what they do at any size: next frame, key 3 of the head
        # lane inserted there, zoomed in and out, lane down to the foot
        assert (s.playhead, s.lane, s.lane_names[s.lane]) == (1, 1, "foot")
        assert s.track.keytrack("head").frames == sorted(head_before + [1.0])
        assert s.message == "insert wide at 1"
        bar, _, _ = _assert_fits(app, 20)
        assert bar == "insert wide at 1"  # the message has the whole (narrow) bar

        await pilot.resize_terminal(15, 4)
        await pilot.pause()
        bar, tl, lines = _assert_fits(app, 15)
        assert bar == "insert wide at…"
        assert tl.view.width == tl.region.width - GUTTER  # the view follows the width
        assert app.screen.query_one("#side").has_class("-hidden")

        await pilot.resize_terminal(200, 50)
        await pilot.pause()
        bar, tl, lines = _assert_fits(app, 200)
        # wide enough for the whole status: timecode and frame of the playhead
        assert "  00:00:00:01  frame 1  " in bar and bar.rstrip().endswith("│ insert wide at 1")
        assert not app.screen.query_one("#side").has_class("-hidden")
        assert tl.view.width == tl.region.width - GUTTER > 100
        # the playhead is on frame 1, where the head lane now has its new event
        # (drawn as a bar at the column its frame starts in)
        head = lines[[r.kind == "events" and r.lane == 0 for r in tl.rows()].index(True)]
        cols, text = _playhead_cells(head)
        assert text[0] == "┃" and head.text[cols[0] + 1 : cols[0] + 4] == "wid"
        assert tl.view.column_of(1) == cols[0] - GUTTER

        # the app still answers keys: up to the head lane, delete the new event
        await pilot.press("k", "x")
        await pilot.pause()
        assert s.track.keytrack("head").frames == head_before
        assert s.track.keytrack("foot") is not None
        bar, _, _ = _assert_fits(app, 200)
        assert bar.rstrip().endswith("│ " + s.message) and s.message


async def test_hostile_names_are_shown_literally(demo):
    track = demo
    text = track.read_text().replace("begin keytrack foot", "begin keytrack [b]x[/b]\x1b[31m")
    track.write_text(text)
    ks = demo.parent / "frog.keyset"
    ks.write_text(
        ks.read_text()
        .replace("begin keyset foot", "begin keyset [b]x[/b]\x1b[31m")
        .replace("end keyset foot", "end")
    )
    services = load_session([str(track), "--no-audio"])
    app = make_app(services)
    async with app.run_test(size=(160, 40)) as pilot:
        await started(pilot)
        tl = app.screen.timeline
        rows = "".join(tl.render_line(y).text for y in range(len(tl.rows())))
        assert "[b]x[/b]" in rows  # markup shown as text, not interpreted
        assert "\x1b" not in rows
        for y in range(len(tl.rows())):
            for seg in tl.render_line(y):
                assert "\x1b" not in seg.text


async def test_wide_and_combining_names_keep_the_columns(demo):
    ks = demo.parent / "frog.keyset"
    ks.write_text(
        ks.read_text().replace("key wide 20", "key 口笛 20").replace("key croak", "key e\u0301")
    )
    demo.write_text(
        demo.read_text().replace("wide smooth", "口笛 smooth").replace("croak flat", "e\u0301 flat")
    )
    services = load_session([str(demo), "--no-audio", "--no-images"])
    app = make_app(services)
    async with app.run_test(size=(100, 30)) as pilot:
        await started(pilot)
        tl = app.screen.timeline
        for y in range(len(tl.rows())):
            strip = tl.render_line(y)
            assert strip.cell_length == tl.size.width
        await pilot.press("3")  # insert the wide-named key
        assert services.session.track.keytrack("head").event_at(0).key == "口笛"


def test_verbose_names_what_was_found(demo):
    s = load_session([str(demo), "--no-audio", "-v"]).session
    assert "keyset " + str(demo.parent / "frog.keyset") in s.message
    assert "frog.wav" in s.message and f"project {demo.parent}" in s.message


async def test_reference_sequence_and_window_toggles(demo):
    services = load_session([str(demo), "--no-audio"])
    app = make_app(services)
    async with app.run_test(size=(200, 50)) as pilot:
        await started(pilot)
        await pilot.press("alt+f")
        await pilot.pause()
        for ch in "ref 1 10":
            await pilot.press(ch if ch != " " else "space")
        await pilot.press("enter")
        await pilot.pause()
        preview = app.screen.query_one("#preview")
        assert len(preview.reference) == 12  # ref.1 .. ref.12 in the demo's pix/
        assert "reference ref: 12 images from frame 10" in services.session.message
        await pilot.press("alt+2")
        assert preview.show_mixed is False
        await pilot.press("alt+2")
        assert preview.show_mixed is True


async def test_diagnostics_follow_edits_and_jump(demo):
    from soundsync_tui.widgets.diagnostics_panel import DiagnosticsPanel

    demo.write_text(demo.read_text().replace("event 30 croak flat 1.2", "event 30 grin flat 1.2"))
    services = load_session([str(demo), "--no-audio", "--no-images"])
    app = make_app(services)
    async with app.run_test(size=(120, 40)) as pilot:
        await started(pilot)
        panel = app.screen.query_one(DiagnosticsPanel)
        assert [d.code for d in panel.items] == ["unknown-key"]
        await pilot.press("2")  # an edit above it: line numbers below do not move (1 line changed)
        await pilot.press("k", "k", "tab")  # the mark lane, then back to head
        panel.post_message(DiagnosticsPanel.Jump(panel.items[0]))
        await pilot.pause()
        s = services.session
        assert s.playhead == 30 and s.lane_name() == "head"
        await pilot.press("x")  # delete the bad event
        await until(
            pilot, lambda: panel.items == [], lambda: f"the panel still shows {panel.items}"
        )


async def test_waveform_fits_the_width_after_the_side_panel_arrives(demo):
    """The palette is mounted after the first frame and narrows the lanes; the
    waveform's columns must follow (they once stayed at the old width)."""
    services = load_session([str(demo), "--no-audio"])
    app = make_app(services)
    async with app.run_test(size=(200, 50)) as pilot:
        await started(pilot)
        tl = app.screen.timeline

        def widths():
            return len(tl.wave_columns[0]), services.viewport.width, tl.time_width()

        def fitted():
            return tl.wave_status is None and len(set(widths())) == 1

        await until(pilot, fitted, lambda: f"the waveform's, view's, lanes' widths {widths()}")
        before = tl.time_width()
        await pilot.resize_terminal(160, 50)
        await until(pilot, lambda: tl.time_width() < before, "the resize narrows the lanes")
        await until(pilot, fitted, lambda: f"after the resize: widths {widths()}")
