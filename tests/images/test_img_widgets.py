"""The palette and preview widgets on the demo frog project and on hostile keysets."""

from __future__ import annotations

import asyncio
import functools
import threading
from pathlib import Path

import numpy as np
import pytest
from textual.app import App

from soundsync_dev.settle import until
from soundsync_tui.images import blend as blend_mod
from soundsync_tui.images.demo_art import DEMO_PIX
from soundsync_tui.images.load import ThumbnailCache, placeholder
from soundsync_tui.model import (
    Project,
    load_keyset,
    load_track,
    parse_keyset,
    parse_track,
    weights_at,
)
from soundsync_tui.widgets import preview as preview_mod
from soundsync_tui.widgets.palette import KeyPalette, KeyTile
from soundsync_tui.widgets.preview import ImageView, PosePreview, dominant_keys

DEMO = DEMO_PIX.parent
# the demo's earlier hand-made track: the frames and poses these tests show
CLASSIC_TRACK = DEMO.parents[2] / "tests" / "editor" / "classic_frog.track"


def demo_files():
    return load_keyset(DEMO / "frog.keyset"), load_track(CLASSIC_TRACK), Project(DEMO)


class PaletteApp(App):
    def __init__(self, kf, project, current="head", **kw):
        super().__init__()
        self.args = (kf, project, current)
        self.kw = kw

    def compose(self):
        yield KeyPalette(*self.args, cache=ThumbnailCache(), **self.kw)


class PreviewApp(App):
    def __init__(self, kf, track, project, **kw):
        super().__init__()
        self.args = (kf, project, track)
        self.kw = kw

    def compose(self):
        yield PosePreview(*self.args, cache=ThumbnailCache(), **self.kw)


def run(coro_fn):
    """Run an async test body (no async plugin is assumed)."""

    @functools.wraps(coro_fn)
    def wrapper(*args, **kwargs):
        return asyncio.run(coro_fn(*args, **kwargs))

    return wrapper


async def settle(pilot):
    await pilot.app.workers.wait_for_complete()
    await pilot.pause()


@run
async def test_palette_lists_every_key_current_keyset_first_numbered():
    kf, _, project = demo_files()
    app = PaletteApp(kf, project, "foot")
    async with app.run_test(size=(100, 40)) as pilot:
        await settle(pilot)
        pal = app.query_one(KeyPalette)
        tiles = list(app.query(KeyTile))
        order = [(t.entry.keyset, t.entry.key, t.entry.number) for t in tiles]
        assert order == [
            ("foot", "stomp", 1),
            ("foot", "lift", 2),
            ("head", "open", None),
            ("head", "closed", None),
            ("head", "wide", None),
            ("head", "open2", None),
            ("head", "croak", None),
        ]
        assert all(t.thumbnail is not None and t.thumbnail.error is None for t in tiles)
        assert tiles[0].entry.position == "frame 60"
        assert pal.loads_started == 7
        pal.current_keyset = "head"
        await pilot.pause()
        assert pal.loads_started == 0  # re-ordered from the cache, nothing to load
        assert all(t.thumbnail is not None for t in app.query(KeyTile))
        order = [(t.entry.keyset, t.entry.number) for t in app.query(KeyTile)]
        assert order[:5] == [("head", 1), ("head", 2), ("head", 3), ("head", 4), ("head", 5)]
        assert order[5:] == [("foot", None), ("foot", None)]


@run
async def test_palette_highlight_follows_the_playhead():
    kf, track, project = demo_files()
    app = PaletteApp(kf, project)
    async with app.run_test(size=(100, 40)) as pilot:
        await settle(pilot)
        pal = app.query_one(KeyPalette)

        def active_tiles():
            return sorted(
                (t.entry.keyset, t.entry.key) for t in app.query(KeyTile) if t.has_class("-active")
            )

        seen = []
        for frame in (0, 4, 9, 20, 30, 45):
            pal.set_active(dominant_keys(kf, track, frame))
            await pilot.pause()
            seen.append(active_tiles())
        assert seen[0] == [("foot", "lift"), ("head", "closed")]
        assert seen[1] == [("foot", "lift"), ("head", "open")]
        assert ("head", "open2") in seen[3] and ("head", "croak") in seen[4]
        assert seen[5] == [("foot", "lift"), ("head", "closed")]
        pal.set_active({"head": None})
        assert active_tiles() == [("foot", "lift")]
        assert pal.active == {"head": None, "foot": "lift"}


HOSTILE_KEYSET = """wire w 0
begin keyset mouth
    key [red]boom 0 good.1
    key noimage 5
    key broken 10 bad.1
    key escape 15 ../../etc/passwd
end
"""


@pytest.fixture
def hostile_project(tmp_path):
    (tmp_path / "pix").mkdir()
    from soundsync_tui.images.pix import encode_pix

    (tmp_path / "pix" / "good.1").write_bytes(encode_pix(np.full((8, 8, 3), 200, np.uint8)))
    (tmp_path / "pix" / "bad.1").write_bytes(b"\x89PNG\r\n\x1a\n-truncated")
    kf = parse_keyset(HOSTILE_KEYSET, str(tmp_path / "m.keyset"))
    return kf, Project(tmp_path)


@run
async def test_palette_missing_broken_and_hostile_keys(hostile_project):
    kf, project = hostile_project
    app = PaletteApp(kf, project, "mouth", thumb_size=(16, 8))
    async with app.run_test(size=(100, 30)) as pilot:
        await settle(pilot)
        tiles = {t.entry.key: t for t in app.query(KeyTile)}
        assert set(tiles) == {"[red]boom", "noimage", "broken", "escape"}
        # no image: listed by name with the -nogeom diagnostic
        assert tiles["noimage"].entry.path is None
        assert "without geometry (-nogeom)" in tiles["noimage"].entry.problem
        assert tiles["noimage"].has_class("-missing")
        # a refused name is not looked up at all
        assert tiles["escape"].entry.path is None and tiles["escape"].thumbnail is None
        assert "leave" in tiles["escape"].entry.problem or ".." in tiles["escape"].entry.problem
        # a corrupt image: placeholder and its error
        broken = tiles["broken"].thumbnail
        assert broken.error and "PNG: corrupt or truncated" in broken.error
        assert np.array_equal(broken.rgb, placeholder(16))
        boom = tiles["[red]boom"]
        assert "[red]boom" in boom.render_line(8).text  # literally, not as markup
        assert "key 'noimage'" in tiles["noimage"].render_line(0).text


@run
async def test_preview_shows_dominant_keys_and_reference():
    kf, track, project = demo_files()
    app = PreviewApp(kf, track, project, current_keyset="head", image_size=(16, 8))
    async with app.run_test(size=(120, 16)) as pilot:
        await settle(pilot)
        prev = app.query_one(PosePreview)
        prev.set_reference("ref", 1, start=10)
        await app.workers.wait_for_complete()  # the 12 reference images decode in a worker
        misses = prev.cache.misses
        prev.show_frame(12)
        await pilot.pause(0.1)
        assert prev.frame == 12
        assert prev.cache.misses == misses  # drawing found every image cached
        assert str(prev.keyset_views["head"].caption) == "head: wide"  # closed -> wide, smooth
        assert str(prev.keyset_views["foot"].caption) == "foot: stomp"
        assert str(prev.reference_view.caption) == "ref.3"
        assert prev.reference_view.thumbnail is not None
        assert prev.pose() == {"head": "wide", "foot": "stomp"}
        prev.show_frame(30)
        await pilot.pause(0.1)
        assert str(prev.keyset_views["head"].caption) == "head: croak"
        assert str(prev.reference_view.caption) == "ref: none at 30"
        prev.show_frame(-5)
        await pilot.pause(0.1)
        assert str(prev.keyset_views["head"].caption) == "head: neutral"
        assert prev.keyset_views["head"].thumbnail is None
        assert str(prev.mixed_view.caption).startswith("neutral")


@run
async def test_mixed_is_the_weighted_blend():
    kf, track, project = demo_files()
    app = PreviewApp(kf, track, project, image_size=(16, 8))
    async with app.run_test(size=(120, 16)) as pilot:
        await settle(pilot)
        prev = app.query_one(PosePreview)
        cache = prev.cache
        closed = cache.thumbnail(DEMO_PIX / "frog.10", 16, 16).rgb.astype(float)
        lift = cache.thumbnail(DEMO_PIX / "stomp.70", 16, 16).rgb.astype(float)
        opened = cache.thumbnail(DEMO_PIX / "frog.0", 16, 16).rgb.astype(float)
        # frame 0: head closed 1.0, foot lift 1.0 -> their mean
        assert np.abs(prev.mixed_image(0).astype(float) - (closed + lift) / 2).max() <= 1
        # frame 2: head eases closed -> open (flat, halfway: 0.5 each); foot goes
        # linearly from lift (frame 0) to stomp (frame 12): 10/12 lift, 2/12 stomp
        stomp = cache.thumbnail(DEMO_PIX / "stomp.60", 16, 16).rgb.astype(float)
        assert weights_at(track.keytrack("head").events, 2) == pytest.approx(
            {"closed": 0.5, "open": 0.5}
        )
        expected = ((closed + opened) / 2 + (lift * 10 + stomp * 2) / 12) / 2
        assert np.abs(prev.mixed_image(2).astype(float) - expected).max() <= 1


@run
async def test_scrubbing_is_coalesced_and_ends_on_the_last_frame():
    kf, track, project = demo_files()
    app = PreviewApp(kf, track, project, image_size=(8, 4))
    async with app.run_test(size=(120, 16)) as pilot:
        await settle(pilot)
        prev = app.query_one(PosePreview)
        before = prev.redraws
        for f in range(0, 100):
            prev.show_frame(f / 2)
        # the coalesced draw comes a MIN_INTERVAL later, or later on a loaded
        # machine (a fixed pause of 4 intervals failed once under load in CI)
        await until(pilot, lambda: prev.frame == 49.5, lambda: f"frame {prev.frame}")
        await pilot.pause(preview_mod.MIN_INTERVAL * 2)
        assert prev.frame == 49.5
        assert 1 <= prev.redraws - before <= 3
        assert str(prev.keyset_views["head"].caption) == "head: closed"


@run
async def test_windows_can_be_switched_off():
    kf, track, project = demo_files()
    app = PreviewApp(kf, track, project, image_size=(8, 4))
    async with app.run_test(size=(120, 16)) as pilot:
        await settle(pilot)
        prev = app.query_one(PosePreview)
        prev.show_reference = False
        prev.show_mixed = False
        prev.show_frame(4)
        await pilot.pause(0.1)
        assert not app.query_one("#reference-window").display
        assert not app.query_one("#mixed-window").display
        assert app.query_one("#keyset-window").display
        assert str(prev.mixed_view.caption) == "frame 0"  # drawn at mount, not while off
        prev.show_mixed = True
        await pilot.pause()
        assert str(prev.mixed_view.caption) == "frame 4"


@run
async def test_graphics_protocol_view_hands_the_image_to_textual_image():
    from textual_image.widget import TGPImage

    class One(App):
        def compose(self):
            yield ImageView((8, 4), protocol="kitty", id="v")

    app = One()
    async with app.run_test(size=(40, 10)) as pilot:
        view = app.query_one(ImageView)
        graphic = app.query_one(TGPImage)
        thumb = ThumbnailCache().thumbnail(DEMO_PIX / "frog.0", 8, 8)
        view.show(thumb, "open")
        await pilot.pause()
        assert graphic.image is not None and graphic.image.size == (
            thumb.rgb.shape[1],
            thumb.rgb.shape[0],
        )


def test_dominant_keys_uses_the_track():
    kf = load_keyset(DEMO / "frog.keyset")
    track = parse_track("fps 24\nbegin keytrack foot\n    event 3 stomp flat 1.0\nend\n")
    assert dominant_keys(kf, track, 5) == {"head": None, "foot": "stomp"}


@run
@pytest.mark.parametrize("mode", ["ascii", "256"])
async def test_palette_modes(mode):
    kf, _, project = demo_files()
    app = PaletteApp(kf, project, mode=mode)
    async with app.run_test(size=(100, 40)) as pilot:
        await settle(pilot)
        tile = next(iter(app.query(KeyTile)))
        rows = [tile.render_line(y) for y in range(6)]
        segments = [seg for row in rows for seg in row]
        if mode == "ascii":
            assert all(seg.text.isascii() for seg in segments)
            assert any(set(seg.text) - {" "} for seg in segments)  # the frog is drawn
        else:
            colours = {seg.style.color for seg in segments if seg.style and seg.style.color}
            assert colours and all(
                c.number is not None and c.number >= 16
                for c in colours
                if c.type.name == "EIGHT_BIT"
            )
            assert any(c.type.name == "EIGHT_BIT" for c in colours)


@run
async def test_preview_shows_a_frame_asked_before_mounting_or_frame_0():
    kf, track, project = demo_files()

    class Early(App):
        def compose(self):
            self.preview = PosePreview(
                kf, project, track, cache=ThumbnailCache(), image_size=(8, 4)
            )
            self.preview.show_frame(30)
            yield self.preview

    app = Early()
    async with app.run_test(size=(120, 16)) as pilot:
        await pilot.pause()
        assert app.preview.frame == 30
        assert str(app.preview.keyset_views["head"].caption) == "head: croak"
    app = PreviewApp(kf, track, project, image_size=(8, 4))
    async with app.run_test(size=(120, 16)) as pilot:
        await pilot.pause()
        prev = app.query_one(PosePreview)
        assert prev.frame == 0 and str(prev.keyset_views["head"].caption) == "head: closed"


@run
@pytest.mark.parametrize("protocol", ["kitty", "sixel"])
async def test_palette_with_a_graphics_protocol_hands_thumbnails_to_textual_image(protocol):
    from textual_image.widget import SixelImage, TGPImage

    cls = SixelImage if protocol == "sixel" else TGPImage
    kf, _, project = demo_files()
    app = PaletteApp(kf, project, protocol=protocol)
    async with app.run_test(size=(100, 40)) as pilot:
        await settle(pilot)
        graphics = list(app.query(cls))
        assert len(graphics) == 7
        assert all(g.image is not None for g in graphics)
        tile = next(iter(app.query(KeyTile)))
        assert tile.render_line(0).text.strip() == ""  # the cells under the graphic stay blank
        assert "open" in tile.render_line(tile.thumb_h).text


class RecordingCache(ThumbnailCache):
    """A thumbnail cache that records the thread of every decode (a miss)."""

    def __init__(self):
        super().__init__()
        self.decoded: list[tuple[str, threading.Thread]] = []

    def thumbnail(self, path, box_w, box_h):
        if self.peek(path, box_w, box_h) is None:
            self.decoded.append((Path(path).name, threading.current_thread()))
        return super().thumbnail(path, box_w, box_h)


class Recorded(App):
    """A palette or a preview on a recording cache; remembers the app's thread."""

    def __init__(self, widget):
        super().__init__()
        self.widget = widget
        self.ui_thread = None

    def compose(self):
        yield self.widget

    def on_mount(self):
        self.ui_thread = threading.current_thread()


@run
async def test_preview_decodes_thumbnails_off_the_ui_thread():
    kf, track, project = demo_files()
    cache = RecordingCache()
    prev = PosePreview(kf, project, track, cache=cache, image_size=(8, 4))
    app = Recorded(prev)
    async with app.run_test(size=(120, 16)) as pilot:
        await settle(pilot)
        prev.set_reference("ref", 1, start=10)
        for frame in (2, 12, 30, 16.5):
            prev.show_frame(frame)
            await pilot.pause(preview_mod.MIN_INTERVAL * 2)
            await settle(pilot)
        names = {name for name, _ in cache.decoded}
        assert {"frog.0", "frog.10", "stomp.60", "ref.3"} <= names
        assert app.ui_thread is not None
        assert all(thread is not app.ui_thread for _, thread in cache.decoded)
        assert prev.reference_view.thumbnail is not None  # ref.7 at 16.5 arrived
        assert str(prev.reference_view.caption) == "ref.7"
        assert str(prev.keyset_views["head"].caption) == "head: wide"


@run
async def test_preview_shows_a_blank_view_until_the_thumbnail_arrives():
    kf, track, project = demo_files()
    gate = threading.Event()

    class Slow(ThumbnailCache):
        def thumbnail(self, path, box_w, box_h):
            gate.wait(10)
            return super().thumbnail(path, box_w, box_h)

    prev = PosePreview(kf, project, track, cache=Slow(), image_size=(8, 4))
    app = Recorded(prev)
    async with app.run_test(size=(120, 16)) as pilot:
        await pilot.pause()
        view = prev.keyset_views["head"]
        assert str(view.caption) == "head: closed"  # the key's name at once
        assert view.thumbnail is None and view.render_line(0).text.strip() == ""
        gate.set()
        await settle(pilot)
        assert view.thumbnail is not None and view.render_line(0).text.strip() != ""


@run
async def test_palette_decodes_thumbnails_off_the_ui_thread():
    kf, _, project = demo_files()
    cache = RecordingCache()
    app = Recorded(KeyPalette(kf, project, "head", cache=cache))
    async with app.run_test(size=(100, 40)) as pilot:
        await settle(pilot)
        assert len(cache.decoded) == 7
        assert all(thread is not app.ui_thread for _, thread in cache.decoded)
        assert all(t.thumbnail is not None for t in app.query(KeyTile))


@run
async def test_redraws_at_one_frame_blend_once(monkeypatch):
    kf, track, project = demo_files()
    calls = []
    real = blend_mod.blend

    def counting(layers):
        calls.append(threading.current_thread())
        return real(layers)

    monkeypatch.setattr(blend_mod, "blend", counting)
    app = PreviewApp(kf, track, project, image_size=(8, 4))
    async with app.run_test(size=(120, 16)) as pilot:
        await settle(pilot)
        prev = app.query_one(PosePreview)
        prev.show_frame(2)  # head closed -> open, foot lift -> stomp: a cross-fade
        await pilot.pause(preview_mod.MIN_INTERVAL * 2)
        await settle(pilot)
        shown_blend = prev.mixed_view.thumbnail
        assert shown_blend is not None and shown_blend.format == "mixed"
        before = len(calls)
        assert before >= 1
        for _ in range(5):
            prev.refresh()
            prev.show_frame(2)
            await pilot.pause(preview_mod.MIN_INTERVAL * 2)
            await settle(pilot)
        assert len(calls) == before  # redrawing the same frame blends nothing
        assert prev.mixed_view.thumbnail is shown_blend
        assert threading.main_thread() not in calls  # blended in the worker


@run
async def test_a_blend_finished_after_the_playhead_moved_is_not_shown():
    kf, track, project = demo_files()
    app = PreviewApp(kf, track, project, image_size=(8, 4))
    async with app.run_test(size=(120, 16)) as pilot:
        await settle(pilot)
        prev = app.query_one(PosePreview)
        gate, started = threading.Event(), threading.Event()
        real = prev.blends.blended

        def slow(layers):
            started.set()
            gate.wait(10)
            return real(layers)

        prev.blends.blended = slow
        seen = []
        show = prev.mixed_view.show
        prev.mixed_view.show = lambda thumb, caption, strips=None: (
            seen.append(thumb),
            show(thumb, caption, strips),
        )
        prev.show_frame(2)
        await pilot.pause(preview_mod.MIN_INTERVAL * 2)
        assert await asyncio.to_thread(started.wait, 10)
        prev.show_frame(2.5)  # the worker still blends frame 2
        await pilot.pause(preview_mod.MIN_INTERVAL * 2)
        assert str(prev.mixed_view.caption) == "frame 2.5"
        gate.set()
        await settle(pilot)
        await settle(pilot)
        prev.blends.blended = real
        stale = prev._blend(prev._layers(2))
        current = prev._blend(prev._layers(2.5))
        assert stale is not current
        assert all(t is not stale for t in seen)  # cached, never shown
        assert prev.mixed_view.thumbnail is current
        assert str(prev.mixed_view.caption) == "frame 2.5"
