"""The built-in targets' standard images, and finding a plug-in's files."""

import subprocess
import sys
import textwrap

import numpy as np
import pytest

from soundsync_tui.images.load import load_image
from soundsync_tui.recognizers import target_images
from soundsync_tui.recognizers.registry import Registry, UnknownRecognizer


@pytest.mark.parametrize("name", ["dialog", "phoneme", "volume"])
def test_every_mouth_target_has_its_standard_image(name):
    registry = Registry()
    spec = registry.spec(name)
    pictures = {}
    for target in spec.targets:
        assert target.image, f"{name} target {target.name} names no image"
        path = registry.resource_path(name, target.image)
        assert path is not None and path.parent.name == "recognizers", target
        picture = load_image(path)  # as the editor loads it
        assert picture.rgb.shape == (24, 32, 3)
        # the committed file is the generator's drawing
        drawn = np.asarray(target_images.draw(target_images.MOUTHS[path.stem]))
        assert np.array_equal(picture.rgb, drawn), path.name
        pictures.setdefault(target.when, []).append(picture.rgb.tobytes())
    for group in pictures.values():  # within a shape set no two look the same
        assert len(set(group)) == len(group)


def test_the_generator_writes_every_image(tmp_path):
    written = target_images.main(tmp_path)
    assert sorted(p.name for p in written) == sorted(f"{n}.png" for n in target_images.MOUTHS)
    assert all(load_image(p).rgb.shape == (24, 32, 3) for p in written)


def test_resource_path_refuses_what_is_not_a_plain_file_beside_the_module():
    registry = Registry()
    assert registry.resource_path("volume", "volume.config").name == "volume.config"
    for bad in ("", ".", "..", "../volume.py", "sub/x.png", "..\\x.png", "missing.png"):
        assert registry.resource_path("volume", bad) is None, bad
    with pytest.raises(UnknownRecognizer, match="installed: dialog, onset, phoneme, volume"):
        registry.resource_path("lipsinc", "A.png")


def test_a_plugins_file_is_found_without_importing_the_plugin(tmp_path):
    pkg = tmp_path / "mouths"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "rec.py").write_text("raise ImportError('never imported')\n")
    (pkg / "wide.png").write_bytes(b"not really a png")
    code = textwrap.dedent(
        """
        import sys
        from importlib.metadata import EntryPoint
        from soundsync_tui.recognizers.registry import GROUP, Registry
        r = Registry([EntryPoint("lips", "mouths.rec:Lips", GROUP)])
        print(r.resource_path("lips", "wide.png"))
        print(r.resource_path("lips", "narrow.png"), "mouths.rec" in sys.modules)
        """
    )
    env = {"PYTHONPATH": str(tmp_path), "PATH": "/usr/bin:/bin"}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert out.returncode == 0, out.stderr
    assert out.stdout.splitlines() == [str(pkg / "wide.png"), "None False"]


def test_a_plugin_whose_package_is_missing_has_no_files():
    from importlib.metadata import EntryPoint

    from soundsync_tui.recognizers.registry import GROUP

    r = Registry([EntryPoint("ghost", "no_such_package_here.rec:R", GROUP)])
    assert r.resource_path("ghost", "A.png") is None
