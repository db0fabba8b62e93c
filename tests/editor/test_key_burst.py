"""Keys typed in one burst (a stalled SSH connection delivers them together) reach
what they were typed for: the keys after one that opens a dialog go into the
dialog, the keys after the Enter or Escape that closes it go to the editor
(soundsync_tui/key_order.py).  Before, the digits of ``g 1 2 Enter`` were lost
and the ``l`` after Enter went into the closing dialog."""

from __future__ import annotations

import re

import pytest
from textual import events

from soundsync_dev.settle import started, until
from soundsync_dev.tmux_pane import Pane, wait
from tests.editor.conftest import make


def burst(app, keys: list[str]) -> None:
    """Every key in the app's queue before any is handled, as a terminal read of
    several keys at once gives them."""
    named = {"enter": "\r", "escape": "\x1b"}
    for k in keys:
        app.post_message(events.Key(k, named.get(k, k if len(k) == 1 else None)))


def where(app, s) -> str:
    return f"frame {s.playhead}, screens {app.screen_stack}, message {s.message!r}"


@pytest.mark.parametrize(
    ("keys", "frame"),
    [
        (["g", "1", "2", "enter", "l", "l"], 14),  # into the dialog, then to the editor
        (["g", "3", "0", "escape", "l"], 1),  # cancelled: the l moves from frame 0
        (["l", "g", "2", "0", "enter", "h", "g", "5", "enter", "l"], 6),  # two dialogs
    ],
)
async def test_a_burst_of_keys_reaches_the_dialog_and_then_the_editor(demo, keys, frame):
    app, services = make(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        await started(pilot)
        s = services.session
        burst(app, keys)
        await until(
            pilot,
            lambda: s.playhead == frame and len(app.screen_stack) == 1,
            lambda: where(app, s),
            timeout=10,
        )
        await pilot.pause(0.1)
        assert s.playhead == frame and len(app.screen_stack) == 1, where(app, s)
        assert app.key_order.timeouts == 0 and not app.key_order.waiting


@pytest.mark.usefixtures("tmux")  # tests/conftest.py: fails under CI without it
def test_a_burst_typed_in_a_real_terminal(demo):
    """One send-keys call writes every key to the pty at once."""
    with Pane(demo.parent, ["frog.track", "--no-audio"]) as pane:

        def at(frame: int) -> bool:
            # the information bar's "frame N" (the palette shows "frame 40" too)
            lines = pane.lines()
            return bool(lines) and re.search(rf"\bframe {frame}\b", lines[0]) is not None

        assert wait(lambda: at(0) and "head" in pane.screen()), pane.screen()
        pane.keys("g", "1", "2", "Enter", "l", "l")
        assert wait(lambda: at(14), timeout=10), pane.screen()
        pane.keys("g", "3", "Enter", "l")
        assert wait(lambda: at(4), timeout=10), pane.screen()
        # g, a bracketed paste of "20" and Enter written to the pty at once: the paste
        # goes into the dialog g opens (before, to the timeline: the field stayed empty)
        pane.keys("g\x1b[200~20\x1b[201~\r", literal=True)
        assert wait(lambda: at(20), timeout=10), pane.screen()


async def test_a_paste_in_a_burst_waits_for_the_dialog_its_keys_open(demo):
    """A bracketed paste comes as one event among the keys: ``g``, the pasted
    "12", Enter puts the frame number into the go-to dialog, not into the
    timeline before the dialog is open; the ``l`` after it moves the editor."""
    app, services = make(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        await started(pilot)
        s = services.session
        app.post_message(events.Key("g", "g"))
        app.post_message(events.Paste("12"))
        burst(app, ["enter", "l"])
        await until(
            pilot,
            lambda: s.playhead == 13 and len(app.screen_stack) == 1,
            lambda: where(app, s),
            timeout=10,
        )
        await pilot.pause(0.1)
        assert s.playhead == 13 and len(app.screen_stack) == 1, where(app, s)
        assert app.key_order.timeouts == 0 and not app.key_order.waiting


def mouse(app, kind, x: int, y: int, button: int = 1) -> None:
    """A mouse event at screen cell ``x, y`` in the app's queue, as the terminal
    driver posts one."""
    app.post_message(kind(None, x, y, 0, 0, button, False, False, False, x, y))


def timeline_cell(app, frame: int) -> tuple[int, int]:
    """The screen cell of ``frame``'s column on the timeline's first lane row."""
    from soundsync_tui.widgets.timeline import GUTTER, Timeline

    timeline = app.screen.query_one(Timeline)
    col = timeline.view.column_of(frame)
    row = next(y for y, kind in enumerate(timeline.rows()) if kind.lane is not None)
    return timeline.region.x + GUTTER + col, timeline.region.y + row


async def test_a_click_in_a_burst_comes_after_the_keys_typed_before_it(demo):
    """``l l l``, a click on a frame, ``l``: the click moves the playhead after the
    three keys have moved it, and the last ``l`` moves on from the clicked frame.
    Before, the click overtook the held keys: they moved on from it."""
    app, services = make(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        await started(pilot)
        s = services.session
        x, y = timeline_cell(app, 30)
        mouse(app, events.MouseDown, x, y)
        mouse(app, events.MouseUp, x, y)
        await until(pilot, lambda: s.playhead >= 29, lambda: where(app, s), timeout=10)
        clicked = s.playhead  # the frame that column is
        burst(app, ["h"] * 5)
        await until(pilot, lambda: s.playhead == clicked - 5, lambda: where(app, s), timeout=10)
        burst(app, ["l", "l", "l"])
        mouse(app, events.MouseDown, x, y)
        mouse(app, events.MouseUp, x, y)
        burst(app, ["l"])
        await pilot.pause(0.5)
        await until(pilot, lambda: not app.key_order.waiting, lambda: where(app, s), timeout=10)
        await pilot.pause(0.1)
        assert s.playhead == clicked + 1, where(app, s)
        assert app.key_order.timeouts == 0


@pytest.mark.usefixtures("tmux")
def test_a_click_typed_among_keys_in_a_real_terminal(demo):
    """Keys and an SGR mouse click written to the pty at once: the click lands
    after the keys before it, and the key after it moves on from the clicked frame."""
    with Pane(demo.parent, ["frog.track", "--no-audio"]) as pane:

        def frame() -> int | None:
            lines = pane.lines()
            found = re.search(r"\bframe (\d+)\b", lines[0]) if lines else None
            return int(found.group(1)) if found else None

        assert wait(lambda: frame() == 0 and "head" in pane.screen()), pane.screen()
        shown = [""]

        def settled() -> bool:  # the sound read, the palette beside the lanes: laid out
            before, shown[0] = shown[0], pane.screen()
            return before == shown[0] and "croak" in before and "reading" not in before

        assert wait(settled), pane.screen()
        row = next(i for i, line in enumerate(pane.lines()) if line.startswith("head "))
        click = f"\x1b[<0;41;{row + 1}M\x1b[<0;41;{row + 1}m"  # press, release (1-based)
        pane.keys(click, literal=True)
        assert wait(lambda: (frame() or 0) > 10), pane.screen()
        clicked = frame()
        pane.keys("h", "h", "h", "h", "h")
        assert wait(lambda: frame() == clicked - 5), pane.screen()
        pane.keys("lll" + click + "l", literal=True)
        assert wait(lambda: frame() == clicked + 1, timeout=10), (clicked, pane.screen())


async def test_a_drag_in_a_burst_keeps_its_moves_after_its_press(demo):
    """``l l``, a drag over the lane from one frame to another, ``l``: the drag
    selects its frames (its moves are held behind its press, not handed out
    before it) and the ``l`` moves on from where it ended."""
    app, services = make(demo)
    async with app.run_test(size=(120, 40)) as pilot:
        await started(pilot)
        s = services.session
        (x0, y), (x1, _) = timeline_cell(app, 20), timeline_cell(app, 40)
        burst(app, ["l", "l"])
        mouse(app, events.MouseDown, x0, y)
        for x in range(x0 + 1, x1 + 1):
            mouse(app, events.MouseMove, x, y)
        mouse(app, events.MouseUp, x1, y)
        burst(app, ["l"])
        await until(
            pilot,
            lambda: s.selection is not None and not app.key_order.waiting,
            lambda: f"{where(app, s)}, selection {s.selection}",
            timeout=10,
        )
        await pilot.pause(0.2)
        start, end = s.selection.normalized()
        assert 19 <= start <= 21 and 39 <= end <= 41, s.selection
        assert s.playhead == s.selection.end + 1, where(app, s)
        assert app.key_order.timeouts == 0
