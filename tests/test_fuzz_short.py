"""A short fuzz run of every target of ``fuzz/`` (parser, views, edits, sound,
image): coverage-guided with atheris when it is installed (``.[fuzz]``), else
the seed corpus plus random mutations from ``fuzz/mutate.py``, so the suite
needs no compiler and still exercises every target.  Any exception a target
does not document, or a broken round trip, fails the test and names the input
class.  Long runs: ``python fuzz/run.py all --seconds 300`` (bench/RESULTS.md)."""

from __future__ import annotations

import json
import os
import random
import subprocess
import sys
from pathlib import Path

import pytest

from fuzz import targets
from fuzz.mutate import mutate
from fuzz.run import NAMES, Tally, have_atheris, run_python, seeds

ROOT = Path(__file__).resolve().parents[1]
PYTHON_RUNS = {"parser": 3000, "views": 1500, "edits": 1500, "sound": 1500, "image": 800}
ATHERIS_RUNS = 500
# SOUNDSYNC_FUZZ_ENGINE=python: the run CI makes without atheris, here too
USE_ATHERIS = have_atheris() and os.environ.get("SOUNDSYNC_FUZZ_ENGINE") != "python"


def test_every_target_has_seeds_and_passes_them():
    assert sorted(targets.TARGETS) == sorted(NAMES)
    for name in NAMES:
        found = seeds(name)
        assert len(found) >= 5, name
        assert sum(map(len, found)) < 20_000, name  # the corpora stay small
        for data in found:
            targets.TARGETS[name](data)


@pytest.mark.parametrize("name", NAMES)
def test_short_fuzz_run(name):
    if USE_ATHERIS:
        r = subprocess.run(
            [sys.executable, str(ROOT / "fuzz" / "run.py"), name, "--runs", str(ATHERIS_RUNS)]
            + ["--json", "--no-save", "--seed", "1"],
            capture_output=True,
            text=True,
            timeout=120,
            cwd=ROOT,
        )
        lines = [line for line in r.stdout.splitlines() if line.startswith("{")]
        assert lines, (r.returncode, r.stderr[-2000:])
        summary = json.loads(lines[-1])
        assert summary["engine"] == "atheris"
        assert summary["executions"] >= ATHERIS_RUNS
    else:
        summary = run_python(name, None, PYTHON_RUNS[name], seed=1, save=False)
        assert summary["executions"] == PYTHON_RUNS[name]
    assert summary["findings"] == {}, summary
    assert summary["exceptions"] == 0 and summary["round_trip_failures"] == 0


def test_the_mutator_changes_inputs_and_is_deterministic():
    base = seeds("parser")
    a = [mutate(d, random.Random(5), base) for d in base]
    b = [mutate(d, random.Random(5), base) for d in base]
    assert a == b
    assert sum(x != y for x, y in zip(a, base, strict=True)) >= len(base) // 2


def test_the_harness_counts_crashes_and_broken_round_trips():
    tally = Tally("parser", "python", save=False)

    def crashes(data):
        raise KeyError(data)

    def breaks(data):
        raise targets.RoundTripFailure("dump differs (3 vs 4 bytes)")

    assert tally.run(crashes, b"x").startswith("exception: KeyError at")
    assert tally.run(breaks, b"y") == "roundtrip: dump differs"
    assert tally.run(lambda data: None, b"z") is None
    s = tally.summary()
    assert (s["executions"], s["exceptions"], s["round_trip_failures"]) == (3, 1, 1)


def test_the_targets_catch_a_broken_property(monkeypatch):
    """Each target's check can fail: a dump that loses a byte, a format that
    adds a line each time, an edit whose line is not written, a loader that
    raises something undocumented."""
    monkeypatch.setattr(targets, "dump_bytes", lambda doc: b"?")
    with pytest.raises(targets.RoundTripFailure):
        targets.parser(b"fps 24\n")
    with pytest.raises(targets.RoundTripFailure):
        targets.edits(b"\0\0\0\0fps 24\nbegin keytrack a\n\tevent 1 x flat 1\nend\n")
    monkeypatch.undo()

    monkeypatch.setattr(targets, "format_text", lambda doc: doc.dump() + "\n")
    with pytest.raises(targets.RoundTripFailure, match="idempotent"):
        targets.views(b"fps 24\n")
    monkeypatch.undo()

    def undocumented(*args, **kwargs):
        raise ZeroDivisionError

    monkeypatch.setattr(targets, "open_sound", undocumented)
    with pytest.raises(ZeroDivisionError):
        targets.sound(seeds("sound")[0])
    monkeypatch.setattr(targets, "decode", undocumented)
    with pytest.raises(ZeroDivisionError):
        targets.image(seeds("image")[0])
