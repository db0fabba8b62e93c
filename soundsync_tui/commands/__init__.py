"""The subcommands of ``soundsync-tui`` (see :mod:`soundsync_tui.cli`), one
module each, and the error they raise for bad usage."""


class UsageError(Exception):
    """Bad usage: exit code 2."""
