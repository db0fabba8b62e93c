"""``soundsync-tui recognize SOUND... --recognizer NAME --keyset F``: run a recognizer
over sound files and write a track per sound.

Links and settings come from the keyset file's ``begin recognizer NAME`` block,
overridden by ``--link TARGET=KEYSET.KEY`` and ``--set SETTING=VALUE``.  Files
run in parallel over a process pool (``-j N``: spawned workers, each loading the
recognizer once, one numeric thread each unless ``--threads`` says more) or on a Dask
distributed cluster (``--executor dask --scheduler ADDRESS``); each reports its own
line, and one failing file does not stop the others.  A long batch shows a progress
bar with its ETA on a terminal and can be resumed (``--skip-existing``).  Each sound
is one :class:`~soundsync_tui.recognizers.request.Request` over the whole sound,
read a few seconds at a time (:mod:`soundsync_tui.recognizers.batch`); the tracks
are the same byte for byte wherever they are made.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

from soundsync_tui.commands import UsageError
from soundsync_tui.model.text import shown


def add_arguments(parser) -> None:
    parser.add_argument("sounds", nargs="*", metavar="SOUND", help="sound files to recognize")
    parser.add_argument(
        "--list",
        action="store_true",
        help="list the installed recognizers with their targets and settings",
    )
    parser.add_argument("--recognizer", "-r", metavar="NAME", help="recognizer name (see --list)")
    parser.add_argument(
        "--keyset",
        "-k",
        metavar="F",
        help="keyset file (its recognizer block gives links and settings)",
    )
    parser.add_argument(
        "--link",
        action="append",
        default=[],
        metavar="TARGET=KEYSET.KEY",
        help="link a target to a keyshape (repeatable; overrides the keyset file)",
    )
    parser.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="SETTING=VALUE",
        dest="settings",
        help="a setting (repeatable; overrides the keyset file)",
    )
    parser.add_argument(
        "--text",
        metavar="F",
        help="transcript for dialog: a text file, or a folder of SOUND-STEM.txt "
        "(default: SOUND-STEM.txt beside each sound)",
    )
    parser.add_argument(
        "-fps",
        "--fps",
        type=float,
        default=None,
        metavar="N",
        help="frame rate of the new tracks (default 30)",
    )
    out = parser.add_mutually_exclusive_group()
    out.add_argument("-o", "--output", metavar="TRACK", help="the track to write (one sound only)")
    out.add_argument(
        "--out-dir",
        metavar="D",
        help="folder for the tracks, each named after its sound (default: beside it)",
    )
    parser.add_argument(
        "-j",
        "--jobs",
        type=int,
        default=1,
        metavar="N",
        help="sounds processed in parallel (default 1, in this process; 0 = one per core)",
    )
    parser.add_argument(
        "--threads",
        type=int,
        default=None,
        metavar="N",
        help="numeric threads per worker (default 1: more cores are put to use by more "
        "workers, -j; keep -j x --threads within the cores)",
    )
    existing = parser.add_mutually_exclusive_group()
    existing.add_argument("--force", action="store_true", help="overwrite existing track files")
    existing.add_argument(
        "--skip-existing",
        action="store_true",
        help="skip (and count) the sounds whose track already exists: resumes a batch",
    )
    parser.add_argument(
        "--executor",
        choices=("local", "dask"),
        default="local",
        help="local: this machine (-j); dask: an existing Dask distributed cluster "
        "(--scheduler; see docs/batch.md)",
    )
    parser.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="the Dask scheduler's address, e.g. tcp://10.0.0.5:8786 (with --executor dask)",
    )


def _text_for(sound: Path, text: str | None, many: bool) -> str | None:
    """The transcript file of ``sound`` (read in the batch by the editor's reader,
    recognizers/transcript.py): --text, a file of --text's folder, or SOUND-STEM.txt."""
    from soundsync_tui.recognizers.transcript import beside

    if text is None:
        candidate = beside(sound)
        return str(candidate) if candidate.is_file() else None
    p = Path(text)
    if p.is_dir():
        return str(p / beside(sound).name)
    if many:
        raise UsageError("with several sounds, --text must be a folder of SOUND-STEM.txt files")
    return str(p)


def _parse_settings(items: list[str]) -> dict[str, str]:
    out = {}
    for item in items:
        key, eq, value = item.partition("=")
        if not eq or not key.strip() or not value.strip():
            raise UsageError(f"a setting is SETTING=VALUE, not {item!r}")
        out[key.strip()] = value.strip()
    return out


def _output_of(sound: Path, args) -> Path:
    """The track a sound's is written to (``-o``, in ``--out-dir``, or beside it)."""
    if args.output:
        return Path(args.output)
    folder = Path(args.out_dir) if args.out_dir else sound.parent
    return folder / (sound.stem + ".track")


def _early_pool(args, batch):
    """The local worker pool, started before anything else is read or checked (the
    recognizer's name, the keyset, the transcripts), so that the workers' start
    (interpreter, imports, models: most of a second) overlaps this process's; None
    when the arguments say no pool will be used: one job, ``-j 1``, Dask, ``--list``,
    or fewer than two tracks to make."""
    workers = args.jobs if args.jobs > 0 else _cores()
    if args.list or not args.recognizer or not args.keyset or args.executor != "local":
        return None
    if workers < 2 or len(args.sounds) < 2 or args.output:
        return None
    todo = sum(args.force or not _output_of(Path(s), args).exists() for s in args.sounds)
    if todo < 2:
        return None
    return batch.start_pool(min(workers, todo), args.recognizer, threads=args.threads)


def run(args) -> int:
    if args.threads is not None and args.threads < 1:
        raise UsageError("--threads must be 1 or more")
    from soundsync_tui.recognizers import batch

    # before numpy is imported (below): this process's numeric threads, and those
    # of the workers it spawns (they start from its environment)
    os.environ.update(batch.thread_env(args.threads or batch.DEFAULT_THREADS))
    pools = [pool] if (pool := _early_pool(args, batch)) is not None else []
    try:
        return _checked_run(args, pools)
    finally:
        for pool in pools:  # not given to the batch (it failed first, or ran here)
            batch.stop_pool(pool)


def _checked_run(args, pools: list) -> int:
    """:func:`run` after the pool's start: the checks, then the batch (which takes
    the pool from ``pools`` when it uses it)."""
    from soundsync_tui.model import has_errors, load_keyset
    from soundsync_tui.model.timing import DEFAULT_FPS, check_fps
    from soundsync_tui.recognizers.base import RecognizerError
    from soundsync_tui.recognizers.links import check_links, merge_links, parse_link, uninstalled
    from soundsync_tui.recognizers.registry import default_registry

    registry = default_registry()
    if args.list:
        return _list(registry)
    for needed, flag in (
        (args.sounds, "SOUND"),
        (args.recognizer, "--recognizer"),
        (args.keyset, "--keyset"),
    ):
        if not needed:
            raise UsageError(f"{flag} is required (or --list)")
    name = args.recognizer
    try:
        spec = registry.spec(name)
    except RecognizerError as exc:
        raise UsageError(shown(exc)) from None
    try:
        fps = check_fps(args.fps if args.fps is not None else DEFAULT_FPS)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    if args.output and len(args.sounds) > 1:
        raise UsageError("-o names one track; with several sounds use --out-dir")
    try:
        overrides = [parse_link(x) for x in args.link]
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    given = _parse_settings(args.settings)
    jobs_n = args.jobs if args.jobs > 0 else _cores()

    try:
        keyset = load_keyset(args.keyset, nogeom=False)  # images are not needed here
    except OSError as exc:
        print(
            f"{args.keyset}: error: cannot read the keyset file: {shown(exc.strerror or exc)}",
            file=sys.stderr,
        )
        return 1
    for d in keyset.diagnostics:
        print(shown(d), file=sys.stderr)
    if has_errors(keyset.diagnostics):
        return 1
    for warning in uninstalled(keyset.recognizers, registry, args.keyset):
        print(shown(warning), file=sys.stderr)
    stored = next((r for r in keyset.recognizers if r.name == name), None)
    settings = dict(stored.settings) if stored else {}
    settings.update(given)
    try:
        spec.resolve(settings)
    except RecognizerError as exc:
        where = f"{args.keyset}: " if stored and set(stored.settings) - set(given) else ""
        raise UsageError(where + shown(exc)) from None
    links = merge_links(stored.links if stored else [], overrides)
    check = check_links(spec, links, keyset.sets, settings)
    for w in check.warnings:
        print(f"{args.keyset}: warning: {shown(w)}", file=sys.stderr)
    if not check.ok:
        for e in check.errors:
            print(f"{args.keyset}: error: {shown(e)}", file=sys.stderr)
        return 1

    if args.executor == "dask" and not args.scheduler:
        raise UsageError("--executor dask needs --scheduler ADDRESS (tcp://host:8786)")
    if args.scheduler and args.executor != "dask":
        raise UsageError("--scheduler is for --executor dask")

    from soundsync_tui.recognizers.batch import BatchJob

    many = len(args.sounds) > 1
    jobs = []
    for s in args.sounds:
        sound = Path(s)
        out = _output_of(sound, args)
        text = _text_for(sound, args.text, many)
        jobs.append(BatchJob(str(sound), str(out), text, name, settings, tuple(links), fps))
    if args.out_dir:
        Path(args.out_dir).mkdir(parents=True, exist_ok=True)
    outputs = [j.output for j in jobs]
    if len(set(outputs)) != len(outputs):
        raise UsageError("two sounds would write the same track (same name in one folder)")
    return _run_batch(jobs, args, jobs_n, pools)


def _run_batch(jobs, args, jobs_n: int, pools: list) -> int:
    """Run the jobs whose track may be written (the others are refused or skipped),
    report a line each (and a progress bar on a terminal), write the tracks; on a
    local pool, the one started already when ``pools`` holds it."""
    from soundsync_tui.commands.batch_output import ProgressBar, Writer
    from soundsync_tui.recognizers import batch
    from soundsync_tui.recognizers.base import RecognizerError

    total = len(jobs)
    done = failures = 0
    todo = []
    skipped = 0
    for job in jobs:
        if not Path(job.output).exists() or args.force:
            todo.append(job)
        elif args.skip_existing:
            skipped += 1
        else:
            done += 1
            failures += 1
            print(
                f"[{done}/{total}] {shown(job.sound)}: error: {shown(job.output)} exists "
                "(use --force to replace it, --skip-existing to keep it)",
                file=sys.stderr,
                flush=True,
            )
    if skipped:
        print(f"skipped {skipped} of {total} sounds: their tracks exist", flush=True)
    total -= skipped
    if args.executor == "dask":
        outcomes = batch.run_dask(todo, args.scheduler)
    elif jobs_n == 1 or len(todo) <= 1:
        batch.limit_threads(args.threads or batch.DEFAULT_THREADS)
        outcomes = batch.run_here(todo)
    else:
        pool = pools.pop() if pools else None
        outcomes = batch.run_pool(todo, jobs_n, threads=args.threads, pool=pool)
    with (
        ProgressBar(len(todo)) as bar,
        Writer(batch.write, args.force, [job.output for job in todo]) as writer,
    ):

        def report(outcomes) -> None:
            nonlocal done, failures
            for outcome in outcomes:
                done += 1
                failures += not outcome.ok
                line = f"[{done}/{total}] {outcome.line}"
                print(line, file=sys.stdout if outcome.ok else sys.stderr, flush=True)
                bar.advance()

        try:
            for job, outcome in outcomes:
                writer.put(job, outcome)
                report(writer.written())
        except RecognizerError as exc:  # the cluster cannot be used
            report(writer.written(wait=True))
            print(f"error: {shown(exc)}", file=sys.stderr)
            return 1
        report(writer.written(wait=True))
    return 1 if failures else 0


def _list(registry) -> int:
    """Print each installed recognizer's description, targets and settings (read from
    the .config files; no plug-in is imported)."""
    from soundsync_tui.recognizers.base import OptionSetting, RecognizerError

    failed = False
    for name in registry.names():
        try:
            spec = registry.spec(name)
        except RecognizerError as exc:
            print(f"{name}: error: {shown(exc)}", file=sys.stderr)
            failed = True
            continue
        print(f"{name}: {shown(spec.description)}")
        groups: dict = {}
        for t in spec.targets:
            groups.setdefault(t.when, []).append(t.name)
        for when, names in groups.items():
            where = f" ({when[0]}={when[1]})" if when else ""
            print(f"  targets{where}: {shown(' '.join(names))}")
        for st in spec.settings:
            if isinstance(st, OptionSetting):
                kind = "|".join(st.options)
            else:
                kind = f"{st.kind} {st.format(st.min)}..{st.format(st.max)}"
            line = f"  {st.name} ({kind}, default {st.format(st.default)})"
            print(shown(line + (f": {st.help}" if st.help else "")))
    return 1 if failed else 0


def _cores() -> int:
    from soundsync_tui.recognizers.batch import cores

    return cores()
