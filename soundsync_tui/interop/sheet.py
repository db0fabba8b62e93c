"""What an export writes: a track's keytracks as frame cues, its marks, its rate.

:func:`sheet_of` builds it once from a track; every writer reads it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from ..model.track import TrackFile
from .convert import FrameCue, export_cues
from .cues import InteropError
from .maps import NameMap


@dataclass
class Sheet:
    fps: float
    tracks: dict[str, list[FrameCue]] = field(default_factory=dict)
    words: list[tuple[int, str]] = field(default_factory=list)
    end: int = 0  # the frame the last cue ends at (the sound's end when known)
    sound: str = ""

    def seconds(self, frame: float) -> float:
        return frame / self.fps


def sheet_of(
    track: TrackFile,
    keytracks: list[str] | None = None,
    *,
    end: int | None = None,
    name_map: NameMap | None = None,
) -> Sheet:
    """The keytracks named (default all) of ``track`` as cues, names mapped.

    ``end`` is the sound's length in frames when known; else the last event
    or mark + 1.
    """
    names = keytracks or [kt.name for kt in track.keytracks]
    if not names:
        raise InteropError(f"{track.path}: the track has no keytrack to export")
    last = track.last_frame() if hasattr(track, "last_frame") else 0
    stop = int(end) if end is not None else int(last) + 1
    name_map = name_map or NameMap()
    tracks = {}
    for name in names:
        cues = export_cues(track, name, stop)
        tracks[name] = [FrameCue(c.start, c.end, name_map(c.key)) for c in cues]
        if cues:
            stop = max(stop, cues[-1].end)
    words = [(int(round(m.frame)), m.char) for m in track.marks]
    return Sheet(track.fps, tracks, words, stop, track.sound or "")
