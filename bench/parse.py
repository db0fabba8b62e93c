"""Benchmark: parse + validate a 100,000-event track, and save one edit.

Prints parse_lines_per_s, parse_vs_floor_ratio (goal <= 3: the floor is read +
splitlines + split per line, measured in the same run, alternating with the
parse so both meet the same load), first_edit_and_save_ms (includes making the
edited keytrack's events, which are made on first use), save_one_edit_ms and
changed_lines_after_one_edit (must be 1).

    python bench/parse.py
"""

from __future__ import annotations

import difflib
import random
import statistics
import sys
import tempfile
import time
from pathlib import Path

from soundsync_tui.model import SetEvents, load_track, save
from soundsync_tui.model.keyset import parse_keyset
from soundsync_tui.model.validate import check_track_against

KEYS = ["open", "closed", "wide", "open2", "croak"]


def make_track(path: Path, n_events: int, n_tracks: int = 4) -> None:
    rng = random.Random(1)
    per = n_events // n_tracks
    lines = ["sound long.wav", "fps 24", "", "begin marktrack"]
    lines += [f"\tmark {i * 7} {chr(97 + i % 26)}" for i in range(200)]
    lines += ["end", ""]
    for t in range(n_tracks):
        lines.append(f"begin keytrack head{t}")
        frame = 0
        for _ in range(per):
            frame += rng.randint(1, 6)
            smooth = rng.choice(("flat", "linear", "smooth"))
            value = rng.choice(("1.0", "0.8", "0.5", "1.25"))
            lines.append(f"\tevent {frame} {rng.choice(KEYS)} {smooth} {value}")
        lines += ["end", ""]
    path.write_text("\n".join(lines) + "\n")


def keyset_text(n_tracks: int) -> str:
    out = ["wire w 0"]
    for t in range(n_tracks):
        out.append(f"begin keyset head{t}")
        out += [f"\tkey {k} {i * 10} frog.{i * 10}" for i, k in enumerate(KEYS)]
        out.append("end")
    return "\n".join(out) + "\n"


def floor(path: Path) -> None:
    text = path.read_bytes().decode("utf-8")
    for line in text.splitlines():
        line.split()


def parse_validate(path: Path, keysets) -> None:
    track = load_track(path)
    check_track_against(track, keysets)
    return track


def best_pair(fa, fb, repeat: int = 15):
    """Run ``fa`` and ``fb`` alternately (so both meet the same load on a shared
    machine); the best and median time of each."""
    ta, tb = [], []
    for _ in range(repeat):
        for fn, times in ((fa, ta), (fb, tb)):
            t0 = time.perf_counter()
            fn()
            times.append(time.perf_counter() - t0)
    return (min(ta), statistics.median(ta)), (min(tb), statistics.median(tb))


def main() -> int:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 100_000
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "long.track"
        make_track(path, n)
        keysets = parse_keyset(keyset_text(4))
        size = path.stat().st_size
        lines = path.read_text().count("\n")
        (floor_s, floor_med), (parse_s, parse_med) = best_pair(
            lambda: floor(path), lambda: parse_validate(path, keysets)
        )
        track = parse_validate(path, keysets)
        assert not [d for d in track.diagnostics if d.severity == "error"]
        before = path.read_text().splitlines()
        kt = track.keytracks[2]
        state = {"value": 0.25}

        def edit_and_save():
            ev = kt.events[len(kt.frames) // 2]
            state["value"] = 0.75 if state["value"] == 0.25 else 0.25
            SetEvents(track, kt.name, [ev], value=state["value"]).apply()
            save(track)

        # the first edit also makes that keytrack's lines and events (they are
        # made on first use); later edits and saves are what the editor repeats
        t0 = time.perf_counter()
        edit_and_save()
        first_s = time.perf_counter() - t0
        times = []
        for _ in range(6):  # an even count: the file ends with the first edit's value
            t0 = time.perf_counter()
            edit_and_save()
            times.append(time.perf_counter() - t0)
        save_s = min(times)
        after = path.read_text().splitlines()
        diff = [
            d
            for d in difflib.unified_diff(before, after, lineterm="", n=0)
            if d[:1] in "+-" and not d.startswith(("+++", "---"))
        ]
        changed = len([d for d in diff if d.startswith("+")])
    print(f"file_bytes {size}")
    print(f"lines {lines}")
    print(f"floor_s {floor_s:.4f} (median {floor_med:.4f})")
    print(f"parse_validate_s {parse_s:.4f} (median {parse_med:.4f})")
    print(f"parse_lines_per_s {lines / parse_s:,.0f}")
    print(
        f"parse_vs_floor_ratio {parse_s / floor_s:.2f}  (goal <= 3; medians "
        f"{parse_med / floor_med:.2f})"
    )
    print(f"first_edit_and_save_ms {first_s * 1000:.1f}  (makes the keytrack's events)")
    print(f"save_one_edit_ms {save_s * 1000:.1f}")
    print(f"changed_lines_after_one_edit {changed}  (must be 1)")
    return 0 if changed == 1 else 1


if __name__ == "__main__":
    raise SystemExit(main())
