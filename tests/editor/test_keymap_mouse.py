"""The user's keymap file remaps bindings by id; the mouse sets the playhead and
lane, drags select, and the wheel pans and zooms."""

from soundsync_dev.settle import started
from soundsync_tui.app import make_app
from soundsync_tui.loading import load_session
from soundsync_tui.screens.keymap import KEYMAP, load_user_keymap
from soundsync_tui.widgets.timeline import GUTTER


def test_keymap_file_problems_are_reported(tmp_path):
    path = tmp_path / "keymap.toml"
    path.write_text('[keys]\n"frame.next" = "n"\n"no.such" = "z"\n"edit.delete" = 3\n')
    keymap, problems = load_user_keymap(path)
    assert keymap == {"frame.next": "n"}
    assert any("no.such" in p for p in problems) and any("edit.delete" in p for p in problems)
    path.write_text("[keys\n")
    assert load_user_keymap(path)[1]  # a TOML error is a problem, not a crash
    ids = [ident for *_, ident in KEYMAP]
    assert len(ids) == len(set(ids))


async def test_remapped_key_moves_the_playhead(demo, tmp_path, monkeypatch):
    config = tmp_path / "config" / "soundsync-tui"
    config.mkdir(parents=True)
    (config / "keymap.toml").write_text('[keys]\n"frame.next" = "n"\n')
    services = load_session([str(demo), "--no-audio"])
    app = make_app(services)
    async with app.run_test(size=(120, 40)) as pilot:
        await started(pilot)
        await pilot.press("n", "n")
        assert services.session.playhead == 2
        await pilot.press("l")  # no longer bound to frame.next
        assert services.session.playhead == 2


async def test_click_drag_and_wheel(demo):
    services = load_session([str(demo), "--no-audio", "--no-images"])
    app = make_app(services)
    async with app.run_test(size=(120, 40)) as pilot:
        await started(pilot)
        s, v = services.session, services.viewport
        tl = app.screen.timeline
        rows = tl.rows()
        foot_y = next(i for i, r in enumerate(rows) if r.kind == "events" and r.lane == 1)
        col = v.column_of(20)
        await pilot.click(tl, offset=(GUTTER + col, foot_y))
        assert s.playhead == 20 and s.lane_name() == "foot"
        await pilot.mouse_down(tl, offset=(GUTTER + v.column_of(10), foot_y))
        await pilot.hover(tl, offset=(GUTTER + v.column_of(30), foot_y))
        await pilot.mouse_up(tl, offset=(GUTTER + v.column_of(30), foot_y))
        await pilot.pause()
        assert s.selection is not None and s.selection.normalized() == (10, 30)
        whole = v.fpc
        await pilot.press("plus", "plus")
        first = v.first
        tl.post_message(tl.Wheel(1, False, 0))
        await pilot.pause()
        assert v.first > first
        tl.post_message(tl.Wheel(1, True, 0))
        await pilot.pause()
        assert whole >= v.fpc > 0


async def test_a_click_on_a_palette_key_inserts_it_on_its_keysets_lane(demo):
    """The palette's keys are clicked as their number keys are pressed: the key
    goes in at the playhead, on the lane of the keyset it belongs to (which
    becomes the current lane), and undo takes the change back.  Before, a click on the
    palette did nothing."""
    services = load_session([str(demo), "--no-audio"])
    app = make_app(services)
    async with app.run_test(size=(120, 40)) as pilot:
        await started(pilot)
        s = services.session
        await pilot.press("g", "1", "2", "enter")
        await pilot.pause()
        assert s.playhead == 12 and s.lane_name() == "head"

        def foot_at_12() -> list[str]:
            return [e.key for e in s.track.keytrack("foot").events_between(12, 12)]

        assert foot_at_12() == ["stomp"]  # the demo's: the click replaces its key
        palette = app.screen.query_one("#palette")
        await pilot.click(palette.tiles[("foot", "lift")])
        await pilot.pause()
        assert foot_at_12() == ["lift"]
        assert s.lane_name() == "foot" and palette.current_keyset == "foot"
        await pilot.press("u")
        await pilot.pause()
        assert foot_at_12() == ["stomp"]
        await pilot.click(app.screen.query_one("#palette").tiles[("head", "wide")])
        await pilot.pause()
        assert [e.key for e in s.track.keytrack("head").events_between(12, 12)] == ["wide"]
        assert s.lane_name() == "head"


async def test_a_click_on_a_key_in_the_narrow_layouts_strip_inserts_it(demo):
    """At 80x24 the keys are a strip of names under the lanes, not a palette of
    images; a click on one inserts it as a click on the palette does, and a
    click between the keys inserts nothing."""
    services = load_session([str(demo), "--no-audio"])
    app = make_app(services)
    async with app.run_test(size=(80, 24)) as pilot:
        await started(pilot)
        s = services.session
        await pilot.press("g", "3", "enter")
        await pilot.pause()
        strip = app.screen.query_one("#keystrip")
        assert strip.region.width > 0 and strip.hits, strip.hits
        version = s.version
        await pilot.click(strip, offset=(0, 0))  # the lane's name: no key
        await pilot.pause()
        assert s.version == version
        row, a, b, keyset, key = next(h for h in strip.hits if h[3] == "head" and h[4] == "wide")
        await pilot.click(strip, offset=((a + b) // 2, row))
        await pilot.pause()
        assert [e.key for e in s.track.keytrack("head").events_between(3, 3)] == ["wide"]
        line = "".join(seg.text for seg in strip.render_line(row))
        assert "wide" in line[a:b], (line, a, b)


async def test_without_images_the_key_list_follows_the_lane_and_is_clickable(demo):
    """The side panel's key list (``--no-images``) shows the current lane's
    keys: after a move to the foot lane it lists foot's, which ``1`` inserts
    (before, it kept listing head's "1 open" while ``1`` inserted "stomp"); a
    click on a listed key inserts it."""
    services = load_session([str(demo), "--no-audio", "--no-images"])
    app = make_app(services)
    async with app.run_test(size=(120, 40)) as pilot:
        await started(pilot)
        s = services.session

        def listed() -> list[str]:
            keys = app.screen.query_one("#keys")
            return [str(keys.render_line(y).text).strip() for y in range(2)]

        assert listed() == ["1 open", "2 closed"]
        await pilot.press("j")
        await pilot.pause()
        assert s.lane_name() == "foot" and listed() == ["1 stomp", "2 lift"]
        await pilot.press("g", "3", "0", "enter", "1")
        await pilot.pause()
        assert [e.key for e in s.track.keytrack("foot").events_between(30, 30)] == ["stomp"]
        await pilot.click(app.screen.query_one("#keys"), offset=(2, 1))  # "2 lift"
        await pilot.pause()
        assert [e.key for e in s.track.keytrack("foot").events_between(30, 30)] == ["lift"]
