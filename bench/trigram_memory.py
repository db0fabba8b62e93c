"""Benchmark: the memory and CPU time of the phoneme recognizer on one long
unbroken line, with the trigram loop's forward sums kept a segment at a time
(``phone_loop.SEGMENT``, the default) against every frame's sums kept (the
baseline, measured in the same run).

    python bench/trigram_memory.py [--seconds 20] [--rounds 2]

An espeak-ng line with no punctuation (so no pause splits it into pieces) is
recognised ``--rounds`` times each way, alternately, after a warm-up.  Printed per
way: the median CPU seconds of a recognition, the peak of the memory allocated
during it (``tracemalloc``: NumPy's arrays included) and whether the tracks are
the same.
"""

from __future__ import annotations

import argparse
import io
import statistics
import subprocess
import time
import tracemalloc

import soundfile as sf
from threadpoolctl import threadpool_limits

from soundsync_tui.recognizers.phone_loop import SEGMENT, TrigramLoop
from soundsync_tui.recognizers.pieces import cut_points
from soundsync_tui.recognizers.registry import Registry

WORDS = "the quick brown fox jumps over the lazy dog and my big bad bear mumbles by the pump"


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--seconds", type=float, default=20.0)
    parser.add_argument("--rounds", type=int, default=2)
    args = parser.parse_args()
    words = []
    while len(words) < args.seconds * 2.6:  # espeak-ng speaks about 2.6 words a second
        words.extend(WORDS.split())
    wav = subprocess.run(
        ["espeak-ng", "-v", "en-us+f3", "--stdout", " ".join(words)],
        capture_output=True,
        check=True,
    ).stdout
    mono, rate = sf.read(io.BytesIO(wav), dtype="float32")
    rec = Registry().load("phoneme")
    ways = {"segments": SEGMENT, "whole": 10**9}
    seen: dict[str, list] = {w: [] for w in ways}
    with threadpool_limits(1):
        rec.recognize(mono, rate, 24)  # warm-up: models loaded
        for _ in range(args.rounds):
            for way, segment in ways.items():
                TrigramLoop.segment = segment
                tracemalloc.start()
                t = time.process_time()
                out = rec.recognize(mono, rate, 24)
                cpu = time.process_time() - t
                peak = tracemalloc.get_traced_memory()[1]
                tracemalloc.stop()
                seen[way].append((cpu, peak, repr(out)))
    TrigramLoop.segment = SEGMENT
    longest = max(b - a for a, b in cut_points(mono, rate, silence_db=-38.0)) / rate
    print(
        f"line: {len(mono) / rate:.1f} s, its longest piece {longest:.1f} s (100 frames a second)"
    )
    for way, runs in seen.items():
        label = f"{way} ({SEGMENT} frames)" if way == "segments" else f"{way} (baseline)"
        cpu = statistics.median(r[0] for r in runs)
        peak = max(r[1] for r in runs)
        print(f"{label:24s} cpu {cpu:.2f} s (median of {len(runs)})  peak {peak / 1e6:.0f} MB")
    tracks = {r[2] for runs in seen.values() for r in runs}
    print("tracks the same:", len(tracks) == 1)


if __name__ == "__main__":
    main()
