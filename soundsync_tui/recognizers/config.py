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
"""

from __future__ import annotations

from .base import FloatSetting, IntSetting, OptionSetting, Setting, Spec, Target


class ConfigError(Exception):
    """A problem in a configuration file, with its place."""

    def __init__(self, path: str, line: int, message: str) -> None:
        super().__init__(path, line, message)
        self.path, self.line, self.message = path, line, message

    def __str__(self) -> str:
        return f"{self.path}:{self.line}: error: {self.message}"


def _clean(text: str) -> str:
    """Text safe to show: control characters replaced."""
    return "".join(c if c.isprintable() else "?" for c in text)


def parse_config(text: str, path: str = "<config>") -> Spec:
    """Read a recognizer configuration file.

    Raises
    ------
    ConfigError
        On the first problem, with its file and line.
    """
    name = None
    description = ""
    settings: list[Setting] = []
    helps: dict[str, str] = {}
    targets: list[Target] = []
    stack: list[tuple[str, int, tuple[str, str] | None]] = []

    def fail(line: int, msg: str):
        raise ConfigError(path, line, _clean(msg))

    for number, raw in enumerate(text.splitlines(), 1):
        words = raw.split()
        if not words or words[0].startswith("#"):
            continue
        command, args = words[0], words[1:]
        if command == "begin":
            if not args:
                fail(number, "begin without a block name")
            if args[0] == "recognizer" and not stack:
                if len(args) != 2:
                    fail(number, "expected: begin recognizer NAME")
                name = args[1]
                stack.append(("recognizer", number, None))
            elif args[0] == "targets" and stack and stack[-1][0] == "recognizer":
                if len(args) != 3:
                    fail(number, "expected: begin targets SETTING VALUE")
                stack.append(("targets", number, (args[1], args[2])))
            else:
                fail(number, f"unexpected block {' '.join(args)!r}")
        elif command == "end":
            if not stack:
                fail(number, "end without begin")
            stack.pop()
        elif not stack:
            fail(number, f"{command!r} outside the recognizer block")
        elif command == "description":
            description = raw.strip()[len("description") :].strip()
        elif command == "help" and args:
            helps[args[0]] = raw.strip()[len("help") :].strip()[len(args[0]) :].strip()
        elif command == "setting":
            settings.append(_setting(args, number, fail))
        elif command == "target":
            if len(args) not in (1, 2):
                fail(number, "expected: target NAME [IMAGE]")
            when = stack[-1][2]
            targets.append(Target(args[0], args[1] if len(args) == 2 else None, when))
        else:
            fail(number, f"unknown command {command!r}")
    if stack:
        fail(stack[-1][1], "block not closed with end")
    if name is None:
        raise ConfigError(path, 1, "no 'begin recognizer NAME' block")
    seen = set()
    for s in settings:
        if s.name in seen:
            raise ConfigError(path, 1, f"setting {s.name!r} declared twice")
        seen.add(s.name)
    for option, value in {t.when for t in targets if t.when}:
        s = next((x for x in settings if x.name == option), None)
        if not isinstance(s, OptionSetting) or value not in s.options:
            raise ConfigError(path, 1, f"targets block names {option} {value}, not an option value")
    settings = [_with_help(s, helps.get(s.name, "")) for s in settings]
    return Spec(name, description, tuple(settings), tuple(targets))


def _with_help(s: Setting, text: str) -> Setting:
    from dataclasses import replace

    return replace(s, help=text) if text else s


def _setting(args: list[str], number: int, fail) -> Setting:
    if len(args) < 3:
        fail(number, "expected: setting NAME float|int|option ...")
    name, kind, rest = args[0], args[1], args[2:]
    try:
        if kind in ("float", "int"):
            if len(rest) != 3:
                fail(number, f"expected: setting {name} {kind} MIN MAX DEFAULT")
            conv = float if kind == "float" else int
            lo, hi, default = (conv(x) for x in rest)
            cls = FloatSetting if kind == "float" else IntSetting
            setting = cls(name, lo, hi, default)
            if not lo <= default <= hi:
                fail(number, f"default {default} of {name} is outside {lo}..{hi}")
            return setting
        if kind == "option":
            if len(rest) < 2:
                fail(number, f"expected: setting {name} option DEFAULT CHOICE...")
            if rest[0] not in rest[1:]:
                fail(number, f"default {rest[0]!r} of {name} is not one of its choices")
            return OptionSetting(name, tuple(rest[1:]), rest[0])
    except ValueError:
        fail(number, f"bad number in setting {name}")
    fail(number, f"setting kind must be float, int or option, not {kind!r}")
    raise AssertionError  # unreachable
