"""Export figures: a 60-minute, 20-keytrack project to per-frame curves CSV.

Prints the time to export it with the vectorised table
(``interop.weights.write_csv``) against the baseline of the same run: the
model's ``curves.weights_at`` called frame by frame, on a tenth of the frames
(scaled up).  ``python bench/interop.py``
"""

from __future__ import annotations

import random
import time

import numpy as np

from soundsync_tui.interop import weights
from soundsync_tui.model.curves import weights_at
from soundsync_tui.model.track import parse_track

FPS, MINUTES, KEYTRACKS = 24, 60, 20


def project():
    rng = random.Random(3)
    end = FPS * 60 * MINUTES
    lines = [f"fps {FPS}"]
    for k in range(KEYTRACKS):
        lines.append(f"begin keytrack kt{k}")
        f = 0
        while f < end:
            key = rng.choice(["A", "B", "C", "D", "E", "F", "G", "H", "X"])
            lines.append(f"\tevent {f} {key} {rng.choice(['flat', 'linear', 'smooth'])} 1.0")
            f += rng.randint(2, 12)
        lines.append("end")
    return parse_track("\n".join(lines) + "\n"), end


def main():
    track, end = project()
    names = [kt.name for kt in track.keytracks]
    n_events = sum(len(kt.events) for kt in track.keytracks)
    t0 = time.perf_counter()
    text = weights.write_csv(track, names, end, {})
    t_csv = time.perf_counter() - t0
    kt = track.keytracks[0]
    keys = weights.keys_of(track, kt.name, None)
    step = 10
    t0 = time.perf_counter()
    for f in range(0, end + 1, step):
        w = weights_at(kt.events, f)
        [w.get(k, 0.0) for k in keys]
    t_base = (time.perf_counter() - t0) * step
    t0 = time.perf_counter()
    weights.weight_table(kt.events, np.arange(end + 1.0), keys)
    t_one = time.perf_counter() - t0
    print(f"project: {MINUTES} min at {FPS} fps, {KEYTRACKS} keytracks, {n_events} events")
    print(f"curves_csv_total_s {t_csv:.2f}  ({t_csv / KEYTRACKS:.3f} s per keytrack, "
          f"{len(text) / 1e6:.0f} MB of CSV)")  # fmt: skip
    print(f"weight_table_one_keytrack_s {t_one:.3f}")
    print(f"baseline_weights_at_one_keytrack_s {t_base:.2f} (frame by frame, scaled from 1/{step})")
    print(f"speedup_table_vs_weights_at {t_base / t_one:.0f}x")


if __name__ == "__main__":
    main()
