"""Cutting long sounds at pauses, so each piece is decoded as its own utterance
(PocketSphinx normalises features over an utterance; lines of a few seconds to
a few tens of seconds decode best)."""

from __future__ import annotations

import numpy as np

HOP = 0.01  # seconds


def cut_points(
    mono: np.ndarray,
    rate: int,
    *,
    longest: float = 20.0,
    pause: float = 0.15,
    silence_db: float = -38.0,
) -> list[tuple[int, int]]:
    """Half-open sample ranges covering ``mono``, each at most ``longest`` seconds,
    cut in the middle of pauses (at least ``pause`` seconds quieter than
    ``silence_db`` below the loudest 10 ms) where there are any, else at the
    quietest 10 ms of the second half of the piece."""
    n = len(mono)
    hop = max(1, int(rate * HOP))
    if n <= longest * rate:
        return [(0, n)]
    count = n // hop
    frames = mono[: count * hop].astype(np.float64).reshape(count, hop)
    rms = np.sqrt((frames**2).mean(axis=1))
    peak = float(rms.max()) or 1.0
    db = 20 * np.log10(np.maximum(rms, 1e-12) / peak)
    quiet = db < silence_db
    # middles of quiet runs long enough to be pauses
    cuts = []
    run = 0
    for i, q in enumerate(np.append(quiet, False)):
        if q:
            run += 1
        else:
            if run * HOP >= pause:
                cuts.append(i - run // 2)
            run = 0
    cuts_arr = np.array(cuts, dtype=int)
    limit = int(longest / HOP)
    out = []
    start = 0
    while count - start > limit:
        options = cuts_arr[(cuts_arr > start + limit // 4) & (cuts_arr <= start + limit)]
        if len(options):
            cut = int(options[-1])
        else:
            lo = start + limit // 2
            cut = lo + int(np.argmin(db[lo : start + limit]))
        out.append((start * hop, cut * hop))
        start = cut
    out.append((start * hop, n))
    return out
