"""Snapshots of the palette and the preview on the demo frog project.

SVGs live in tests/snapshots/images/ (see conftest.py); update with
``python -m pytest tests/images/test_img_snapshots.py --snapshot-update`` and
look at them (``rsvg-convert``) before accepting.
"""

from __future__ import annotations

from textual.app import App

from soundsync_tui.images.demo_art import DEMO_PIX
from soundsync_tui.images.load import ThumbnailCache
from soundsync_tui.model import Project, load_keyset, load_track
from soundsync_tui.widgets.palette import KeyPalette
from soundsync_tui.widgets.preview import PosePreview, dominant_keys

DEMO = DEMO_PIX.parent
# the demo's earlier hand-made track: the frames and poses these tests show
CLASSIC_TRACK = DEMO.parents[2] / "tests" / "editor" / "classic_frog.track"


class DemoApp(App):
    """The palette over the preview, for the demo frog at one frame."""

    CSS = "KeyPalette { height: 26; }"

    def __init__(self, frame: float):
        super().__init__()
        self.frame = frame
        self.kf = load_keyset(DEMO / "frog.keyset")
        self.track = load_track(CLASSIC_TRACK)
        self.project = Project(DEMO)

    def compose(self):
        cache = ThumbnailCache()
        yield KeyPalette(self.kf, self.project, "head", cache=cache)
        yield PosePreview(
            self.kf,
            self.project,
            self.track,
            current_keyset="head",
            image_size=(16, 8),
            cache=cache,
        )


def _at(frame):
    async def run_before(pilot):
        app = pilot.app
        await app.workers.wait_for_complete()
        preview = app.query_one(PosePreview)
        preview.set_reference("ref", 1, start=10)
        preview.show_frame(frame)
        app.query_one(KeyPalette).set_active(dominant_keys(app.kf, app.track, frame))
        await pilot.pause(0.1)
        # the thumbnails and the Mixed blend are made in a worker: wait for it
        await app.workers.wait_for_complete()
        await pilot.pause()

    return run_before


class TestPaletteAndPreview:
    """Palette: head keys 1-5 then foot; the keys active at the frame framed in
    orange.  Preview: Keyset (head, foot), Mixed and Reference windows."""

    def test_frame_16_5(self, snap_compare):
        # head: wide (closed->wide->open2), foot: stomp; reference ref.7
        assert snap_compare(DemoApp(16.5), terminal_size=(96, 42), run_before=_at(16.5))

    def test_frame_30(self, snap_compare):
        # head: croak, foot: lift; no reference frame at 30 (ref.1..12 at 10..21)
        assert snap_compare(DemoApp(30), terminal_size=(96, 42), run_before=_at(30))
