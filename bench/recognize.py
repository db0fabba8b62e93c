"""Benchmark: recognizer speed and frame accuracy on synthetic speech, per voice family.

    python bench/recognize.py [--families espeak,festival,flite] [--quick N]
                              [--corpus tuning] [--sentences N] [--fps 24]
                              [--batch-lines 200]

Synthesises Harvard sentences in each voice family (espeak-ng through
libespeak-ng, Festival's kal, ked and slt-HTS voices through ``festival
--batch``, CMU Flite's kal16, awb, rms and slt voices through libflite; phone
timings known exactly), runs the recognizers on one core, and
prints, for every family: phoneme, dialog and the plain allphone baseline of the
same run, tolerant (±1 frame) and exact accuracy, and the bilabial closures shown
(each P, B, M of the truth with the closed shape within one frame) and the false
closures (runs of the closed shape that show no P, B or M); then a
Markdown table of them, per family and per voice.  The flite family is held out:
it has no tuning corpus, so ``--corpus tuning`` leaves it out (and refuses it when
named).  For the espeak family also:

- ``phoneme_rtf``, ``dialog_rtf``, ``volume_rtf``: seconds of audio per second
  of processing on one core (the process's CPU time, so other load on the
  machine does not count; wall-clock figures are printed too), after a warm-up;
- ``phoneme_accuracy_24fps``, ``dialog_accuracy_24fps``: frames whose shape
  matches the truth at that frame or a neighbouring one (exact figures too);
- baselines measured in the same run: a plain PocketSphinx allphone pass with a
  one-shape-per-phone table, the phoneme recognizer's ``best_path`` decoding (its
  rules on PocketSphinx's one best phone sequence), and a loudness-only rule
  (volume: closed -> X, half -> B, extreme -> C);
- the confusion table of the dialog recognizer.

Last, the batch figures of ``bench/batch.py`` (``--batch-lines``, 0 for none):
``batch_rtf_short_lines`` (``-j 1``), per core (``--threads 1``), ``-j 2`` and
``batch_scaling_j2_vs_j1``, for phoneme and dialog, whole commands timed by the
wall clock: each the median of ``--batch-repeat`` rounds (3).
"""

from __future__ import annotations

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")  # the recognizers' figures are per core
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import argparse
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))  # soundsync_dev is not installed

from soundsync_dev.evaluation.corpus import (
    FAMILIES,
    HARVARD,
    HELD_OUT,
    corpus_of,
    speak,
    voice_of,
)
from soundsync_dev.evaluation.espeak import synthesize
from soundsync_dev.evaluation.scoring import (
    Score,
    bilabial_closures,
    change_rates,
    false_closures,
    score_matches,
)
from soundsync_tui.recognizers import sphinx
from soundsync_tui.recognizers.base import Match
from soundsync_tui.recognizers.registry import Registry
from soundsync_tui.recognizers.shapes import RHUBARB, phone_shapes

LOUDNESS_SHAPES = {"closed": "X", "half": "B", "extreme": "C"}


def plain_allphone(u, fps):
    """Baseline: allphone with PocketSphinx's defaults, one shape per phone, no rules."""
    segs = sphinx.recognise_phones(sphinx.prepare(u.samples, u.rate))
    shapes = phone_shapes([s.phone for s in segs], RHUBARB, "X")
    return [
        Match(max(0, int(round(s.start * fps))), sh) for s, sh in zip(segs, shapes, strict=True)
    ]


def garbled(text: str) -> str:
    """The text with its third word replaced and its second-to-last word left out."""
    words = text.split()
    words[2] = "banana"
    del words[-2]
    return " ".join(words)


FAMILY_RUNS = ("phoneme", "dialog", "baseline_allphone")


def measure(runs, names, utts, voices, fps):
    """name -> dict of the run's figures over ``utts`` (``voices[i]`` speaks ``utts[i]``)."""
    audio = sum(u.duration for u in utts)
    out = {}
    for name in names:
        fn = runs[name]
        fn(utts[0])  # warm-up: decoders are made once per process
        score, per_voice = Score(), {v: Score() for v in dict.fromkeys(voices)}
        spent = wall = 0.0
        rates = [0, 0, 0.0]  # changes proposed, changes in the truth, seconds of speech
        closed = [0, 0]  # bilabials shown, bilabials in the truth
        false = [0, 0]  # closed runs that show no bilabial, closed runs
        voice_closed = {v: [0, 0] for v in per_voice}
        for u, voice in zip(utts, voices, strict=True):
            t, w = time.process_time(), time.perf_counter()
            matches = fn(u)
            spent += time.process_time() - t
            wall += time.perf_counter() - w
            s = score_matches(u, matches, fps)
            score.add(s)
            per_voice[voice].add(s)
            rates = [a + b for a, b in zip(rates, change_rates(u, matches, fps), strict=True)]
            shown, total = bilabial_closures(u, matches, fps)
            closed = [closed[0] + shown, closed[1] + total]
            false = [a + b for a, b in zip(false, false_closures(u, matches, fps), strict=True)]
            voice_closed[voice] = [voice_closed[voice][0] + shown, voice_closed[voice][1] + total]
        out[name] = {
            "score": score,
            "rtf": audio / spent,
            "wall_rtf": audio / wall,
            "rates": rates,
            "closures": closed,
            "false_closures": false,
            "voices": per_voice,
            "voice_closures": voice_closed,
        }
    return out


def closures_cell(counts) -> str:
    """``shown/total (share)`` for each run, separated by slashes."""
    return " / ".join(f"{a}/{b} ({a / max(1, b):.0%})" for a, b in counts)


def family_table(results, fps) -> str:
    """The per-family figures as a Markdown table."""
    f = int(fps)
    lines = [
        f"| family (voices) | phoneme {f} fps ±1 (exact) | dialog ±1 (exact) "
        "| plain allphone ±1 (exact) | phoneme − allphone "
        "| bilabials shown: phoneme / dialog / allphone "
        "| closed runs showing no bilabial (false) |",
        "| --- | --- | --- | --- | --- | --- | --- |",
    ]
    for family, (m, voices, seconds) in results.items():
        cells = []
        for name in FAMILY_RUNS:
            s = m[name]["score"]
            cells.append(f"{s.accuracy:.2%} ({s.exact_accuracy:.2%})")
        gain = m["phoneme"]["score"].accuracy - m["baseline_allphone"]["score"].accuracy
        shown = closures_cell([m[n]["closures"] for n in FAMILY_RUNS])
        label = f"{family} ({', '.join(voices)}; {seconds:.0f} s)"
        false = closures_cell([m[n]["false_closures"] for n in FAMILY_RUNS])
        lines.append(
            f"| {label} | " + " | ".join(cells) + f" | {100 * gain:+.1f} | {shown} | {false} |"
        )
        for voice in voices:
            cells = []
            for name in FAMILY_RUNS:
                s = m[name]["voices"][voice]
                cells.append(f"{s.accuracy:.2%} ({s.exact_accuracy:.2%})")
            gain = (
                m["phoneme"]["voices"][voice].accuracy
                - m["baseline_allphone"]["voices"][voice].accuracy
            )
            shown = closures_cell([m[n]["voice_closures"][voice] for n in FAMILY_RUNS])
            lines.append(
                f"| &nbsp; {voice} | " + " | ".join(cells) + f" | {100 * gain:+.1f} | {shown} | |"
            )
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sentences", type=int, default=len(HARVARD))
    parser.add_argument("--quick", type=int, metavar="N", help="only the first N sentences")
    parser.add_argument("--fps", type=float, default=24.0)
    parser.add_argument(
        "--corpus",
        choices=("benchmark", "tuning"),
        default="benchmark",
        help="tuning: the sentences and voices the settings were chosen on",
    )
    parser.add_argument(
        "--families",
        help=f"comma-separated voice families to score (default: all, {', '.join(FAMILIES)}; "
        f"held out, with no tuning corpus: {', '.join(HELD_OUT)}); the espeak "
        "family also gets the speed, baseline, garbled-text, marks and long-sound figures",
    )
    parser.add_argument(
        "--batch-lines",
        type=int,
        default=200,
        metavar="N",
        help="then time the recognize command over N short lines (bench/batch.py; 0: not)",
    )
    parser.add_argument(
        "--batch-repeat",
        type=int,
        default=3,
        metavar="R",
        help="rounds of the batch timing; the medians are the figures (bench/batch.py --repeat)",
    )
    args = parser.parse_args()
    if args.batch_repeat < 1:
        parser.error("--batch-repeat must be at least 1 (--batch-lines 0 skips the batch)")
    fps = args.fps
    if args.families is None:
        families = [f for f in FAMILIES if args.corpus in FAMILIES[f]]
        for family in FAMILIES:
            if family not in families:
                print(f"(the {family} family is held out: it has no {args.corpus} corpus)")
    else:
        families = [x.strip() for x in args.families.split(",") if x.strip()]
    for family in families:
        try:
            corpus_of(family, args.corpus)
        except ValueError as exc:
            parser.error(str(exc))
    count = args.quick if args.quick is not None else args.sentences
    registry = Registry()
    runs = {
        "phoneme": lambda u: registry.load("phoneme").recognize(u.samples, u.rate, fps),
        "dialog": lambda u: registry.load("dialog").recognize(u.samples, u.rate, fps, text=u.text),
        "volume": lambda u: [
            Match(m.frame, LOUDNESS_SHAPES[m.target])
            for m in registry.load("volume").recognize(u.samples, u.rate, fps)
        ],
        "baseline_allphone": lambda u: plain_allphone(u, fps),
        "phoneme_best_path": lambda u: registry.load("phoneme").recognize(
            u.samples, u.rate, fps, {"decoding": "best_path"}
        ),
        "dialog_garbled": lambda u: registry.load("dialog").recognize(
            u.samples, u.rate, fps, text=garbled(u.text)
        ),
    }
    results = {}
    for family in families:
        texts = corpus_of(family, args.corpus)[0][:count]
        t0 = time.perf_counter()
        utts = speak(family, args.corpus, len(texts))
        synth = time.perf_counter() - t0
        voices = [voice_of(family, args.corpus, i) for i in range(len(utts))]
        audio = sum(u.duration for u in utts)
        names = list(runs) if family == "espeak" else list(FAMILY_RUNS)
        print(
            f"corpus {family}/{args.corpus}: {len(utts)} sentences, {audio:.1f} s of speech "
            f"(voices {', '.join(dict.fromkeys(voices))}), synthesised in {synth:.2f} s; "
            f"{fps:g} fps; {time.strftime('%H:%M:%S')}",
            flush=True,
        )
        m = measure(runs, names, utts, voices, fps)
        results[family] = (m, list(dict.fromkeys(voices)), audio)
        for name in FAMILY_RUNS:
            s, (shown, total) = m[name]["score"], m[name]["closures"]
            false, closed_runs = m[name]["false_closures"]
            print(
                f"  {family}_{name}_accuracy_{int(fps)}fps {s.accuracy:.4f} "
                f"(exact {s.exact_accuracy:.3f}), bilabials shown {shown}/{total}, "
                f"closed runs showing none {false}/{closed_runs}, "
                f"rtf {m[name]['rtf']:.1f}",
                flush=True,
            )
        made = {name: m[name]["rates"] for name in FAMILY_RUNS}
        truth, speech = made["phoneme"][1], made["phoneme"][2]
        print(
            f"  {family} events per second of speech: "
            + ", ".join(f"{name} {made[name][0] / speech:.2f}" for name in FAMILY_RUNS)
            + f" (the truth's shape changes: {truth / speech:.2f})",
            flush=True,
        )
        if family == "espeak":
            espeak_report(registry, runs, m, utts, texts, fps, audio)
    print()
    print("per family (each with the plain allphone baseline of the same run):")
    print(family_table(results, fps))
    if args.batch_lines:
        batch_figures(args.batch_lines, args.batch_repeat)


THREAD_VARIABLES = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS")


def batch_figures(lines: int, repeat: int = 3) -> None:
    """``batch_rtf_short_lines`` and the scaling from ``-j 1`` to ``-j 2``: the whole
    ``recognize`` command over ``lines`` short lines, for each recognizer
    (bench/batch.py; the commands size their own thread pools, so the one-thread
    setting of this process is not passed on); the medians of ``repeat`` rounds."""
    print(f"\nbatch ({lines} short lines, bench/batch.py):", flush=True)
    env = {k: v for k, v in os.environ.items() if k not in THREAD_VARIABLES}
    script = Path(__file__).resolve().parent / "batch.py"
    cmd = [sys.executable, str(script), "--lines", str(lines), "--repeat", str(repeat)]
    subprocess.run(cmd, env=env, check=True)


def espeak_report(registry, runs, m, utts, texts, fps, audio) -> None:
    """The espeak family's further figures (the benchmark's original report)."""
    figures = {n: (m[n]["rtf"], m[n]["score"], m[n]["wall_rtf"]) for n in m}
    scores = {n: m[n]["score"] for n in m}
    rates = {n: m[n]["rates"] for n in m}
    f = int(fps)
    print()
    for name in ("phoneme", "dialog", "volume"):
        print(f"{name}_rtf {figures[name][0]:.1f}")
    print(
        "(rtf: seconds of audio per second of this process's CPU time, i.e. one core; "
        "wall-clock: "
        + ", ".join(f"{n} {figures[n][2]:.1f}" for n in ("phoneme", "dialog", "volume"))
        + ")"
    )
    for name in ("phoneme", "dialog"):
        s = scores[name]
        print(f"{name}_accuracy_{f}fps {s.accuracy:.4f}")
        print(f"{name}_exact_accuracy_{f}fps {s.exact_accuracy:.4f}")
    for name in ("phoneme", "dialog", "baseline_allphone"):
        made, truth, speech = rates[name]
        print(
            f"{name}_events_per_second_of_speech {made / speech:.2f}  "
            f"(the truth's shape changes per second: {truth / speech:.2f})"
        )
    g = scores["dialog_garbled"]
    print(f"dialog_accuracy_{f}fps_garbled_text {g.accuracy:.3f}  (a word replaced, one left out)")
    marks_hit = marks_total = 0
    for u in utts:
        result = registry.load("dialog").analyse(u.samples, u.rate, fps, text=u.text)
        for word, start in u.words:
            marks_total += 1
            marks_hit += any(
                m.char == word[0] and abs(m.frame - start * fps) <= 1 for m in result.marks
            )
    print(
        f"dialog_marks_within_1_frame {marks_hit / max(1, marks_total):.3f}  "
        f"(word starts as espeak-ng reports them, {marks_total} words)"
    )
    long_text = " ".join(texts)
    long_utt = synthesize(long_text)
    for name in ("phoneme", "dialog"):
        t = time.process_time()
        matches = registry.load(name).recognize(
            long_utt.samples, long_utt.rate, fps, text=long_text
        )
        spent = time.process_time() - t
        s = score_matches(long_utt, matches, fps)
        print(
            f"{name}_accuracy_{f}fps_one_long_sound {s.accuracy:.3f}  "
            f"({long_utt.duration:.0f} s in one file, voice en-us, rtf {long_utt.duration / spent:.1f})"
        )
    print()
    print("baselines (same run):")
    b = scores["baseline_allphone"]
    print(
        f"  plain allphone, one shape per phone: accuracy {b.accuracy:.3f} "
        f"(exact {b.exact_accuracy:.3f}), rtf {figures['baseline_allphone'][0]:.1f}"
    )
    p = scores["phoneme_best_path"]
    print(
        f"  phoneme with decoding best_path (one best phone sequence): accuracy {p.accuracy:.3f} "
        f"(exact {p.exact_accuracy:.3f}), rtf {figures['phoneme_best_path'][0]:.1f}"
    )
    v = scores["volume"]
    print(
        f"  loudness only (volume -> X/B/C): accuracy {v.accuracy:.3f} (exact {v.exact_accuracy:.3f})"
    )
    for name in ("phoneme", "dialog"):
        gain = scores[name].accuracy - b.accuracy
        print(f"  {name} vs plain allphone: {gain:+.3f}")
    print()
    print("dialog confusion (frames; rows truth, columns predicted):")
    print(scores["dialog"].confusion_table())
    print()
    print("phoneme confusion:")
    print(scores["phoneme"].confusion_table())


if __name__ == "__main__":
    main()
