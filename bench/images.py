"""Benchmark: a keyshape palette's thumbnails, cold and cached.

Loads and renders 20 keyshape images (384x288, 10 Alias PIX and 10 PNG, no
extensions) into thumbnails of 16x8 cells, as the palette does:
content sniffing, decoding, resizing, half-block rendering and Textual strips.

- ``palette_cold_ms``: empty caches (every file read, decoded, resized, drawn)
- ``palette_warm_ms``: the same 20 with the thumbnail and strip caches warm
- ``baseline_pillow_ms``: a plain Pillow ``open`` + ``resize`` of the same 20
  images saved as PNG (Pillow cannot read PIX), measured in the same run
- ``preview_draw_ms``: one redraw of the preview (what each playback or scrub
  frame costs the UI thread), against ``baseline_one_thumbnail_cold_ms``, one
  thumbnail made from scratch
- ``preview_worker_ms``: the draw worker's part of a new frame (the Mixed
  blend and its cells), off the UI thread

Run: ``python bench/images.py`` (median of ``--repeat`` runs, default 15).
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np
from PIL import Image

from soundsync_tui.images import demo_art
from soundsync_tui.images.load import ThumbnailCache
from soundsync_tui.images.pix import encode_pix
from soundsync_tui.widgets import cells as palette  # image_strips and its strip cache

CELLS = (16, 8)
SIZE = (384, 288)


def make_files(folder: Path) -> tuple[list[Path], list[Path]]:
    """20 keyshape images in project form, and the same as PNG for the baseline."""
    shapes = ["open", "closed", "wide", "open2", "croak", "stomp", "lift"]
    ours, pngs = [], []
    for i in range(20):
        if i < len(shapes):
            rgb = demo_art.draw_keyshape(shapes[i])
        else:
            rgb = demo_art.draw_reference(i - len(shapes) + 1, 13)
        big = np.asarray(Image.fromarray(rgb).resize(SIZE, Image.Resampling.NEAREST))
        path = folder / f"key.{i}"
        if i % 2:
            Image.fromarray(big).save(path, format="PNG")
        else:
            path.write_bytes(encode_pix(big))
        png = folder / f"base{i}.png"
        Image.fromarray(big).save(png, format="PNG")
        ours.append(path)
        pngs.append(png)
    return ours, pngs


def palette_pass(files: list[Path], cache: ThumbnailCache) -> None:
    w, h = CELLS
    for path in files:
        thumb = cache.thumbnail(path, w, 2 * h)
        strips = palette.image_strips(thumb, w, h)
        assert len(strips) == h


def baseline_pass(pngs: list[Path]) -> None:
    w, h = CELLS
    for path in pngs:
        with Image.open(path) as im:
            im.convert("RGB").resize((w, 2 * h * 3 // 4), Image.Resampling.BOX)


def preview_draws(frames: int = 240) -> tuple[float, float, float]:
    """Median ms of one PosePreview redraw (Keyset, Mixed, Reference windows of
    12x6 cells) on the demo project, of drawing one thumbnail from scratch
    (decode + resize + cells) as a baseline, and of the draw worker's part of a
    frame (the Mixed blend and its cells, off the UI thread), measured headless."""
    import asyncio

    from textual.app import App

    from soundsync_tui.model import Project, load_keyset, load_track
    from soundsync_tui.widgets.preview import PosePreview

    demo = demo_art.DEMO_PIX.parent
    kf, track = load_keyset(demo / "frog.keyset"), load_track(demo / "frog.track")
    results: list[float] = []
    work: list[float] = []

    class Bench(App):
        def compose(self):
            yield PosePreview(kf, Project(demo), track, image_size=(12, 6), cache=ThumbnailCache())

    async def run():
        app = Bench()
        async with app.run_test(size=(120, 20)) as pilot:
            prev = app.query_one(PosePreview)
            prev.set_reference("ref", 1, start=0)
            await app.workers.wait_for_complete()
            await pilot.pause()
            for i in range(frames):
                t0 = time.perf_counter()
                prev._draw((i * 0.37) % 45)  # the work show_frame does per redraw
                results.append((time.perf_counter() - t0) * 1000.0)
                t0 = time.perf_counter()  # what that redraw left to the draw worker
                if prev.job is not None:
                    prev.prepare(*prev.job)
                work.append((time.perf_counter() - t0) * 1000.0)

    asyncio.run(run())
    singles = []
    for _ in range(20):
        t0 = time.perf_counter()
        palette.image_strips(
            ThumbnailCache().thumbnail(demo_art.DEMO_PIX / "frog.10", 12, 12), 12, 6
        )
        singles.append((time.perf_counter() - t0) * 1000.0)
    return statistics.median(results), statistics.median(singles), statistics.median(work)


def timed(fn) -> float:
    t0 = time.perf_counter()
    fn()
    return (time.perf_counter() - t0) * 1000.0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=15)
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        files, pngs = make_files(Path(tmp))
        baseline_pass(pngs)  # warm the OS file cache and Pillow's plug-in imports
        palette_pass(files, ThumbnailCache())
        cold, warm, base = [], [], []
        for _ in range(args.repeat):
            palette._STRIP_CACHE.clear()
            cache = ThumbnailCache()
            cold.append(timed(lambda c=cache: palette_pass(files, c)))
            warm.append(timed(lambda c=cache: palette_pass(files, c)))
            base.append(timed(lambda: baseline_pass(pngs)))
    med = statistics.median
    print(
        f"files: 20 ({SIZE[0]}x{SIZE[1]}, 10 PIX + 10 PNG) -> {CELLS[0]}x{CELLS[1]} cells, "
        f"median of {args.repeat}"
    )
    print(f"palette_cold_ms {med(cold):.2f}")
    print(f"palette_warm_ms {med(warm):.3f}")
    print(f"baseline_pillow_ms {med(base):.2f}  (Pillow open+resize of the same images as PNG)")
    print(f"cold/baseline {med(cold) / med(base):.2f}x  warm/baseline {med(warm) / med(base):.3f}x")
    draw, single, work = preview_draws()
    print(
        f"preview_draw_ms {draw:.2f}  (one redraw of the three windows; a frame at 24 fps is 41.7)"
    )
    print(
        f"preview_worker_ms {work:.2f}  (what a redraw leaves to the draw worker: the Mixed blend)"
    )
    print(f"baseline_one_thumbnail_cold_ms {single:.2f}  (decode+resize+cells of one image)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
