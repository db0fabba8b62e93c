"""The architecture rules that the import-linter contracts (pyproject.toml) do
not check: module sizes, and that importing the core leaves the UI unloaded."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "soundsync_tui"
MODULE_LIMIT = 400
SCREEN_LIMIT = 600
CORE = ("model", "audio", "images", "recognizers", "interop")
UI = ("textual", "rich", "textual_image")


def _limit(path: Path) -> int:
    return SCREEN_LIMIT if path.parent == PACKAGE / "screens" else MODULE_LIMIT


def test_the_limits_apply_to_screens_and_other_modules():
    assert _limit(PACKAGE / "screens" / "editor.py") == 600
    assert _limit(PACKAGE / "widgets" / "preview.py") == 400
    assert _limit(PACKAGE / "session.py") == 400
    assert len(list(PACKAGE.rglob("*.py"))) > 50  # the walk finds the package


def test_no_module_over_400_lines_and_no_screen_over_600():
    too_long = []
    for path in sorted(PACKAGE.rglob("*.py")):
        with path.open(encoding="utf-8") as f:
            n = sum(1 for _ in f)
        if n > _limit(path):
            too_long.append(f"{path.relative_to(ROOT)}: {n} lines (limit {_limit(path)})")
    assert too_long == []


def test_importing_every_core_module_loads_no_ui_package():
    code = f"""
import importlib, pkgutil, sys
names = []
for pkg_name in {[f"soundsync_tui.{p}" for p in CORE]!r}:
    pkg = importlib.import_module(pkg_name)
    names.append(pkg_name)
    for info in pkgutil.walk_packages(pkg.__path__, pkg_name + "."):
        importlib.import_module(info.name)
        names.append(info.name)
ui = {UI!r}
loaded = sorted(m for m in sys.modules if m.split(".")[0] in ui)
print(len(names), " ".join(loaded))
"""
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=120, cwd=ROOT
    )
    assert out.returncode == 0, out.stderr
    count, _, loaded = out.stdout.strip().partition(" ")
    assert int(count) > 40  # every module of the core was imported
    assert loaded == ""


def test_every_format_note_the_code_cites_is_in_docs_format_md():
    notes = (ROOT / "docs" / "format.md").read_text(encoding="utf-8")
    written = set(re.findall(r"^### §(\d+)\. ", notes, flags=re.M))
    cited = {}
    for path in [*PACKAGE.rglob("*.py"), *(ROOT / "tests").rglob("*.py")]:
        text = path.read_text(encoding="utf-8")
        for group in re.findall(r"FORMAT-NOTES((?:[\s,]+§\d+)+)", text):
            for n in re.findall(r"§(\d+)", group):
                cited.setdefault(n, path.relative_to(ROOT))
    assert {"1", "10", "13"} <= set(cited)  # the scan finds the citations
    assert {n: str(p) for n, p in cited.items() if n not in written} == {}
