"""From the command line to an editing session: what the opened file is
(track, keyset or sound, by content), its keyset, project, sound and player."""

from __future__ import annotations

import argparse
from pathlib import Path

from .model import timing
from .model.keyset import load_keyset
from .model.project import NameEscapes, Project
from .model.sniff import OTHER, sniff_path
from .model.track import load_track, new_track
from .model.validate import find_keyset_for
from .services import LoadError, Services, free_track_path
from .session import Session


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="soundsync-tui",
        description="Terminal editor for SoundSync lip-sync tracks. Run 'soundsync-tui help' "
        "for the quick-edit commands.",
    )
    p.add_argument("file", nargs="?", help="a track, keyset or sound file")
    p.add_argument("--keyset", help="the keyset file of the track")
    p.add_argument("--project", help="the project folder (default: found from the file)")
    p.add_argument("--sound", help="the sound file (default: the track's sound line)")
    p.add_argument("-fps", "--fps", type=float, help="frame rate of a new track (default 30)")
    p.add_argument(
        "-nogeom",
        "--nogeom",
        action="store_true",
        help="images only, no geometry (always the case here)",
    )
    p.add_argument(
        "-a",
        "--bell",
        action="store_true",
        help="ring the terminal bell when an event is inserted or deleted",
    )
    p.add_argument("-v", "--verbose", action="store_true", help="say more")
    p.add_argument("--ascii", action="store_true", help="pure ASCII drawing")
    p.add_argument("--audio-device", help="output device (name or number)")
    p.add_argument("--no-audio", action="store_true", help="do not open an audio device")
    p.add_argument("--no-images", action="store_true", help="a key list instead of images")
    p.add_argument("--list-devices", action="store_true", help="list audio devices and exit")
    return p


def sniff(path: Path) -> str:
    """``"sound"``, ``"keyset"`` or ``"track"``, by content
    (:func:`~.model.sniff.sniff_path`); :class:`LoadError` for anything else
    (binary bytes, UTF-16 text, a folder), so no new track is made beside a
    file that is not a sound."""
    try:
        found = sniff_path(path)
    except OSError as exc:
        raise LoadError(f"{path}: {exc.strerror or exc}") from None
    if found.kind == OTHER:
        raise LoadError(f"{path}: {found.reason}")
    return found.kind


def load_session(argv, make_player=None):
    """Parse ``argv`` (editor options) and build the app's services.

    ``make_player(device)``, when given, makes the player (tests hand in a
    capturing one); another file opened in the editor
    (:meth:`Services.open_path`) gets the same player maker and the same
    options of the interface (audio, drawing, images, bell, verbosity)."""
    args = parser().parse_args(argv)
    keysets = track = None
    sound_path = None
    sound_problem = None
    fps_question = None
    track_is_new = False
    stem = "new"  # a new track's name: STEM.track or the next free one
    if args.file:
        path = Path(args.file)
        if not path.exists():
            raise LoadError(f"{path}: no such file")
        kind = sniff(path)
    else:
        path, kind = None, None
    project = Project.find(path or Path.cwd(), args.project)
    asked_fps = args.fps
    if asked_fps is not None:
        try:
            asked_fps = timing.check_fps(asked_fps)
        except ValueError as exc:
            raise LoadError(f"-fps: {exc}") from None
    if kind == "track":
        track = load_track(path)
        if asked_fps is not None and asked_fps != track.fps:
            fps_question = (track.fps, asked_fps)
    elif kind == "keyset":
        keysets = load_keyset(path)
    elif kind == "sound":
        sound_path = path
    if args.keyset:
        kp = Path(args.keyset)
        if not kp.is_file():
            raise LoadError(f"{kp}: no such keyset file")
        keysets = load_keyset(kp)
    if track is None:
        fps = asked_fps or timing.DEFAULT_FPS
        folder = path.parent if path else Path.cwd()
        stem = path.stem if path else "new"
        target = free_track_path(folder, stem)
        sound_name = sound_path.name if sound_path is not None else None
        track = new_track(fps, sound_name, path=str(target))
        track_is_new = True
    if keysets is None and kind == "track":
        keysets = find_keyset_for(track, project)
    if args.sound:
        sound_path = Path(args.sound)
    elif sound_path is None and track.sound:
        try:
            sound_path = project.sound_path(track.sound, track.path)
        except NameEscapes as exc:
            sound_problem = f"sound: {exc}"
    if sound_path is not None and not sound_path.is_file():
        sound_problem = f"sound file {sound_path.name} not found"
        sound_path = None
    session = Session(track, keysets, project, bell=args.bell, track_is_new=track_is_new)
    open_ended(session, sound=sound_path is not None)
    if args.verbose:
        session.message = (
            f"track {track.path} · keyset {keysets.path if keysets else 'none'} · "
            f"sound {sound_path or sound_problem or 'none'} · project {project.root}"
        )
    device = args.audio_device

    def player_factory():
        """Opening PortAudio takes a while: the editor calls this after its first frame."""
        if args.no_audio:
            from .audio.silent import SilentPlayer

            return SilentPlayer("--no-audio")
        if make_player is not None:
            return make_player(device)
        from .audio.player import make_player as real

        return real(device)

    services = Services(
        session,
        player_factory=player_factory,
        sound_path=sound_path,
        sound_problem=sound_problem,
        ascii_only=args.ascii,
        verbose=args.verbose,
        images=not args.no_images,
        fps_question=fps_question,
        new_stem=stem,
        opener=lambda other: load_session([*_interface_options(args), "--", other], make_player),
    )
    return services


DEFAULT_SPAN_SECONDS = 10


def open_ended(session, *, sound: bool) -> None:
    """Without a sound the timeline has no length of its own: a new track (a
    keyset opened alone) spans :data:`DEFAULT_SPAN_SECONDS`, and the playhead
    may go past the end of any track, the span growing by as much again."""
    session.grow_by = max(1, round(DEFAULT_SPAN_SECONDS * session.fps))
    session.open_ended = not sound
    if not sound and session.track_is_new:
        session.min_frames = session.grow_by


def _interface_options(args) -> list[str]:
    """The options of ``args`` that belong to the run, not to the opened file."""
    out = [
        flag
        for flag, on in (
            ("--bell", args.bell),
            ("--verbose", args.verbose),
            ("--ascii", args.ascii),
            ("--no-audio", args.no_audio),
            ("--no-images", args.no_images),
        )
        if on
    ]
    if args.audio_device is not None:
        out += ["--audio-device", args.audio_device]
    return out
