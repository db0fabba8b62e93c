"""Development tools for soundsync-tui's tests and benchmarks; not installed.

``pip install -e .`` installs only ``soundsync_tui``; this package is imported
from the repository root (pytest puts the root on ``sys.path`` through
``pythonpath`` in ``pyproject.toml``; the ``bench/`` scripts insert it).  The
editor never imports it (an import-linter contract says so).

- :mod:`.capture` -- a sound card made of files, for tests and benchmarks of
  the real player (writes the ``.asoundrc``);
- :mod:`.fake_player` -- a recording fake player for the editor's UI tests;
- :mod:`.settle` -- waits for the editor's pilot tests (``started``: the start-up
  after the first frame is done; ``opened``; ``until``), never fixed sleeps;
- :mod:`.evaluation` -- speech with known phoneme timings (espeak-ng), a
  sentence corpus and frame scoring, for measuring recognizers.
"""
