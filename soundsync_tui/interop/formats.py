"""Which format a file is in: named, or told by its extension; and the
readers and writers by name (the command line and the editor's dialog use
this table, so they offer the same formats)."""

from __future__ import annotations

from pathlib import Path

from . import audacity, moho, papagayo, rhubarb, textgrid
from .cues import Cues, InteropError

IMPORT_FORMATS = ("tsv", "json", "xml", "dat", "pgo", "labels", "textgrid")
EXPORT_FORMATS = (
    "dat", "tsv", "json", "xml", "pgo", "labels", "textgrid", "csv", "curves-json", "blender", "images",
)  # fmt: skip
# formats that hold one keytrack per file (an export of several writes one file each)
ONE_KEYTRACK = ("dat", "tsv", "json", "xml", "labels")

_EXTENSIONS = {
    ".tsv": "tsv", ".json": "json", ".xml": "xml", ".dat": "dat", ".pgo": "pgo",
    ".txt": "labels", ".labels": "labels", ".textgrid": "textgrid", ".csv": "csv", ".py": "blender",
}  # fmt: skip


def format_of(path, given: str | None, choices: tuple[str, ...]) -> str:
    """The format named (``given``) or told by the extension of ``path``."""
    if given:
        if given not in choices:
            raise InteropError(f"unknown format '{given}' (one of {', '.join(choices)})")
        return given
    fmt = _EXTENSIONS.get(Path(str(path)).suffix.lower())
    if fmt is None or fmt not in choices:
        raise InteropError(
            f"{path}: cannot tell the format from the extension; give --format "
            f"({', '.join(choices)})"
        )
    return fmt


def read(path, fmt: str, *, pgo_base: int = 0) -> Cues:
    """The cues of the file at ``path`` in format ``fmt``."""
    if fmt == "textgrid":
        return textgrid.read_textgrid(path)
    try:
        text = Path(path).read_text(encoding="utf-8-sig")
    except UnicodeDecodeError as exc:
        raise InteropError(f"{path}: not UTF-8 text ({exc.reason})") from None
    except OSError as exc:
        raise InteropError(f"{path}: cannot be read ({exc.strerror or exc})") from None
    readers = {
        "tsv": rhubarb.read_tsv,
        "json": rhubarb.read_json,
        "xml": rhubarb.read_xml,
        "dat": moho.read_dat,
        "labels": audacity.read_labels,
    }
    if fmt == "pgo":
        return papagayo.read_pgo(text, path, base=pgo_base)
    return readers[fmt](text, path)
