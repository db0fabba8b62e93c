"""Name maps: a source's shape names -> the keyset's keys.

A map is built from ``--map`` arguments, applied in order, each one of:

- a built-in map between the standard vocabularies, named ``FROM:TO``:
  ``rhubarb:preston``, ``preston:rhubarb``, ``arpabet:rhubarb``,
  ``arpabet:preston`` (CMU/ARPAbet phones, stress digits ignored, through the
  recognizers' phoneme tables);
- pairs ``A=closed,B=open`` (a name not listed passes through unchanged);
- a map file: one ``NAME KEY`` or ``NAME=KEY`` pair per line, ``#`` comments.

After mapping, every name must be a key of the target keyset (when one is
known); :meth:`NameMap.check` lists every one that is not, never dropping one
silently.
"""

from __future__ import annotations

from pathlib import Path

from ..recognizers.shapes import PRESTON, PRESTON_SHAPES, RHUBARB, RHUBARB_SHAPES, normalise_phone
from .cues import InteropError

# Rhubarb's shapes and Preston Blair's as Rhubarb's documentation pairs them.
RHUBARB_TO_PRESTON = {
    "A": "MBP", "B": "etc", "C": "E", "D": "AI", "E": "O",
    "F": "U", "G": "FV", "H": "L", "X": "rest",
}  # fmt: skip
PRESTON_TO_RHUBARB = {v: k for k, v in RHUBARB_TO_PRESTON.items()} | {"WQ": "F"}

VOCABULARIES = {
    "rhubarb": frozenset(RHUBARB_SHAPES),
    "preston": frozenset(PRESTON_SHAPES),
}


def _arpabet(table: dict[str, str], rest: str):
    def look(name: str) -> str | None:
        shape = table.get(normalise_phone(name))
        if shape is None:
            return None
        return rest if shape.startswith("<") else shape  # HH (NEXT) rests alone

    return look


BUILT_IN = {
    "rhubarb:preston": RHUBARB_TO_PRESTON.get,
    "preston:rhubarb": PRESTON_TO_RHUBARB.get,
    "arpabet:rhubarb": _arpabet(RHUBARB, "X"),
    "arpabet:preston": _arpabet(PRESTON, "rest"),
}


def _pairs(text: str, where: str) -> dict[str, str]:
    out: dict[str, str] = {}
    for part in text.split(","):
        part = part.strip()
        if not part:
            continue
        name, sep, key = part.partition("=")
        if not sep or not name.strip() or not key.strip():
            raise InteropError(f"{where}: '{part}' is not NAME=KEY")
        out[name.strip()] = key.strip()
    return out


def _map_file(path: Path) -> dict[str, str]:
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise InteropError(f"{path}: cannot be read as a map ({exc})") from None
    out: dict[str, str] = {}
    for n, raw in enumerate(text.splitlines(), 1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        if "=" in line:
            name, _, key = line.partition("=")
        else:
            parts = line.split()
            if len(parts) != 2:
                raise InteropError(f"{path}:{n}: a map line is 'NAME KEY' or 'NAME=KEY'")
            name, key = parts
        if not name.strip() or not key.strip():
            raise InteropError(f"{path}:{n}: a map line is 'NAME KEY' or 'NAME=KEY'")
        out[name.strip()] = key.strip()
    return out


class NameMap:
    """The chain of maps given on the command line (or in the editor's dialog)."""

    def __init__(self, specs: list[str] | tuple[str, ...] = ()):
        self.steps = []
        for spec in specs:
            if spec in BUILT_IN:
                self.steps.append(BUILT_IN[spec])
            elif "=" in spec:
                self.steps.append(_pairs(spec, "--map").get)
            elif Path(spec).is_file():
                self.steps.append(_map_file(Path(spec)).get)
            else:
                known = ", ".join(sorted(BUILT_IN))
                raise InteropError(
                    f"--map '{spec}': not NAME=KEY pairs, a map file or a built-in map ({known})"
                )

    def __call__(self, name: str) -> str:
        for step in self.steps:
            mapped = step(name)
            if mapped is not None:
                name = mapped
        return name

    def check(self, names, keys: set[str] | None) -> list[str]:
        """Every source name whose mapped name is not in ``keys`` (sorted)."""
        if keys is None:
            return []
        return sorted({n for n in names if self(n) not in keys})
