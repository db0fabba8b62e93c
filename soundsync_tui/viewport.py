"""The visible span of the timeline: first frame and frames per column.

Zoom as in SoundSync: on open the whole sound fits the width; zoom in fits
the selection, or magnifies by 50% without one; zoom out doubles the visible
span until everything shows.  No Textual import.
"""

from __future__ import annotations

import math

MIN_FPC = 1 / 16  # sixteen columns per frame at the most
FIT_MIN_FPC = 0.25  # fitting the whole shows at most four columns per frame


class Viewport:
    def __init__(self, width: int = 80, length: int = 1):
        self.width = max(1, width)
        self.length = max(1, length)
        self.first = 0.0
        self.fpc = 1.0
        self.version = 0
        # the whole is shown (fitted): a new width or length fits it again; any
        # zoom, pan or fit to a part clears it.  A flag, not a comparison of
        # fpc with the whole's, so the order of the first resize and the
        # sound's length does not matter
        self.whole = True
        self.fit_all()

    # -- geometry ----------------------------------------------------------
    @property
    def span(self) -> float:
        return self.width * self.fpc

    @property
    def last(self) -> float:
        return self.first + self.span

    def column_of(self, frame: float) -> int | None:
        col = math.floor((frame - self.first) / self.fpc + 1e-9)
        return col if 0 <= col < self.width else None

    def frame_at(self, column: int) -> int:
        """The frame a click on ``column`` means: the first frame that starts in
        it (where the drawing puts that frame's events), else the one covering it."""
        a = self.first + column * self.fpc
        start = math.ceil(a - 1e-9)
        if start < a + self.fpc - 1e-9:
            return int(start)
        return int(math.floor(a + 1e-9))

    def column_frames(self, column: int) -> tuple[float, float]:
        a = self.first + column * self.fpc
        return a, a + self.fpc

    def visible_frames(self) -> tuple[int, int]:
        """First and last whole frame shown."""
        return int(math.floor(self.first)), int(math.ceil(self.last)) - 1

    def whole_fpc(self) -> float:
        return max(self.length / self.width, FIT_MIN_FPC)

    def describe(self) -> str:
        if self.fpc >= 1:
            return f"{self.fpc:.3g} fr/col"
        return f"{1 / self.fpc:.3g} col/fr"

    # -- changes -----------------------------------------------------------------
    def _changed(self) -> None:
        self.version += 1

    def resize(self, width: int, length: int | None = None) -> None:
        whole = self.whole
        self.width = max(1, width)
        if length is not None:
            self.length = max(1, length)
        if whole:
            self.fit_all()
        else:
            self._clamp()
        self._changed()

    def set_length(self, length: int) -> None:
        if max(1, length) == self.length:
            return
        self.length = max(1, length)
        if self.whole:
            self.fit_all()
        else:
            self._clamp()
        self._changed()

    def fit_all(self) -> None:
        self.whole = True
        self.fpc = self.whole_fpc()
        self.first = 0.0
        self._changed()

    def fit(self, a: float, b: float) -> None:
        """Show frames ``a`` to ``b`` (inclusive) across the width."""
        a, b = min(a, b), max(a, b) + 1
        self.fpc = max((b - a) / self.width, MIN_FPC)
        self.first = a
        self.whole = False
        self._clamp()
        self._changed()

    def zoom_in(self, around: float, selection: tuple[int, int] | None = None) -> None:
        if selection is not None and selection[1] > selection[0]:
            self.fit(*selection)
            return
        self._zoom(self.fpc / 1.5, around)

    def zoom_out(self, around: float) -> None:
        if self.fpc * 2 >= self.whole_fpc() - 1e-9:
            self.fit_all()
            return
        self._zoom(self.fpc * 2, around)

    def _zoom(self, fpc: float, around: float) -> None:
        col = (around - self.first) / self.fpc
        if not 0 <= col < self.width:
            col = self.width / 2
        self.fpc = max(MIN_FPC, fpc)
        self.first = around - col * self.fpc
        self.whole = False
        self._clamp()
        self._changed()

    def pan(self, columns: float) -> None:
        if self.fpc >= self.whole_fpc() - 1e-9:
            return  # everything shows: nothing to pan to
        self.whole = False
        self.first += columns * self.fpc
        self._clamp()
        self._changed()

    def follow(self, frame: float) -> bool:
        """Pan so that ``frame`` is visible; True when the view moved."""
        if self.first <= frame < self.last - self.fpc * 0.001 and self.column_of(frame) is not None:
            return False
        if frame < self.first:
            self.first = frame - self.span * 0.25
        else:
            self.first = frame - self.span * 0.75
        self._clamp()
        self._changed()
        return True

    def _clamp(self) -> None:
        if self.fpc >= self.whole_fpc() - 1e-9:
            self.first = 0.0
            return
        if self.first + self.span > self.length:
            self.first = self.length - self.span
        if self.first < 0:
            self.first = 0.0
        # whole frames at column 0 keep the drawing steady
        if self.fpc >= 1:
            self.first = float(math.floor(self.first))
        else:
            self.first = math.floor(self.first / self.fpc) * self.fpc
