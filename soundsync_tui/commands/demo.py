"""``soundsync-tui demo [--fresh]``: open the built-in demo project.

Copies the packaged frog project (``soundsync_tui/demo/frog``: sound, keyset,
track and keyshape images) to the user data folder
(``platformdirs.user_data_dir("soundsync-tui")/demo``) the first time, or
again with ``--fresh`` (overwriting the user's changes to it), then opens its
track in the editor (``--no-edit``: only copy and say where).  The editor's
options are passed on to it (``soundsync-tui demo --no-audio --ascii``),
checked before anything is copied.
"""

from __future__ import annotations

import shutil
from importlib import resources
from pathlib import Path

from ._files import fail, say

TRACK = "frog.track"
EDITOR_OPTIONS = True  # cli.py: the options this command does not know go to the editor


def add_arguments(parser) -> None:
    """Declare the command's options."""
    parser.add_argument(
        "--fresh", action="store_true", help="copy the demo again, overwriting the earlier copy"
    )
    parser.add_argument(
        "--no-edit", action="store_true", help="only copy the demo and print where it is"
    )
    parser.epilog = "The editor's options (soundsync-tui -h) are passed on to it."


def demo_folder() -> Path:
    """Where the demo project is copied."""
    from platformdirs import user_data_dir

    return Path(user_data_dir("soundsync-tui")) / "demo"


def _copy_tree(source, target: Path) -> None:
    """Copy a resources Traversable folder (works from a wheel or a zip too)."""
    target.mkdir(parents=True, exist_ok=True)
    for entry in source.iterdir():
        if entry.name == "__pycache__":
            continue
        if entry.is_dir():
            _copy_tree(entry, target / entry.name)
        else:
            (target / entry.name).write_bytes(entry.read_bytes())


def install_demo(fresh: bool = False) -> Path:
    """Copy the demo project when it is not there yet (or ``fresh``); return
    the path of its track file."""
    folder = demo_folder()
    track = folder / TRACK
    if fresh and folder.exists():
        shutil.rmtree(folder)
    if not track.is_file():
        source = resources.files("soundsync_tui") / "demo" / "frog"
        tmp = folder.with_name(folder.name + ".partial")
        if tmp.exists():
            shutil.rmtree(tmp)
        _copy_tree(source, tmp)
        if folder.exists():
            shutil.rmtree(folder)
        tmp.rename(folder)
    return track


def run(args) -> int:
    """Copy the demo if needed, then hand its track to the editor."""
    from soundsync_tui.commands import edit_session

    options = list(getattr(args, "editor_options", []))
    edit_session.check_usage([TRACK, *options])  # a bad option exits 2 here, before the copy
    try:
        track = install_demo(args.fresh)
    except OSError as exc:
        return fail(
            "demo", f"cannot copy the demo project to {demo_folder()}: {exc.strerror or exc}"
        )
    say(f"demo project: {track.parent}")
    if args.no_edit:
        return 0
    return int(edit_session.main([str(track), *options]) or 0)
