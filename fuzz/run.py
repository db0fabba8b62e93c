"""Run a fuzz target: ``python fuzz/run.py TARGET|all [--seconds N] [--runs N]``.

Targets (:mod:`fuzz.targets`): ``parser``, ``views``, ``edits``, ``sound``,
``image``.  With atheris installed (``pip install -e '.[fuzz]'``; it may need
a compiler) the run is coverage-guided over the package's own code; without it,
or with ``--engine python``, inputs are the seed corpus plus random mutations
(:mod:`fuzz.mutate`).  Seeds: ``fuzz/corpus/TARGET/``; inputs atheris finds
interesting go to a temporary folder, not into the seeds.  Each finding (an
exception the code does not document, or a broken round trip) is saved as
``fuzz/findings/TARGET/KIND-HASH`` with its traceback beside it.

Prints one line per target: executions, exceptions, round-trip failures, and
with ``--json`` one JSON object per line.  Exits 1 when anything was found.
``all`` runs the targets one after another, each in its own process.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import random
import shutil
import subprocess
import sys
import tempfile
import time
import traceback
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

NAMES = ("parser", "views", "edits", "sound", "image")


def seeds(target: str) -> list[bytes]:
    folder = HERE / "corpus" / target
    return [p.read_bytes() for p in sorted(folder.iterdir()) if p.is_file()]


class Tally:
    """Executions and findings of one run."""

    def __init__(self, target: str, engine: str, save: bool = True):
        self.target, self.engine, self.save = target, engine, save
        self.executions = self.exceptions = self.round_trip_failures = 0
        self.kinds: dict[str, int] = {}
        self.slowest_ms = 0.0
        self.start = time.monotonic()

    def run(self, fn, data: bytes) -> str | None:
        """Run ``fn(data)``; the signature of a finding, else None."""
        from fuzz.targets import RoundTripFailure

        self.executions += 1
        t0 = time.perf_counter()
        try:
            fn(data)
            return None
        except RoundTripFailure as exc:
            self.round_trip_failures += 1
            return self._found("roundtrip", exc, data)
        except Exception as exc:  # a crash: an exception the target does not document
            self.exceptions += 1
            return self._found("exception", exc, data)
        finally:
            self.slowest_ms = max(self.slowest_ms, (time.perf_counter() - t0) * 1000)

    def _found(self, kind: str, exc: BaseException, data: bytes) -> str:
        tb = traceback.extract_tb(exc.__traceback__)
        where = f"{Path(tb[-1].filename).name}:{tb[-1].lineno}" if tb else "?"
        sig = f"{kind}: {type(exc).__name__} at {where}"
        if kind == "roundtrip":
            sig = f"{kind}: {str(exc).split('(')[0].strip()[:80]}"
        first = sig not in self.kinds
        self.kinds[sig] = self.kinds.get(sig, 0) + 1
        if self.save and first:
            folder = HERE / "findings" / self.target
            folder.mkdir(parents=True, exist_ok=True)
            name = f"{kind}-{hashlib.sha1(data).hexdigest()[:12]}"
            (folder / name).write_bytes(data)
            (folder / f"{name}.txt").write_text(
                sig + "\n\n" + "".join(traceback.format_exception(exc)), encoding="utf-8"
            )
        return sig

    def summary(self) -> dict:
        return {
            "target": self.target,
            "engine": self.engine,
            "executions": self.executions,
            "exceptions": self.exceptions,
            "round_trip_failures": self.round_trip_failures,
            "findings": self.kinds,
            "seconds": round(time.monotonic() - self.start, 1),
            "slowest_ms": round(self.slowest_ms, 1),
        }


def report(summary: dict, as_json: bool) -> None:
    if as_json:
        print(json.dumps(summary), flush=True)
        return
    s = summary
    print(
        f"{s['target']}: {s['executions']} executions, {s['exceptions']} exceptions, "
        f"{s['round_trip_failures']} round-trip failures ({s['engine']}, {s['seconds']} s, "
        f"slowest input {s['slowest_ms']} ms)",
        flush=True,
    )
    for sig, n in s["findings"].items():
        print(f"  {n} x {sig}", flush=True)


def run_python(target: str, seconds: float | None, runs: int | None, seed: int, save=True) -> dict:
    """Seeds, then random mutations of seeds and of earlier mutants."""
    from fuzz.mutate import mutate
    from fuzz.targets import TARGETS

    fn = TARGETS[target]
    tally = Tally(target, "python", save)
    rng = random.Random(seed)
    pool = seeds(target)
    base = list(pool)
    for data in base:
        tally.run(fn, data)
    deadline = None if seconds is None else tally.start + seconds
    while (runs is None or tally.executions < runs) and (
        deadline is None or time.monotonic() < deadline
    ):
        parent = rng.choice(pool) if rng.random() < 0.5 else rng.choice(base)
        child = mutate(parent, rng, base)
        tally.run(fn, child)
        if rng.random() < 0.05:  # let mutations pile up now and then
            pool.append(child)
            if len(pool) > 500:
                del pool[len(base) : len(base) + 100]
    return tally.summary()


def run_atheris(target: str, seconds, runs, seed: int, as_json: bool, save: bool = True):
    """Coverage-guided, in this process; never returns (exits when done)."""
    import atheris

    with atheris.instrument_imports(include=["soundsync_tui"]):
        from fuzz import targets
        from fuzz.targets import TARGETS

        try:  # imports what the target imports lazily, instrumented
            TARGETS[target](b"")
        except Exception:
            pass
    fn = TARGETS[target]
    tally = Tally(target, "atheris", save)
    deadline = None if seconds is None else time.monotonic() + seconds

    def one(data: bytes) -> None:
        tally.run(fn, data)
        if (runs is not None and tally.executions >= runs) or (
            deadline is not None and time.monotonic() >= deadline
        ):
            s = tally.summary()
            report(s, as_json)
            targets.cleanup()
            shutil.rmtree(work, ignore_errors=True)
            os._exit(1 if s["exceptions"] or s["round_trip_failures"] else 0)

    work = tempfile.mkdtemp(prefix=f"soundsync-fuzz-{target}-")
    limit = int(seconds or 3600) + 120
    args = [
        sys.argv[0],
        work,
        str(HERE / "corpus" / target),
        f"-seed={seed}",
        "-max_len=8192",
        "-rss_limit_mb=4096",
        "-timeout=60",
        f"-max_total_time={limit}",
        "-print_final_stats=0",
    ]
    atheris.Setup(args, one)
    atheris.Fuzz()


def have_atheris() -> bool:
    try:
        import atheris  # noqa: F401
    except ImportError:
        return False
    return True


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("target", choices=[*NAMES, "all"])
    ap.add_argument("--seconds", type=float, help="stop after this long (default 60)")
    ap.add_argument("--runs", type=int, help="stop after this many executions")
    ap.add_argument("--engine", choices=["auto", "atheris", "python"], default="auto")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--json", action="store_true", help="one JSON object per target")
    ap.add_argument("--no-save", action="store_true", help="do not save findings")
    args = ap.parse_args(argv)
    seconds = args.seconds if args.seconds is not None or args.runs is not None else 60.0
    engine = args.engine
    if engine == "auto":
        engine = "atheris" if have_atheris() else "python"
    if args.target == "all":
        status = 0
        for name in NAMES:
            cmd = [sys.executable, str(Path(__file__).resolve()), name, "--engine", engine]
            cmd += ["--seed", str(args.seed)]
            if seconds is not None:
                cmd += ["--seconds", str(seconds)]
            if args.runs is not None:
                cmd += ["--runs", str(args.runs)]
            if args.json:
                cmd.append("--json")
            if args.no_save:
                cmd.append("--no-save")
            r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
            sys.stdout.write(r.stdout)
            if r.returncode != 0:
                status = 1
                if not r.stdout.strip():
                    print(f"{name}: the fuzzer died (exit {r.returncode})", flush=True)
        return status
    if engine == "atheris":
        run_atheris(args.target, seconds, args.runs, args.seed, args.json, not args.no_save)
    summary = run_python(args.target, seconds, args.runs, args.seed, not args.no_save)
    report(summary, args.json)
    return 1 if summary["exceptions"] or summary["round_trip_failures"] else 0


if __name__ == "__main__":
    sys.exit(main())
