"""The batch's output for ``soundsync-tui recognize``: the tracks written on a
thread of their own while the next sounds are recognized (:class:`Writer`), and
the progress bar with its ETA on a terminal (:class:`ProgressBar`)."""

from __future__ import annotations

import sys


class Writer:
    """Writes the tracks on a thread of its own, in the order they come, while the
    next sounds are recognized: each write waits about 10 ms for the disk (the
    track's and its folder's fsync), which ``-j 1`` would otherwise add to every
    sound.  ``written()`` gives the outcomes of the writes done so far (a failed
    write is a failed outcome), in order; ``wait=True`` waits for them all."""

    def __init__(self, write, force: bool, outputs=()) -> None:
        from soundsync_tui.model.stale_temporaries import clean_stale_temporaries_of

        # the stale temporaries of every track, one listing a folder (not one a track)
        clean_stale_temporaries_of(outputs)
        self.write, self.force = write, force
        self.pending: list = []
        self.pool = None

    def __enter__(self) -> Writer:
        from concurrent.futures import ThreadPoolExecutor

        self.pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="track-writer")
        return self

    def put(self, job, outcome) -> None:
        self.pending.append(
            self.pool.submit(self.write, job, outcome, force=self.force, clean=False)
        )

    def written(self, *, wait: bool = False):
        while self.pending and (wait or self.pending[0].done()):
            yield self.pending.pop(0).result()

    def __exit__(self, kind, *exc) -> None:
        # a track being written is finished; on an interrupt, those not begun are not
        self.pool.shutdown(wait=True, cancel_futures=kind is not None)


class ProgressBar:
    """A progress bar with the ETA on stderr when it is a terminal (Rich's progress;
    the report lines print above it); nothing otherwise (the lines say it)."""

    def __init__(self, total: int) -> None:
        self.total = total
        self.progress = None
        self.task = None

    def __enter__(self) -> ProgressBar:
        if self.total > 1 and sys.stderr.isatty():
            from rich.console import Console
            from rich.progress import (
                BarColumn,
                MofNCompleteColumn,
                Progress,
                TextColumn,
                TimeElapsedColumn,
                TimeRemainingColumn,
            )

            self.progress = Progress(
                TextColumn("recognizing"),
                BarColumn(),
                MofNCompleteColumn(),
                TimeElapsedColumn(),
                TextColumn("ETA"),
                TimeRemainingColumn(),
                console=Console(file=sys.stderr),
                redirect_stdout=sys.stdout.isatty(),
                redirect_stderr=True,
                transient=False,
            )
            self.progress.start()
            self.task = self.progress.add_task("recognizing", total=self.total)
        return self

    def advance(self) -> None:
        if self.progress is not None:
            self.progress.advance(self.task)

    def __exit__(self, *exc) -> None:
        if self.progress is not None:
            self.progress.stop()
