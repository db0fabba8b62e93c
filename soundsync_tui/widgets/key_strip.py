"""Keys drawn as text, each clickable as the palette's keys are: the narrow
layout's strip under the lanes (``screens.layout.strip_lines``) and the side
panel's key list without images (``screens.side.key_list``)."""

from __future__ import annotations

from textual import events
from textual.widgets import Static


class KeyStrip(Static):
    """Shows the strip's text; a click on a key posts the palette's
    ``KeyChosen`` (the editor inserts the key at the playhead on its lane)."""

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, markup=False, **kwargs)
        self.hits: list[tuple[int, int, int, str, str]] = []
        """``(row, first cell, end cell, keyset, key)`` of each key shown."""

    def show(self, text, hits: list[tuple[int, int, int, str, str]]) -> None:
        self.hits = hits
        self.update(text)

    def key_at(self, x: int, y: int) -> tuple[str, str] | None:
        for row, a, b, keyset, key in self.hits:
            if row == y and a <= x < b:
                return keyset, key
        return None

    def on_click(self, event: events.Click) -> None:
        hit = self.key_at(event.x, event.y)
        if hit is not None:
            from .palette import KeyPalette

            self.post_message(KeyPalette.KeyChosen(*hit))
