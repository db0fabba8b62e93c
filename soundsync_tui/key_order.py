"""Keys typed in one burst reach what they were typed for.

Textual hands each key to the focused widget's queue and goes on to the next
key at once; a key the widget does not take bubbles back to the app, which only
then runs the key's binding.  So in a burst ``g 1 2 0 enter l`` the digits are
handed to the timeline before ``g`` has opened the go-to dialog, reach the
dialog only as unbound keys and are lost; and a key typed right after the Enter
that closes a dialog goes to the closing dialog's field.  Over SSH a burst is
common: a stalled connection delivers the keys it held together.

A bracketed paste is one event among the keys (``g``, a pasted "120", Enter) and
is held with them: it reaches the dialog the key before it opened.  So are the
mouse's: ``l l l``, a click on a frame, ``i`` moves three frames, then to the
clicked frame, and inserts there (before, the click overtook the held keys and
they moved on from it).  A button or wheel event is handled in turn like a key
(done when the widget under the pointer, and those above it, have handled what
they were given); a move is only kept in its place among held events (a drag
stays after its press), and passes at once when nothing is held.

:class:`KeyOrder` hands out one key at a time: the next is held until the one
before has been handled (taken by a widget, or bubbled back and its binding
run) and, when it opened or closed a dialog, until the new screen has handled
its start (compose, mount, resume: its focus is set; or the closed dialog's
result).  The wait for one key is bounded (``SETTLE_LIMIT``): a handler that
waits on the app itself only delays the next key, it cannot hang it.
"""

from __future__ import annotations

import asyncio
from collections import deque

from textual import events
from textual.errors import NoWidget

SETTLE_LIMIT = 0.25  # seconds one key may hold back the next


class KeyOrder:
    """The app's keys in order: :meth:`arrived` for each key the terminal gives
    (and each held key coming back), :meth:`bubbled` when a handed-out key comes
    back to the app after its bindings ran; ``hand_out`` is Textual's own way of
    handing a key out (priority bindings, then the focused widget)."""

    def __init__(self, app, hand_out) -> None:
        self.app, self.hand_out = app, hand_out
        self.waiting: deque = deque()
        self.current = None  # the key handed out and not yet handled
        self.screen_before = None  # the screen when it was handed out
        self.target = None  # the node it was handed to
        self.at_app = None  # a key back at the app, its bindings running
        self.releasing = False  # a held key is on its way back to the app's queue
        self.released: set[int] = set()
        self.tasks: set[asyncio.Task] = set()
        self.timeouts = 0  # keys that held the next one the whole SETTLE_LIMIT

    async def arrived(self, event) -> None:
        """Hand ``event`` out now if no key is in hand, else hold it."""
        if id(event) in self.released:
            self.released.discard(id(event))
            self.releasing = False
        elif self.current is not None or self.releasing or self.waiting:
            self.waiting.append(event)
            return
        elif isinstance(event, events.MouseMove):  # nothing held: it needs no turn
            await self.hand_out(event)
            return
        app = self.app
        if isinstance(event, events.MouseEvent):
            await self._hand_out_mouse(event)
            return
        target = app.focused or app.screen
        self.current, self.screen_before, self.target = event, app.screen, target
        await self.hand_out(event)
        if event.is_forwarded:  # given to a widget: done when taken or bubbled back
            self._spawn(self._watch(event, target))
        else:  # a priority binding took it here
            self._done(event)

    async def _hand_out_mouse(self, event) -> None:
        """A held move passes and the next held event follows; a button or wheel
        event is done when the widget it went to has handled it (and the
        messages it posted up to its screen)."""
        app = self.app
        self.current, self.screen_before, self.target = event, app.screen, app.screen
        await self.hand_out(event)
        if isinstance(event, events.MouseMove):
            self._done(event)
            return
        if app.mouse_captured is not None:
            self.target = app.mouse_captured
        else:
            try:
                self.target, _ = app.screen.get_widget_at(int(event.x), int(event.y))
            except NoWidget:
                pass  # the screen's
        self._spawn(self._settle(event, self.target))

    async def _settle(self, event, target) -> None:
        try:
            await asyncio.wait_for(_drained_up(target), SETTLE_LIMIT)
        except TimeoutError:
            self.timeouts += 1
        self._done(event)

    def returning(self, event) -> None:
        """``event`` came back to the app; its bindings run now."""
        self.at_app = event

    def bubbled(self, event) -> None:
        """``event`` came back to the app and its bindings have run."""
        self.at_app = None
        self._done(event)

    def _spawn(self, coroutine) -> None:
        task = asyncio.get_running_loop().create_task(coroutine)
        self.tasks.add(task)
        task.add_done_callback(self.tasks.discard)

    async def _watch(self, event, target) -> None:
        """Until the nodes from ``target`` up to its screen have handled what they
        were given: then the key was taken (stopped) there, or it is on its way
        back to the app (where :meth:`bubbled` ends it)."""
        try:
            await asyncio.wait_for(_drained_up(target), SETTLE_LIMIT)
        except TimeoutError:
            self.timeouts += 1
            self._done(event)
            return
        if event._stop_propagation and event is not self.at_app:  # taken by a widget
            self._done(event)

    def _done(self, event) -> None:
        if event is not self.current:
            return
        self.current = None
        if self.waiting:
            self.releasing = True
            self._spawn(self._release(self.target, self.screen_before))

    async def _release(self, target, screen_before) -> None:
        """The next held key back to the app's queue, once what the last key's
        binding posted has been handled (an Input's submit, a dialog's answer)
        and a screen it opened or closed has settled."""
        app = self.app
        try:
            await asyncio.wait_for(_drained_up(target), SETTLE_LIMIT)
            if app.screen is not screen_before:
                await asyncio.wait_for(_drained(app.screen), SETTLE_LIMIT)
        except TimeoutError:
            self.timeouts += 1
        event = self.waiting.popleft()
        self.released.add(id(event))
        app.post_message(event)


async def _drained_up(node) -> None:
    while node is not None:
        await _drained(node)
        if node is getattr(node, "screen", None):
            return
        node = node.parent


async def _drained(node) -> None:
    """Until ``node``'s message queue has been empty with nothing in hand at least
    once (Textual's queue counts a message done after its handler returns)."""
    queue = getattr(node, "_message_queue", None)
    if isinstance(queue, asyncio.Queue):
        await queue.join()
