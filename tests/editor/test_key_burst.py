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
