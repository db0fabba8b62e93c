"""Keyset files: ``wire``, ``keyset`` and ``shapeset`` blocks, recognizer blocks.

Read from the lossless tree (:mod:`.blockfile`); every rule of the manual and
of FORMAT-NOTES is checked in one pass and reported as diagnostics, while the
rest of the file stays loaded.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from .blockfile import BEGIN, STATEMENT, Block, Document, Line
from .blockparse import parse
from .diagnostics import Diagnostic, Reporter
from .names import name_problem
from .numbers import number_problem, parse_number
from .project import NameEscapes, Project, is_file
from .recognizer_links import RecognizerConfig, read_recognizer


@dataclass
class Key:
    name: str
    frame: float | None = None  # keyset keys
    value: float | None = None  # shapeset keys
    image: str | None = None
    line: Line | None = field(default=None, repr=False, compare=False)


@dataclass
class Keyset:
    name: str
    kind: str = "keyset"  # or "shapeset"
    keys: list[Key] = field(default_factory=list)
    dag: str | None = None
    channel: str | None = None
    block: Block | None = field(default=None, repr=False, compare=False)

    def key(self, name: str) -> Key | None:
        for k in self.keys:
            if k.name == name:
                return k
        return None

    def index(self, name: str) -> int:
        for i, k in enumerate(self.keys):
            if k.name == name:
                return i
        return -1

    @property
    def key_names(self) -> list[str]:
        return [k.name for k in self.keys]


@dataclass
class Wire:
    name: str
    neutral_frame: float
    line: Line | None = field(default=None, repr=False)


class KeysetFile:
    """A keyset file: its tree, its keysets and shapesets, and its diagnostics."""

    def __init__(self, doc: Document):
        self.doc = doc
        self.path = doc.path
        self.wire: Wire | None = None
        self.sets: dict[str, Keyset] = {}
        self.rejected: dict[str, list[int]] = {}  # duplicated names -> their lines
        self.recognizers: list[RecognizerConfig] = []
        self.diagnostics: list[Diagnostic] = []

    @property
    def keysets(self) -> list[Keyset]:
        return list(self.sets.values())

    def find_key(self, keyset: str, key: str) -> Key | None:
        ks = self.sets.get(keyset)
        return ks.key(key) if ks else None

    def recognizer(self, name: str) -> RecognizerConfig | None:
        return next((r for r in self.recognizers if r.name == name), None)


def parse_keyset(data: bytes | str, path: str = "<text>", *, nogeom: bool = True) -> KeysetFile:
    """The keyset file held in ``data`` (``nogeom``: a key needs an image)."""
    return read_keyset(parse(data, path), nogeom=nogeom)


def load_keyset(path, *, nogeom: bool = True, project: Project | None = None) -> KeysetFile:
    """Read the keyset file at ``path``.  With ``project`` (a
    :class:`~.project.Project`), images that cannot be found there are added
    to its diagnostics as warnings."""
    path = Path(path)
    ks = parse_keyset(path.read_bytes(), str(path), nogeom=nogeom)
    if project is not None:
        ks.diagnostics = sorted(
            ks.diagnostics + missing_images(ks, project), key=lambda d: (d.line, d.column)
        )
    return ks


def missing_images(ks: KeysetFile, project: Project) -> list[Diagnostic]:
    """``image-not-found`` warnings for the images of ``ks``'s keys that are not
    in ``project``'s ``pix/`` (names that would leave it are errors of the file)."""
    rep = Reporter(ks.path)
    for keyset in ks.sets.values():
        for key in keyset.keys:
            if key.image is None:
                continue
            try:
                path = project.image_path(key.image)
            except NameEscapes:
                continue  # already an error of the file itself
            if not is_file(path):
                assert key.line is not None  # a key read from the file
                rep.warning(
                    key.line.lineno,
                    key.line.column(3),
                    "image-not-found",
                    f"image '{key.image}' of key '{key.name}' is not in {project.pix}",
                )
    return rep.finish()


def read_keyset(doc: Document, *, nogeom: bool = True) -> KeysetFile:
    """The typed view of a parsed keyset file.

    Parameters
    ----------
    doc : Document
        A tree from :func:`~.blockparse.parse`.
    nogeom : bool
        Without geometry (the terminal editor always is): a key without an
        image is an error.

    Returns
    -------
    KeysetFile
        The wire line, every keyset and shapeset (a name defined twice is not
        loaded; both places are reported), recognizer blocks, and every
        problem in ``diagnostics``.
    """
    ks = KeysetFile(doc)
    rep = Reporter(doc.path)
    wires: list[Wire] = []
    found: dict[str, list[Keyset]] = {}
    for node in doc.children:
        if isinstance(node, Block):
            kind = node.kind_name
            if kind in ("keyset", "shapeset"):
                s = _read_set(node, kind, rep, nogeom)
                if s is not None:
                    found.setdefault(s.name, []).append(s)
            elif kind == "recognizer":
                ks.recognizers.append(read_recognizer(node, rep))
            elif kind:
                rep.warning(
                    node.begin.lineno,
                    node.begin.column(1),
                    "unknown-block",
                    f"unknown block '{kind}' is kept but not read",
                )
            continue
        line = node
        if line.kind != STATEMENT:
            continue
        t = line.tokens
        if t[0] == "wire":
            w = _read_wire(line, rep)
            if w is not None:
                wires.append(w)
        else:
            rep.warning(
                line.lineno,
                1,
                "unknown-statement",
                f"unknown statement '{t[0]}' is kept but not read",
            )
    for name, sets in found.items():
        if len(sets) == 1:
            ks.sets[name] = sets[0]
            continue
        blocks = [s.block for s in sets if s.block is not None]  # all: read from the file
        lines = [b.begin.lineno for b in blocks]
        ks.rejected[name] = lines
        where = ", ".join(str(n) for n in lines)
        for block in blocks:
            rep.error(
                block.begin.lineno,
                block.begin.column(2),
                "duplicate-keyset",
                f"'{name}' is defined more than once (lines {where}); it is not loaded",
            )
    if wires:
        ks.wire = wires[0]
        first = wires[0].line
        for w in wires[1:]:
            assert first is not None and w.line is not None  # wires read from the file
            if w.neutral_frame != wires[0].neutral_frame:
                rep.error(
                    w.line.lineno,
                    w.line.column(2),
                    "neutral-frame",
                    f"neutral frame {w.line.tokens[2]} differs from "
                    f"{first.tokens[2]} (line {first.lineno}): "
                    "all keysets must share one neutral frame",
                )
            else:
                rep.warning(
                    w.line.lineno,
                    1,
                    "duplicate-statement",
                    f"a second 'wire' line; the first (line {first.lineno}) is used",
                )
    else:
        rep.warning(1, 1, "missing-wire", "no 'wire <wirefile> <neutral-frame>' line")
    ks.diagnostics = doc.diagnostics + rep.finish()
    ks.diagnostics.sort(key=lambda d: (d.line, d.column))
    return ks


def _read_wire(line: Line, rep: Reporter) -> Wire | None:
    t = line.tokens
    if len(t) != 3:
        rep.error(
            line.lineno, 1, "bad-arguments", "'wire' needs a wire file name and a neutral frame"
        )
        if len(t) < 3:
            return None
    problem = name_problem(t[1])
    if problem:
        rep.error(line.lineno, line.column(1), "name-escapes-project", problem)
    frame = parse_number(t[2])
    if frame is None:
        rep.error(
            line.lineno, line.column(2), "bad-number", f"neutral frame: {number_problem(t[2])}"
        )
        return None
    return Wire(t[1], frame, line)


def _read_set(block: Block, kind: str, rep: Reporter, nogeom: bool) -> Keyset | None:
    begin = block.begin
    words = block.words
    if len(words) < 2:
        rep.error(begin.lineno, 1, "bad-arguments", f"'begin {kind}' needs a name")
        return None
    name = words[1]
    s = Keyset(name, kind, block=block)
    if kind == "shapeset":
        if len(words) < 4:
            rep.error(
                begin.lineno,
                begin.column(2),
                "bad-arguments",
                f"'begin shapeset {name}' needs a control dag node and a channel",
            )
        else:
            s.dag, s.channel = words[2], words[3]
            if len(words) > 4 and words[4:] != ["key"]:
                rep.warning(
                    begin.lineno,
                    begin.column(5),
                    "bad-arguments",
                    "extra words after the channel are ignored",
                )
    elif len(words) > 2:
        rep.warning(
            begin.lineno,
            begin.column(3),
            "bad-arguments",
            "extra words after the keyset name are ignored",
        )
    seen: dict[str, int] = {}
    for child in block.children:
        if isinstance(child, Block):
            rep.warning(
                child.begin.lineno,
                1,
                "unknown-block",
                f"block '{child.kind_name}' inside {kind} '{name}' is kept but not read",
            )
            continue
        if child.kind == BEGIN:
            continue  # nested past the depth limit; already reported
        if child.kind != STATEMENT:
            continue
        key = _read_key(child, kind, name, rep, nogeom)
        if key is None:
            continue
        if key.name in seen:
            rep.error(
                child.lineno,
                child.column(1),
                "duplicate-key",
                f"key '{key.name}' is already in {kind} '{name}' (line {seen[key.name]}); "
                "this one is not loaded",
            )
            continue
        seen[key.name] = child.lineno
        s.keys.append(key)
    if kind == "shapeset" and len(s.keys) < 2:
        rep.error(
            begin.lineno,
            begin.column(2),
            "shapeset-values",
            f"shapeset '{name}' needs at least two values (a minimum and a maximum), "
            f"it has {len(s.keys)}",
        )
    elif not s.keys:
        rep.warning(begin.lineno, begin.column(2), "empty-keyset", f"{kind} '{name}' has no keys")
    return s


def _read_key(line: Line, kind: str, set_name: str, rep: Reporter, nogeom: bool) -> Key | None:
    t = line.tokens
    if t[0] != "key":
        rep.warning(
            line.lineno,
            1,
            "unknown-statement",
            f"unknown statement '{t[0]}' in {kind} '{set_name}' is kept but not read",
        )
        return None
    what = "frame" if kind == "keyset" else "value"
    if len(t) < 3:
        rep.error(
            line.lineno,
            1,
            "bad-arguments",
            f"'key' needs a key name and a {what}" + (" (and an image)" if nogeom else ""),
        )
        return None
    if len(t) > 4:
        rep.warning(
            line.lineno,
            line.column(4),
            "bad-arguments",
            "extra words after the image name are ignored",
        )
    number = parse_number(t[2])
    if number is None:
        rep.error(line.lineno, line.column(2), "bad-number", f"key {what}: {number_problem(t[2])}")
        return None
    image = t[3] if len(t) > 3 else None
    if image is not None:
        problem = name_problem(image)
        if problem:
            rep.error(line.lineno, line.column(3), "name-escapes-project", problem)
            image = None
    elif nogeom:
        rep.error(
            line.lineno,
            len(line.raw.rstrip()) + 1,
            "key-without-image",
            f"key '{t[1]}' of {kind} '{set_name}' has no image; "
            "without geometry (-nogeom) every key needs one",
        )
    if kind == "keyset":
        return Key(t[1], frame=number, image=image, line=line)
    return Key(t[1], value=number, image=image, line=line)
