"""Benchmark: what two processes on this machine's cores scale to, the ceiling for
``recognize -j 2`` against ``-j 1``.

    python bench/two_processes.py

Runs, in two spawned processes, a pure Python loop and then PocketSphinx aligning
40 of the batch benchmark's short lines (dialog's inner loop): first one process
alone, then both at once.  Prints each one's CPU seconds alone and beside the other
(a ratio near 1 means the cores do not slow each other down per CPU second, as two
hyperthreads of one physical core would) and the wall-clock scaling (two processes'
work over the time both took; 2.0 is perfect; only meaningful on an idle machine)
with the load average before.
"""

from __future__ import annotations

import os
import sys
import tempfile
import time
from multiprocessing import get_context
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))  # soundsync_dev is not installed


def loop(n: int) -> tuple[float, float]:
    t, w = time.process_time(), time.perf_counter()
    x = 0
    for i in range(n):
        x += i * i % 7
    return time.process_time() - t, time.perf_counter() - w


def align(folder: str, repeats: int = 2) -> tuple[float, float]:
    import soundfile as sf

    from soundsync_tui.recognizers import dialog, forced_alignment, sphinx
    from soundsync_tui.recognizers.text import words_of

    items = []
    for wav in sorted(Path(folder).glob("*.wav")):
        known, _ = dialog.dictionary_words(words_of(wav.with_suffix(".txt").read_text()))
        items.append((sphinx.prepare(*sf.read(wav, dtype="float32")), [s for _, s in known]))
    forced_alignment.align_words(*items[0], **dialog.ALIGN_OPTIONS)  # decoders made before timing
    t, w = time.process_time(), time.perf_counter()
    for _ in range(repeats):
        for pcm, words in items:
            forced_alignment.align_words(pcm, words, **dialog.ALIGN_OPTIONS)
    return time.process_time() - t, time.perf_counter() - w


def main() -> None:
    from batch import make_corpus  # bench/batch.py

    with tempfile.TemporaryDirectory(prefix="soundsync-two-") as folder:
        make_corpus(Path(folder), 40)
        ctx = get_context("spawn")
        for name, f, arg in (
            ("python loop", loop, 15_000_000),
            ("pocketsphinx align", align, folder),
        ):
            with ctx.Pool(2) as pool:
                pool.map(loop, [10, 10])  # both started
                load = os.getloadavg()[0]
                one = pool.apply(f, (arg,))
                two = pool.map(f, [arg, arg])
            wall = max(w for _, w in two)
            ratio = (two[0][0] + two[1][0]) / 2 / one[0]
            print(
                f"{name}: alone {one[0]:.2f} s CPU ({one[1]:.2f} s wall); two at once "
                f"{two[0][0]:.2f} + {two[1][0]:.2f} s CPU ({wall:.2f} s wall): CPU per process "
                f"x{ratio:.2f}, scaling {2 * one[1] / wall:.2f} (load average {load:.2f} before)"
            )


if __name__ == "__main__":
    main()
