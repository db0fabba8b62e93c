"""Benchmark: batch throughput of ``soundsync-tui recognize`` on short lines.

    python bench/batch.py [--lines 200] [--recognizer phoneme dialog] [--jobs 1 2]

Synthesises ``--lines`` espeak-ng lines of 1-3 s (four voices, transcripts beside
them), then, for each recognizer, times the whole command (a fresh process each
time, models loaded and all) with each ``-j`` and prints:

- ``batch_rtf_short_lines``: seconds of audio per second of wall clock with
  ``-j 1`` (one process, numeric threads as the machine allows);
- ``batch_rtf_short_lines_j1_threads1``: the same with ``--threads 1`` (one core:
  the figure per core);
- ``batch_rtf_short_lines_j2`` and per core, and ``batch_scaling_j2_vs_j1`` (wall
  clock of -j 1 over that of -j 2);
- the load average (``os.getloadavg``) before each run: the machine may be shared.

The tracks of every run are compared byte for byte.
"""

from __future__ import annotations

import argparse
import os
import random
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import soundfile as sf

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))  # soundsync_dev is not installed
from soundsync_dev.evaluation.corpus import HARVARD, HARVARD_TUNING
from soundsync_dev.evaluation.espeak import synthesize

VOICES = ("en-us", "en-us+f3", "en", "en-us+m3")
KEYSET = """wire mywirefile 0

begin keyset mouth
    key A 0
    key B 1
    key C 2
    key D 3
    key E 4
    key F 5
    key G 6
    key H 7
    key X 8
end
"""


def short_lines(n: int, seed: int = 0) -> list[tuple[str, str]]:
    """``n`` (text, voice): runs of 2-7 words from the Harvard sentences."""
    words = " ".join(HARVARD + HARVARD_TUNING).replace(".", "").split()
    rng = random.Random(seed)
    out = []
    for i in range(n):
        k = rng.randint(2, 7)
        at = rng.randrange(0, len(words) - k)
        out.append((" ".join(words[at : at + k]) + ".", VOICES[i % len(VOICES)]))
    return out


def make_corpus(folder: Path, n: int) -> float:
    """Write the lines as WAV files with their transcripts; the summed seconds."""
    total = 0.0
    made = 0
    for i, (text, voice) in enumerate(short_lines(4 * n)):
        u = synthesize(text, voice=voice)
        if not 1.0 <= u.duration <= 3.0:
            continue
        sf.write(folder / f"line{i:05d}.wav", u.samples, u.rate)
        (folder / f"line{i:05d}.txt").write_text(text)
        total += u.duration
        made += 1
        if made == n:
            return total
    raise SystemExit(f"only {made} lines of 1-3 s from {4 * n} tried")


def run(folder: Path, out: Path, recognizer: str, jobs: int, *extra: str) -> float:
    sounds = sorted(str(p) for p in folder.glob("*.wav"))
    links = [f"--link={t}=mouth.{t}" for t in "ABCDEFGHX"]
    cmd = [sys.executable, "-m", "soundsync_tui", "recognize", *sounds, "-r", recognizer]
    cmd += ["-k", str(folder / "mouth.keyset"), *links, "-fps", "24", "--out-dir", str(out)]
    cmd += ["-j", str(jobs), *extra]
    t = time.perf_counter()
    done = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.perf_counter() - t
    if done.returncode != 0:
        raise SystemExit(f"-j {jobs} failed:\n{done.stderr[-2000:]}")
    return wall


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--lines", type=int, default=200)
    parser.add_argument("--recognizer", nargs="+", default=["phoneme", "dialog"])
    parser.add_argument("--jobs", type=int, nargs="+", default=[1, 2])
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="soundsync-batch-") as tmp:
        folder = Path(tmp)
        (folder / "mouth.keyset").write_text(KEYSET)
        audio = make_corpus(folder, args.lines)
        print(
            f"corpus: {args.lines} espeak-ng lines of 1-3 s, {audio:.1f} s in all "
            f"(voices {', '.join(VOICES)}); {os.cpu_count()} cores"
        )
        for recognizer in args.recognizer:
            print(f"\n{recognizer}:")
            measure(folder, recognizer, args.jobs, audio, args.lines)


def measure(folder: Path, recognizer: str, jobs: list[int], audio: float, lines: int) -> None:
    runs = [(j, ()) for j in jobs]
    if 1 in jobs:
        runs.insert(jobs.index(1) + 1, (1, ("--threads", "1")))
    walls, outputs = {}, {}
    for j, extra in runs:
        key = f"j{j}" + ("_threads1" if extra else "")
        load = os.getloadavg()[0]
        out = folder / f"tracks-{recognizer}-{key}"
        walls[key] = run(folder, out, recognizer, j, *extra)
        outputs[key] = {p.name: p.read_bytes() for p in out.glob("*.track")}
        rtf = audio / walls[key]
        name = "batch_rtf_short_lines" + ("" if key == "j1" else f"_{key}")
        print(
            f"{name} {rtf:.1f}  (-j {j} {' '.join(extra)}: {walls[key]:.2f} s wall, "
            f"{rtf / j:.1f} per process; load average {load:.2f} before)"
        )
    for j in jobs:
        if j != 1 and "j1" in walls:
            print(f"batch_scaling_j{j}_vs_j1 {walls['j1'] / walls[f'j{j}']:.2f}")
            if "j1_threads1" in walls:
                scaling = walls["j1_threads1"] / walls[f"j{j}"]
                print(f"batch_scaling_j{j}_vs_j1_threads1 {scaling:.2f}")
    first = next(iter(outputs.values()))
    same = all(o == first for o in outputs.values()) and len(first) == lines
    print(f"tracks byte-identical across the runs: {same}")


if __name__ == "__main__":
    main()
