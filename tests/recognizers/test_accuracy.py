"""Frame accuracy on espeak-ng speech with known phoneme timings (24 fps).

Floors are regression guards well below what the code reaches (see
bench/RESULTS.md for the figures on the larger corpus)."""

import pytest

from soundsync_dev.evaluation.corpus import HARVARD, VOICES, speak_apart, spoken
from soundsync_dev.evaluation.scoring import Score, bilabial_closures, score_matches
from soundsync_tui.recognizers.registry import Registry

FPS = 24


@pytest.fixture(scope="module")
def corpus():
    picks = (1, 4, 10, 16)
    return speak_apart([HARVARD[i] for i in picks], VOICES)  # whatever ran before


def run(name, utts, settings=None, shape_set="rhubarb", text=lambda u: u.text):
    rec = Registry().load(name)
    total = Score()
    for u in utts:
        matches = rec.recognize(u.samples, u.rate, FPS, settings, text=text(u))
        total.add(score_matches(u, matches, FPS, shape_set))
    return total


def test_phoneme_accuracy_floor(corpus):
    # 82.8% (exact 70.1%) with the spread brought towards the model's and the
    # neighbours' share (session 6; 80.4%, exact 69.1%, before), 5 of the 6 bilabials shown
    s = run("phoneme", corpus)
    assert s.accuracy >= 0.815
    assert s.exact_accuracy >= 0.69
    rec = Registry().load("phoneme")
    shown = sum(bilabial_closures(u, rec.recognize(u.samples, u.rate, FPS), FPS)[0] for u in corpus)
    assert shown >= 4
    # the one-best-path decoding stays available, a little less accurate
    best = run("phoneme", corpus, {"decoding": "best_path"})
    assert best.accuracy >= 0.70
    assert best.exact_accuracy >= 0.55


def test_dialog_accuracy_floor_and_beats_phoneme(corpus):
    s = run("dialog", corpus)
    assert s.accuracy >= 0.87
    assert s.exact_accuracy >= 0.72
    # 93.1% against phoneme's 86.3% (trigram phone loop, session 10; 8+ points before)
    assert s.accuracy > run("phoneme", corpus).accuracy + 0.05
    # the lips close for M, B, P: most closed-mouth frames are found
    closed = sum(v for (t, _), v in s.confusion.items() if t == "A")
    assert s.confusion[("A", "A")] >= 0.5 * closed


def test_preston_blair_shapes(corpus):
    s = run("dialog", corpus, {"shapes": "preston"}, "preston")
    assert s.accuracy >= 0.85


def test_dialog_tolerates_text_that_does_not_match(corpus):
    def garbled(u):
        words = u.text.split()
        words[2] = "banana"
        del words[-2]
        return " ".join(words)

    assert run("dialog", corpus, text=garbled).accuracy >= 0.65


def test_dialog_marks_word_starts(corpus):
    u = corpus[0]
    result = Registry().load("dialog").analyse(u.samples, u.rate, FPS, text=u.text)
    assert [m.char for m in result.marks] == [w[0] for w, _ in u.words]
    for mark, (_, start) in zip(result.marks, u.words, strict=True):
        assert abs(mark.frame - start * FPS) <= 2


def test_unknown_words_are_pronounced_from_their_spelling():
    u = spoken("Hello Zorbo, this is Kwazimu speaking.")
    dialog = Registry().load("dialog")
    result = dialog.analyse(u.samples, u.rate, FPS, text=u.text)
    assert any("Zorbo" in n and "Kwazimu" in n and "spelling" in n for n in result.notes)
    assert "".join(m.char for m in result.marks) == "HZtiKs"
    assert score_matches(u, result.matches, FPS).accuracy >= 0.8
    again = dialog.analyse(u.samples, u.rate, FPS, text=u.text + " 名前")
    assert any("left out: 名前" in n for n in again.notes)
    assert again.matches == result.matches and again.notes[0] == result.notes[0]


@pytest.mark.parametrize("rate", [8000, 48000])
def test_other_rates_and_channels(corpus, rate):
    import numpy as np

    from soundsync_tui.recognizers.signal import resample

    u = corpus[1]
    x = resample(u.samples, u.rate, rate)
    stereo = np.stack([x, x], axis=1)
    base = score_matches(
        u, Registry().load("dialog").recognize(u.samples, u.rate, FPS, text=u.text), FPS
    )
    other = score_matches(
        u, Registry().load("dialog").recognize(stereo, rate, FPS, text=u.text), FPS
    )
    assert other.accuracy >= base.accuracy - (0.15 if rate == 8000 else 0.05)


def test_text_of_another_line_is_mostly_distrusted(corpus):
    """Text of another line is either distrusted word by word (the words that do not
    fit follow the sound) or, where the aligner finds no way through it at all,
    left out piece by piece; either way the animator is told, and fewer marks are
    made than when the text is trusted."""
    dialog = Registry().load("dialog")
    distrusted = 0
    for k, u in enumerate(corpus):
        other = corpus[(k + 1) % len(corpus)].text
        result = dialog.analyse(u.samples, u.rate, FPS, text=other)
        trusting = dialog.analyse(u.samples, u.rate, FPS, {"mismatch": "0"}, text=other)
        said = [n for n in result.notes if n.startswith("words that do not seem")]
        lost = [n for n in result.notes if n.startswith("parts of the text could not be aligned")]
        assert said or lost
        distrusted += bool(said)
        assert len(result.marks) < len(trusting.marks) or (lost and not result.marks)
        assert not any(n.startswith("words that do not seem") for n in trusting.notes)
    assert distrusted >= len(corpus) // 2
    # with the right text nothing is distrusted
    for u in corpus:
        assert not Registry().load("dialog").analyse(u.samples, u.rate, FPS, text=u.text).notes


@pytest.mark.parametrize("name", ["phoneme", "dialog"])
def test_results_do_not_depend_on_what_was_recognized_before(corpus, name):
    rec = Registry().load(name)
    a, b = corpus[0], corpus[2]
    first = rec.analyse(a.samples, a.rate, FPS, text=a.text)
    again = rec.analyse(a.samples, a.rate, FPS, text=a.text)
    rec.analyse(b.samples, b.rate, FPS, text=b.text)
    rec.analyse(a.samples, a.rate, FPS, text=b.text)
    assert rec.analyse(a.samples, a.rate, FPS, text=a.text) == first == again


def test_long_sounds_are_cut_at_pauses_and_aligned_piece_by_piece(monkeypatch):
    from soundsync_tui.recognizers import dialog, phoneme, pieces

    text = " ".join(HARVARD[i] for i in (1, 4, 10))
    u = spoken(text)
    trust = {"mismatch": "0"}
    whole = Registry().load("dialog").analyse(u.samples, u.rate, FPS, trust, text=text)

    def short(mono, rate, **kw):
        return pieces.cut_points(mono, rate, longest=3.0, **kw)

    monkeypatch.setattr(dialog, "cut_points", short)
    monkeypatch.setattr(phoneme, "cut_points", short)
    cuts = short(u.samples, u.rate)
    assert len(cuts) >= 3
    assert cuts[0][0] == 0 and cuts[-1][1] == len(u.samples)
    assert all(a[1] == b[0] for a, b in zip(cuts, cuts[1:], strict=False))
    result = Registry().load("dialog").analyse(u.samples, u.rate, FPS, trust, text=text)
    assert len(result.marks) == len(text.split()) == len(whole.marks)
    assert score_matches(u, result.matches, FPS).accuracy >= 0.85
    assert all(abs(a.frame - b.frame) <= 2 for a, b in zip(result.marks, whole.marks, strict=True))
