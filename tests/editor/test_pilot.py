"""Drive the editor with key presses and check the document and the saved bytes."""

from soundsync_dev.settle import started
from tests.editor.conftest import make


async def test_insert_move_save_changes_one_line(demo):
    before = demo.read_text().splitlines()
    app, services = make(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        s = services.session
        assert s.playhead == 0 and s.lane_name() == "head"
        await pilot.press("right", "right", "l")  # frame 3
        assert s.playhead == 3
        await pilot.press("3")  # insert the 3rd key of head (wide) at frame 3
        kt = s.track.keytrack("head")
        assert kt.event_at(3).key == "wide"
        await pilot.press("ctrl+s")
        await pilot.pause()
    after = demo.read_text().splitlines()
    added = [line for line in after if line not in before]
    assert len(after) == len(before) + 1
    assert [a.strip() for a in added] == ["event 3 wide flat 1.0"]
    # written in its neighbours' style (the classic track indents with 8 spaces),
    # in frame order after the head lane's event 0 and before its event 4
    i = after.index(added[0])
    assert after[i - 1 : i + 2] == [
        "        event 0 closed flat 1.0",
        "        event 3 wide flat 1.0",
        "        event 4 open flat 1.0",
    ]


async def test_move_smooth_value_delete_undo_redo(demo):
    original = demo.read_bytes()
    app, services = make(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        s = services.session
        kt = s.track.keytrack("head")
        await pilot.press("w")  # next event: frame 4
        assert s.playhead == 4
        await pilot.press("greater_than_sign")  # move it to 5
        assert kt.event_at(5) is not None and kt.event_at(4) is None
        assert s.playhead == 5
        await pilot.press("t")  # flat -> linear
        assert kt.event_at(5).smooth == "linear"
        await pilot.press("left_square_bracket")  # value 1.0 -> 0.9
        assert abs(kt.event_at(5).value - 0.9) < 1e-9
        await pilot.press("x")
        assert kt.event_at(5) is None
        for _ in range(4):
            await pilot.press("u")
        assert kt.event_at(4) is not None and kt.event_at(5) is None
        await pilot.press("ctrl+s")
        await pilot.pause()
        assert demo.read_bytes() == original
        await pilot.press("ctrl+y", "ctrl+r")
        assert kt.event_at(5).smooth == "linear"


async def test_lanes_selection_and_range_delete(demo):
    app, services = make(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        s = services.session
        await pilot.press("j")
        assert s.lane_name() == "foot"
        await pilot.press("k", "k")
        assert s.lane == -1  # the mark lane
        await pilot.press("tab")
        assert s.lane_name() == "head"
        await pilot.press("v", "L", "L", "v")  # select 0..20
        assert s.selection.normalized() == (0, 20)
        await pilot.press("delete")
        kt = s.track.keytrack("head")
        assert kt.events_between(0, 20) == []
        assert kt.event_at(30) is not None
        await pilot.press("escape")
        assert s.selection is None


async def test_marks_and_goto(demo):
    app, services = make(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        s = services.session
        await pilot.press("g")
        await pilot.pause()
        for ch in "00:00:00:20":
            await pilot.press(ch)
        await pilot.press("enter")
        await pilot.pause()
        assert s.playhead == 20
        await pilot.press("k")  # mark lane
        await pilot.press("m", "z")
        assert [m.char for m in s.track.marks_at(20)] == ["z"]
        await pilot.press("x")
        assert s.track.marks_at(20) == []


async def test_copy_paste(demo):
    app, services = make(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        s = services.session
        await pilot.press("v", "right", "right", "right", "right", "v")  # 0..4
        await pilot.press("ctrl+c")
        await pilot.press("escape")
        await pilot.press("end")
        end = s.playhead
        await pilot.press("ctrl+v")
        kt = s.track.keytrack("head")
        assert kt.event_at(end).key == "closed"
        assert kt.event_at(end + 4).key == "open"


async def test_quit_asks_when_unsaved(demo):
    original = demo.read_bytes()
    app, services = make(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press("2")
        await pilot.press("q")
        await pilot.pause()
        assert app.screen.__class__.__name__ == "Choice"
        await pilot.click("#discard")
        await pilot.pause()
    assert demo.read_bytes() == original


async def test_zoom(demo):
    app, services = make(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        await started(pilot)  # the sound sets the length, the view fits it
        v = services.viewport
        whole = v.fpc
        await pilot.press("plus")
        assert v.fpc < whole
        await pilot.press("minus", "minus")
        assert v.fpc == whole
        await pilot.press("v", "L", "L", "L", "v", "plus")  # fit the selection 0..30
        assert v.first == 0 and abs(v.span - 31) < 1e-6
        await pilot.press("equals_sign")
        assert v.fpc == whole


async def test_bell_on_insert_with_a(demo):
    app, services = make(demo, "-a")
    async with app.run_test(size=(120, 40)) as pilot:
        await pilot.press("1")
        assert services.session.bells == 1
        await pilot.press("x")
        assert services.session.bells == 2
