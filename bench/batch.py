"""Benchmark: batch throughput of ``soundsync-tui recognize`` on short lines.

    python bench/batch.py [--lines 200] [--recognizer phoneme dialog] [--jobs 1 2]
                          [--repeat 1]

Synthesises ``--lines`` espeak-ng lines of 1-3 s (four voices, transcripts beside
them), then, for each recognizer, times the whole command (a fresh process each
time, models loaded and all) with each ``-j`` and prints:

- ``batch_rtf_short_lines``: seconds of audio per second of wall clock with
  ``-j 1`` (one process, numeric threads as the machine allows);
- ``batch_rtf_short_lines_j1_threads1``: the same with ``--threads 1`` (one core:
  the figure per core);
- ``batch_rtf_short_lines_j2`` and per core, and ``batch_scaling_j2_vs_j1`` (wall
  clock of -j 1 over that of -j 2);
- the CPU seconds of each run (user + system of the command and its workers,
  ``resource.getrusage(RUSAGE_CHILDREN)``) and the audio per CPU second: other
  load on the machine hardly changes them, the wall clock it does;
- the load average (``os.getloadavg``) before each run: the machine may be shared.

``--against DIR`` also times the code of another checkout (e.g. the base commit:
``git archive BASE | tar -x -C DIR``) the same way, each run of it just before the
same run of this one, and prints the ratios: a fair comparison on a busy machine.
Byte code is compiled once before the timed runs (into a temporary cache, as an
installed package has it), so no run pays for compiling the sources.

``--repeat N`` makes N rounds of every run (the rounds one after another, each
round in the same order) and prints the *median* wall clock of each run's N
(``median of N rounds``) for the figures and the scaling, with the spread (least
and most): on this shared machine one run's wall clock moves by up to 30%, so a
single scaling figure near a goal says little.

The tracks of every run of a checkout are compared byte for byte; with
``--against``, whether the two checkouts' tracks are the same is printed too.
"""

from __future__ import annotations

import argparse
import os
import random
import resource
import statistics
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


def environment(source: str | None, cache: Path) -> dict[str, str]:
    """The commands' environment: byte code cached in ``cache`` (not beside the
    sources), ``source``'s package first on the path when given (the commands run
    in the corpus folder, so that ``-m`` does not put this checkout first)."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    env["PYTHONPYCACHEPREFIX"] = str(cache)
    if source:
        env["PYTHONPATH"] = os.pathsep.join([source, *filter(None, [env.get("PYTHONPATH")])])
    return env


def command(folder: Path, out: Path, recognizer: str, jobs: int, sounds, *extra) -> list[str]:
    links = [f"--link={t}=mouth.{t}" for t in "ABCDEFGHX"]
    cmd = [sys.executable, "-m", "soundsync_tui", "recognize", *sounds, "-r", recognizer]
    cmd += ["-k", str(folder / "mouth.keyset"), *links, "-fps", "24", "--out-dir", str(out)]
    return cmd + ["-j", str(jobs), *extra]


def run(folder: Path, out: Path, recognizer: str, jobs: int, *extra, env=None):
    """``(wall seconds, CPU seconds)`` of one command over every sound."""
    sounds = sorted(str(p) for p in folder.glob("*.wav"))
    cmd = command(folder, out, recognizer, jobs, sounds, *extra)
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.perf_counter()
    done = subprocess.run(cmd, capture_output=True, text=True, env=env, cwd=folder)
    wall = time.perf_counter() - t
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if done.returncode != 0:
        raise SystemExit(f"-j {jobs} failed:\n{done.stderr[-2000:]}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


def warm_up(folder: Path, recognizer: str, env) -> None:
    """One untimed command over one sound: byte code compiled, files cached."""
    sound = sorted(str(p) for p in folder.glob("*.wav"))[:1]
    out = folder / "warm-up"
    cmd = command(folder, out, recognizer, 1, sound, "--force")
    subprocess.run(cmd, capture_output=True, env=env, check=True, cwd=folder)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--lines", type=int, default=200)
    parser.add_argument("--recognizer", nargs="+", default=["phoneme", "dialog"])
    parser.add_argument("--jobs", type=int, nargs="+", default=[1, 2])
    parser.add_argument("--repeat", type=int, default=1, help="rounds; the medians are printed")
    parser.add_argument(
        "--against", metavar="DIR", help="also time the soundsync_tui package in DIR"
    )
    args = parser.parse_args()
    with tempfile.TemporaryDirectory(prefix="soundsync-batch-") as tmp:
        folder = Path(tmp)
        (folder / "mouth.keyset").write_text(KEYSET)
        audio = make_corpus(folder, args.lines)
        print(
            f"corpus: {args.lines} espeak-ng lines of 1-3 s, {audio:.1f} s in all "
            f"(voices {', '.join(VOICES)}); {os.cpu_count()} cores"
        )
        sources = {"this": environment(None, folder / "pycache-this")}
        if args.against:
            sources = {"other": environment(args.against, folder / "pycache-other"), **sources}
        for recognizer in args.recognizer:
            for env in sources.values():
                warm_up(folder, recognizer, env)
            print(f"\n{recognizer}:")
            measure(folder, recognizer, args.jobs, audio, args.lines, sources, args.repeat)


def measure(folder, recognizer, jobs, audio, lines, sources, repeat: int = 1) -> None:
    runs = [(j, ()) for j in jobs]
    if 1 in jobs:
        runs.insert(jobs.index(1) + 1, (1, ("--threads", "1")))
    walls: dict = {}
    outputs: dict = {}
    for round_ in range(repeat):
        if repeat > 1:
            print(f"round {round_ + 1} of {repeat}:")
        for j, extra in runs:
            key = f"j{j}" + ("_threads1" if extra else "")
            for who, env in sources.items():
                load = os.getloadavg()[0]
                out = folder / f"tracks-{recognizer}-{key}-{who}-{round_}"
                wall, cpu = run(folder, out, recognizer, j, *extra, env=env)
                walls.setdefault((who, key), []).append(wall)
                outputs[who, key, round_] = {p.name: p.read_bytes() for p in out.glob("*.track")}
                rtf = audio / wall
                name = "batch_rtf_short_lines" + ("" if key == "j1" else f"_{key}")
                label = "" if who == "this" else f"  [{args_label(who)}]"
                print(
                    f"{name} {rtf:.1f}  (-j {j} {' '.join(extra)}: {wall:.2f} s wall, "
                    f"{rtf / j:.1f} per process; {cpu:.2f} s CPU, {audio / cpu:.1f}x per CPU "
                    f"second; load average {load:.2f} before){label}"
                )
                if who == "this" and ("other", key) in walls:
                    ratio = walls["other", key][-1] / wall
                    print(f"  this / other: wall {ratio:.2f}x faster")
    wall_of = {k: statistics.median(v) for k, v in walls.items()}
    for who in sources:
        label = "" if who == "this" else f"  [{args_label(who)}]"
        if repeat > 1:
            print(f"median of {repeat} rounds{label}:")
            for j, extra in runs:
                key = f"j{j}" + ("_threads1" if extra else "")
                name = "batch_rtf_short_lines" + ("" if key == "j1" else f"_{key}")
                least, most = audio / max(walls[who, key]), audio / min(walls[who, key])
                print(
                    f"{name} {audio / wall_of[who, key]:.1f}  ({wall_of[who, key]:.2f} s wall; "
                    f"{least:.1f} to {most:.1f} over the rounds){label}"
                )
        for j in jobs:
            if j != 1 and (who, "j1") in walls:
                scalings = [
                    a / b for a, b in zip(walls[who, "j1"], walls[who, f"j{j}"], strict=True)
                ]
                spread = (
                    f"  (rounds {min(scalings):.2f} to {max(scalings):.2f})" if repeat > 1 else ""
                )
                print(
                    f"batch_scaling_j{j}_vs_j1 "
                    f"{wall_of[who, 'j1'] / wall_of[who, f'j{j}']:.2f}{spread}{label}"
                )
                if (who, "j1_threads1") in walls:
                    scaling = wall_of[who, "j1_threads1"] / wall_of[who, f"j{j}"]
                    print(f"batch_scaling_j{j}_vs_j1_threads1 {scaling:.2f}{label}")
    for who in sources:
        mine = [o for k, o in outputs.items() if k[0] == who]
        same = all(o == mine[0] for o in mine) and len(mine[0]) == lines
        label = "" if who == "this" else f"  [{args_label(who)}]"
        print(f"tracks byte-identical across the runs: {same}{label}")
    if len(sources) > 1:
        first = f"j{runs[0][0]}" + ("_threads1" if runs[0][1] else "")
        same = outputs["other", first, 0] == outputs["this", first, 0]
        print(f"tracks the same as the other checkout's: {same}")


def args_label(who: str) -> str:
    return "the --against checkout" if who == "other" else who


if __name__ == "__main__":
    main()
