"""Batches of sounds: one :class:`~.request.Request` per sound, the track it makes
returned as bytes (the caller writes it), on this process, a local process pool or
a Dask distributed cluster.

What a worker costs is loaded once per worker process, not per file: the pool's
initializer (:func:`init_worker`) and, on Dask, the per-process cache of
:func:`warm` load the recognizer and run it once on a moment of faint noise, which
makes its models and PocketSphinx decoders (kept per process by the recognizer
modules).  Each worker's numeric thread pools are sized before it imports numpy
(:func:`thread_env`, :func:`limit_threads`): one thread each by default
(``DEFAULT_THREADS``; the matrices of a short line are too small for a second
BLAS thread to pay, even on an idle machine), so that workers x threads never
exceeds the cores while ``-j`` is at most the cores.

The tracks do not depend on where they were made: each is the model's bytes of a
track made from the sound alone (same request, same settings, same links), so a
pool, a cluster or this process write the same files byte for byte.

Nothing here imports numpy at module level: a spawned worker imports this module
to find its initializer, and must set its thread counts first.
"""

from __future__ import annotations

import os
import time
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from concurrent.futures import ProcessPoolExecutor

THREAD_VARIABLES = (
    "OMP_NUM_THREADS",
    "OPENBLAS_NUM_THREADS",
    "MKL_NUM_THREADS",
    "BLIS_NUM_THREADS",
    "VECLIB_MAXIMUM_THREADS",
    "NUMEXPR_NUM_THREADS",
)
DEFAULT_THREADS = 1  # numeric threads per worker unless --threads says otherwise
CONNECT_TIMEOUT = 30.0  # seconds to reach a Dask scheduler
WARM_SECONDS = 0.5  # of faint noise, run once per worker to load everything


@dataclass(frozen=True)
class BatchJob:
    """One sound of a batch: the request's parts (all picklable) and where its track
    goes (only named in it: the track's bytes are returned, not written)."""

    sound: str
    output: str
    text_path: str | None
    name: str
    settings: dict = field(default_factory=dict)
    links: tuple = ()
    fps: float = 30.0


@dataclass(frozen=True)
class Outcome:
    """What one job made: ``ok``, the line to report, and the track's bytes (None
    when it failed); ``seconds`` of sound heard, ``took`` seconds spent."""

    ok: bool
    line: str
    data: bytes | None = None
    seconds: float = 0.0
    took: float = 0.0


def cores() -> int:
    """The cores this process may run on."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except (AttributeError, OSError):  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


def threads_per_worker(workers: int, available: int | None = None) -> int:
    """Numeric threads each of ``workers`` processes may use: workers x threads
    never exceeds the cores (one thread each when there are more workers)."""
    available = cores() if available is None else available
    return max(1, available // max(1, workers))


def thread_env(threads: int) -> dict[str, str]:
    """The environment variables that size the numeric libraries' thread pools."""
    return {name: str(int(threads)) for name in THREAD_VARIABLES}


def limit_threads(threads: int) -> None:
    """Size this process's numeric thread pools to ``threads``: the environment
    variables (read when numpy and its BLAS are first imported; call before), and
    threadpoolctl's limit on the pools already loaded when it is installed."""
    os.environ.update(thread_env(threads))
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:
        return
    threadpool_limits(int(threads))


def init_worker(threads: int | None, name: str, settings: dict) -> None:
    """A pool worker's initializer: its thread pools sized (before numpy is imported
    here), then the recognizer loaded and warmed (:func:`warm`)."""
    if threads is not None:
        limit_threads(threads)
    try:
        warm(name, _settings_key(settings))
    except Exception:  # a recognizer that cannot load fails each job with its message
        pass


@lru_cache(maxsize=8)
def warm(name: str, settings: tuple[tuple[str, str], ...] = ()) -> None:
    """Load recognizer ``name`` in this process and run it once over
    ``WARM_SECONDS`` of faint noise with ``settings``, so its models, decoders and
    tables are made before the first sound (once per process and settings)."""
    import numpy as np

    from .registry import default_registry

    recognizer = default_registry().load(name)
    noise = np.random.default_rng(0).normal(0.0, 1e-3, int(16000 * WARM_SECONDS))
    try:
        recognizer.analyse(noise.astype(np.float32), 16000, 24.0, dict(settings), text="a")
    except Exception:  # noise may be refused by a recognizer; what loaded stays loaded
        pass


def warmed() -> tuple[int, int]:
    """``(recognizer settings warmed in this process, times one was loaded)``: equal
    when each was loaded once."""
    info = warm.cache_info()
    return info.currsize, info.misses


def _settings_key(settings: dict) -> tuple[tuple[str, str], ...]:
    return tuple(sorted((str(k), str(v)) for k, v in settings.items()))


def run_warm(job: BatchJob) -> Outcome:
    """:func:`run_job` after :func:`warm` (cached per process): what a cluster's
    workers run, so each loads the recognizer once."""
    try:
        warm(job.name, _settings_key(job.settings))
    except Exception:  # the job reports why the recognizer cannot run
        pass
    return run_job(job)


def run_job(job: BatchJob) -> Outcome:
    """Recognize one sound and make its track's bytes; never raises."""
    from soundsync_tui.model.text import shown

    t0 = time.perf_counter()
    try:
        out = _run(job)
    except Exception as exc:  # one bad file must not stop the batch
        out = Outcome(False, f"{shown(job.sound)}: error: {shown(exc)}")
    return Outcome(out.ok, out.line, out.data, out.seconds, time.perf_counter() - t0)


def _run(job: BatchJob) -> Outcome:
    from soundsync_tui.audio.source import SoundError
    from soundsync_tui.model import SetRecognizerConfig, dump_bytes, new_track
    from soundsync_tui.model.text import shown

    from .base import RecognizerError
    from .request import Request
    from .transcript import TranscriptError, read_transcript

    name = Path(job.sound).name
    if not name.isprintable() or any(c.isspace() for c in name):
        return Outcome(
            False,
            f"{shown(job.sound)}: error: a track file cannot name this sound "
            "(names cannot hold spaces or control characters); rename the file",
        )
    text = None
    if job.text_path is not None:
        try:  # the editor's reader too: the same messages
            text = read_transcript(job.text_path)
        except TranscriptError as exc:
            return Outcome(False, f"{shown(job.sound)}: error: {exc}")
    t0 = time.perf_counter()
    request = Request(job.name, job.settings, job.links, job.sound, None, job.fps, text)
    try:
        plan = request.plan()
        result = request.run()
    except RecognizerError as exc:
        if isinstance(exc.__cause__, SoundError):  # the message names the sound
            return Outcome(False, shown(exc))
        return Outcome(False, f"{shown(job.sound)}: error: {shown(exc)}")
    track = new_track(job.fps, sound=name, path=job.output)
    request.edit(result, track).apply()
    SetRecognizerConfig(track, job.name, dict(job.settings), list(job.links)).apply()
    data = dump_bytes(track.doc)
    took = time.perf_counter() - t0
    events = sum(len(kt.events) for kt in track.keytracks)
    notes = "".join(f"; note: {shown(n)}" for n in result.notes)
    line = (
        f"{shown(job.sound)} -> {shown(job.output)}: {events} events, {len(track.marks)} marks, "
        f"{plan.seconds:.1f} s of sound in {took:.2f} s{notes}"
    )
    return Outcome(True, line, data, plan.seconds)


def write(job: BatchJob, outcome: Outcome, *, force: bool = False, clean: bool = True) -> Outcome:
    """Write a successful outcome's track to ``job.output`` (atomically; ``force``
    replaces a read-only track; ``clean=False`` when the batch has removed the
    stale temporaries of all its tracks at once); a write that fails becomes a
    failed outcome naming the file."""
    from soundsync_tui.model import atomic_write
    from soundsync_tui.model.text import shown

    if not outcome.ok or outcome.data is None:
        return outcome
    try:
        atomic_write(job.output, outcome.data, force=force, clean=clean)
    except OSError as exc:
        return Outcome(
            False,
            f"{shown(job.output)}: error: cannot write the track: {shown(exc.strerror or exc)}",
            None,
            outcome.seconds,
            outcome.took,
        )
    return outcome


# -- executors: each yields (job, outcome) as the jobs finish -------------------------------
def run_here(jobs: Sequence[BatchJob]) -> Iterator[tuple[BatchJob, Outcome]]:
    """The jobs one after the other in this process (its thread pools as they are)."""
    for job in jobs:
        yield job, run_job(job)


def start_pool(
    workers: int, name: str, *, threads: int | None = None, settings: dict | None = None
) -> ProcessPoolExecutor:
    """``workers`` spawned processes, started now, each with ``threads`` numeric
    threads (default ``DEFAULT_THREADS``) set before it imports numpy and recognizer
    ``name`` loaded by its initializer (warmed with ``settings``): their interpreters
    start, import and load the models while the caller goes on preparing the jobs
    (the ``recognize`` command starts them before it reads the keyset and checks
    the sounds).  Give it to :func:`run_pool`, or end it with :func:`stop_pool`."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    pool = ProcessPoolExecutor(
        max_workers=workers,
        mp_context=multiprocessing.get_context("spawn"),
        initializer=init_worker,
        initargs=(threads or DEFAULT_THREADS, name, dict(settings or {})),
    )
    for _ in range(workers):  # a spawning pool starts one process a task while none is idle
        pool.submit(os.getpid)
    return pool


def stop_pool(pool: ProcessPoolExecutor) -> None:
    """End a pool that was given no jobs (the command failed first): its workers
    are stopped now, not when they have loaded the models, and have ended when this
    returns (killed if a terminated one has not within ``STOP_LIMIT``)."""
    import time

    workers = list((getattr(pool, "_processes", None) or {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for process in workers:
        process.terminate()
    # until each has ended: the pool's own thread may reap a worker first, and then
    # a join returns before the exit code is set (seen under load, 1 run in 12)
    deadline = time.monotonic() + STOP_LIMIT
    for process in workers:
        while process.exitcode is None and time.monotonic() < deadline:
            process.join(0.05)
        if process.exitcode is None:
            process.kill()


STOP_LIMIT = 10.0  # seconds stop_pool waits for its terminated workers to end


def run_pool(
    jobs: Sequence[BatchJob],
    workers: int,
    *,
    threads: int | None = None,
    pool: ProcessPoolExecutor | None = None,
) -> Iterator[tuple[BatchJob, Outcome]]:
    """The jobs over ``workers`` spawned processes, each with ``threads`` numeric
    threads (default ``DEFAULT_THREADS``) set before it imports numpy, and the
    recognizer loaded once by its initializer (the jobs share one recognizer and
    settings: the first job's), or over ``pool`` from :func:`start_pool` (ended
    when the jobs are done)."""
    from concurrent.futures import as_completed

    if not jobs:
        if pool is not None:
            stop_pool(pool)
        return
    if pool is None:
        first = jobs[0]
        workers = max(1, min(workers, len(jobs)))
        pool = start_pool(workers, first.name, threads=threads, settings=first.settings)
    with pool:
        futures = {pool.submit(run_job, job): job for job in jobs}
        try:
            for fut in as_completed(futures):
                yield futures[fut], _outcome(futures[fut], fut)
        except BaseException:
            for fut in futures:
                fut.cancel()
            raise


def run_dask(
    jobs: Sequence[BatchJob], scheduler: str, *, timeout: float | None = None
) -> Iterator[tuple[BatchJob, Outcome]]:
    """The jobs on the Dask distributed cluster whose scheduler is at ``scheduler``
    (``tcp://host:8786``); each worker process loads the recognizer once
    (:func:`run_warm`).  The workers read the sounds at the paths the jobs name;
    the tracks' bytes come back here.  ``timeout``: seconds to reach the scheduler
    (default ``CONNECT_TIMEOUT``).

    Raises
    ------
    RecognizerError
        When ``distributed`` is not installed or the scheduler cannot be reached.
    """
    from .base import RecognizerError

    try:
        from distributed import Client, as_completed
    except ImportError as exc:
        raise RecognizerError(
            "--executor dask needs the distributed package (pip install 'soundsync-tui[dask]')"
        ) from exc
    try:
        client = Client(scheduler, timeout=timeout or CONNECT_TIMEOUT, set_as_default=False)
    except (OSError, TimeoutError, ValueError) as exc:
        raise RecognizerError(f"cannot reach the Dask scheduler at {scheduler}: {exc}") from exc
    with client, client.as_current():
        futures = client.map(run_warm, list(jobs), pure=False)
        by_key = {fut.key: job for fut, job in zip(futures, jobs, strict=True)}
        try:
            for fut in as_completed(futures):
                yield by_key[fut.key], _outcome(by_key[fut.key], fut)
        finally:
            client.cancel(futures)


def _outcome(job: BatchJob, fut) -> Outcome:
    """A finished future's outcome; a worker that died is the job's failure."""
    from soundsync_tui.model.text import shown

    try:
        return fut.result()
    except Exception as exc:
        return Outcome(False, f"{shown(job.sound)}: error: the worker failed: {shown(exc)}")
