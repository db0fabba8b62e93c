"""The command line: the editor (``soundsync-tui [FILE] [options]``) and the
quick-edit subcommands (``soundsync-tui check FILE`` ...).

Each subcommand lives in ``soundsync_tui/commands/<name>.py`` and exposes
``add_arguments(parser)`` and ``run(args) -> int``; modules are imported only
when their command runs.  Exit codes: 0 fine (warnings allowed), 1 an error was
found, 2 bad usage, 141 (as for a tool killed by SIGPIPE) when the reader of
the output went away (``soundsync-tui info x.track | head -1``): quietly, with
no traceback.
"""

from __future__ import annotations

import argparse
import gc
import importlib
import os
import sys

from soundsync_tui.commands import UsageError  # also soundsync_tui.cli.UsageError
from soundsync_tui.model.text import shown

# what a shell reports for a command that a closed pipe stopped (128 + SIGPIPE)
BROKEN_PIPE = 141

# name -> (module, one-line help)
SUBCOMMANDS: dict[str, tuple[str, str]] = {
    "check": ("check", "check keyset and track files; print FILE:LINE:COL diagnostics"),
    "info": ("info", "summarise a keyset or track file"),
    "fmt": ("fmt", "print (or --write) a file in canonical layout"),
    "event": ("event", "add, remove or move a keytrack event"),
    "mark": ("mark", "add or remove a mark"),
    "shift": ("shift", "shift events and marks by a number of frames"),
    "fps": ("fps", "change a track's frame rate, keeping frames or time"),
    "demo": ("demo", "open the built-in demo project"),
    "image": ("image", "print a keyshape image as terminal cells"),
    "recognize": ("recognize", "run a recognizer over sound files and write tracks"),
    "import": ("importing", "import Rhubarb, Papagayo, Moho, Audacity or TextGrid cues"),
    "export": ("exporting", "export a track for Moho, OpenToonz, Rhubarb, Papagayo, ..."),
}


class _Parser(argparse.ArgumentParser):
    def error(self, message: str):  # argparse API
        # the message quotes the arguments, which may hold escape sequences
        self.print_usage(sys.stderr)
        self.exit(2, f"{self.prog}: error: {shown(message)}\n")


def _subcommand(name: str, argv: list[str]) -> int:
    module_name, help_text = SUBCOMMANDS[name]
    module = importlib.import_module(f"soundsync_tui.commands.{module_name}")
    parser = _Parser(prog=f"soundsync-tui {name}", description=help_text)
    module.add_arguments(parser)
    if getattr(module, "EDITOR_OPTIONS", False):  # the rest is the editor's to check
        args, args.editor_options = parser.parse_known_args(argv)
    else:
        args = parser.parse_args(argv)
    try:
        return int(module.run(args) or 0)
    except UsageError as exc:
        print(shown(f"soundsync-tui {name}: error: {exc}"), file=sys.stderr)
        return 2


# words animators type for a command that has another name here
OTHER_NAMES = {
    "format": "fmt",
    "convert": "import or export",
    "recognise": "recognize",
    "validate": "check",
    "lint": "check",
}


def unknown_command(argv: list[str]) -> str | None:
    """The message for a first word that is neither a command nor a file
    (``soundsync-tui format x.track``), naming the command meant; None when the
    editor should have it (a file, an option, nothing)."""
    word = argv[0] if argv else ""
    if not (word.isascii() and word.isalpha() and word.islower()) or os.path.exists(word):
        return None
    import difflib  # only for a word that is neither: not on the editor's start-up

    meant = OTHER_NAMES.get(word) or next(
        iter(difflib.get_close_matches(word, list(SUBCOMMANDS), n=1, cutoff=0.7)), None
    )
    hint = f"; did you mean '{meant}'?" if meant else ""
    return (
        f"soundsync-tui: '{word}' is neither a command nor a file{hint} "
        "('soundsync-tui help' lists the commands)"
    )


def _top_help() -> str:
    lines = [
        "usage: soundsync-tui [TRACK | KEYSET | SOUND] [options]",
        "       soundsync-tui COMMAND ...",
        "",
        "commands:",
    ]
    lines += [f"  {name:<10} {help_text}" for name, (_, help_text) in SUBCOMMANDS.items()]
    lines += ["", "Run 'soundsync-tui COMMAND -h' for a command's options, 'soundsync-tui -h'"]
    lines += ["for the editor's."]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    """Run the editor or a subcommand; its exit code."""
    try:
        code = _main(argv)
        sys.stdout.flush()  # output still buffered fails here, not at exit
        return code
    except BrokenPipeError:
        _drop_stdout()
        return BROKEN_PIPE


def _drop_stdout() -> None:
    """Point stdout at the null device, so that the interpreter's last flush of
    what is still buffered for the closed pipe does not fail again at exit."""
    try:
        fd = sys.stdout.fileno()
    except (AttributeError, OSError, ValueError):  # not a real file (a test's capture)
        return
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, fd)
    finally:
        os.close(devnull)


def _main(argv: list[str] | None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv and argv[0] in SUBCOMMANDS:
        return _subcommand(argv[0], argv[1:])
    if argv and argv[0] in ("help", "--commands"):
        print(_top_help())
        return 0
    wrong = unknown_command(argv)
    if wrong:
        print(wrong, file=sys.stderr)
        return 2
    from soundsync_tui.commands import edit_session

    # The editor's start-up (Textual's import, the files, the first frame) makes
    # hundreds of thousands of objects and frees no cycles worth the collector's
    # passes (~20 ms of them): it is off until the first frame (app.py turns it on)
    gc.disable()
    try:
        return edit_session.main(argv)
    finally:
        gc.enable()
