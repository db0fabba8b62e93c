"""``soundsync-tui fmt FILE [--write]``: the file in canonical layout.

Prints the result (escaping control characters when the output is a
terminal), or with ``--write`` replaces the file atomically when it changes.
The only command that reformats; see :mod:`soundsync_tui.model.fmt`.  A file
whose blocks do not balance is not rewritten (its indentation would follow
the broken structure): exit 1, fix it first.
"""

from __future__ import annotations

import sys

from soundsync_tui.model.diagnostics import ERROR
from soundsync_tui.model.fmt import STRUCTURE_CODES, format_text
from soundsync_tui.model.save import atomic_write
from soundsync_tui.model.text import shown

from ._files import FileProblem, add_force, fail, format_diagnostic, not_written, read_doc, say


def add_arguments(parser) -> None:
    """Declare the command's options."""
    parser.add_argument("file", metavar="FILE", help="a keyset or track file")
    parser.add_argument("--write", action="store_true", help="rewrite the file in place")
    add_force(parser)


def run(args) -> int:
    """Print or write the canonical layout; 1 when the file has errors."""
    try:
        doc = read_doc(args.file)
    except FileProblem as exc:
        return fail("fmt", str(exc))
    text = format_text(doc)
    data = text.encode("utf-8", "surrogateescape")
    errors = [d for d in doc.diagnostics if d.severity == ERROR]
    structural = [d for d in errors if d.code in STRUCTURE_CODES]
    for d in errors:
        say(format_diagnostic(d), err=True)
    if args.write:
        if structural:
            return fail(
                "fmt", f"{args.file}: not rewritten: its begin/end lines do not balance (see above)"
            )
        with open(args.file, "rb") as fh:
            old = fh.read()
        if old != data:
            try:
                atomic_write(args.file, data, force=args.force)
            except OSError as exc:
                return fail("fmt", not_written(args.file, exc))
            say(shown(f"reformatted {args.file}"))
        else:
            say(shown(f"{args.file} is already formatted"))
    elif sys.stdout.isatty():
        for line in text.splitlines():
            say(line)
    else:
        sys.stdout.flush()
        sys.stdout.buffer.write(data)
        sys.stdout.flush()
    return 1 if errors else 0
