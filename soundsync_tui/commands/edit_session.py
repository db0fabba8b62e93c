"""``soundsync-tui [FILE] [options]``: open the editor."""

from __future__ import annotations

import sys

from soundsync_tui.model.text import shown


def _check_usage(parser, argv: list[str]) -> None:
    """Parse ``argv`` with the editor's ``parser``: bad usage exits 2 with
    argparse's message, escaped (it quotes the arguments, which may hold
    escape sequences)."""

    def error(message: str):
        parser.print_usage(sys.stderr)
        parser.exit(2, f"{parser.prog}: error: {shown(message)}\n")

    parser.error = error
    parser.parse_args(argv)


def check_usage(argv: list[str]) -> None:
    """Exit 2 with argparse's message if ``argv`` is not the editor's usage."""
    from soundsync_tui.loading import parser

    _check_usage(parser(), argv)


def main(argv: list[str]) -> int:
    from soundsync_tui.loading import LoadError, load_session

    if "--list-devices" in argv:
        from soundsync_tui.audio.player import list_devices

        devices = list_devices()
        for d in devices:
            print(shown(d))
        if not devices:
            from soundsync_tui.audio.player import make_player

            print(shown(f"no output devices: {make_player().reason}"))
        return 0
    check_usage(argv)  # argparse errors exit 2 before anything opens
    try:
        services = load_session(argv)
    except LoadError as exc:
        print(shown(f"soundsync-tui: {exc}"), file=sys.stderr)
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
    return _exit_code(app)


def _exit_code(app) -> int:
    """0 after a normal quit; 1 when the app died of an exception (Textual
    prints it and records a return code of 1), or the code it exited with."""
    code = app.return_code
    if code is None:
        return 1 if getattr(app, "_exception", None) is not None else 0
    return int(code)
