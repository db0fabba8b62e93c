"""The phoneme recognizer's decision replayed from cached evidence, and scored.

``closure_cache.evidence`` keeps each utterance's per-piece cepstra and phone
posteriors (the slow part); :func:`matches` makes the recognizer's matches from
them exactly as ``PhonemeRecognizer.run`` does, with the decision's settings
given, so candidate decisions can be compared in seconds.  :func:`lovo_closed`
gives every tuning piece the lips-closed probability of a classifier trained on
the *other* voices (leave one voice out), so a replay on a tuning voice sees
that voice as the benchmark's unseen voices are seen.
"""

from __future__ import annotations

import pickle
from collections.abc import Callable, Mapping

import numpy as np

from soundsync_tui.model.timing import frames_in
from soundsync_tui.recognizers.lip_closure import closed_probability
from soundsync_tui.recognizers.phoneme import CLOSURE_RISE, NEIGHBOURS, decided_frames
from soundsync_tui.recognizers.shape_posteriors import closure_peaks, frame_posteriors
from soundsync_tui.recognizers.speech import shapes_from_frames

from .closure_cache import CACHE, SETTINGS, code_version, phone_names, times_of
from .scoring import Score, bilabial_closures, change_rates, score_matches

DEFAULTS = {
    **SETTINGS,
    "closure_rise": CLOSURE_RISE,
    "closure_classifier": "on",
    "neighbours": NEIGHBOURS,
    "min_hold": 1,
    "anticipation": 0,
    "short_pause": 3,
    "long_pause": 5,
    "tweens": "off",
}


def probabilities(item, fps: float, settings: Mapping, closed: Mapping | None = None):
    """``(shape probabilities (frames, shapes), closure peak frames)`` of ``item``
    as ``phoneme.shape_probabilities`` computes them.  ``closed``: ``id(piece) ->``
    lips-closed probability (else the stored classifier's)."""
    names = phone_names()
    utt = item.utt
    n = frames_in(len(utt.samples), fps, utt.rate)
    shape_set = str(settings.get("shapes", "rhubarb"))
    rise = float(settings["closure_rise"])
    classifier = str(settings["closure_classifier"]) == "on"
    out, peaks = None, []
    for piece in item.pieces:
        times = times_of(piece)
        fp = frame_posteriors(piece.post, names, shape_set, times, fps, n)
        out = fp if out is None else out + fp
        c = None
        if classifier and rise <= 1:
            c = (
                closed[id(piece)]
                if closed is not None
                else closed_probability(piece.cepstra, piece.post, names)
            )
        peaks.append(closure_peaks(piece.post, names, times, fps, n, rise, c))
    if out is None:
        out = np.zeros((n, 9))
    return out, (np.unique(np.concatenate(peaks)) if peaks else np.zeros(0, dtype=np.int64))


def matches(
    item, fps: float = 24.0, settings: Mapping | None = None, closed: Mapping | None = None
):
    """``item``'s matches as the phoneme recognizer makes them with ``settings``
    (over :data:`DEFAULTS`) from the cached evidence; ``closed`` as for
    :func:`probabilities`."""
    s = {**DEFAULTS, **(settings or {})}
    probs, peaks = probabilities(item, fps, s, closed)
    u = item.utt
    return shapes_from_frames(decided_frames(probs, peaks, s), u.samples, u.rate, fps, s, None)


def score_items(items, made: Callable, fps: float = 24.0) -> dict:
    """``voice -> (Score, [bilabials shown, total], [changes, truth changes, speech s])``
    and ``"all"`` for the sum, ``made(item)`` giving each item's matches."""
    out: dict = {}
    for it in items:
        ms = made(it)
        s = score_matches(it.utt, ms, fps)
        b = bilabial_closures(it.utt, ms, fps)
        r = change_rates(it.utt, ms, fps)
        for key in (it.voice, "all"):
            sc, bb, rr = out.setdefault(key, (Score(), [0, 0], [0, 0, 0.0]))
            sc.add(s)
            bb[0] += b[0]
            bb[1] += b[1]
            for k in range(3):
                rr[k] += r[k]
    return out


def summary(result: dict) -> str:
    sc, (shown, total), (made, truth, speech) = result["all"]
    voices = ", ".join(
        f"{v} {r[0].accuracy:.1%} {r[1][0]}/{r[1][1]}" for v, r in result.items() if v != "all"
    )
    return (
        f"{sc.accuracy:.2%} ({sc.exact_accuracy:.2%}) {shown}/{total} "
        f"ev/s {made / speech:.2f} (truth {truth / speech:.2f}) [{voices}]"
    )


def lovo_closed(items, spread: float = SETTINGS["spread"]) -> dict:
    """``id(piece) -> `` the lips-closed probability from a classifier trained on
    every tuning voice but the piece's own (cached beside the evidence; ``spread``:
    the setting the evidence was computed with)."""
    from .train_closures import cross_validate

    path = CACHE / f"lovo_closed_spread{float(spread):g}_{code_version()}.pkl"
    keys = [(it.voice, it.utt.text, k) for it in items for k in range(len(it.pieces))]
    if path.exists():
        stored = pickle.loads(path.read_bytes())
        if all(k in stored for k in keys):
            pieces = [p for it in items for p in it.pieces]
            return {id(p): stored[k] for p, k in zip(pieces, keys, strict=True)}
    probs = cross_validate(items)
    pieces = [p for it in items for p in it.pieces]
    path.write_bytes(pickle.dumps({k: probs[id(p)] for p, k in zip(pieces, keys, strict=True)}))
    return probs
