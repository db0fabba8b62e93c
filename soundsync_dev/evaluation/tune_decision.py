"""Cross-validate the phoneme recognizer's frame decision on the tuning corpora.

    python -m soundsync_dev.evaluation.tune_decision [--acoustic]

The tuning corpora only (espeak-ng en-us+m1, en-us+f3, en-us+m7 and Festival's
kal, ked and slt-HTS voices on Harvard lists 3-5); never the benchmark corpus or
the held-out Flite family.  Every figure is leave one voice out: the lips-closed
classifier that places the closures is trained on the other five voices
(``replay.lovo_closed``), and a parameter fitted to data (``neighbours``' value in
the nested row, the per-shape weights) is fitted on the other five voices too.
Prints, per family, tolerant (±1 frame) and exact accuracy at 24 fps and the
bilabials shown, for:

- the neighbours' share (the ``neighbours`` setting) from 0 (each frame alone, the
  decision before session 6) to 1, and chosen per held-out voice on the other five
  (the selection rule, fixed before the benchmark was looked at: the highest mean
  tolerant accuracy over the voices whose family's exact accuracy stays within
  1.5 points of the share 0's);
- per-shape weights on the probabilities (8 numbers fitted by coordinate ascent);
- a Viterbi path over the shapes with a penalty per change instead of the argmax;
- ``--acoustic``: the acoustic scale, language weight, insertion bonus and
  adaptation prior around today's values, and a second adaptation pass (the
  posteriors recomputed, the classifiers of the other voices applied to them).
"""

from __future__ import annotations

import argparse

import numpy as np

from soundsync_tui.recognizers.shape_posteriors import most_probable

from . import replay
from .closure_cache import SETTINGS, evidence
from .corpus import family_of
from .scoring import Score

FAMILIES = ("espeak", "festival")
EXACT_SLACK = 0.015  # the selection rule: exact accuracy at most this below the share 0's
GRID = tuple(round(0.1 * k, 1) for k in range(11))


def tuning(spread: float = SETTINGS["spread"]):
    """The tuning corpora's cached evidence (posteriors with ``spread``) and the
    lips-closed probabilities of classifiers trained on the other voices."""
    settings = {**SETTINGS, "spread": spread}
    items = [it for family in FAMILIES for it in evidence(family, "tuning", settings)]
    return items, replay.lovo_closed(items, spread)


def scored(items, made) -> dict:
    """``voice`` and ``family`` -> ``[Score, shown, total, changes, truth's changes,
    seconds of speech]`` of ``made(item)``."""
    out: dict = {}
    for key, (score, (shown, total), rates) in replay.score_items(items, made).items():
        if key != "all":
            out[key] = [score, shown, total, *rates]
    for family in FAMILIES:
        out[family] = summed(
            [r for v, r in out.items() if v not in FAMILIES and family_of(v) == family]
        )
    return out


def summed(results) -> list:
    total = [Score(), 0, 0, 0, 0, 0.0]
    for r in results:
        total[0].add(r[0])
        for k in range(1, 6):
            total[k] += r[k]
    return total


def row(name: str, result: dict) -> str:
    cells = [
        f"{r[0].accuracy:.1%} ({r[0].exact_accuracy:.1%}), {r[1]}/{r[2]}"
        for r in (result[f] for f in FAMILIES)
    ]
    return f"| {name} | " + " | ".join(cells) + " |"


def select(per: dict, voices: list[str], today=0.0):
    """The selection rule on ``voices`` over the candidates ``per`` (candidate ->
    ``scored`` result): the highest mean of the families' tolerant accuracy among
    the candidates that, in each family, keep today's (``per[today]``) tolerant
    accuracy and closures shown, lose at most ``EXACT_SLACK`` of its exact
    accuracy, and make events at a rate within 15% of the truth's."""

    def family(c, f):
        return summed([per[c][v] for v in voices if family_of(v) == f])

    def allowed(c):
        for f in FAMILIES:
            r, base = family(c, f), family(today, f)
            if r[0].accuracy < base[0].accuracy - 1e-9 or r[1] < base[1]:
                return False
            if r[0].exact_accuracy < base[0].exact_accuracy - EXACT_SLACK:
                return False
            if abs(r[3] / r[4] - 1) > 0.15:
                return False
        return True

    return max(
        (c for c in per if allowed(c)),
        key=lambda c: np.mean([family(c, f)[0].accuracy for f in FAMILIES]),
    )


def nested(per: dict, voices: list[str], today=0.0) -> tuple[dict, dict]:
    """The candidate chosen for each voice on the other five by the selection rule,
    and the held-out voices' figures with it."""
    chosen, out = {}, {}
    for voice in voices:
        best = select(per, [v for v in voices if v != voice], today)
        chosen[voice] = best
        out[voice] = per[best][voice]
    for family in FAMILIES:
        out[family] = summed([out[v] for v in voices if family_of(v) == family])
    return chosen, out


SPREADS = (0.0, 0.25, 0.375, 0.5, 0.625, 0.75, 1.0)
SHARES = (0.0, 0.2, 0.4, 0.6)


def spread_rows():
    """The ``spread`` setting against the neighbours' share, every pair left one
    voice out (the evidence recomputed and the classifiers retrained for each
    spread), and the pair chosen per held-out voice on the other five."""
    per = {}
    for spread in SPREADS:
        items, closed = tuning(spread)
        for w in SHARES:
            settings = {"neighbours": w, "spread": spread}
            per[(spread, w)] = scored(
                items, lambda it, s=settings, c=closed: replay.matches(it, settings=s, closed=c)
            )
            yield f"spread {spread}, neighbours {w}", per[(spread, w)]
    voices = [v for v in per[(0.0, 0.0)] if v not in FAMILIES]
    best = select(per, voices, (0.0, 0.0))
    chosen, out = nested(per, voices, (0.0, 0.0))
    picks = ", ".join(f"{chosen[v][0]}/{chosen[v][1]}" for v in voices)
    yield f"chosen per voice on the other five (spread/share: {picks}; all six: {best})", out


def with_decision(decide):
    """A ``made(item)`` replaying the recognizer with ``decide(probabilities)`` in
    place of its argmax (closures and rules as the recognizer's)."""
    from soundsync_tui.recognizers.shape_posteriors import with_closures
    from soundsync_tui.recognizers.speech import shapes_from_frames

    def made(it, closed):
        s = replay.DEFAULTS
        probs, peaks = replay.probabilities(it, 24.0, s, closed)
        frames = with_closures(decide(probs), peaks, "A")
        return shapes_from_frames(frames, it.utt.samples, it.utt.rate, 24.0, s, None)

    return made


def viterbi(penalty: float):
    """The best shape path: the sum of each frame's log share minus ``penalty`` per
    change."""

    def decide(p):
        total = p.sum(axis=1, keepdims=True)
        q = np.log(p / np.maximum(total, 1e-12) + 1e-3)
        score, back = q[0].copy(), np.zeros(p.shape, dtype=int)
        for f in range(1, len(p)):
            best = int(score.argmax())
            switch = score[best] - penalty > score
            back[f] = np.where(switch, best, np.arange(p.shape[1]))
            score = np.where(switch, score[best] - penalty, score) + q[f]
        path = [int(score.argmax())] if len(p) else []
        for f in range(len(p) - 1, 0, -1):
            path.append(int(back[f][path[-1]]))
        names = "ABCDEFGHX"
        return [names[k] if total[i, 0] > 0 else "X" for i, k in enumerate(path[::-1])]

    return decide


def fit_weights(items, closed, made_for) -> np.ndarray:
    """Per-shape log weights (X fixed at 0) by two sweeps of coordinate ascent on
    the mean per-voice tolerant accuracy of ``items``."""

    def value(lw):
        r = scored(items, lambda it: made_for(lw)(it, closed))
        return np.mean([r[v][0].accuracy for v in r if v not in FAMILIES])

    lw = np.zeros(9)
    best = value(lw)
    for sweep in range(2):
        for k in range(8):
            for step in (-0.6, -0.4, -0.2, -0.1, 0.1, 0.2, 0.4, 0.6):
                trial = lw.copy()
                trial[k] += step * 0.5**sweep
                v = value(trial)
                if v > best + 1e-9:
                    best, lw = v, trial
    return lw


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--acoustic", action="store_true", help="also recompute the posteriors")
    parser.add_argument(
        "--spread", action="store_true", help="only the spread against the neighbours' share"
    )
    args = parser.parse_args()
    if args.spread:
        print("| decision (leave one voice out) | espeak ±1 (exact), closures | festival |")
        print("| --- | --- | --- |")
        for name, result in spread_rows():
            print(row(name, result), flush=True)
        return
    items, closed = tuning(0.0)
    voices = list(dict.fromkeys(it.voice for it in items))
    print("| decision (leave one voice out) | espeak ±1 (exact), closures | festival |")
    print("| --- | --- | --- |")
    per = {}
    for w in GRID:
        per[w] = scored(
            items, lambda it, w=w: replay.matches(it, settings={"neighbours": w}, closed=closed)
        )
        print(row(f"neighbours {w}", per[w]), flush=True)
    print(f"(the selection rule on all six voices chooses {select(per, voices)})")
    chosen, out = nested(per, voices)
    print(
        row(
            "neighbours chosen on the other five ("
            + ", ".join(f"{chosen[v]}" for v in voices)
            + ")",
            out,
        )
    )
    for penalty in (0.25, 0.5, 1.0):
        made = with_decision(viterbi(penalty))
        print(
            row(
                f"Viterbi, penalty {penalty}", scored(items, lambda it, made=made: made(it, closed))
            )
        )

    def made_for(lw):
        return with_decision(lambda p: most_probable(p * np.exp(lw), "rhubarb"))

    held = {}
    for voice in voices:
        lw = fit_weights([it for it in items if it.voice != voice], closed, made_for)
        mine = [it for it in items if it.voice == voice]
        held.update(scored(mine, lambda it, lw=lw: made_for(lw)(it, closed)))
    for family in FAMILIES:
        held.pop(family, None)
    total = {f: [Score(), 0, 0] for f in FAMILIES}
    for v, r in held.items():
        t = total[family_of(v)]
        t[0].add(r[0])
        t[1] += r[1]
        t[2] += r[2]
    print(row("per-shape weights fitted on the other five", total))
    if args.acoustic:
        from .tune_acoustic import acoustic_rows

        for name, result in acoustic_rows(items):
            print(row(name, result), flush=True)


if __name__ == "__main__":
    main()
