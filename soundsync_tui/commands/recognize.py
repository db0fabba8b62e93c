"""``soundsync-tui recognize SOUND... --recognizer NAME --keyset F``: run a recognizer
over sound files and write a track per sound.

Links and settings come from the keyset file's ``begin recognizer NAME`` block,
overridden by ``--link TARGET=KEYSET.KEY`` and ``--set SETTING=VALUE``.  Files
run in parallel over a process pool (``-j N``); each reports its own line, and
one failing file does not stop the others.  Each sound is one
:class:`~soundsync_tui.recognizers.request.Request` over the whole sound, read a few
seconds at a time.
"""

from __future__ import annotations

import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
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
        help="sounds processed in parallel (default 1; 0 = one per core)",
    )
    parser.add_argument("--force", action="store_true", help="overwrite existing track files")


@dataclass(frozen=True)
class _Job:
    sound: str
    output: str
    text_path: str | None
    name: str
    settings: dict
    links: tuple
    fps: float
    force: bool


def _text_for(sound: Path, text: str | None, many: bool) -> str | None:
    if text is None:
        candidate = sound.with_suffix(".txt")
        return str(candidate) if candidate.is_file() else None
    p = Path(text)
    if p.is_dir():
        return str(p / (sound.stem + ".txt"))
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


def run(args) -> int:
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
    jobs_n = args.jobs if args.jobs > 0 else (os.cpu_count() or 1)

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

    many = len(args.sounds) > 1
    jobs = []
    for s in args.sounds:
        sound = Path(s)
        if args.output:
            out = Path(args.output)
        else:
            folder = Path(args.out_dir) if args.out_dir else sound.parent
            out = folder / (sound.stem + ".track")
        text = _text_for(sound, args.text, many)
        jobs.append(_Job(str(sound), str(out), text, name, settings, tuple(links), fps, args.force))
    if args.out_dir:
        Path(args.out_dir).mkdir(parents=True, exist_ok=True)
    outputs = [j.output for j in jobs]
    if len(set(outputs)) != len(outputs):
        raise UsageError("two sounds would write the same track (same name in one folder)")

    failures = 0
    total = len(jobs)
    done = 0

    def report(ok: bool, line: str) -> None:
        nonlocal done, failures
        done += 1
        failures += not ok
        print(f"[{done}/{total}] {line}", file=sys.stdout if ok else sys.stderr, flush=True)

    if jobs_n == 1 or total == 1:
        for job in jobs:
            report(*_run_one(job))
    else:
        with ProcessPoolExecutor(max_workers=min(jobs_n, total)) as pool:
            futures = [pool.submit(_run_one, job) for job in jobs]
            for fut in as_completed(futures):
                report(*fut.result())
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


def _run_one(job: _Job) -> tuple[bool, str]:
    """Recognize one sound and write its track; never raises."""
    try:
        return _recognize_file(job)
    except Exception as exc:  # one bad file must not stop the batch
        return False, f"{shown(job.sound)}: error: {shown(exc)}"


def _recognize_file(job: _Job) -> tuple[bool, str]:
    from soundsync_tui.audio.source import SoundError
    from soundsync_tui.model import SetRecognizerConfig, new_track, save
    from soundsync_tui.recognizers.base import RecognizerError
    from soundsync_tui.recognizers.request import Request

    out = Path(job.output)
    name = Path(job.sound).name
    if not name.isprintable() or any(c.isspace() for c in name):
        return False, (
            f"{shown(job.sound)}: error: a track file cannot name this sound "
            "(names cannot hold spaces or control characters); rename the file"
        )
    if out.exists() and not job.force:
        return (
            False,
            f"{shown(job.sound)}: error: {shown(out)} exists (use --force to replace it)",
        )
    text = None
    if job.text_path is not None:
        try:
            text = Path(job.text_path).read_text(encoding="utf-8", errors="replace")
        except OSError as exc:
            return (
                False,
                f"{shown(job.text_path)}: error: cannot read the text: {shown(exc.strerror)}",
            )
    t0 = time.perf_counter()
    request = Request(job.name, job.settings, job.links, job.sound, None, job.fps, text)
    try:
        plan = request.plan()
        result = request.run()
    except RecognizerError as exc:
        if isinstance(exc.__cause__, SoundError):  # the message names the sound
            return False, shown(exc)
        return False, f"{shown(job.sound)}: error: {shown(exc)}"
    track = new_track(job.fps, sound=name, path=str(out))
    request.edit(result, track).apply()
    SetRecognizerConfig(track, job.name, dict(job.settings), list(job.links)).apply()
    save(track, out)
    took = time.perf_counter() - t0
    events = sum(len(kt.events) for kt in track.keytracks)
    notes = "".join(f"; note: {shown(n)}" for n in result.notes)
    return True, (
        f"{shown(job.sound)} -> {shown(out)}: {events} events, {len(track.marks)} marks, "
        f"{plan.seconds:.1f} s of sound in {took:.2f} s{notes}"
    )
