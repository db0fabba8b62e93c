"""The problems panel rebuilds its list only when the problems change (the
files are re-checked after each pause of the keys; on a long track the same
hundred problems were rebuilt each time, and the highlight went back to the top)."""

from __future__ import annotations

from textual.app import App

from soundsync_tui.model.diagnostics import Diagnostic
from soundsync_tui.widgets.diagnostics_panel import DiagnosticsPanel


def _problems(n: int) -> list[Diagnostic]:
    return [Diagnostic("a.track", i + 1, 1, "warning", "W1", f"problem {i}") for i in range(n)]


async def test_the_same_problems_leave_the_list_as_it_is():
    class One(App):
        def compose(self):
            yield DiagnosticsPanel(id="diagnostics")

    app = One()
    async with app.run_test() as pilot:
        panel = app.query_one(DiagnosticsPanel)
        panel.show([])
        assert panel.option_count == 1 and panel.has_class("-empty")  # "no problems"
        panel.show([])
        assert panel.option_count == 1
        panel.show(_problems(3))
        panel.highlighted = 2
        first = panel.get_option_at_index(0)
        panel.show(_problems(3))  # equal problems, other objects
        await pilot.pause()
        assert panel.highlighted == 2 and panel.get_option_at_index(0) is first
        panel.show(_problems(2))
        assert panel.option_count == 2 and panel.items == _problems(2)
        panel.show([])
        assert panel.option_count == 1 and panel.has_class("-empty") and panel.items == []
