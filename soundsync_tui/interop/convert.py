"""Cues <-> a track: what an import writes and what an export reads.

Import: each cue's start becomes an event of its mapped key (flat, value 1
unless told otherwise) -- switch data says when a shape starts, and the
editor's curves ease between events as the track's smoothing says; a word
becomes a mark, the word's first character, at its first frame.  Over
existing events an import replaces only the imported span
(:class:`~soundsync_tui.model.edits.ReplaceRange`), all keytracks and the
marks in one undoable edit.

Export: each event starts a cue that lasts until the next event (the key in
force, as the Keyset window shows it); the last lasts until ``end`` (the
sound's end, else one frame after the last event), and a closing rest cue
starts there when the format wants one.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..model.edits import Compound, ReplaceRange
from ..model.range_edits import ReplaceMarks
from ..model.text import mark_problem, shown
from ..model.track import TrackFile
from .cues import Cue, Cues, InteropError, Word, to_frame
from .maps import NameMap


@dataclass(frozen=True)
class FrameCue:
    """A cue in frames (ours, 0-based): ``key`` from ``start`` to ``end``."""

    start: int
    end: int
    key: str


def as_name(text: str) -> str:
    """A voice's or tier's name as a keytrack name: one word (spaces become ``_``)."""
    return "_".join(text.split()) or "voice"


def frames_of(
    cues: Cues, fps: float
) -> tuple[dict[str, list[tuple[int, str]]], list[tuple[int, str]]]:
    """The cues' starts and the words as frames at ``fps``: ``(tracks, words)``."""

    def frame(t: float) -> int:
        return int(round(t)) if cues.unit == "frames" else to_frame(t, fps)

    tracks = {name: [(frame(c.start), c.name) for c in cs] for name, cs in cues.tracks.items()}
    words = [(frame(w.start), w.text) for w in cues.words]
    return tracks, words


def import_edit(
    track: TrackFile,
    cues: Cues,
    fps: float,
    targets: dict[str, str],
    name_map: NameMap,
    keys: dict[str, set[str] | None],
    *,
    drop_unmapped: bool = False,
    marks: bool = True,
    smooth: str = "flat",
    source: str = "import",
):
    """The one undoable edit that writes ``cues`` into ``track``.

    Parameters
    ----------
    targets : dict
        The source's track name -> the keytrack it goes to.
    keys : dict
        Keytrack name -> its keyset's keys (None: unknown, anything goes).
    drop_unmapped : bool
        Leave out cues whose name maps to no key instead of refusing.

    Returns
    -------
    (Edit, list of str)
        The edit (not applied) and notes (what was left out).

    The imported span runs from the first cue or word to the last one's end;
    in it, every event of each target keytrack (and, when words are imported,
    every mark) is replaced; outside it nothing changes.
    """
    tracks, words = frames_of(cues, fps)
    unmapped: set[str] = set()
    for name, items in tracks.items():
        unmapped.update(name_map.check([n for _, n in items], keys.get(targets[name])))
    if unmapped and not drop_unmapped:
        listed = ", ".join(shown(n, 24) for n in sorted(unmapped))
        raise InteropError(
            f"{len(unmapped)} name(s) map to no key of the keyset: {listed} "
            "(give --map NAME=KEY, or --drop-unmapped to leave them out)"
        )
    notes: list[str] = []
    frames = [f for items in tracks.values() for f, _ in items] + [f for f, _ in words]
    if not frames:
        raise InteropError("the file holds no cues or words to import")

    def frame_end(t: float) -> int:
        return int(round(t)) if cues.unit == "frames" else to_frame(t, fps)

    ends = [frame_end(c.end) for cs in cues.tracks.values() for c in cs if c.end is not None]
    ends += [frame_end(w.end) for w in cues.words if w.end is not None]
    lo, hi = min(frames), max(frames + ends)
    steps = []
    count = 0
    for name, items in tracks.items():
        events: list[tuple[int, str, str, float]] = []
        dropped = 0
        for frame, src in sorted(items, key=lambda x: x[0]):
            if src in unmapped:
                dropped += 1
                continue
            key = name_map(src)
            if events and events[-1][0] == frame:
                events[-1] = (frame, key, smooth, 1.0)  # the later cue on a frame wins
            elif not events or events[-1][1] != key:
                events.append((frame, key, smooth, 1.0))
        if dropped:
            notes.append(f"{dropped} cue(s) of '{shown(name)}' left out (no key)")
        count += len(events)
        steps.append(ReplaceRange(track, targets[name], lo, hi, events, label=source))
    if marks and words:
        mark_items = []
        for frame, text in sorted(words, key=lambda x: x[0]):
            char = text.strip()[:1]
            if not char or mark_problem(char):
                notes.append(f"'{shown(text, 20)}' at frame {frame} gives no mark")
                continue
            if mark_items and mark_items[-1][0] == frame:
                continue
            mark_items.append((frame, char))
        steps.append(ReplaceMarks(track, lo, hi, mark_items, label=source))
    what = f"{count} events" + (f", {len(words)} marks" if marks and words else "")
    return Compound(steps, label=f"{source}: {what} in frames {lo}-{hi}"), notes


def export_cues(track: TrackFile, keytrack: str, end: int | None = None) -> list[FrameCue]:
    """The key in force from each event to the next, as frame cues."""
    kt = track.keytrack(keytrack)
    if kt is None:
        raise InteropError(f"{track.path}: no keytrack '{shown(keytrack)}'")
    events = kt.events
    out: list[FrameCue] = []
    for i, e in enumerate(events):
        start = int(round(e.frame))
        if i + 1 < len(events):
            stop = int(round(events[i + 1].frame))
        else:
            stop = max(start + 1, end if end is not None else start + 1)
        if out and out[-1].key == e.key:
            out[-1] = FrameCue(out[-1].start, stop, e.key)
        elif stop > start:
            out.append(FrameCue(start, stop, e.key))
    return out


def words_of(track: TrackFile) -> list[Word]:
    """The track's marks as words (frames)."""
    return [Word(m.frame, None, m.char) for m in track.marks]


def cues_in_seconds(cues: list[FrameCue], fps: float) -> list[Cue]:
    return [Cue(c.start / fps, c.end / fps, c.key) for c in cues]
