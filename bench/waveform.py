"""Benchmark of the audio engine: the waveform pyramid, its queries, and scrub latency.

Run: ``python bench/waveform.py`` (``--quick`` for 1- and 5-minute files).

Generates 10- and 60-minute 48 kHz stereo 16-bit WAVs in a temporary folder
and prints, for each:

- ``raw_read_s``: the floor, ``soundfile.read(path, dtype="int16")`` of the whole file;
- ``pyramid_s``: ``build_pyramid`` (all levels, min/max/RMS), and
  ``pyramid_vs_raw_read_ratio`` (goal <= 2.5);
- ``open_with_cache_s``: ``load_or_build_pyramid`` the first time (build and
  save) and the second (from the on-disk cache);
- ``columns_query_ms``: a 200-column ``Pyramid.columns`` view at whole-file,
  1-minute and 1-second zooms, median over random positions (goal <= 1);

and once: ``peak_rss_mb`` of building the longest file's pyramid in a fresh
process, next to the same process's RSS before the build (goal <= 100 MB:
memory must not grow with the file), and ``scrub_latency_ms``, from
``scrub()`` to the first callback that outputs that frame's samples, through
the real PortAudio into an ALSA file device paced at the real rate (goal:
within two callback periods).
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import textwrap
import time
from pathlib import Path

import numpy as np
import soundfile as sf

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from soundsync_dev.capture import capture_env, make_capture_home  # noqa: E402
from soundsync_tui.audio.peaks_build import build_pyramid  # noqa: E402
from soundsync_tui.audio.peaks_cache import load_or_build_pyramid  # noqa: E402
from soundsync_tui.audio.source import open_sound  # noqa: E402

RATE = 48000


def make_wav(path: Path, minutes: float) -> None:
    """A speech-like test signal: noise bursts under a slow envelope, written in chunks."""
    rng = np.random.default_rng(1)
    total = int(minutes * 60 * RATE)
    chunk = RATE * 10
    with sf.SoundFile(str(path), "w", RATE, 2, subtype="PCM_16") as f:
        for start in range(0, total, chunk):
            n = min(chunk, total - start)
            t = (start + np.arange(n)) / RATE
            env = (0.5 + 0.5 * np.sin(2 * np.pi * 0.7 * t)) ** 2
            x = rng.standard_normal((n, 2)) * (8000 * env)[:, None]
            f.write(np.clip(x, -32768, 32767).astype(np.int16))


def best(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times)


def query_ms(pyr, span: int, n: int = 200, k: int = 200) -> float:
    rng = np.random.default_rng(2)
    starts = rng.integers(0, max(1, pyr.frames - span), size=k)
    times = []
    for s in starts:
        t = time.perf_counter()
        pyr.columns(int(s), int(s) + span, n)
        times.append(time.perf_counter() - t)
    return statistics.median(times) * 1000


RSS_CHILD = textwrap.dedent(
    """
    import json, sys
    def hwm_mb():  # this process's peak resident memory (VmHWM is reset at exec)
        for line in open("/proc/self/status"):
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024
    sys.path.insert(0, sys.argv[2])
    from soundsync_tui.audio.source import open_sound
    from soundsync_tui.audio.peaks_build import build_pyramid
    before = hwm_mb()
    src = open_sound(sys.argv[1])
    pyr = build_pyramid(src)
    print(json.dumps({"before_mb": before, "peak_mb": hwm_mb(), "levels": len(pyr.levels)}))
    """
)

SCRUB_CHILD = textwrap.dedent(
    """
    import json, sys, time
    sys.path.insert(0, sys.argv[1])
    import numpy as np
    from soundsync_tui.audio.player import make_player
    p = make_player("soundsync_capture")
    if not p.available:
        print(json.dumps({"error": p.reason})); sys.exit(0)
    x = (np.random.default_rng(3).standard_normal((48000 * 20, 2)) * 0.1).astype(np.float32)
    p.load(x, 48000)
    time.sleep(0.3)
    lat = []
    rng = np.random.default_rng(4)
    for _ in range(60):
        # scrub at a random moment within the callback cycle
        time.sleep(0.02 + rng.random() * 0.01)
        p.scrub(int(rng.integers(0, 400)), 24)
        v = p.last_voice
        t = time.perf_counter()
        while v.first_output is None and time.perf_counter() - t < 1:
            time.sleep(0.0002)
        if v.first_output is not None:
            lat.append(v.first_output - v.requested)
    p.close()
    print(json.dumps({"latencies": lat, "period": p.blocksize / 48000, "blocksize": p.blocksize,
                      "underflows": p.underflows}))
    """
)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument(
        "--quick", action="store_true", help="1- and 5-minute files instead of 10 and 60"
    )
    args = ap.parse_args()
    lengths = (1, 5) if args.quick else (10, 60)
    print(f"files: {', '.join(f'{m} min' for m in lengths)} of 48 kHz stereo 16-bit WAV")
    with tempfile.TemporaryDirectory(prefix="bench-waveform-") as tmp:
        tmp = Path(tmp)
        longest = None
        for minutes in lengths:
            path = tmp / f"{minutes}min.wav"
            make_wav(path, minutes)
            longest = path
            repeat = 3 if minutes <= 10 else 2
            sf.read(str(path), dtype="int16")  # warm the page cache
            raw = best(lambda p=path: sf.read(str(p), dtype="int16"), repeat)
            src = open_sound(path)
            pyr_s = best(lambda s=src: build_pyramid(s), repeat)
            pyr = build_pyramid(src)
            print(
                f"\n[{minutes} min: {path.stat().st_size / 1e6:.0f} MB, {pyr.frames} frames, "
                f"{len(pyr.levels)} levels]"
            )
            print(f"raw_read_s {raw:.3f}")
            print(f"pyramid_s {pyr_s:.3f}")
            print(f"pyramid_vs_raw_read_ratio {pyr_s / raw:.2f}  (goal <= 2.5)")
            for name, span in (
                ("whole_file", pyr.frames),
                ("1_minute", 60 * RATE),
                ("1_second", RATE),
            ):
                print(f"columns_query_ms[{name}] {query_ms(pyr, span):.3f}  (goal <= 1)")
            cache = tmp / "cache"
            t = time.perf_counter()
            load_or_build_pyramid(path, cache_dir=cache)
            first = time.perf_counter() - t
            second = best(lambda p=path, c=cache: load_or_build_pyramid(p, cache_dir=c), repeat)
            print(
                f"open_with_cache_s first {first:.3f} (build + save)  second {second:.4f} (cached)"
            )
            src.close()
        out = subprocess.run(
            [sys.executable, "-c", RSS_CHILD, str(longest), str(ROOT)],
            capture_output=True,
            text=True,
            check=True,
        )
        rss = json.loads(out.stdout)
        print(f"\n[fresh process building the {lengths[-1]}-minute pyramid]")
        print(f"rss_before_build_mb {rss['before_mb']:.1f}  (python + numpy + soundfile)")
        print(
            f"peak_rss_mb {rss['peak_mb']:.1f}  (goal <= 100; the file is "
            f"{longest.stat().st_size / 1e6:.0f} MB)"
        )
        home = make_capture_home(tmp / "alsa-home")
        out = subprocess.run(
            [sys.executable, "-c", SCRUB_CHILD, str(ROOT)],
            capture_output=True,
            text=True,
            env=capture_env(home),
            timeout=120,
        )
        res = json.loads(out.stdout or "{}") if out.returncode == 0 else {"error": out.stderr}
        print("\n[scrub through the real PortAudio, ALSA file device paced at 48 kHz]")
        if "error" in res:
            print(f"scrub_latency_ms unavailable: {res['error']}")
        else:
            lat = np.array(res["latencies"]) * 1000
            period = res["period"] * 1000
            print(f"callback_period_ms {period:.2f}  (blocksize {res['blocksize']})")
            print(
                f"scrub_latency_ms median {np.median(lat):.2f}  p90 {np.percentile(lat, 90):.2f}  "
                f"max {lat.max():.2f}  (goal <= {2 * period:.2f}, two periods)"
            )
            within = np.mean(lat <= 2 * period) * 100
            print(
                f"scrubs_within_two_periods {within:.0f}%  of {len(lat)}; underflows {res['underflows']}"
            )
    return 0


if __name__ == "__main__":
    sys.exit(main())
