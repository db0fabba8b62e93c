"""The onset recognizer: percussive onsets by spectral flux -> a hit target (and a release)."""

from __future__ import annotations

import numpy as np

from soundsync_tui.model.timing import frames_in, sample_to_frame

from .base import Match, Recognizer, Result
from .signal import resample

RATE = 22050
HOP = 256
WINDOW = 1024


def spectral_flux(x: np.ndarray) -> np.ndarray:
    """Half-wave rectified log-magnitude spectral flux, one value per ``HOP`` samples."""
    if len(x) < WINDOW:
        x = np.pad(x, (0, WINDOW - len(x)))
    n = 1 + (len(x) - WINDOW) // HOP
    idx = np.arange(WINDOW)[None, :] + HOP * np.arange(n)[:, None]
    frames = x[idx] * np.hanning(WINDOW)[None, :].astype(np.float32)
    mag = np.log1p(100.0 * np.abs(np.fft.rfft(frames, axis=1)))
    flux = np.maximum(0.0, np.diff(mag, axis=0, prepend=mag[:1])).sum(axis=1)
    return flux


def pick_peaks(novelty: np.ndarray, sensitivity: float, gap: int) -> list[int]:
    """Indices of local maxima above an adaptive threshold (median + k * MAD), at
    least ``gap`` apart (the stronger wins)."""
    if len(novelty) < 3:
        return []
    med = float(np.median(novelty))
    mad = float(np.median(np.abs(novelty - med))) + 1e-9
    k = 2.0 + 18.0 * (1.0 - sensitivity)
    floor = max(med + k * mad, 0.05 * float(novelty.max()))
    cand = [
        i
        for i in range(1, len(novelty) - 1)
        if novelty[i] >= floor and novelty[i] >= novelty[i - 1] and novelty[i] > novelty[i + 1]
    ]
    chosen: list[int] = []
    for i in sorted(cand, key=lambda i: -novelty[i]):
        if all(abs(i - j) >= gap for j in chosen):
            chosen.append(i)
    return sorted(chosen)


class OnsetRecognizer(Recognizer):
    """Footsteps, hits and other percussive events."""

    name = "onset"

    def run(self, mono, rate, fps, settings, job, *, text=None) -> Result:
        job.step(0.0)
        x = resample(mono, rate, RATE)
        flux = spectral_flux(x)
        job.step(0.7)
        gap_hops = max(1, int(round(int(settings["min_gap"]) / fps * RATE / HOP)))
        peaks = pick_peaks(flux, float(settings["sensitivity"]), gap_hops)
        if not peaks:
            return Result([])
        strongest = max(float(flux[i]) for i in peaks)
        floor = float(settings["min_value"])
        release = int(settings["release"])
        hits: dict[int, float] = {}
        for i in peaks:
            # the flux peaks when a hit enters the (Hann) window's last fifth
            frame = sample_to_frame(i * HOP + (WINDOW * 13) // 16, fps, RATE)
            value = floor + (1 - floor) * float(flux[i]) / strongest
            hits[frame] = max(hits.get(frame, 0.0), round(value, 3))
        last = frames_in(len(mono), fps, rate)
        matches = []
        frames = sorted(hits)
        for n, frame in enumerate(frames):
            matches.append(Match(frame, "stomp", hits[frame]))
            nxt = frames[n + 1] if n + 1 < len(frames) else None
            if release and frame + release < last and (nxt is None or frame + release < nxt):
                matches.append(Match(frame + release, "lift", 1.0))
        return Result(matches)
