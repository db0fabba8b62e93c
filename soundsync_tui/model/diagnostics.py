"""Diagnostics: what is wrong with a file, where, and how bad."""

from __future__ import annotations

from dataclasses import asdict, dataclass

from .text import shown

ERROR = "error"
WARNING = "warning"

# Codes are stable: tools and tests may match on them.
CODES = {
    # lines and bytes
    "invalid-utf8": "bytes that are not UTF-8 (kept as they are)",
    "control-character": "a control character in the text",
    "lone-carriage-return": "the last line ends with a carriage return alone (kept)",
    "unreadable-file": "a file that cannot be read at all",
    "too-many-diagnostics": "further problems of one kind are not listed",
    # structure
    "unclosed-block": "a begin without its end",
    "unmatched-end": "an end without its begin",
    "end-mismatch": "an end whose words do not match its begin",
    "block-without-name": "a begin without a block name",
    "nesting-too-deep": "blocks nested deeper than the limit",
    # content
    "unknown-statement": "a statement this editor does not know (kept)",
    "unknown-block": "a block this editor does not know (kept)",
    "bad-arguments": "a statement with missing or extra arguments",
    "bad-number": "a malformed number",
    "bad-fps": "an unusable frame rate",
    "duplicate-statement": "a statement that may appear only once",
    "missing-wire": "a keyset file without a wire line",
    "neutral-frame": "keysets that do not share one neutral frame",
    "duplicate-keyset": "two keysets or shapesets of one name (not loaded)",
    "duplicate-key": "two keys of one name in a keyset",
    "empty-keyset": "a keyset without keys",
    "shapeset-values": "a shapeset with fewer than two values",
    "key-without-image": "a key without an image in -nogeom mode",
    "name-escapes-project": "a file name that would leave its project folder",
    "image-not-found": "an image file that cannot be found",
    "sound-not-found": "a sound file that cannot be found",
    "missing-fps": "a track without an fps line",
    "duplicate-keytrack": "two keytracks for one keyset (the second is not loaded)",
    "duplicate-marktrack": "two marktracks (the second is not loaded)",
    "unknown-keyset": "a keytrack that names no keyset",
    "unknown-key": "an event whose key is not in its keyset",
    "bad-smooth": "a smooth type other than flat, linear or smooth",
    "missing-smooth": "an event without a smooth type (flat assumed)",
    "duplicate-frame": "two events on one frame of a keytrack",
    "bad-mark": "a mark that is not one printable character",
    "events-unsorted": "events written out of frame order",
    "negative-frame": "an event or mark before the start of the sound",
    "no-keyset": "a track checked without its keyset",
    "recognizer-not-installed": "a recognizer named in a file but not installed",
    "recognizer-link": "a recognizer link to a key that does not exist",
}


@dataclass(frozen=True, slots=True)
class Diagnostic:
    """One problem: ``path:line:column: severity: message [code]``.

    ``line`` and ``column`` are 1-based; column counts characters (code points).
    """

    path: str
    line: int
    column: int
    severity: str
    code: str
    message: str

    def __str__(self) -> str:
        return (
            f"{self.path}:{self.line}:{self.column}: {self.severity}: {self.message} [{self.code}]"
        )

    def to_json(self) -> dict:
        return asdict(self)


class Reporter:
    """Collects diagnostics for one file, capping each code so a hostile file
    (a million bad lines) cannot flood the output."""

    LIMIT_PER_CODE = 200

    def __init__(self, path: str):
        self.path = path
        self.items: list[Diagnostic] = []
        self._counts: dict[str, int] = {}
        self._dropped: dict[str, int] = {}
        self._first_dropped: dict[str, tuple[int, int, str]] = {}

    def add(self, line: int, column: int, severity: str, code: str, message: str) -> None:
        n = self._counts.get(code, 0)
        self._counts[code] = n + 1
        if n >= self.LIMIT_PER_CODE:
            if code not in self._dropped:
                self._first_dropped[code] = (line, column, severity)
            self._dropped[code] = self._dropped.get(code, 0) + 1
            return
        self.items.append(Diagnostic(self.path, line, column, severity, code, shown(message)))

    def error(self, line: int, column: int, code: str, message: str) -> None:
        self.add(line, column, ERROR, code, message)

    def warning(self, line: int, column: int, code: str, message: str) -> None:
        self.add(line, column, WARNING, code, message)

    def finish(self) -> list[Diagnostic]:
        """Every diagnostic sorted by place; for each capped code, one
        ``too-many-diagnostics`` entry where the first unlisted one was."""
        out = list(self.items)
        for code, n in self._dropped.items():
            line, column, severity = self._first_dropped[code]
            out.append(
                Diagnostic(
                    self.path,
                    line,
                    column,
                    severity,
                    "too-many-diagnostics",
                    f"{n} more problems [{code}] from here on are not listed",
                )
            )
        out.sort(key=lambda d: (d.line, d.column))
        return out


def has_errors(diagnostics) -> bool:
    return any(d.severity == ERROR for d in diagnostics)
