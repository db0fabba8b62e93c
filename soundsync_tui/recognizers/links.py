"""Recognizer links: each target of a recognizer names a keyshape (keyset, key).

The links and settings live in ``begin recognizer NAME`` blocks of keyset and
track files (FORMAT-NOTES §12); the model reads them as ``RecognizerConfig``.
This module checks them against a recognizer's targets and the keyset file,
and reports recognizer blocks naming recognizers that are not installed.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field

from soundsync_tui.model import Link, RecognizerConfig

from .base import RecognizerError, Spec
from .registry import Registry


class NotLinked(RecognizerError):
    """Recognize is refused: some targets are not (validly) linked."""


@dataclass
class LinkCheck:
    """The outcome of checking links: ``errors`` block recognition, ``warnings`` do not."""

    missing: list[str] = field(default_factory=list)
    errors: list[str] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return not self.errors

    def raise_for_errors(self) -> None:
        if self.errors:
            raise NotLinked("; ".join(self.errors))


def parse_link(text: str) -> Link:
    """``TARGET=KEYSET.KEY`` (as given on the command line) as a :class:`Link`.

    Raises
    ------
    ValueError
        When the text is not of that form.
    """
    target, eq, rest = text.partition("=")
    keyset, dot, key = rest.partition(".")
    if not eq or not dot or not target.strip() or not keyset.strip() or not key.strip():
        raise ValueError(f"a link is TARGET=KEYSET.KEY, not {text!r}")
    return Link(target.strip(), keyset.strip(), key.strip())


def merge_links(base: Iterable[Link], overrides: Iterable[Link]) -> list[Link]:
    """``base`` links with those of the same targets replaced by ``overrides``."""
    out = {lk.target: lk for lk in base}
    for lk in overrides:
        out[lk.target] = lk
    return list(out.values())


def check_links(
    spec: Spec,
    links: Iterable[Link],
    sets: Mapping[str, object],
    settings: Mapping[str, object] | None = None,
) -> LinkCheck:
    """Check that every target of ``spec`` (under ``settings``) is linked to an
    existing key of a keyset in ``sets`` (``KeysetFile.sets``).

    Returns
    -------
    LinkCheck
        ``missing`` names the unlinked targets; ``errors`` say what is wrong in
        words a person understands; links for unknown targets are ``warnings``.
    """
    check = LinkCheck()
    try:
        targets = [t.name for t in spec.active_targets(settings)]
    except RecognizerError as exc:
        check.errors.append(str(exc))
        return check
    by_target = {lk.target: lk for lk in links}
    check.missing = [t for t in targets if t not in by_target]
    if check.missing:
        check.errors.append(
            f"recognizer {spec.name!r}: link every target before recognizing; not linked: "
            + ", ".join(check.missing)
        )
    for target in targets:
        lk = by_target.get(target)
        if lk is None:
            continue
        keyset = sets.get(lk.keyset)
        if keyset is None:
            known = ", ".join(sets) or "none"
            check.errors.append(
                f"target {target!r} is linked to keyset {lk.keyset!r}, which the keyset file "
                f"does not have (keysets: {known})"
            )
        elif keyset.key(lk.key) is None:
            keys = ", ".join(k.name for k in keyset.keys) or "none"
            check.errors.append(
                f"target {target!r} is linked to {lk.keyset}.{lk.key}, but keyset "
                f"{lk.keyset!r} has no key {lk.key!r} (keys: {keys})"
            )
    for lk in links:
        if lk.target not in targets:
            check.warnings.append(
                f"recognizer {spec.name!r} has no target {lk.target!r} "
                f"(targets: {', '.join(targets)}); that link is kept but not used"
            )
    return check


def uninstalled(configs: Iterable[RecognizerConfig], registry: Registry, path: str) -> list[str]:
    """Warnings for recognizer blocks naming recognizers that are not installed (the
    blocks are kept as they are; nothing is ever loaded from a path in a file)."""
    out = []
    for config in configs:
        if config.name and config.name not in registry:
            line = config.block.begin.lineno if config.block is not None else 0
            installed = ", ".join(registry.names()) or "none"
            out.append(
                f"{path}:{line}: warning: recognizer {config.name!r} is not installed "
                f"(installed: {installed}); its block is kept"
            )
    return out


def stored_config(name: str, *files) -> RecognizerConfig | None:
    """The ``begin recognizer NAME`` block of the first of ``files`` (track, keyset...)
    that has one."""
    for f in files:
        if f is None:
            continue
        config = next((r for r in f.recognizers if r.name == name), None)
        if config is not None:
            return config
    return None
