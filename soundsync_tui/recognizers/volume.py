"""The volume recognizer: RMS loudness per frame -> closed / half / extreme.

Loudness is measured below the whole sound's loudest frame (``job.reference``
when the run covers a selection), so a quiet selection stays quiet.
"""

from __future__ import annotations

import numpy as np

from .base import Match, Recognizer, Result
from .speech import loudness_db

LEVELS = ("closed", "half", "extreme")


def levels(db: np.ndarray, thresholds: tuple[float, float], hysteresis: float, min_hold: int):
    """Level (0 closed, 1 half, 2 extreme) of each frame, with hysteresis and a minimum hold."""
    out = np.zeros(len(db), dtype=np.int8)
    level, held = 0, min_hold
    for f, x in enumerate(db):
        want = level
        while want < 2 and x >= thresholds[want]:
            want += 1
        while want > 0 and x < thresholds[want - 1] - hysteresis:
            want -= 1
        if want != level and held >= min_hold:
            level, held = want, 0
        held += 1
        out[f] = level
    return out


class VolumeRecognizer(Recognizer):
    """Mouth opening from loudness alone: fast, language-free, good for creatures."""

    name = "volume"

    def run(self, mono, rate, fps, settings, job, *, text=None) -> Result:
        job.step(0.0)
        db = loudness_db(mono, rate, fps, job.reference)  # the whole sound's loudest frame
        lo, hi = float(settings["half_db"]), float(settings["extreme_db"])
        lo, hi = min(lo, hi), max(lo, hi)
        lv = levels(db, (lo, hi), float(settings["hysteresis_db"]), int(settings["min_hold"]))
        job.step(0.8)
        floor = float(settings["min_value"])
        matches = []
        start = 0
        for f in range(1, len(lv) + 1):
            if f == len(lv) or lv[f] != lv[start]:
                level = int(lv[start])
                if level == 0:
                    value = 1.0
                else:
                    peak = float(db[start:f].max())
                    frac = (peak - lo) / (0.0 - lo) if lo < 0 else 1.0
                    value = floor + (1.0 - floor) * min(1.0, max(0.0, frac))
                matches.append(Match(start, LEVELS[level], round(value, 3)))
                start = f
        return Result(matches)
