"""Checks across files: a track against its keyset, names against the project."""

from __future__ import annotations

from pathlib import Path

from .blockfile import dump
from .diagnostics import Diagnostic, Reporter
from .keyset import KeysetFile, load_keyset, missing_images, parse_keyset
from .project import NameEscapes, Project, is_file
from .track import TrackFile, parse_track


def check_track_against(track: TrackFile, keysets: KeysetFile | None) -> list[Diagnostic]:
    """Check a track's names against its keyset file.

    Parameters
    ----------
    track : TrackFile
    keysets : KeysetFile or None
        ``None`` when none was found: one ``no-keyset`` warning.

    Returns
    -------
    list of Diagnostic
        Keytracks that name no keyset (``unknown-keyset``), events whose key
        is not in their keyset (``unknown-key``), recognizer links to keys
        that do not exist (``recognizer-link``).
    """
    rep = Reporter(track.path)
    if keysets is None:
        if track.keytracks:
            kt = track.keytracks[0]
            assert kt.block is not None  # keytracks read from the file
            rep.warning(
                kt.block.begin.lineno,
                1,
                "no-keyset",
                "no keyset file was found for this track, so its keys are not checked "
                "(give one with --keyset)",
            )
        return rep.finish()
    for kt in track.keytracks:
        ks = keysets.sets.get(kt.name)
        assert kt.block is not None  # keytracks read from the file
        begin = kt.block.begin
        if ks is None:
            if kt.name in keysets.rejected:
                why = (
                    f"keyset '{kt.name}' is defined more than once in {keysets.path} "
                    "and is not loaded"
                )
            else:
                known = ", ".join(keysets.sets) or "none"
                why = f"keytrack '{kt.name}' names no keyset of {keysets.path} (it has: {known})"
            rep.error(begin.lineno, begin.column(2), "unknown-keyset", why)
            continue
        names = set(ks.key_names)
        unknown = kt.key_set() - names
        if not unknown:
            continue
        for ev in kt.events:
            if ev.key in unknown:
                assert ev.line is not None  # events read from the file
                rep.error(
                    ev.line.lineno,
                    ev.line.column(2),
                    "unknown-key",
                    f"key '{ev.key}' is not in {ks.kind} '{ks.name}' "
                    f"(its keys: {', '.join(ks.key_names)})",
                )
    for config in track.recognizers:
        _check_links(config, keysets, rep)
    return rep.finish()


def check_keyset_links(keysets: KeysetFile) -> list[Diagnostic]:
    """Recognizer links of a keyset file to keys it does not have."""
    rep = Reporter(keysets.path)
    for config in keysets.recognizers:
        _check_links(config, keysets, rep)
    return rep.finish()


def _check_links(config, keysets: KeysetFile, rep: Reporter) -> None:
    if config.block is None:
        return
    for child in config.block.children:
        t = getattr(child, "tokens", None)
        if not t or t[0] != "link" or len(t) != 4:
            continue
        if keysets.find_key(t[2], t[3]) is None:
            rep.error(
                child.lineno,
                child.column(2),
                "recognizer-link",
                f"recognizer '{config.name}' links target '{t[1]}' to {t[2]}.{t[3]}, "
                "which is not a key of the keyset file",
            )


def check_project_files(file, project: Project) -> list[Diagnostic]:
    """Warnings for the files a keyset or track file names that are missing.

    Parameters
    ----------
    file : KeysetFile or TrackFile
    project : Project
        Where images (``pix/``) and sounds (beside the track, ``sound/``) are.

    Returns
    -------
    list of Diagnostic
        ``image-not-found`` and ``sound-not-found`` warnings.
    """
    if isinstance(file, KeysetFile):
        return missing_images(file, project)
    rep = Reporter(file.path)
    if isinstance(file, TrackFile) and file.sound and file.sound_line is not None:
        try:
            path = project.sound_path(file.sound, file.path)
        except NameEscapes:
            return rep.finish()
        if not is_file(path):
            rep.warning(
                file.sound_line.lineno,
                file.sound_line.column(1),
                "sound-not-found",
                f"sound file '{file.sound}' is neither next to the track nor in "
                f"{project.root / 'sound'}",
            )
    return rep.finish()


def find_keyset_for(
    track: TrackFile, project: Project, *, nogeom: bool = True
) -> KeysetFile | None:
    """The keyset file beside the track or in the project that holds the keysets
    its keytracks name (the one holding most of them)."""
    wanted = {kt.name for kt in track.keytracks}
    best, best_score = None, 0
    track_path = (
        Path(track.path).resolve() if track.path and not track.path.startswith("<") else None
    )
    for path in project.keyset_candidates(track_path):
        if track_path is not None and path == track_path:
            continue
        try:
            ks = load_keyset(path, nogeom=nogeom)
        except OSError:
            continue
        names = set(ks.sets) | set(ks.rejected)
        score = len(wanted & names) if wanted else len(names)
        if score > best_score:
            best, best_score = ks, score
    return best


def fresh_diagnostics(file) -> list[Diagnostic]:
    """The diagnostics of a keyset or track file as it is now, after edits.

    ``file.diagnostics`` describe the file as it was read; edits do not
    update them (an edit may fix a problem or shift the lines below it).

    Parameters
    ----------
    file : KeysetFile or TrackFile

    Returns
    -------
    list of Diagnostic
        Those of the file's current text, with its current line numbers (the
        text is read again; the file and its tree are left as they are).
    """
    text = dump(file.doc)
    if isinstance(file, KeysetFile):
        return parse_keyset(text, file.path).diagnostics
    return parse_track(text, file.path).diagnostics
