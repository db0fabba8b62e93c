import subprocess
import sys
import textwrap
from importlib.metadata import EntryPoint
from pathlib import Path

import numpy as np
import pytest

from soundsync_tui.recognizers.registry import (
    GROUP,
    RecognizerFailed,
    Registry,
    UnknownRecognizer,
    run_isolated,
)


def test_builtins_are_found_through_the_entry_point_group():
    assert Registry().names() == ["dialog", "onset", "phoneme", "volume"]


def test_names_and_specs_do_not_import_plugins():
    code = textwrap.dedent(
        """
        import sys
        from soundsync_tui.recognizers.registry import Registry
        r = Registry()
        names = r.names()
        targets = [t.name for t in r.spec("volume").active_targets()]
        loaded = [n for n in names if f"soundsync_tui.recognizers.{n}" in sys.modules]
        print(names, targets, loaded, "textual" in sys.modules)
        """
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == (
        "['dialog', 'onset', 'phoneme', 'volume'] ['closed', 'half', 'extreme'] [] False"
    )


def test_a_wrong_name_lists_what_is_installed():
    with pytest.raises(UnknownRecognizer) as info:
        Registry().load("lipsinc")
    assert "'lipsinc'" in str(info.value)
    assert "dialog, onset, phoneme, volume" in str(info.value)


PLUGIN = """
from soundsync_tui.recognizers.base import Match, Recognizer, Result

class GoodRecognizer(Recognizer):
    name = "good"
    def run(self, mono, rate, fps, settings, job, *, text=None):
        return Result([Match(0, "beep", float(settings["gain"]))])

class BadRecognizer(Recognizer):
    name = "bad"
    def run(self, mono, rate, fps, settings, job, *, text=None):
        return 1 / 0

class NotARecognizer:
    pass

class SillyRecognizer(Recognizer):
    name = "silly"
    def run(self, mono, rate, fps, settings, job, *, text=None):
        return Result([Match(0, "beep"), Match(3, "nonsense\x1b[2J")])
"""

CONFIG = """begin recognizer {name}
    setting gain float 0 1 0.5
    target beep
end
"""


def _install(tmp_path):
    """A third-party plug-in package with a real dist-info, on sys.path for a subprocess."""
    pkg = tmp_path / "thirdparty"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "plug.py").write_text(PLUGIN)
    (pkg / "broken.py").write_text("raise ImportError('needs libfoo')\n")
    for name in ("good", "bad", "broken", "odd", "silly"):
        (pkg / f"{name}.config").write_text(CONFIG.format(name=name))
    dist = tmp_path / "thirdparty-1.0.dist-info"
    dist.mkdir()
    (dist / "METADATA").write_text("Metadata-Version: 2.1\nName: thirdparty\nVersion: 1.0\n")
    (dist / "entry_points.txt").write_text(
        f"[{GROUP}]\ngood = thirdparty.plug:GoodRecognizer\nbad = thirdparty.plug:BadRecognizer\n"
        "broken = thirdparty.broken:Whatever\nodd = thirdparty.plug:NotARecognizer\n"
        "silly = thirdparty.plug:SillyRecognizer\n"
    )


def test_third_party_plugins_are_found_run_and_isolated(tmp_path):
    _install(tmp_path)
    code = textwrap.dedent(
        """
        import numpy as np
        from soundsync_tui.recognizers.base import RecognizerError
        from soundsync_tui.recognizers.registry import Registry, run_isolated
        r = Registry()
        print(r.names())
        x = np.zeros(800, np.float32)
        print(run_isolated(r.load("good"), x, 8000, 24, {"gain": "0.25"}).matches)
        for name in ("bad", "broken", "odd", "silly"):
            try:
                rec = r.load(name)
                run_isolated(rec, x, 8000, 24)
            except RecognizerError as exc:
                print(name, "FAILED", str(exc).encode("unicode_escape").decode())
        print(r.load("volume").spec.name)
        """
    )
    env = {"PYTHONPATH": str(tmp_path), "PATH": "/usr/bin:/bin"}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert out.returncode == 0, out.stderr
    lines = out.stdout.splitlines()
    assert lines[0] == (
        "['bad', 'broken', 'dialog', 'good', 'odd', 'onset', 'phoneme', 'silly', 'volume']"
    )
    assert lines[1] == "[Match(frame=0, target='beep', strength=0.25)]"
    assert lines[2].startswith("bad FAILED recognizer 'bad' raised ZeroDivisionError")
    assert "plug.py:" in lines[2]
    assert "broken FAILED recognizer 'broken' failed to import" in lines[3]
    assert "needs libfoo" in lines[3]
    assert "odd FAILED" in lines[4] and "is not a Recognizer class" in lines[4]
    assert lines[5].startswith("silly FAILED") and "unusable match" in lines[5]
    assert "nonsense" in lines[5]
    assert lines[6] == "volume"


def test_a_plugin_without_its_config_is_reported():
    ep = EntryPoint("ghost", "soundsync_tui.recognizers.volume:VolumeRecognizer", GROUP)
    r = Registry([ep])
    with pytest.raises(RecognizerFailed) as info:
        r.load("ghost")
    assert "ghost.config" in str(info.value)


def test_run_isolated_passes_recognizer_errors_through():
    from soundsync_tui.recognizers.base import RecognizerError

    volume = Registry().load("volume")
    with pytest.raises(RecognizerError) as info:
        run_isolated(volume, np.zeros(100), 8000, 24, {"min_hold": "0"})
    assert not isinstance(info.value, RecognizerFailed)
    assert "min_hold must be between 1 and 48" in str(info.value)


def test_core_does_not_import_textual():
    code = (
        "import sys, soundsync_tui.recognizers.registry, soundsync_tui.recognizers.apply, "
        "soundsync_tui.recognizers.links, soundsync_tui.recognizers.phoneme, "
        "soundsync_tui.recognizers.dialog, soundsync_tui.recognizers.volume, "
        "soundsync_tui.recognizers.onset, soundsync_dev.evaluation.scoring; "
        "print('textual' in sys.modules)"
    )
    root = Path(__file__).resolve().parents[2]  # soundsync_dev is imported from the repository
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=root
    )
    assert out.stdout.strip() == "False"


@pytest.mark.parametrize("name", ["volume", "onset", "phoneme", "dialog"])
def test_progress_is_reported_and_cancel_stops(hello, name):
    from soundsync_tui.recognizers.base import Cancelled

    rec = Registry().load(name)
    seen = []
    rec.recognize(hello.samples, hello.rate, 24, progress=seen.append, text=hello.text)
    assert seen == sorted(seen) and seen[-1] == 1.0 and len(seen) >= 3
    with pytest.raises(Cancelled):
        rec.recognize(hello.samples, hello.rate, 24, cancel=lambda: len(seen) > 0, text=hello.text)


def test_a_broken_config_is_reported_with_its_file_and_line(tmp_path):
    pkg = tmp_path / "brokencfg"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "rec.py").write_text(
        "from soundsync_tui.recognizers.base import Recognizer\nclass R(Recognizer):\n    pass\n"
    )
    (pkg / "zap.config").write_text("begin recognizer zap\n    setting x float 0 1 7\nend\n")
    code = textwrap.dedent(
        """
        from importlib.metadata import EntryPoint
        from soundsync_tui.recognizers.registry import Registry, RecognizerFailed, GROUP
        r = Registry([EntryPoint("zap", "brokencfg.rec:R", GROUP)])
        try:
            r.spec("zap")
        except RecognizerFailed as exc:
            print(exc)
        """
    )
    env = {"PYTHONPATH": str(tmp_path), "PATH": "/usr/bin:/bin"}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert out.returncode == 0, out.stderr
    assert f"{pkg / 'zap.config'}:2:25: error: default 7.0 of x is outside 0.0..1.0" in out.stdout
