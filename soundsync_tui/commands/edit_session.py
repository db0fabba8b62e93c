"""``soundsync-tui [FILE] [options]``: open the editor (until it lands: print info)."""

from __future__ import annotations


def main(argv: list[str]) -> int:
    from soundsync_tui.cli import _top_help

    print(_top_help())
    return 0 if not argv else 2
