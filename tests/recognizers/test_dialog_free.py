"""The dialog recognizer decodes the sound freely only where a word might be doubted
(issue #14, batch speed): the same results as always decoding it, for less."""

from __future__ import annotations

import numpy as np
import pytest

from soundsync_dev.evaluation.corpus import HARVARD, HARVARD_TUNING, speak_apart
from soundsync_tui.recognizers import dialog, forced_alignment, sphinx
from soundsync_tui.recognizers.registry import Registry

FPS = 24
VOICES = ("en-us", "en-us+f3", "en", "en-us+m3")


@pytest.fixture(scope="module")
def lines():
    texts = [HARVARD[i] for i in (0, 7, 13)] + [HARVARD_TUNING[i] for i in (2, 9, 14)]
    return speak_apart(texts, VOICES)  # the same samples whatever ran before


def garbled(text: str) -> str:
    words = text.split()
    words[2] = "banana"
    del words[-2]
    return " ".join(words)


def word(start: float, end: float, score: float) -> sphinx.WordSegment:
    return sphinx.WordSegment("w", start, end, (), score)


def test_a_word_that_fits_against_zero_cannot_be_doubted():
    frames = lambda w: dialog._frames(w)[1] - dialog._frames(w)[0]  # noqa: E731
    good = word(0.0, 0.2, 0.0)
    good = word(0.0, 0.2, -40.0 * frames(good))  # exactly -40 per 10 ms
    worse = word(0.2, 0.4, -41.0 * frames(word(0.2, 0.4, 0.0)))
    assert dialog.fits([good], 40.0)
    assert not dialog.fits([good, worse], 40.0)
    # whatever the free decoding scores below 0, such a word is not doubted
    for free in (0.0, -5.0, -60.0):
        assert dialog.doubtful_words([good, good], np.full(200, free), 40.0) == set()


def test_sure_doubts_the_words_that_come_within_it_of_the_bounds():
    n = dialog._frames(word(0.0, 0.3, 0.0))[1] - dialog._frames(word(0.0, 0.3, 0.0))[0]
    shaky = word(0.0, 0.3, -45.0 * n)  # fits 45 worse than a free decoding scoring 0
    fine = word(0.3, 0.6, 0.0)
    assert dialog._frames(fine)[1] - dialog._frames(fine)[0] == n
    ref = np.zeros(200)
    # own -45 < -40, but with its neighbour -22.5, not below -30
    assert dialog.doubtful_words([shaky, fine], ref, 40.0) == set()
    # 10 lower (-55, -32.5) it would be: sure=10 doubts it now
    assert dialog.doubtful_words([shaky, fine], ref, 40.0, sure=10.0) == {0}
    assert dialog.doubtful_words([shaky, fine], ref, 40.0, sure=2.0) == set()


def test_the_same_results_as_always_decoding_freely(lines, monkeypatch):
    rec = Registry().load("dialog")
    made = []
    real = sphinx.recognise_phones

    def counted(pcm, tick=None, *, beside=None, **options):
        assert beside == dialog.ALIGN_OPTIONS  # in the alignment's decoder
        made.append(tuple(sorted(options)))
        return real(pcm, tick, beside=beside, **options)

    monkeypatch.setattr(sphinx, "recognise_phones", counted)
    texts = [(u, u.text) for u in lines] + [(u, garbled(u.text)) for u in lines]
    lazy = [rec.analyse(u.samples, u.rate, FPS, text=t) for u, t in texts[: len(lines)]]
    made_right = list(made)
    lazy += [rec.analyse(u.samples, u.rate, FPS, text=t) for u, t in texts[len(lines) :]]
    # the old way: every line decoded freely in full and every word judged on it
    monkeypatch.setattr(dialog, "fits", lambda spoken, limit: False)
    made.clear()
    always = [rec.analyse(u.samples, u.rate, FPS, text=t) for u, t in texts]
    assert all(("lw",) == options for options in made)  # the full search each time
    assert len(made) == len(texts)
    assert lazy == always
    # with the right text fewer free decodings than lines, most not in full;
    # a replaced word is found
    # (espeak-ng's audio depends on what the process synthesised before, so a
    # line may need the full search after other tests: "most not in full")
    assert len(made_right) < len(lines)
    assert made_right.count(("lw",)) < len(lines) // 2
    doubted = [r for r in lazy[len(lines) :] if any("do not seem" in n for n in r.notes)]
    assert doubted
    assert not any(r.notes for r in lazy[: len(lines)])


def test_no_free_decoding_at_all_when_the_text_is_trusted(lines, monkeypatch):
    rec = Registry().load("dialog")
    monkeypatch.setattr(sphinx, "recognise_phones", lambda *a, **k: pytest.fail("decoded"))
    u = lines[0]
    result = rec.analyse(u.samples, u.rate, FPS, {"mismatch": "0"}, text=garbled(u.text))
    assert result.matches and result.marks


def test_free_decodings_beside_the_alignment_are_those_of_a_decoder_of_their_own(lines):
    """dialog's phone searches live in its alignment decoder (one acoustic model per
    worker): the same phones and scores as decoders of their own, and an alignment
    made between them is unchanged."""
    words = [w.strip(".,").lower() for w in lines[1].text.split()]
    pcm = sphinx.prepare(lines[1].samples, lines[1].rate)
    first = forced_alignment.align_words(pcm, words, **dialog.ALIGN_OPTIONS)
    assert first
    for beams in (dialog.FULL_BEAMS, dialog.NARROW_BEAMS):
        options = {"lw": 0.8, **dict(beams)}
        beside = sphinx.recognise_phones(pcm, beside=dialog.ALIGN_OPTIONS, **options)
        assert beside and beside == sphinx.recognise_phones(pcm, **options)
        assert forced_alignment.align_words(pcm, words, **dialog.ALIGN_OPTIONS) == first
    with pytest.raises(ValueError, match="topn"):  # the acoustic model is the decoder's
        sphinx.recognise_phones(pcm, beside=dialog.ALIGN_OPTIONS, topn=2)
