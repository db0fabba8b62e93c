"""The edit log: what each applied edit changed, as the lines of the file it
replaced, so the edits can be replayed onto another version of the file (one
changed behind the editor's back, or the saved file after a crash).  No
Textual import.

A :class:`Hunk` is one edit's effect: at line ``at`` (0-based) of the text
before it, the lines ``old`` became ``new``; ``before`` and ``after`` are up
to :data:`CONTEXT` lines around it, so that :func:`replay` finds the place
again in a file whose other lines moved.  :class:`EditLog` turns each new
state of the document into a hunk (the common first and last lines are cut
off, so an edit of one event is a hunk of one line); an undo that exactly
reverts the last hunk removes it instead.

:func:`replay` applies hunks in order, each where its old lines and context
are found nearest to where they were; a hunk whose lines are not found (the
other change touched them) is a conflict, named by its label.
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass, field

CONTEXT = 2  # lines kept on each side of a hunk (see _CONTEXTS)


def split_lines(text: str) -> list[str]:
    """``text`` cut after each ``\\n`` only (``str.splitlines`` also cuts at
    form feeds, U+2028 …, which are text inside a line here)."""
    parts = text.split("\n")
    lines = [p + "\n" for p in parts[:-1]]
    if parts[-1]:
        lines.append(parts[-1])
    return lines


def as_text(data: bytes) -> str:
    return data.decode("utf-8", "surrogateescape")


def as_bytes(text: str) -> bytes:
    return text.encode("utf-8", "surrogateescape")


@dataclass
class Hunk:
    at: int
    old: list[str]
    new: list[str]
    before: list[str] = field(default_factory=list)
    after: list[str] = field(default_factory=list)
    label: str = "edit"

    def to_json(self) -> dict:
        return {
            "label": self.label,
            "at": self.at,
            "old": self.old,
            "new": self.new,
            "before": self.before,
            "after": self.after,
        }

    @classmethod
    def from_json(cls, d: dict) -> Hunk:
        lines = [d.get(k, []) for k in ("old", "new", "before", "after")]
        if not isinstance(d.get("at"), int) or not all(
            isinstance(x, list) and all(isinstance(s, str) for s in x) for x in lines
        ):
            raise ValueError("not a hunk")
        return cls(int(d["at"]), *lines, label=str(d.get("label", "edit")))

    def inverts(self, other: Hunk) -> bool:
        """``self`` undoes ``other`` exactly (applied right after it)."""
        return self.at == other.at and self.old == other.new and self.new == other.old


def hunk_between(old: list[str], new: list[str], label: str = "edit") -> Hunk | None:
    """The one hunk that turns the lines ``old`` into ``new`` (None: the same)."""
    return hunk_of("".join(old), "".join(new), label)


_CHUNK = 1 << 14


def _prefix(a: str, b: str, limit: int, i: int = 0) -> int:
    """The length of the common start of ``a`` and ``b`` (at most ``limit``),
    compared a chunk at a time, then in halving chunks (C speed: a long file
    costs little); their first ``i`` characters are known to be the same."""
    size = _CHUNK
    while size:
        while i + size <= limit and a[i : i + size] == b[i : i + size]:
            i += size
        size //= 2
    return i


def _suffix(a: str, b: str, limit: int, i: int = 0) -> int:
    """The length of the common end of ``a`` and ``b`` (at most ``limit``; the
    last ``i`` characters are known to be the same)."""
    la, lb, size = len(a), len(b), _CHUNK
    while size:
        while i + size <= limit and a[la - i - size : la - i] == b[lb - i - size : lb - i]:
            i += size
        size //= 2
    return i


def hunk_of(old: str, new: str, label: str = "edit", same: tuple[int, int] = (0, 0)) -> Hunk | None:
    """The one hunk of whole lines that turns the text ``old`` into ``new``
    (the common first and last lines cut off), or None when they are the same.
    ``same``: how many first and last characters are known to be the same in
    both (the comparison starts there; the hunk is the same)."""
    if old == new:
        return None
    limit = min(len(old), len(new))
    p = _prefix(old, new, limit, min(same[0], limit))
    start = old.rfind("\n", 0, p) + 1  # the first line that differs
    s = _suffix(old, new, limit - start, min(same[1], limit - start))
    end_old = len(old) - s
    while True:  # the common end from a line start in both texts on
        end_new = len(new) - (len(old) - end_old)
        if end_old == len(old) or (
            (end_old == 0 or old[end_old - 1] == "\n")
            and (end_new == 0 or new[end_new - 1] == "\n")
        ):
            break
        nl = old.find("\n", end_old)
        end_old = len(old) if nl < 0 else nl + 1
    first = start
    for _ in range(CONTEXT):
        if first == 0:
            break
        first = old.rfind("\n", 0, first - 1) + 1
    last = end_old
    for _ in range(CONTEXT):
        nl = old.find("\n", last)
        last = len(old) if nl < 0 else nl + 1
    return Hunk(
        old.count("\n", 0, start),
        split_lines(old[start:end_old]),
        split_lines(new[start:end_new]),
        split_lines(old[first:start]),
        split_lines(old[end_old:last]),
        label,
    )


class EditLog:
    """The hunks of the edits since ``base`` (the text loaded or last saved)."""

    def __init__(self, base: str):
        self.take(base, [], base)

    def take(self, base: str, hunks: list[Hunk], text: str) -> None:
        """The edits are now ``hunks`` on ``base``, the document ``text``."""
        self.base, self.hunks, self._text = base, list(hunks), text

    @property
    def text(self) -> str:
        """The document as last recorded."""
        return self._text

    def record(
        self, text: str, label: str, unchanged: tuple[str, int, int] | None = None
    ) -> tuple[str, Hunk | None]:
        """The document is now ``text``: ``("add", hunk)``, ``("pop", last)`` (an
        undo of the last hunk) or ``("none", None)``.  ``unchanged``: (a text,
        how many of its first and last characters ``text`` keeps), used when
        that text is the one last recorded (the track text keeper's)."""
        same = (0, 0)
        if unchanged is not None and unchanged[0] is self._text:
            same = unchanged[1:]
        hunk = hunk_of(self._text, text, label, same)
        self._text = text
        if hunk is None:
            return "none", None
        if self.hunks and hunk.inverts(self.hunks[-1]):
            return "pop", self.hunks.pop()
        self.hunks.append(hunk)
        return "add", hunk


def _find(lines: list[str], pattern: list[str], near: int) -> int | None:
    """The start of ``pattern`` in ``lines`` nearest to ``near``."""
    if not pattern:
        return max(0, min(near, len(lines)))
    size, top = len(pattern), len(lines) - len(pattern)
    near = max(0, min(near, top))
    for d in range(max(near, top - near) + 1):
        for p in (near - d, near + d) if d else (near,):
            if 0 <= p <= top and lines[p : p + size] == pattern:
                return p
    return None


# (lines of context before, after) tried in turn: all of it, then less, then
# one side only (the other side's lines were changed by someone else)
_CONTEXTS = [(2, 2), (1, 1), (0, 2), (2, 0), (0, 1), (1, 0), (0, 0)]


def _place(lines: list[str], hunk: Hunk, near: int) -> int | None:
    """Where ``hunk``'s old lines start in ``lines``: found with all its context,
    then with less (an insertion needs at least one line of context, unless it
    was made in an empty file)."""
    for nb, na in _CONTEXTS:
        before = hunk.before[len(hunk.before) - nb :] if nb else []
        pattern = before + hunk.old + hunk.after[:na]
        if not pattern:
            if hunk.before or hunk.after:
                return None
            return max(0, min(near, len(lines)))
        p = _find(lines, pattern, near - len(before))
        if p is not None:
            return p + len(before)
    return None


def replay(lines: list[str], hunks: list[Hunk]) -> tuple[list[str], list[Hunk], list[Hunk]]:
    """Apply ``hunks`` in order onto ``lines``.

    Returns
    -------
    (lines, applied, conflicts)
        The new lines; the hunks applied, re-targeted to where they went (their
        ``at`` and context as in the result's history); those that did not apply.
    """
    lines = list(lines)
    applied: list[Hunk] = []
    conflicts: list[Hunk] = []
    drift = 0
    for hunk in hunks:
        at = _place(lines, hunk, hunk.at + drift)
        if at is None:
            conflicts.append(hunk)
            continue
        drift = at - hunk.at
        placed = Hunk(
            at,
            list(hunk.old),
            list(hunk.new),
            lines[max(0, at - CONTEXT) : at],
            lines[at + len(hunk.old) : at + len(hunk.old) + CONTEXT],
            hunk.label,
        )
        lines[at : at + len(hunk.old)] = hunk.new
        applied.append(placed)
    return lines, applied, conflicts


def unified_diff(on_disk: str, ours: str, name: str) -> str:
    """The difference between the file on disk and what a save would write."""
    return "".join(
        difflib.unified_diff(
            split_lines(on_disk),
            split_lines(ours),
            f"{name} (on disk)",
            f"{name} (yours, unsaved)",
        )
    )
