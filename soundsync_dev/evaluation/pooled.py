"""A better-powered check of the phoneme recognizer's decision: the tuning corpora
and the training sentences pooled, every voice scored by a lips-closed classifier
that never saw it.

    python -m soundsync_dev.evaluation.pooled [--rise 0.25 0.2 ...]

The tuning corpora alone have 45 bilabials a family: too few to tell candidates one
or two closures apart (bench/RESULTS.md, sessions 11 and 12).  This pools, per family:

- espeak: its tuning corpus and its training corpus (9 voices, 1,503 bilabials);
- Festival: its tuning corpus and its ``check`` corpus, the training sentences in its
  three voices (774 bilabials), on which no classifier is trained.

The classifier is trained as shipped (``train_closures``: the tuning corpora and the
espeak training corpus and their reverberant copies, its frame weights, its L2, its
ensemble), once per voice without that voice's frames or copies, and each voice's
pieces get that model's lips-closed probability.  Never the benchmark's sentences or
voices, never the held-out Flite family.  The models are cached under
:func:`.closure_cache.code_version`, which hashes ``train_closures`` too: a change to
the recipe trains them again.

Use it as sessions 11 and 12 did: write the adoption rule down before the run, compare
a candidate with today's decision in the same run, then score the benchmark once.

Read the closures on the pooled sets, but the accuracy on the tuning corpora too
(printed beside them). The training and check sentences were written for their P, B
and M: they have 1.4-1.7 bilabials a second of speech, against 0.5-0.7 in the
tuning corpora's and the benchmark's Harvard sentences, and they are 86-93% of the
pooled frames. A change that closes the mouth more therefore gains accuracy on them that
ordinary speech does not give. In session 13 a closure held over its plateau gained
1.1 points on the pooled espeak set, lost 0.4 on espeak's tuning corpus and 1.2 on
Festival's, and lost 0.3-1.0 on the benchmark (bench/RESULTS.md).
Prints per family the tolerant (±1 frame) and exact accuracy at 24 fps, the
bilabials shown and the closed runs that show none (false).
"""

from __future__ import annotations

import argparse
import pickle
from collections.abc import Mapping
from dataclasses import dataclass, fields

from . import replay
from .closure_cache import CACHE, SETTINGS, code_version, evidence
from .scoring import false_closures

# family -> the corpora pooled for it
SETS = {
    "espeak": (("espeak", "tuning"), ("espeak", "training")),
    "festival": (("festival", "tuning"), ("festival", "check")),
}


@dataclass
class Row:
    """One family's figures: frames right (±1, exact), bilabials shown, false runs."""

    frames: int = 0
    tolerant: int = 0
    exact: int = 0
    shown: int = 0
    bilabials: int = 0
    false: int = 0
    runs: int = 0

    def __add__(self, other: Row) -> Row:
        return Row(*(getattr(self, f.name) + getattr(other, f.name) for f in fields(self)))

    def accuracy(self) -> str:
        return f"{self.tolerant / self.frames:.2%} ({self.exact / self.frames:.2%})"

    def __str__(self) -> str:
        return f"{self.accuracy()}, {self.shown}/{self.bilabials}, false {self.false}/{self.runs}"


def pooled(settings: Mapping = SETTINGS) -> dict[tuple[str, str], list]:
    """``(family, corpus) -> `` the cached evidence of every corpus in :data:`SETS`."""
    return {key: evidence(*key, dict(settings)) for corpora in SETS.values() for key in corpora}


def closed_probabilities(corpora: Mapping[tuple[str, str], list], settings=SETTINGS) -> dict:
    """``id(piece) -> `` the lips-closed probability of each piece of ``corpora``
    (:func:`pooled`'s) from the classifier trained as shipped without the piece's
    voice (the models cached beside the evidence)."""
    from .train_closures import TRAINING, TUNING, lovo_models, piece_probabilities

    spread, model = float(settings["spread"]), settings.get("phone_model", "trigram")
    path = CACHE / f"pooled_models_spread{spread:g}_{model}_{code_version()}.pkl"
    if path.exists():
        models = pickle.loads(path.read_bytes())
    else:
        tuning = [it for key in TUNING for it in corpora[key]]
        training = [it for key in TRAINING for it in corpora[key]]
        models = lovo_models(tuning, training, every_voice=True)
        path.write_bytes(pickle.dumps(models))
    return piece_probabilities(models, [it for items in corpora.values() for it in items])


def corpus_rows(
    corpora: Mapping[tuple[str, str], list], closed: Mapping, decision: Mapping | None = None
) -> dict[tuple[str, str], Row]:
    """``(family, corpus) -> ``:class:`Row` of the recognizer's decision with
    ``decision``'s settings (over ``replay.DEFAULTS``) replayed on each pooled corpus."""
    from .scoring import bilabial_closures, score_matches

    out = {}
    for key in (key for keys in SETS.values() for key in keys):
        row = Row()
        for it in corpora[key]:
            ms = replay.matches(it, 24.0, decision, closed)
            s = score_matches(it.utt, ms, 24.0)
            shown, total = bilabial_closures(it.utt, ms, 24.0)
            false, runs = false_closures(it.utt, ms, 24.0)
            row += Row(s.frames, s.tolerant, s.exact, shown, total, false, runs)
        out[key] = row
    return out


def score(
    corpora: Mapping[tuple[str, str], list], closed: Mapping, decision: Mapping | None = None
) -> dict[str, Row]:
    """``family -> ``:class:`Row` of the recognizer's decision with ``decision``'s
    settings (over ``replay.DEFAULTS``) replayed on the family's pooled corpora: the
    sum of its :func:`corpus_rows`."""
    return family_rows(corpus_rows(corpora, closed, decision))


def family_rows(rows: Mapping[tuple[str, str], Row]) -> dict[str, Row]:
    """``family -> `` the sum of its corpora's ``rows`` (:func:`corpus_rows`'s)."""
    return {family: sum((rows[key] for key in keys), Row()) for family, keys in SETS.items()}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rise", type=float, nargs="+", default=[replay.DEFAULTS["closure_rise"]])
    args = parser.parse_args()
    from threadpoolctl import threadpool_limits

    with threadpool_limits(1):  # the classifiers' fits are then deterministic
        corpora = pooled()
        closed = closed_probabilities(corpora)
        head = [f"{f} | {f}: tuning corpus" for f in SETS]
        print("| closure_rise | " + " | ".join(head) + " |")
        print("| --- |" + " --- | --- |" * len(SETS))
        for rise in args.rise:
            rows = corpus_rows(corpora, closed, {"closure_rise": rise})
            pools = family_rows(rows)
            cells = [f"{pools[f]} | {rows[keys[0]].accuracy()}" for f, keys in SETS.items()]
            print(f"| {rise:g} | " + " | ".join(cells) + " |", flush=True)


if __name__ == "__main__":
    main()
