"""``begin recognizer <name>`` blocks: settings and target links (FORMAT-NOTES §12).

::

    begin recognizer volume
        set threshold 0.4
        link extreme head open
    end
"""

from __future__ import annotations

from dataclasses import dataclass, field

from .blockfile import BEGIN, STATEMENT, Block
from .diagnostics import Reporter


@dataclass(frozen=True)
class Link:
    target: str
    keyset: str
    key: str


@dataclass
class RecognizerConfig:
    name: str
    settings: dict[str, str] = field(default_factory=dict)
    links: list[Link] = field(default_factory=list)
    block: Block | None = None


def read_recognizer(block: Block, rep: Reporter) -> RecognizerConfig:
    words = block.words
    name = words[1] if len(words) > 1 else ""
    if not name:
        rep.error(
            block.begin.lineno, 1, "bad-arguments", "'begin recognizer' needs a recognizer name"
        )
    config = RecognizerConfig(name, block=block)
    for child in block.children:
        line = child.begin if isinstance(child, Block) else child
        if isinstance(child, Block) or line.kind == BEGIN:
            rep.warning(
                line.lineno,
                1,
                "unknown-block",
                f"block '{' '.join(line.tokens[1:])}' inside a recognizer is kept but not read",
            )
            continue
        if line.kind != STATEMENT:
            continue
        t = line.tokens
        if t[0] == "set":
            if len(t) < 3:
                rep.error(line.lineno, 1, "bad-arguments", "'set' needs a setting name and a value")
                continue
            config.settings[t[1]] = " ".join(t[2:])
        elif t[0] == "link":
            if len(t) != 4:
                rep.error(
                    line.lineno,
                    1,
                    "bad-arguments",
                    "'link' needs a target, a keyset name and a key name",
                )
                continue
            config.links.append(Link(t[1], t[2], t[3]))
        else:
            rep.warning(
                line.lineno,
                1,
                "unknown-statement",
                f"unknown statement '{t[0]}' in recognizer '{name}' is kept but not read",
            )
    return config
