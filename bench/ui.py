"""Benchmark: editor start-up and key latency in a real pseudo-terminal.

(a) process start to the first painted frame: the editor on the demo against
    a bare Textual app (``startup_vs_bare_ratio``, goal <= 1.3);
(b) median key-press-to-frame time for ``right`` (whole file in view, the
    closest zoom of 16 columns a frame, and 4 columns a frame as session 1's
    closest zoom was) and for inserting an event (``1``) on a large document (a 60-minute sound, 20 keytracks of 5,000
    events) at 200x50, against the same measurement on a minimal Line-API
    Textual app (``key_latency_vs_floor_ratio``, goal <= 2).

The key's bytes are written to the pty and the output is read until the
frame that shows the change has arrived ("frame N" in the information bar,
or the floor app's counter).

    python bench/ui.py [--quick] [--startup-only] [--runs N] [--keys-only]

``--keys-only`` skips (a) and measures the key latencies (b) alone;
``--startup-only`` stops after (a) (and skips the graphics-query start-ups),
and prints each pair's ratio and the CPU time of both processes when they were
killed at their first frame (``startup_cpu_vs_bare_ratio``: steadier than the
wall clock on a loaded machine);
``--runs N`` sets the number of interleaved start-up pairs (default 11, 3
with ``--quick``).
"""

from __future__ import annotations

import os
import pty
import select
import shutil
import statistics
import subprocess
import sys
import tempfile
import textwrap
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
BARE = textwrap.dedent("""
    from textual.app import App
    from textual.widgets import Static
    class Bare(App):
        def compose(self):
            yield Static("READY-0")
    Bare().run()
""")
FLOOR = textwrap.dedent("""
    from textual.app import App
    from textual.strip import Strip
    from textual.widget import Widget
    from rich.segment import Segment
    class Lines(Widget):
        n = 0
        def render_line(self, y):
            return Strip([Segment(f"frame {self.n} row {y}".ljust(self.size.width))])
    class Floor(App):
        BINDINGS = [("right", "step", "step"), ("1", "step", "step")]
        def compose(self):
            yield Lines()
        def action_step(self):
            w = self.query_one(Lines)
            w.n += 1
            w.refresh()
    Floor().run()
""")


class Pty:
    def __init__(self, argv, cwd=None, size=(200, 50), env=None):
        self.master, slave = pty.openpty()
        import fcntl
        import struct
        import termios

        fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", size[1], size[0], 0, 0))
        env = dict(
            os.environ if env is None else env,
            TERM="xterm-256color",
            COLUMNS=str(size[0]),
            LINES=str(size[1]),
        )
        self.t0 = time.perf_counter()
        self.proc = subprocess.Popen(
            argv,
            stdin=slave,
            stdout=slave,
            stderr=slave,
            cwd=cwd,
            env=env,
            close_fds=True,
            start_new_session=True,
        )
        os.close(slave)
        self.buf = b""

    def read_until(self, pattern: bytes, timeout: float = 60.0) -> float:
        """Seconds until ``pattern`` has been read (from the last mark)."""
        end = time.perf_counter() + timeout
        while pattern not in self.buf:
            left = end - time.perf_counter()
            if left <= 0:
                raise TimeoutError(pattern)
            r, _, _ = select.select([self.master], [], [], left)
            if r:
                try:
                    data = os.read(self.master, 65536)
                except OSError:
                    raise TimeoutError(pattern) from None
                self.buf += data
        return time.perf_counter()

    def send(self, data: bytes) -> float:
        self.buf = b""
        t = time.perf_counter()
        os.write(self.master, data)
        return t

    def drain(self, quiet: float = 0.3) -> None:
        while True:
            r, _, _ = select.select([self.master], [], [], quiet)
            if not r:
                return
            try:
                os.read(self.master, 65536)
            except OSError:
                return

    def close(self) -> None:
        try:
            self.proc.kill()
        except ProcessLookupError:
            pass
        self.proc.wait()
        os.close(self.master)


def startup(argv, marker: bytes, cwd=None, env=None, cpu: list | None = None) -> float:
    """Seconds from the process's start to ``marker`` on its terminal; with
    ``cpu``, the CPU seconds (user + system) the process had used when it was
    killed, just after, are appended to it."""
    p = Pty(argv, cwd=cwd, env=env)
    try:
        return p.read_until(marker) - p.t0
    finally:
        if cpu is None:
            p.close()
        else:
            p.proc.kill()
            _, status, usage = os.wait4(p.proc.pid, 0)
            p.proc.returncode = status
            os.close(p.master)
            cpu.append(usage.ru_utime + usage.ru_stime)


CPU = {}  # name -> the process's CPU seconds a key (all its threads; see cpu_seconds)


def cpu_seconds(pid: int) -> float:
    """User + system CPU seconds of process ``pid`` so far (Linux /proc): a key's
    cost that the machine's load does not change, unlike the wall clock."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return float("nan")
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def key_latency(
    argv,
    cwd,
    keys: bytes,
    expect,
    n: int,
    env=None,
    setup: bytes = b"",
    shows: bytes = b"",
    name: str = "",
) -> float:
    """Median seconds from writing ``keys`` to reading the frame ``expect(i)``
    (after writing ``setup``, e.g. zoom keys, whose last frame shows ``shows``);
    the CPU a key goes to ``CPU[name]``."""
    p = Pty(argv, cwd=cwd, env=env)
    try:
        p.read_until(expect(0))
        p.drain(1.0)
        for k, byte in enumerate(setup):
            p.send(bytes([byte]))
            if shows and k == len(setup) - 1:
                p.read_until(shows)
            p.drain(0.2)
        times = []
        cpu = cpu_seconds(p.proc.pid)
        for i in range(1, n + 1):
            t = p.send(keys)
            times.append(p.read_until(expect(i)) - t)
            p.drain(0.05)
        CPU[name] = (cpu_seconds(p.proc.pid) - cpu) / n
        return statistics.median(times)
    finally:
        p.close()


def insert_latency(argv, cwd, n: int, env=None) -> float:
    p = Pty(argv, cwd=cwd, env=env)
    try:
        p.read_until(b"frame 0")
        p.drain(1.0)
        times = []
        cpu = cpu_seconds(p.proc.pid)
        for i in range(1, n + 1):
            p.send(b"\x1b[C")
            p.read_until(f"frame {i} ".encode())
            p.drain(0.05)
            t = p.send(b"1")
            times.append(p.read_until(f"insert a at {i}".encode()) - t)
            p.drain(0.05)
        CPU["insert"] = (cpu_seconds(p.proc.pid) - cpu) / n  # with its step right
        return statistics.median(times)
    finally:
        p.close()


def make_large(folder: Path, minutes: float) -> Path:
    import numpy as np
    import soundfile as sf

    rate = 8000
    n = int(minutes * 60 * rate)
    rng = np.random.default_rng(1)
    with sf.SoundFile(folder / "long.wav", "w", rate, 1, "PCM_16") as f:
        block = rate * 60
        for start in range(0, n, block):
            m = min(block, n - start)
            f.write((rng.standard_normal(m) * 3000).astype(np.int16))
    keys = ["a", "b", "c", "d", "e"]
    ks = ["wire w 0"]
    tr = ["sound long.wav", "fps 24", ""]
    for t in range(20):
        ks.append(f"begin keyset k{t}")
        ks += [f"\tkey {k} {i * 10} img" for i, k in enumerate(keys)]
        ks.append("end")
        tr.append(f"begin keytrack k{t}")
        tr += [f"\tevent {e * 17 + 5} {keys[e % 5]} flat 1.0" for e in range(5000)]
        tr += ["end", ""]
    (folder / "large.keyset").write_text("\n".join(ks) + "\n")
    (folder / "large.track").write_text("\n".join(tr) + "\n")
    (folder / "pix").mkdir()
    return folder / "large.track"


def key_latencies(py: str, tmp: Path, env: dict, quick: bool) -> int:
    """(b): the key latencies on the large document against the floor app."""
    large = make_large(tmp, 6 if quick else 60)
    n = 10 if quick else 30
    floor = key_latency(
        [py, str(tmp / "floor.py")],
        tmp,
        b"\x1b[C",
        lambda i: f"frame {i} row 0".encode(),
        n,
        name="floor",
    )
    cmd = [py, "-m", "soundsync_tui", str(large), "--no-audio", "--no-images"]
    right = key_latency(
        cmd, tmp, b"\x1b[C", lambda i: f"frame {i} ".encode(), n, env=env, name="right"
    )
    # zoomed in to the closest zoom, every step moves the playhead's columns
    step = (cmd, tmp, b"\x1b[C", lambda i: f"frame {i} ".encode(), n)
    right_zoomed = key_latency(
        *step, env=env, setup=b"+" * 40, shows=b"zoom 16 col/fr", name="right_zoomed"
    )
    # and at 4 columns a frame (session 1's closest zoom): in to 16, out twice
    right_zoomed4 = key_latency(
        *step, env=env, setup=b"+" * 40 + b"--", shows=b"zoom 4 col/fr", name="right_zoomed4"
    )
    # insert: step one frame (not timed), then time '1' until the info bar
    # says that the event was inserted on that frame
    insert = insert_latency(cmd, tmp, 5 if quick else 15, env=env)
    print(f"floor_key_ms {floor * 1000:.1f}")
    print(f"editor_right_ms {right * 1000:.1f} (whole file in view)")
    print(
        f"editor_right_zoomed_ms {right_zoomed * 1000:.1f} (the closest zoom, 16 columns a frame)"
    )
    print(f"editor_right_zoomed4_ms {right_zoomed4 * 1000:.1f} (4 columns a frame)")
    print(f"editor_insert_ms {insert * 1000:.1f}")
    print(
        f"key_latency_vs_floor_ratio {right / floor:.2f} (right), "
        f"{right_zoomed / floor:.2f} (right, zoomed in), "
        f"{right_zoomed4 / floor:.2f} (right, 4 col/fr), "
        f"{insert / floor:.2f} (insert)  (goal <= 2)"
    )
    # CPU a key (every thread of the process, the frame's output included): what
    # the wall clock means on a loaded machine; insert's includes its step right
    print("cpu_per_key_ms " + ", ".join(f"{k} {v * 1000:.1f}" for k, v in CPU.items()))
    return 0


def main() -> int:
    quick = "--quick" in sys.argv
    startup_only = "--startup-only" in sys.argv
    runs = 3 if quick else 11
    if "--runs" in sys.argv:
        runs = int(sys.argv[sys.argv.index("--runs") + 1])
    keys_only = "--keys-only" in sys.argv
    py = sys.executable
    tmp = Path(tempfile.mkdtemp())
    # cells: the Kitty/Sixel query of textual-image waits for an answer that this
    # pty never gives (a real terminal answers at once); it is measured apart
    env = dict(
        os.environ,
        XDG_CACHE_HOME=str(tmp / "cache"),
        XDG_STATE_HOME=str(tmp / "state"),
        XDG_CONFIG_HOME=str(tmp / "config"),
        SOUNDSYNC_TUI_GRAPHICS="cells",
    )
    try:
        demo = tmp / "demo"
        shutil.copytree(ROOT / "soundsync_tui" / "demo" / "frog", demo)
        (tmp / "bare.py").write_text(BARE)
        (tmp / "floor.py").write_text(FLOOR)
        # an installed package has its bytecode compiled (pip does it at install
        # time, as it has for Textual); this checkout is editable and this machine
        # sets PYTHONDONTWRITEBYTECODE=1, which would have the editor compile each
        # of its modules from source at every start (~30 ms here)
        subprocess.run([py, "-m", "compileall", "-q", str(ROOT / "soundsync_tui")], check=True)
        if keys_only:
            return key_latencies(py, tmp, env, quick)
        # interleaved, so a change in the machine's load hits both alike
        bare_t, editor_t = [], []
        bare_cpu, editor_cpu = [], []  # CPU seconds until killed at the first frame
        for _ in range(runs):
            bare_t.append(startup([py, str(tmp / "bare.py")], b"READY-0", cpu=bare_cpu))
            editor_t.append(
                startup(
                    [py, "-m", "soundsync_tui", "frog.track", "--no-audio"],
                    b"frame 0",
                    cwd=demo,
                    env=env,
                    cpu=editor_cpu,
                )
            )
        bare, editor = statistics.median(bare_t), statistics.median(editor_t)
        if startup_only:
            # the CPU time is less at the mercy of other processes on a shared
            # machine; the editor's includes what it did between its first frame
            # and the kill (a few ms of the work that follows the frame)
            bare_c, editor_c = statistics.median(bare_cpu), statistics.median(editor_cpu)
            print(f"bare_first_frame_ms {bare * 1000:.0f}")
            print(f"editor_first_frame_ms {editor * 1000:.0f}")
            print(f"startup_vs_bare_ratio {editor / bare:.2f}  (goal <= 1.3)")
            pairs = " ".join(f"{e / b:.2f}" for b, e in zip(bare_t, editor_t, strict=True))
            print(f"pair_ratios {pairs}")
            print(f"bare_cpu_ms {bare_c * 1000:.0f}  editor_cpu_ms {editor_c * 1000:.0f}")
            print(f"startup_cpu_vs_bare_ratio {editor_c / bare_c:.2f}")
            return 0
        auto_env = dict(env, SOUNDSYNC_TUI_GRAPHICS="auto")
        auto = statistics.median(
            startup(
                [py, "-m", "soundsync_tui", "frog.track", "--no-audio"],
                b"frame 0",
                cwd=demo,
                env=auto_env,
            )
            for _ in range(max(3, runs // 3))
        )
        print(f"editor_first_frame_with_graphics_query_ms {auto * 1000:.0f}")
        print(f"bare_first_frame_ms {bare * 1000:.0f}")
        print(f"editor_first_frame_ms {editor * 1000:.0f}")
        print(f"startup_vs_bare_ratio {editor / bare:.2f}  (goal <= 1.3)")

        return key_latencies(py, tmp, env, quick)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
