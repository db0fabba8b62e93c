"""Benchmark: the editor at 80x24 in a real pseudo-terminal (#12, 4).

The band's pose picture is mounted after the first frame and drawn as the
playhead moves; this measures what that costs against another checkout of
the package (e.g. the commit before it), run interleaved:

- ``first_frame_ms``: process start to the first frame showing "frame 0";
- ``right_ms``: median time from writing ``l`` to the frame showing the next
  frame number (48 steps over the demo);
- ``cpu_ms_per_step``: the editor process's CPU time (user + system, its
  threads included) over those steps, divided by their number.

    python bench/layout80.py [OTHER_CHECKOUT] [--runs N]

OTHER_CHECKOUT is a folder holding a ``soundsync_tui`` package (e.g. made
with ``git archive BASE | tar -x -C /tmp/base``); without it only this
checkout is measured.
"""

from __future__ import annotations

import os
import shutil
import statistics
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from ui import Pty  # bench/ui.py's pseudo-terminal

ROOT = Path(__file__).resolve().parents[1]
STEPS = 48


def _cpu_ms(pid: int) -> float:
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) * 1000 / os.sysconf("SC_CLK_TCK")


def measure(root: Path, project: Path, state: Path) -> dict[str, float]:
    env = dict(
        os.environ,
        PYTHONPATH=str(root),
        SOUNDSYNC_TUI_STATE=str(state / "state"),
        XDG_CACHE_HOME=str(state / "cache"),
        XDG_CONFIG_HOME=str(state / "config"),
    )
    argv = [sys.executable, "-m", "soundsync_tui", "frog.track", "--no-audio"]
    p = Pty(argv, cwd=project, size=(80, 24), env=env)
    try:
        first = p.read_until(b"frame 0") - p.t0
        p.drain(1.5)  # the palette, the previews and their workers
        cpu0 = _cpu_ms(p.proc.pid)
        times = []
        for i in range(1, STEPS + 1):
            t = p.send(b"l")
            times.append(p.read_until(f"frame {i} ".encode()) - t)
        p.drain(0.5)
        cpu = (_cpu_ms(p.proc.pid) - cpu0) / STEPS
    finally:
        p.close()
    return {
        "first_frame_ms": first * 1000,
        "right_ms": statistics.median(times) * 1000,
        "cpu_ms_per_step": cpu,
    }


def main(argv: list[str]) -> None:
    runs = 3
    if "--runs" in argv:
        i = argv.index("--runs")
        runs = int(argv[i + 1])
        del argv[i : i + 2]
    roots = {"this": ROOT}
    if argv:
        roots = {"other": Path(argv[0]).resolve(), "this": ROOT}
    results: dict[str, list[dict[str, float]]] = {name: [] for name in roots}
    with tempfile.TemporaryDirectory() as tmp:
        for run in range(runs):
            for name, root in roots.items():  # interleaved
                state = Path(tmp) / f"{name}-{run}"
                project = state / "frog"  # a copy each: no lock or journal left by another
                shutil.copytree(ROOT / "soundsync_tui" / "demo" / "frog", project)
                results[name].append(measure(root, project, state))
                time.sleep(0.5)
    for name, rows in results.items():
        for key in rows[0]:
            values = " / ".join(f"{r[key]:.1f}" for r in rows)
            print(f"{name:5} {key:16} {values}")


if __name__ == "__main__":
    main(sys.argv[1:])
