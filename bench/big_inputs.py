"""Benchmark: big inputs scale.  Generates, in a temporary folder, a track of
1,000,000 events (one keytrack), one of 1,000,000 marks and one of 100,000
keytracks (one event each), each with a keyset beside it naming what it uses,
then for each file, in a fresh subprocess (so peak memory is that file's):

- ``check_s``: ``check_file`` (what ``soundsync-tui check`` runs for a file:
  read, parse, validate against the keyset, project files), timed in-process;
- ``info_s``: ``soundsync-tui info`` on it (its output to /dev/null);
- ``check_peak_rss_mb``: the subprocess's peak resident memory (``ru_maxrss``)
  after the check, ``peak_rss_mb`` after info too, and ``base_rss_mb`` its
  resident memory after the imports, before the file.

With ``--editor``, also the editor on the 1 M-event track in a pseudo-terminal
(as bench/ui.py does): ``editor_ready_s`` from the process start to the first
frame showing "frame 0", and ``editor_peak_rss_mb`` (its ``VmHWM`` then).

    python bench/big_inputs.py [--only events|marks|keytracks] [--keep DIR] [--editor]
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

KEYS = ["open", "closed", "wide", "smile", "croak"]


def make_events(folder: Path, n: int = 1_000_000) -> Path:
    lines = ["sound none.wav", "fps 24", "", "begin keytrack head"]
    smooths = ("flat", "linear", "smooth")
    lines += [f"\tevent {i} {KEYS[i % 5]} {smooths[i % 3]} 1.0" for i in range(n)]
    lines += ["end", ""]
    (folder / "events.track").write_text("\n".join(lines))
    keyset = ["wire w 0", "begin keyset head"]
    keyset += [f"\tkey {k} {i * 10} frog.{i * 10}" for i, k in enumerate(KEYS)]
    keyset += ["end", ""]
    (folder / "events.keyset").write_text("\n".join(keyset))
    return folder / "events.track"


def make_marks(folder: Path, n: int = 1_000_000) -> Path:
    lines = ["sound none.wav", "fps 24", "", "begin marktrack"]
    lines += [f"\tmark {i} {chr(97 + i % 26)}" for i in range(n)]
    lines += ["end", ""]
    (folder / "marks.track").write_text("\n".join(lines))
    return folder / "marks.track"


def make_keytracks(folder: Path, n: int = 100_000) -> Path:
    lines = ["sound none.wav", "fps 24", ""]
    keyset = ["wire w 0"]
    for i in range(n):
        lines += [f"begin keytrack k{i}", f"\tevent {i % 1000} open flat 1.0", "end"]
        keyset += [f"begin keyset k{i}", "\tkey open 0 frog.0", "end"]
    (folder / "keytracks.track").write_text("\n".join(lines) + "\n")
    (folder / "keytracks.keyset").write_text("\n".join(keyset) + "\n")
    return folder / "keytracks.track"


MAKERS = {"events": make_events, "marks": make_marks, "keytracks": make_keytracks}


def _rss_mb() -> float:
    with open("/proc/self/status") as fh:
        for line in fh:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    return float("nan")


def measure_one(path: Path) -> dict:
    """In this process: time check_file and info on ``path``; peak memory."""
    from soundsync_tui.cli import main
    from soundsync_tui.commands.check import check_file

    base = _rss_mb()
    t0 = time.perf_counter()
    kind, found = check_file(str(path))
    check_s = time.perf_counter() - t0
    errors = sum(d.severity == "error" for d in found)
    check_peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    with open(os.devnull, "w") as null, contextlib.redirect_stdout(null):
        t0 = time.perf_counter()
        main(["info", str(path)])
        info_s = time.perf_counter() - t0
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    return {
        "file": path.name,
        "size_mb": round(path.stat().st_size / 1e6, 1),
        "kind": kind,
        "diagnostics": len(found),
        "errors": errors,
        "check_s": round(check_s, 2),
        "info_s": round(info_s, 2),
        "base_rss_mb": round(base),
        "check_peak_rss_mb": round(check_peak),
        "peak_rss_mb": round(peak),
    }


def editor_ready(path: Path) -> dict:
    """The editor on ``path`` in a pty: seconds to its first frame, peak RSS."""
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    from ui import Pty  # bench/ui.py

    env = dict(
        os.environ,
        XDG_CACHE_HOME=str(path.parent / "cache"),
        XDG_STATE_HOME=str(path.parent / "state"),
        XDG_CONFIG_HOME=str(path.parent / "config"),
        SOUNDSYNC_TUI_GRAPHICS="cells",
    )
    argv = [sys.executable, "-m", "soundsync_tui", str(path), "--no-audio"]
    p = Pty(argv, cwd=path.parent, env=env)
    try:
        ready = p.read_until(b"frame 0", timeout=600) - p.t0
        with open(f"/proc/{p.proc.pid}/status") as fh:
            hwm = next(int(ln.split()[1]) for ln in fh if ln.startswith("VmHWM:"))
    finally:
        p.close()
    return {"file": path.name, "editor_ready_s": round(ready, 2), "editor_peak_rss_mb": hwm // 1024}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--only", choices=sorted(MAKERS))
    ap.add_argument("--keep", metavar="DIR", help="generate into DIR and keep the files")
    ap.add_argument("--editor", action="store_true", help="also time the editor on 1 M events")
    ap.add_argument("--one", metavar="PATH", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.one:
        print(json.dumps(measure_one(Path(args.one))))
        return
    names = [args.only] if args.only else list(MAKERS)
    with tempfile.TemporaryDirectory(prefix="big-inputs-") as tmp:
        folder = Path(args.keep or tmp)
        folder.mkdir(parents=True, exist_ok=True)
        for name in names:
            t0 = time.perf_counter()
            path = MAKERS[name](folder)
            made = time.perf_counter() - t0
            out = subprocess.run(
                [sys.executable, __file__, "--one", str(path)],
                capture_output=True,
                text=True,
                check=True,
            )
            figures = json.loads(out.stdout.strip().splitlines()[-1])
            figures["generate_s"] = round(made, 1)
            print(json.dumps(figures), flush=True)
            if args.editor and name == "events":
                print(json.dumps(editor_ready(path)), flush=True)


if __name__ == "__main__":
    main()
