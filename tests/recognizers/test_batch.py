"""Batches: models loaded once per worker, thread pools sized to the cores, the same
tracks byte for byte in this process, a process pool and a Dask cluster, and a
batch that can be resumed (issue #14, deliverables 4 and 5)."""

from __future__ import annotations

import multiprocessing
import os
from concurrent.futures import ProcessPoolExecutor

import pytest
import soundfile as sf

from soundsync_dev.evaluation.corpus import speak_apart
from soundsync_tui.cli import main
from soundsync_tui.recognizers import batch

LINES = {
    "bob": ("Bob, map, pump.", "en-us"),
    "frog": ("I am the frog.", "en-us+f3"),
    "sing": ("We sing all night.", "en"),
}
VOLUME = ["--link", "closed=head.closed", "--link", "half=head.open", "--link", "extreme=head.wide"]
DIALOG = [f"--link={t}=mouth.{t}" for t in "ABCDEFGHX"]


@pytest.fixture(scope="module")
def lines(tmp_path_factory):
    """Three short espeak-ng lines with their transcripts beside them."""
    folder = tmp_path_factory.mktemp("lines")
    spoken = speak_apart([t for t, _ in LINES.values()], [v for _, v in LINES.values()])
    for stem, u in zip(LINES, spoken, strict=True):
        text = u.text
        sf.write(folder / f"{stem}.wav", u.samples, u.rate)
        (folder / f"{stem}.txt").write_text(text)
    return folder


def recognize(lines, keyset, out, recognizer, *extra):
    links = VOLUME if recognizer == "volume" else DIALOG
    sounds = [str(lines / f"{stem}.wav") for stem in LINES]
    args = ["recognize", *sounds, "-r", recognizer, "-k", str(keyset), *links]
    return main([*args, "-fps", "24", "--out-dir", str(out), *extra])


@pytest.fixture
def keyset(tmp_path, keyset_text):
    path = tmp_path / "mouth.keyset"
    path.write_text(keyset_text)
    return path


def tracks(folder):
    return {p.name: p.read_bytes() for p in sorted(folder.glob("*.track"))}


def test_workers_times_threads_never_exceeds_the_cores():
    assert batch.threads_per_worker(1, 2) == 2
    assert batch.threads_per_worker(2, 2) == 1
    assert batch.threads_per_worker(3, 2) == 1
    assert batch.threads_per_worker(2, 8) == 4
    assert set(batch.thread_env(3).values()) == {"3"}
    assert {"OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"} <= set(
        batch.thread_env(1)
    )


def blas_threads():
    from threadpoolctl import threadpool_info

    return [pool["num_threads"] for pool in threadpool_info()]


def one_worker(recognizer: str) -> ProcessPoolExecutor:
    """A spawned pool of one worker started as ``recognize -j`` starts them (one
    numeric thread, ``recognizer`` loaded by the initializer)."""
    return ProcessPoolExecutor(
        max_workers=1,
        mp_context=multiprocessing.get_context("spawn"),
        initializer=batch.init_worker,
        initargs=(1, recognizer, {}),
    )


def test_a_pool_worker_sizes_its_threads_before_numpy_and_loads_the_recognizer_once():
    with one_worker("volume") as pool:
        assert pool.submit(os.getenv, "OMP_NUM_THREADS").result() == "1"
        assert pool.submit(os.getenv, "OPENBLAS_NUM_THREADS").result() == "1"
        # numpy was imported after the limit: its BLAS runs one thread
        assert set(pool.submit(blas_threads).result()) <= {1}
        assert pool.submit(batch.warmed).result() == (1, 1)  # the initializer loaded it


def dialog_decoders(sounds) -> tuple[int, int]:
    """In a pool worker: recognize the sounds with dialog, with their texts and with
    one word replaced; the PocketSphinx decoders and phone searches this process made."""
    from soundsync_tui.recognizers import sphinx, sphinx_search
    from soundsync_tui.recognizers.registry import default_registry

    recognizer = default_registry().load("dialog")
    for samples, rate, text in sounds:
        for words in (text, "banana " + text.split(" ", 1)[1]):
            recognizer.analyse(samples, rate, 24.0, text=words)
    return sphinx._decoder.cache_info().currsize, sphinx_search.made()


def test_a_dialog_worker_holds_two_decoders(lines):
    """One for the cepstral mean, one for the alignment and the free decodings beside
    it (each decoder loads the acoustic model: once, not three times)."""
    sounds = [
        (*sf.read(lines / f"{stem}.wav", dtype="float32"), text)
        for stem, (text, _) in LINES.items()
    ]
    with one_worker("dialog") as pool:
        decoders, searches = pool.submit(dialog_decoders, sounds).result()
    assert decoders == 2
    assert searches >= 1  # a replaced word was decoded freely, in the alignment's decoder


@pytest.mark.parametrize("recognizer", ["volume", "dialog"])
def test_j1_and_j2_write_the_same_tracks_byte_for_byte(lines, keyset, tmp_path, capsys, recognizer):
    one, two = tmp_path / "one", tmp_path / "two"
    assert recognize(lines, keyset, one, recognizer, "-j", "1") == 0, capsys.readouterr().err
    assert recognize(lines, keyset, two, recognizer, "-j", "2") == 0, capsys.readouterr().err
    a, b = tracks(one), tracks(two)
    assert sorted(a) == ["bob.track", "frog.track", "sing.track"]
    assert a == b
    assert all(b"begin keytrack" in data for data in a.values())


def test_skip_existing_resumes_a_batch(lines, keyset, tmp_path, capsys):
    out = tmp_path / "out"
    assert recognize(lines, keyset, out, "volume") == 0
    capsys.readouterr()
    first = tracks(out)
    (out / "frog.track").unlink()
    stamp = (out / "bob.track").stat().st_mtime_ns
    assert recognize(lines, keyset, out, "volume", "--skip-existing") == 0
    captured = capsys.readouterr()
    assert "skipped 2 of 3 sounds" in captured.out
    assert "[1/1]" in captured.out and "frog.wav" in captured.out and "bob.wav" not in captured.out
    assert tracks(out) == first
    assert (out / "bob.track").stat().st_mtime_ns == stamp
    # without it an existing track is an error per file that names both ways out
    assert recognize(lines, keyset, out, "volume") == 1
    err = capsys.readouterr().err
    assert err.count("exists (use --force to replace it, --skip-existing to keep it)") == 3


def test_no_progress_bar_when_stderr_is_not_a_terminal(lines, keyset, tmp_path, capsys):
    assert recognize(lines, keyset, tmp_path / "out", "volume") == 0
    captured = capsys.readouterr()
    assert captured.err == ""
    assert [line[:5] for line in captured.out.splitlines()] == ["[1/3]", "[2/3]", "[3/3]"]


def test_dask_needs_a_scheduler_and_says_when_it_cannot_reach_it(
    lines, keyset, tmp_path, capsys, monkeypatch
):
    pytest.importorskip("distributed")
    monkeypatch.setattr(batch, "CONNECT_TIMEOUT", 1.0)
    assert recognize(lines, keyset, tmp_path / "out", "volume", "--executor", "dask") == 2
    assert "--scheduler" in capsys.readouterr().err
    rc = recognize(
        lines, keyset, tmp_path / "out", "volume", "--executor", "dask", "--scheduler",
        "tcp://127.0.0.1:9",
    )  # fmt: skip
    assert rc == 1
    assert "cannot reach the Dask scheduler" in capsys.readouterr().err


def test_a_dask_cluster_writes_the_same_tracks_as_the_local_pool(lines, keyset, tmp_path, capsys):
    distributed = pytest.importorskip("distributed")
    local = tmp_path / "local"
    for recognizer in ("volume", "dialog"):
        assert recognize(lines, keyset, local / recognizer, recognizer, "-j", "2") == 0
    with distributed.LocalCluster(
        n_workers=2, processes=True, threads_per_worker=1, dashboard_address=None
    ) as cluster:
        address = cluster.scheduler_address
        remote = tmp_path / "dask"
        for recognizer in ("volume", "dialog"):
            rc = recognize(
                lines, keyset, remote / recognizer, recognizer, "--executor", "dask",
                "--scheduler", address,
            )  # fmt: skip
            assert rc == 0, capsys.readouterr().err
            assert tracks(remote / recognizer) == tracks(local / recognizer)
            assert len(tracks(local / recognizer)) == 3
        with distributed.Client(address) as client:
            caches = client.run(batch.warmed)
            threads = client.run(lambda: os.environ.get("OMP_NUM_THREADS"))
    # each worker loaded each recognizer at most once (the cache is keyed by it)
    assert len(caches) == 2
    assert all(1 <= size == loads <= 2 for size, loads in caches.values())
    assert set(threads.values()) == {"1"}  # the nanny's default: one numeric thread


def test_a_progress_bar_with_eta_when_stderr_is_a_terminal(lines, keyset, tmp_path, monkeypatch):
    import io
    import sys

    class Terminal(io.StringIO):
        def isatty(self):
            return True

    err, out = Terminal(), io.StringIO()
    monkeypatch.setattr(sys, "stderr", err)
    monkeypatch.setattr(sys, "stdout", out)
    monkeypatch.setenv("COLUMNS", "100")
    assert recognize(lines, keyset, tmp_path / "out", "volume") == 0
    shown = err.getvalue()
    assert "ETA" in shown and "3/3" in shown
    # the report lines still go to stdout (not a terminal here), one per sound
    assert [line[:5] for line in out.getvalue().splitlines()] == ["[1/3]", "[2/3]", "[3/3]"]


def test_threads_sets_the_numeric_threads_in_this_process(lines, keyset, tmp_path, monkeypatch):
    for name in batch.THREAD_VARIABLES:
        monkeypatch.setenv(name, "7")
    calls = []
    monkeypatch.setattr(batch, "limit_threads", calls.append)
    assert recognize(lines, keyset, tmp_path / "out", "volume", "--threads", "1") == 0
    assert calls == [1]
    assert recognize(lines, keyset, tmp_path / "again", "volume", "--threads", "2") == 0
    assert calls == [1, 2]
    assert recognize(lines, keyset, tmp_path / "default", "volume") == 0
    assert calls == [1, 2, 1]  # -j 1 without --threads: one thread (faster even when idle)
    assert os.environ["OMP_NUM_THREADS"] == "1"  # also for numpy imported after it
    assert recognize(lines, keyset, tmp_path / "no", "volume", "--threads", "0") == 2


def test_j1_runs_one_numeric_thread_set_before_numpy_is_imported(lines, keyset, tmp_path):
    """In a fresh process (numpy not yet imported), ``-j 1`` without ``--threads``
    sizes the BLAS pool to one thread through the environment, before numpy loads."""
    import subprocess
    import sys

    sounds = [str(lines / f"{stem}.wav") for stem in LINES]
    argv = ["recognize", *sounds, "-r", "volume", "-k", str(keyset), *VOLUME]
    argv += ["--out-dir", str(tmp_path / "out")]
    code = (
        "import sys\n"
        "from soundsync_tui.cli import main\n"
        "assert 'numpy' not in sys.modules\n"
        "import soundsync_tui.recognizers.batch as batch\n"
        "seen = []\n"
        "batch.limit_threads = lambda n: seen.append(__import__('os').environ['OMP_NUM_THREADS'])\n"
        f"rc = main({argv!r})\n"
        "from threadpoolctl import threadpool_info\n"
        "print(rc, seen, sorted({p['num_threads'] for p in threadpool_info()}))\n"
    )
    env = {k: v for k, v in os.environ.items() if k not in batch.THREAD_VARIABLES}
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env)
    assert done.returncode == 0, done.stderr
    # threadpoolctl was not asked: the environment alone gave numpy one thread
    assert done.stdout.splitlines()[-1] == "0 ['1'] [1]"


def test_a_track_that_cannot_be_written_fails_alone(lines, keyset, tmp_path, capsys):
    """The tracks are written on a thread of their own while the next sounds are
    recognized: a write that fails is that sound's failure, reported once, in turn."""
    out = tmp_path / "out"
    (out / "frog.track").mkdir(parents=True)  # a folder where the track would go
    assert recognize(lines, keyset, out, "volume", "--force") == 1
    captured = capsys.readouterr()
    errors = [line for line in captured.err.splitlines() if line.startswith("[")]
    assert len(errors) == 1 and "frog.track: error: cannot write the track" in errors[0]
    reported = [line for line in (captured.out + captured.err).splitlines() if line.startswith("[")]
    assert sorted(line.split("]")[0] for line in reported) == ["[1/3", "[2/3", "[3/3"]
    assert sorted(p.name for p in out.iterdir() if p.is_file()) == ["bob.track", "sing.track"]


def test_j2_starts_its_workers_before_it_reads_the_keyset(lines, keyset, tmp_path, monkeypatch):
    """The workers' start (interpreter, imports, models) overlaps this process's
    checks: the pool is started first and the batch runs on it, with the same tracks
    as -j 1 (test_j1_and_j2_write_the_same_tracks_byte_for_byte)."""
    import soundsync_tui.model as model

    events = []
    start, read, run = batch.start_pool, model.load_keyset, batch.run_pool

    def started(*a, **k):
        events.append("pool")
        events.append(pool := start(*a, **k))
        return pool

    monkeypatch.setattr(batch, "start_pool", started)
    monkeypatch.setattr(
        model, "load_keyset", lambda *a, **k: (events.append("keyset"), read(*a, **k))[1]
    )
    monkeypatch.setattr(
        batch, "run_pool", lambda *a, **k: (events.append(k["pool"]), run(*a, **k))[1]
    )
    assert recognize(lines, keyset, tmp_path / "out", "volume", "-j", "2") == 0
    assert events[0] == "pool" and events[2] == "keyset" and events[3] is events[1]
    assert len(tracks(tmp_path / "out")) == 3


def test_a_j2_batch_that_fails_its_checks_stops_the_workers_it_started(
    lines, keyset, tmp_path, capsys, monkeypatch
):
    import signal

    pools, workers = [], []
    start = batch.start_pool

    def started(*a, **k):
        pools.append(pool := start(*a, **k))
        workers.extend(pool._processes.values())  # spawned as it starts
        return pool

    monkeypatch.setattr(batch, "start_pool", started)
    missing = tmp_path / "missing.keyset"
    assert recognize(lines, missing, tmp_path / "out", "volume", "-j", "2") == 1
    assert "cannot read the keyset file" in capsys.readouterr().err
    assert len(pools) == 1
    # ended when the command returns, while they were still loading (not left to load
    # the models first)
    assert workers and {p.exitcode for p in workers} == {-signal.SIGTERM}
    # -j 1, one sound, or tracks that all exist: no pool at all
    pools.clear()
    assert recognize(lines, keyset, tmp_path / "one", "volume", "-j", "1") == 0
    assert recognize(lines, keyset, tmp_path / "one", "volume", "-j", "2", "--skip-existing") == 0
    assert pools == []
