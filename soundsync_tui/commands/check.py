"""``soundsync-tui check FILE... [--json] [--keyset F] [--project DIR]``.

Prints every problem as ``FILE:LINE:COL: error|warning: message [code]``.  A
file is read as a keyset or a track by its content; a track is checked against
its keyset (``--keyset``, else the keyset file beside it or in its project
that holds the keysets its keytracks name).  The ``-nogeom`` rules always
apply.  An image or sound file that cannot be found is a warning.  Exit 1 when
any error is found, else 0.
"""

from __future__ import annotations

import json

from soundsync_tui.commands import UsageError
from soundsync_tui.model.diagnostics import ERROR, Diagnostic
from soundsync_tui.model.keyset import KeysetFile
from soundsync_tui.model.validate import (
    check_keyset_links,
    check_project_files,
    check_track_against,
)

from ._files import (
    FileProblem,
    _block_file,
    format_diagnostic,
    keyset_for,
    project_for,
    read_any,
    say,
)


def add_arguments(parser) -> None:
    """Declare the command's options."""
    parser.add_argument("files", nargs="+", metavar="FILE", help="keyset or track files")
    parser.add_argument("--json", action="store_true", help="print one JSON document")
    parser.add_argument("--keyset", metavar="F", help="check tracks against this keyset file")
    parser.add_argument(
        "--project",
        metavar="DIR",
        help="the project folder (default: found by walking up to a folder with pix/ or wire/)",
    )
    parser.add_argument(
        "-nogeom",
        "--nogeom",
        action="store_true",
        help="accepted for SoundSync compatibility; always in effect",
    )


def check_file(path: str, keyset_path=None, project_dir=None) -> tuple[str, list[Diagnostic]]:
    """(kind, diagnostics) of one file; raises FileProblem when it cannot be read."""
    file = read_any(path)
    project = project_for(path, project_dir)
    found = list(file.diagnostics)
    if isinstance(file, KeysetFile):
        kind = "keyset"
        found += check_keyset_links(file)
    else:
        kind = "track"
        keysets = keyset_for(file, keyset_path, project)
        found += check_track_against(file, keysets)
    found += check_project_files(file, project)
    found.sort(key=lambda d: (d.line, d.column))
    return kind, found


def run(args) -> int:
    """Check every file; 1 when any error is found."""
    if args.keyset is not None:
        try:
            open(args.keyset, "rb").close()
        except OSError as exc:
            raise UsageError(f"--keyset {args.keyset}: {exc.strerror or exc}") from None
        try:  # a UTF-16 or binary --keyset: one message naming it, not one per track
            _block_file(args.keyset)
        except FileProblem as exc:
            raise UsageError(f"--keyset {exc}") from None
    errors = warnings = 0
    report = []
    for path in args.files:
        try:
            kind, found = check_file(path, args.keyset, args.project)
        except FileProblem as exc:
            found = [Diagnostic(path, 1, 1, ERROR, "unreadable-file", str(exc))]
            kind = None
        errors += sum(d.severity == ERROR for d in found)
        warnings += sum(d.severity != ERROR for d in found)
        if args.json:
            report.append({"path": path, "kind": kind, "diagnostics": [d.to_json() for d in found]})
        else:
            for d in found:
                say(format_diagnostic(d))
    if args.json:
        print(json.dumps({"files": report, "errors": errors, "warnings": warnings}, indent=1))
    return 1 if errors else 0
