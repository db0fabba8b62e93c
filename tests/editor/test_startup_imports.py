"""What the editor does before its first frame (issue #12, item 8): started for
real (``soundsync-tui TRACK``, in a pseudo-terminal), it is stopped when the
driver writes the first frame, and the modules and widgets it has by then are
checked.  The sound, images, audio, recognizers, file formats, dialogs, the
journal and the lock, and the problems panel all come after that frame; a
module-level import that brings one of them back fails here (behaviour, not
timing: bench/ui.py times the start-up).  The garbage collector is off until
the first frame, and on after it."""

from __future__ import annotations

import fcntl
import json
import os
import select
import struct
import subprocess
import sys
import termios
import time

from tests.editor.conftest import copy_demo

# run in the editor's process: at the first frame, what is loaded and mounted
AT_FIRST_FRAME = """
import os, sys
from textual.drivers import linux_driver

write = linux_driver.LinuxDriver.write

def first_frame(self, data):
    write(self, data)
    if "frame 0" in data and not hasattr(first_frame, "seen"):
        first_frame.seen = True
        modules = sorted(sys.modules)  # (before this report's own json)
        import gc, json
        from textual._context import active_app
        app = active_app.get()
        report = {
            "modules": modules,
            "widgets": [type(w).__name__ for w in app.screen.walk_children(with_self=True)],
            "text": data,
            "gc_at_first_frame": gc.isenabled(),
        }

        def later():
            report["gc_later"] = gc.isenabled()
            report["frozen_later"] = gc.get_freeze_count()
            with open(os.environ["FIRST_FRAME_REPORT"], "w") as f:
                json.dump(report, f)
            os._exit(0)

        app.set_timer(0.3, later)

linux_driver.LinuxDriver.write = first_frame
from soundsync_tui.cli import main
sys.exit(main(sys.argv[1:]))
"""

# third-party packages the first frame does without
HEAVY = ("numpy", "PIL", "soundfile", "sounddevice", "pocketsphinx", "scipy", "textual_image")
# and the editor's own modules that come after it
LATER = (
    "soundsync_tui.audio",
    "soundsync_tui.images",
    "soundsync_tui.recognizers",
    "soundsync_tui.interop",
    "soundsync_tui.journal",
    "soundsync_tui.lockfile",
    "soundsync_tui.screens.dialogs",
    "soundsync_tui.screens.conflict",
    "soundsync_tui.screens.interop_dialog",
    "soundsync_tui.screens.recognize",
    "soundsync_tui.widgets.palette",
    "soundsync_tui.widgets.preview",
)


def _first_frame(tmp_path, *args: str, size=(200, 50)) -> dict:
    track = copy_demo(tmp_path / "frog", classic=False)
    report = tmp_path / "first-frame.json"
    env = dict(
        os.environ,
        TERM="xterm-256color",
        SOUNDSYNC_TUI_GRAPHICS="cells",  # (auto probes the terminal with textual-image)
        SOUNDSYNC_TUI_STATE=str(tmp_path / "state"),
        XDG_CONFIG_HOME=str(tmp_path / "config"),
        XDG_CACHE_HOME=str(tmp_path / "cache"),
        FIRST_FRAME_REPORT=str(report),
    )
    master, slave = os.openpty()
    fcntl.ioctl(slave, termios.TIOCSWINSZ, struct.pack("HHHH", size[1], size[0], 0, 0))
    proc = subprocess.Popen(
        [sys.executable, "-c", AT_FIRST_FRAME, str(track), *args],
        stdin=slave,
        stdout=slave,
        stderr=slave,
        cwd=track.parent,
        env=env,
        start_new_session=True,
    )
    os.close(slave)
    out = b""
    deadline = time.monotonic() + 60
    try:
        while proc.poll() is None and time.monotonic() < deadline:
            if select.select([master], [], [], 0.2)[0]:
                try:
                    out += os.read(master, 65536)
                except OSError:
                    break
    finally:
        if proc.poll() is None:
            proc.kill()
        proc.wait()
        os.close(master)
    assert report.exists(), out.decode("utf-8", "replace")[-2000:]
    return json.loads(report.read_text())


def _loaded(modules: list[str], names) -> list[str]:
    return [m for m in modules if any(m == n or m.startswith(n + ".") for n in names)]


def test_the_first_frame_comes_before_the_heavy_modules_and_the_problems_panel(tmp_path):
    found = _first_frame(tmp_path)  # the demo as it ships, its sound and images
    assert _loaded(found["modules"], HEAVY) == []
    assert _loaded(found["modules"], LATER) == []
    assert "json" not in found["modules"]  # (the journal's and the lock's)
    widgets = found["widgets"]
    # what an animator needs is there: the information bar, the lanes, the footer
    assert {"InfoBar", "Timeline", "Footer"} <= set(widgets)
    assert "DiagnosticsPanel" not in widgets  # mounted (hidden) after the first frame
    assert "reading the sound" in found["text"]
    # the collector is off for the start-up (cli.py) and on again after the first frame
    assert (found["gc_at_first_frame"], found["gc_later"]) == (False, True)
    # and what the start-up made is out of its passes (a full pass over a long
    # track's objects paused the keys)
    assert found["frozen_later"] > 30_000
