"""The exported Blender script, run in real Blender: the ``bpy`` package
(Blender as a Python module, about 370 MB) in its own virtualenv,
``.venv-blender`` beside the checkout (bpy needs numpy < 2, so it cannot
share the project's).  The first run makes it (``pip install bpy==5.0.1``);
``BLENDER_PYTHON`` may name another Python that imports bpy.  When bpy
cannot be had, the tests fail under CI and are skipped with that reason
elsewhere."""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from soundsync_tui.cli import main
from soundsync_tui.model.curves import weights_at
from soundsync_tui.model.track import load_track

ROOT = Path(__file__).resolve().parents[2]

DRIVER = r"""
import json, runpy, sys
import bpy

keys = json.loads(sys.argv[2])
bpy.ops.wm.read_factory_settings(use_empty=True)
mesh = bpy.data.meshes.new("face")
mesh.from_pydata([(0, 0, 0), (1, 0, 0), (0, 1, 0)], [], [(0, 1, 2)])
obj = bpy.data.objects.new("face", mesh)
bpy.context.scene.collection.objects.link(obj)
bpy.context.view_layer.objects.active = obj
obj.shape_key_add(name="Basis")
for k in keys:
    obj.shape_key_add(name=k)
runpy.run_path(sys.argv[1], run_name="__main__")
scene = bpy.context.scene
out = {"fps": scene.render.fps / scene.render.fps_base, "start": scene.frame_start,
       "end": scene.frame_end, "values": {}}
blocks = obj.data.shape_keys.key_blocks
for frame in json.loads(sys.argv[3]):
    scene.frame_set(scene.frame_start + frame)
    out["values"][str(frame)] = {k: blocks[k].value for k in keys}
print("RESULT" + json.dumps(out))
"""


BPY = "bpy==5.0.1"


def _imports_bpy(exe: str) -> bool:
    if not Path(exe).exists():
        return False
    run = subprocess.run([exe, "-c", "import bpy"], capture_output=True, timeout=120)
    return run.returncode == 0


@pytest.fixture(scope="session")
def blender_python() -> str:
    exe = os.environ.get("BLENDER_PYTHON")
    if exe is None:
        venv = ROOT / ".venv-blender"
        exe = str(venv / "bin" / "python")
        if not _imports_bpy(exe):
            subprocess.run([sys.executable, "-m", "venv", str(venv)], check=False, timeout=300)
            subprocess.run([exe, "-m", "pip", "install", "-q", BPY], check=False, timeout=1800)
    if not _imports_bpy(exe):
        message = (
            f"Blender as a Python module ({BPY}) could not be installed into "
            ".venv-blender (it needs Python 3.11 and PyPI); set BLENDER_PYTHON to a Python "
            "that imports bpy"
        )
        if os.environ.get("CI"):
            pytest.fail(message)
        pytest.skip(message)
    return exe


def test_the_script_keys_the_shape_keys_in_real_blender(frog, tmp_path, blender_python):
    exe = blender_python
    script = tmp_path / "keys.py"
    assert main(["export", str(frog / "frog.track"), "--keytrack", "head", "-o", str(script)]) == 0
    keys = ["open", "closed", "wide", "open2", "croak"]
    frames = [0, 3, 5, 6, 9, 17, 20, 22, 40, 61, 83]
    driver = tmp_path / "driver.py"
    driver.write_text(DRIVER)
    run = subprocess.run(
        [exe, str(driver), str(script), json.dumps(keys), json.dumps(frames)],
        capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    line = next((x for x in run.stdout.splitlines() if x.startswith("RESULT")), None)
    assert line is not None, run.stdout[-2000:] + run.stderr[-2000:]
    got = json.loads(line[len("RESULT") :])
    assert got["fps"] == pytest.approx(24)
    events = load_track(frog / "frog.track").keytrack("head").events
    for f in frames:
        want = weights_at(events, f)
        for k in keys:
            assert got["values"][str(f)][k] == pytest.approx(want.get(k, 0.0), abs=1e-5), (f, k)
    assert got["end"] >= got["start"] + 83


def test_a_missing_shape_key_is_named_before_anything_is_keyed(frog, tmp_path, blender_python):
    exe = blender_python
    script = tmp_path / "keys.py"
    assert main(["export", str(frog / "frog.track"), "--keytrack", "head", "-o", str(script)]) == 0
    driver = tmp_path / "driver.py"
    driver.write_text(DRIVER)
    run = subprocess.run(
        [exe, str(driver), str(script), json.dumps(["open", "closed"]), "[0]"],
        capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert run.returncode != 0
    assert "no shape key for: croak, open2, wide" in run.stderr
