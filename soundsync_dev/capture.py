"""A sound card made of files, for tests and benchmarks of the real player.

:func:`make_capture_home` writes, in a folder meant to be used as ``HOME``, an
``.asoundrc`` whose default ALSA PCM is ``type file`` over ``null``: PortAudio
sees a real output device, and every stream opened on it is written, as a WAV
stream, into a small pacing program that consumes it at the stream's real rate
(a bare ``null`` PCM swallows samples as fast as they come, so callbacks would
spin) and stores the samples in ``capture-<n>.raw`` with ``capture-<n>.json``
describing them.  PortAudio reads the ALSA configuration when ``sounddevice``
is imported, so run the player in a subprocess with ``HOME`` set to the folder
(:func:`capture_env`).  :func:`read_captures` returns what was played.

Nothing here is used by the editor itself.
"""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path

import numpy as np

_PACER = r'''
"""Read a WAV stream from stdin at its real rate; store samples and format."""
import json, os, struct, sys, time
folder = sys.argv[1]
n = 0
while os.path.exists(os.path.join(folder, f"capture-{n}.json")):
    n += 1
fd = sys.stdin.fileno()
def read_exact(k):
    b = b""
    while len(b) < k:
        c = os.read(fd, k - len(b))
        if not c:
            break
        b += c
    return b
hdr = read_exact(44)
if len(hdr) < 44 or hdr[:4] != b"RIFF":
    sys.exit(0)
tag, ch, rate, byte_rate, align, bits = struct.unpack("<HHIIHH", hdr[20:36])
meta = {"rate": rate, "channels": ch, "bits": bits, "header_format_tag": tag}
with open(os.path.join(folder, f"capture-{n}.json.tmp"), "w") as fh:
    json.dump(meta, fh)
os.replace(os.path.join(folder, f"capture-{n}.json.tmp"), os.path.join(folder, f"capture-{n}.json"))
out = open(os.path.join(folder, f"capture-{n}.raw"), "wb", buffering=0)
t0 = time.monotonic()
total = 0
while True:
    b = os.read(fd, 1024)  # small steps: the stream's callbacks come at an even pace
    if not b:
        break
    out.write(b)
    total += len(b)
    ahead = t0 + total / byte_rate - time.monotonic()
    if ahead > 0:
        time.sleep(ahead)
out.close()
'''


def make_capture_home(folder: str | os.PathLike) -> Path:
    """Write ``.asoundrc`` and the pacer into ``folder`` and return it."""
    folder = Path(folder).resolve()
    folder.mkdir(parents=True, exist_ok=True)
    pacer = folder / "pacer.py"
    pacer.write_text(_PACER)
    # The plug turns whatever the client sends into float32, so captures are
    # always FLOAT_LE (pcm_file's WAV header calls that PCM, so it is forced here).
    (folder / ".asoundrc").write_text(
        "pcm.!default {\n"
        "  type plug\n"
        '  slave { pcm "soundsync_capture"; format FLOAT_LE }\n'
        "}\n"
        "pcm.soundsync_capture {\n"
        "  type file\n"
        '  slave.pcm "null"\n'
        f'  file "|{sys.executable} {pacer} {folder}"\n'
        '  format "wav"\n'
        "}\n"
    )
    return folder


def capture_env(folder: str | os.PathLike) -> dict[str, str]:
    """An environment for a subprocess that plays into ``folder``'s captures."""
    env = dict(os.environ)
    env["HOME"] = str(folder)
    for var in ("ALSA_CONFIG_PATH", "PULSE_SERVER", "AUDIODEV"):
        env.pop(var, None)
    return env


def read_captures(folder: str | os.PathLike) -> list[tuple[int, np.ndarray]]:
    """Every capture in ``folder``, in order, as ``(rate, float32 (n, channels))``."""
    folder = Path(folder)
    out = []
    n = 0
    while (folder / f"capture-{n}.json").exists():
        meta = json.loads((folder / f"capture-{n}.json").read_text())
        raw = (folder / f"capture-{n}.raw").read_bytes()
        ch = meta["channels"]
        if meta["bits"] != 32:
            raise ValueError(f"capture-{n} is not float32 ({meta})")
        data = np.frombuffer(raw[: len(raw) // 4 * 4], "<f4")
        out.append((int(meta["rate"]), data[: len(data) // ch * ch].reshape(-1, ch)))
        n += 1
    return out
