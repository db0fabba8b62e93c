"""What the phoneme and dialog recognizers share: timed phones to matched shapes."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from soundsync_tui.model.timing import frames_in

from .base import Match
from .rules import CLOSED, Rules, apply_rules, frame_shapes, frames_to_matches
from .shapes import REST
from .signal import frame_rms

FILLER = {"rhubarb": "B", "preston": "etc"}


def loudness_db(
    mono: np.ndarray, rate: int, fps: float, reference: float | None = None
) -> np.ndarray:
    """Per-frame RMS in dB below the loudest frame (0 = loudest).

    ``reference``: the RMS of the whole sound's loudest frame when ``mono`` is only
    part of it (``job.reference``); the loudest of it and of ``mono``'s own frames is
    0 dB.  None (the default): ``mono``'s own loudest frame.
    """
    rms = frame_rms(mono, rate, fps).astype(np.float64)
    peak = float(rms.max()) if len(rms) else 0.0
    if reference is not None:
        peak = max(peak, float(reference))
    if peak <= 0:
        return np.full(len(rms), -120.0)
    return 20 * np.log10(np.maximum(rms, 1e-12) / peak)


def shapes_from_phones(
    segments: Sequence[tuple[str, float, float]],
    mono: np.ndarray,
    rate: int,
    fps: float,
    settings: Mapping[str, object],
    reference: float | None = None,
) -> list[Match]:
    """Timed phones to matches: per-frame shapes, corrected by loudness (quiet frames
    are pauses; a recognised pause over sound is speech), then the animation rules."""
    rules = Rules.from_settings(settings)
    n = frames_in(len(mono), fps, rate)
    frames = frame_shapes(segments, fps, n, rules.shape_set)
    return shapes_from_frames(frames, mono, rate, fps, settings, reference)


def shapes_from_frames(
    frames: list[str],
    mono: np.ndarray,
    rate: int,
    fps: float,
    settings: Mapping[str, object],
    reference: float | None = None,
) -> list[Match]:
    """Per-frame shapes to matches: corrected by loudness (quiet frames are pauses;
    a pause over sound is speech; ``reference`` as for :func:`loudness_db`), then
    the animation rules.  A quiet frame of the closed shape stays closed: the lips
    shut on a P, B or M silence the sound, which must not make it a pause."""
    rules = Rules.from_settings(settings)
    frames = list(frames)
    rest, filler = REST[rules.shape_set], FILLER[rules.shape_set]
    closed = CLOSED[rules.shape_set]
    db = loudness_db(mono, rate, fps, reference)
    threshold = float(settings.get("silence_db", -38.0))
    for f in range(min(len(frames), len(db))):
        if db[f] < threshold:
            if frames[f] != closed:
                frames[f] = rest
        elif frames[f] == rest:
            frames[f] = filler
    frames = apply_rules(frames, rules)
    return frames_to_matches(frames)
