"""``soundsync-tui [FILE] [options]``: open the editor."""

from __future__ import annotations

import sys


def main(argv: list[str]) -> int:
    from soundsync_tui.loading import LoadError, load_session, parser

    if "--list-devices" in argv:
        from soundsync_tui.audio.player import list_devices

        devices = list_devices()
        for d in devices:
            print(d)
        if not devices:
            from soundsync_tui.audio.player import make_player

            print(f"no output devices: {make_player().reason}")
        return 0
    parser()  # argparse errors exit 2 before anything opens
    try:
        services = load_session(argv)
    except LoadError as exc:
        print(f"soundsync-tui: {exc}", file=sys.stderr)
        return 1
    from soundsync_tui.app import make_app
    from soundsync_tui.recovery import Recovery

    services.recovery = Recovery.for_session(services.session)
    if services.images and not services.ascii_only:
        from soundsync_tui.widgets.graphics import choose_protocol

        services.graphics = choose_protocol()
    app = make_app(services)
    with services.recovery.guard(services.session):
        app.run()
    return 0
