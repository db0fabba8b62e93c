"""Recognizer configuration files: ``<name>.config`` beside the recognizer's module.

The file is a block file (the format of keyset files) declaring the
recognizer's settings with their ranges and defaults, and its targets::

    begin recognizer volume
        description Loudness per frame picks a mouth opening
        setting hold int 1 48 2
        help hold frames a shape is held at least
        setting open float 0 1 0.3
        setting shapes option rhubarb rhubarb preston
        target closed
        target extreme extreme.png
        begin targets shapes preston
            target MBP
        end
    end

``setting NAME float MIN MAX DEFAULT``, ``setting NAME int MIN MAX DEFAULT``,
``setting NAME option DEFAULT CHOICE...``; ``target NAME [IMAGE]``; targets in
a ``begin targets SETTING VALUE`` block apply only when that option has that
value.

The text is read with the model's parser (:func:`~soundsync_tui.model.blockfile.parse`),
so lines, words, comments and blocks are what they are in track and keyset
files: words are separated by spaces and tabs only (a non-breaking space is
part of a word), and every error names its line and column.
"""

from __future__ import annotations

from dataclasses import replace

from ..model.blockfile import BEGIN, END, STATEMENT, Block, Line
from ..model.blockparse import parse
from ..model.text import shown
from .base import FloatSetting, IntSetting, OptionSetting, Setting, Spec, Target


class ConfigError(Exception):
    """A problem in a configuration file, with its place:
    ``path:line:column: error: message``."""

    def __init__(self, path: str, line: int, message: str, column: int = 1) -> None:
        super().__init__(path, line, message, column)
        self.path, self.line, self.column, self.message = path, line, column, message

    def __str__(self) -> str:
        return f"{shown(self.path)}:{self.line}:{self.column}: error: {shown(self.message)}"


class _Reader:
    """Walks the parsed tree, failing at the first problem in file order."""

    def __init__(self, path: str) -> None:
        self.path = path
        self.name: str | None = None
        self.description = ""
        self.settings: list[tuple[Setting, Line]] = []
        self.helps: dict[str, str] = {}
        self.targets: list[Target] = []
        self.whens: dict[tuple[str, str], Line] = {}

    def fail(self, line: Line | None, message: str, token: int = 0):
        if line is None:
            raise ConfigError(self.path, 1, message)
        raise ConfigError(self.path, line.lineno, message, line.column(token))

    def top(self, nodes: list) -> None:
        for node in nodes:
            if isinstance(node, Block):
                words = node.words
                if words[:1] != ["recognizer"]:
                    self.unexpected(node)
                if len(words) != 2:
                    self.fail(node.begin, "expected: begin recognizer NAME", min(len(words) + 1, 3))
                self.name = words[1]
                self.block(node, None)
            else:
                self.loose(node)

    def block(self, block: Block, when: tuple[str, str] | None) -> None:
        for node in block.children:
            if isinstance(node, Block):
                words = node.words
                if when is not None or words[:1] != ["targets"]:
                    self.unexpected(node)
                if len(words) != 3:
                    self.fail(
                        node.begin, "expected: begin targets SETTING VALUE", min(len(words) + 1, 4)
                    )
                key = (words[1], words[2])
                self.whens.setdefault(key, node.begin)
                self.block(node, key)
            elif node.kind == STATEMENT:
                self.statement(node, when)
            else:
                self.loose(node)
        if block.end is None:
            self.fail(block.begin, "block not closed with end")

    def unexpected(self, block: Block) -> None:
        if not block.words:
            self.fail(block.begin, "begin without a block name")
        self.fail(block.begin, f"unexpected block {' '.join(block.words)!r}", 1)

    def loose(self, line: Line) -> None:
        """A line outside the recognizer block, or a begin/end the tree left as a line."""
        if line.kind == END:
            self.fail(line, "end without begin")
        if line.kind == BEGIN:  # nested past the parser's depth limit
            self.fail(line, f"unexpected block {' '.join(line.tokens[1:])!r}", 1)
        if line.kind == STATEMENT:
            self.fail(line, f"{line.tokens[0]!r} outside the recognizer block")

    def statement(self, line: Line, when: tuple[str, str] | None) -> None:
        command, args = line.tokens[0], line.tokens[1:]
        if command == "description":
            self.description = _rest(line, 1)
        elif command == "help" and args:
            self.helps[args[0]] = _rest(line, 2)
        elif command == "setting":
            self.settings.append((_setting(line, self.fail), line))
        elif command == "target":
            if len(args) not in (1, 2):
                self.fail(line, "expected: target NAME [IMAGE]", min(len(args) + 1, 3))
            self.targets.append(Target(args[0], args[1] if len(args) == 2 else None, when))
        else:
            self.fail(line, f"unknown command {command!r}")

    def spec(self) -> Spec:
        if self.name is None:
            self.fail(None, "no 'begin recognizer NAME' block")
        seen = set()
        for s, line in self.settings:
            if s.name in seen:
                self.fail(line, f"setting {s.name!r} declared twice", 1)
            seen.add(s.name)
        for (option, value), line in self.whens.items():
            s = next((x for x, _ in self.settings if x.name == option), None)
            if not isinstance(s, OptionSetting) or value not in s.options:
                token = 3 if isinstance(s, OptionSetting) else 2
                self.fail(line, f"targets block names {option} {value}, not an option value", token)
        settings = tuple(
            replace(s, help=self.helps[s.name]) if self.helps.get(s.name) else s
            for s, _ in self.settings
        )
        return Spec(self.name, self.description, settings, tuple(self.targets))


def _rest(line: Line, token: int) -> str:
    """The line's text from word ``token`` on, its own spacing kept."""
    if len(line.tokens) <= token:
        return ""
    return line.raw[line.column(token) - 1 :].rstrip(" \t")


def parse_config(text: str, path: str = "<config>") -> Spec:
    """Read a recognizer configuration file.

    Raises
    ------
    ConfigError
        On the first problem, with its file, line and column.
    """
    reader = _Reader(path)
    reader.top(parse(text, path).children)
    return reader.spec()


def _setting(line: Line, fail) -> Setting:
    args = line.tokens[1:]
    if len(args) < 3:
        fail(line, "expected: setting NAME float|int|option ...", len(args) + 1)
    name, kind, rest = args[0], args[1], args[2:]
    if kind in ("float", "int"):
        if len(rest) != 3:
            fail(line, f"expected: setting {name} {kind} MIN MAX DEFAULT", min(len(rest), 3) + 3)
        conv = float if kind == "float" else int
        values = []
        for i, word in enumerate(rest, 3):
            try:
                values.append(conv(word))
            except ValueError:
                fail(line, f"bad number in setting {name}", i)
        lo, hi, default = values
        if not lo <= default <= hi:
            fail(line, f"default {default} of {name} is outside {lo}..{hi}", 5)
        cls = FloatSetting if kind == "float" else IntSetting
        return cls(name, lo, hi, default)
    if kind == "option":
        if len(rest) < 2:
            fail(line, f"expected: setting {name} option DEFAULT CHOICE...", len(rest) + 3)
        if rest[0] not in rest[1:]:
            fail(line, f"default {rest[0]!r} of {name} is not one of its choices", 3)
        return OptionSetting(name, tuple(rest[1:]), rest[0])
    fail(line, f"setting kind must be float, int or option, not {kind!r}", 2)
    raise AssertionError  # unreachable
