"""Honest waits for the editor's pilot tests: poll the app's state until a
condition holds, with a timeout and a failure that names what did not happen;
never a fixed sleep that is long enough only on an idle machine.

The editor starts in steps after its first frame (``call_after_refresh``): the
sound worker (the sound's length, the waveform, then the player), the palette
and previews, the file guards (lock, journals, the watch on the disk).  A bare
``app.workers.wait_for_complete()`` can return before the sound worker has
even started; :func:`started` waits for each step's visible result instead.
"""

from __future__ import annotations

import time
from collections.abc import Callable

TIMEOUT = 30.0  # far beyond any start-up on a loaded CI machine; only a hang reaches it


async def until(
    pilot,
    predicate: Callable[[], object],
    what: str | Callable[[], str],
    timeout: float = TIMEOUT,
    step: float = 0.02,
):
    """``predicate()``'s value once it is true (the app runs meanwhile), else
    fail with ``what`` (a text, or a function giving it at the timeout)."""
    end = time.monotonic() + timeout
    while True:
        value = predicate()
        if value:
            return value
        if time.monotonic() > end:
            text = what() if callable(what) else what
            raise AssertionError(f"not within {timeout:g} s: {text}")
        await pilot.pause(step)


def editor_of(app):
    """The editor screen under any dialogs (None before it is mounted)."""
    from soundsync_tui.screens.editor import EditorScreen

    editors = [s for s in app.screen_stack if isinstance(s, EditorScreen)]
    return editors[-1] if editors else None


def not_started(app) -> list[str]:
    """The steps of the editor's start-up that have not happened yet (empty:
    it has started)."""
    from soundsync_tui.screens.layout import shows_images

    editor = editor_of(app)
    if editor is None or not editor.is_mounted:
        return ["the editor screen is not mounted"]
    services, playback = editor.services, editor.playback
    session, view = editor.session, editor.view
    missing = []
    status = playback.status.wave_status or ""
    if services.sound_path is not None and playback.source is None:
        if status == "reading the sound…" or status.startswith("computing the waveform"):
            missing.append(f"the sound is not read ({status!r})")
    if services.player is None and services.player_factory is not None:
        missing.append("the sound worker has not opened the player")
    if view.length != max(1, session.length):
        missing.append(f"the view's length {view.length} is not the session's {session.length}")
    if shows_images(editor) and not editor.images_mounted:
        missing.append("the palette and previews are not mounted")
    if getattr(editor, "_disk_timer", None) is None:
        missing.append("the file guards (lock, journals, disk watch) have not run")
    return missing


async def started(pilot, timeout: float = TIMEOUT) -> None:
    """The editor has started: the sound is read (or failed) and sets the
    length, the view is fitted to it, the player is open, the images are
    mounted, the file guards ran, no worker is left running, and the result
    has been drawn."""
    app = pilot.app
    await pilot.pause()
    await until(
        pilot,
        lambda: not not_started(app),
        lambda: "the editor's start-up: " + "; ".join(not_started(app)),
        timeout,
    )
    await app.workers.wait_for_complete()  # the previews' decoding
    await pilot.pause()


async def opened(pilot, instead_of, timeout: float = TIMEOUT) -> None:
    """The editor has gone on to another session (an opened file, a restored
    copy: the screen is recomposed after the dialog that asked for it is gone)
    than the services ``instead_of``, and has started on it."""
    app = pilot.app

    def swapped() -> bool:
        editor = editor_of(app)
        return (
            app.services is not instead_of
            and editor is not None
            and (editor.services is app.services)
        )

    await until(pilot, swapped, "the editor goes on to the other file", timeout)
    await started(pilot, timeout)
