"""--ascii is complete (#12, 5): every screen and dialog, drawn in ASCII mode,
puts nothing but ASCII in any cell of the screen (borders, scrollbars, the
footer, the problems box, the command palette included)."""

from __future__ import annotations

import pytest

from soundsync_dev.settle import started
from tests.editor.conftest import make


def _not_ascii(app) -> list[str]:
    """Each cell of the whole screen as it would be written that is not ASCII,
    with its row."""
    update = app.screen._compositor.render_update(full=True, screen_stack=app._background_screens)
    out = []
    for y, strip in enumerate(update.strips):
        line = "".join(seg.text for seg in strip)
        bad = sorted({ch for ch in line if not ch.isascii()})
        if bad:
            out.append(f"{y}: {''.join(bad)!r} in {line!r}")
    return out


# (what, keys pressed in the editor to get there, the screen's class name)
WALK = [
    ("editor", [], "EditorScreen"),
    ("help", ["question_mark"], "HelpScreen"),
    ("help scrolled", ["question_mark", "end"], "HelpScreen"),
    ("go to", ["g"], "TextPrompt"),
    ("key chooser", ["i"], "KeyChooser"),
    ("event dialog", ["e"], "EventDialog"),
    ("mark prompt", ["m"], "EditorScreen"),
    ("unsaved quit", ["2", "q"], "Choice"),
    ("file picker", ["ctrl+o"], "FilePicker"),
    ("command palette", ["ctrl+p"], "CommandPalette"),
    ("recognizer", ["R"], "RecognizeScreen"),
    ("reference", ["alt+f"], "TextPrompt"),
    ("selection", ["v", "L", "v", "o", "r"], "EditorScreen"),
]


async def _back_to_the_editor(pilot) -> None:
    """Escape out of the screen the walk reached (dialogs, prompts in the bar)."""
    app = pilot.app
    for _ in range(4):
        await pilot.press("escape")
        await started(pilot)
        if type(app.screen).__name__ == "EditorScreen" and len(app.screen_stack) == 1:
            return
    raise AssertionError(f"escape does not leave {type(app.screen).__name__}")


@pytest.mark.parametrize("size", [(80, 24), (120, 40)])
async def test_every_screen_is_ascii(demo, size):
    """One editor walks to each screen and escapes back (one start a size:
    every start of the editor costs a second under load)."""
    problems = []
    app, _ = make(demo, "--ascii")
    async with app.run_test(size=size) as pilot:
        await started(pilot)
        for what, keys, screen in WALK:
            for key in keys:
                await pilot.press(key)
                await started(pilot)
            assert type(app.screen).__name__ == screen, what
            problems += [f"{what}: {p}" for p in _not_ascii(app)]
            await _back_to_the_editor(pilot)
    assert not problems, "\n".join(problems)


async def test_the_problems_panel_and_the_fps_question_are_ascii(demo):
    text = demo.read_text().replace("event 9 closed", "event 9 nosuchkey")
    demo.write_text(text)
    app, _ = make(demo, "--ascii", "-fps", "25")
    async with app.run_test(size=(100, 34)) as pilot:
        await started(pilot)
        assert type(app.screen).__name__ == "Choice"  # the -fps question
        problems = _not_ascii(app)
        await pilot.press("escape")
        await started(pilot)
        problems += _not_ascii(app)
    assert not problems, "\n".join(problems)
