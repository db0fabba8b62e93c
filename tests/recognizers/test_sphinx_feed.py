"""Each PocketSphinx pass over a sound is fed the cepstra its front end made once
(issue #14, batch speed): the same words, phones, scores and senone scores as
when every pass was given the samples (and ran the front end again)."""

from __future__ import annotations

import os

import numpy as np
import pytest

from soundsync_dev.evaluation.corpus import spoken
from soundsync_tui.recognizers import dialog, forced_alignment, sphinx, sphinx_feed, sphinx_model
from soundsync_tui.recognizers.registry import Registry

WORDS = ["bob", "map"]


@pytest.fixture(scope="module")
def pcms():
    """One short line cut 0, 3, 6 and 9 frames shorter: the acoustic model's feature
    buffer (12 frames) is then at four places 3 apart when the utterance ends, so at
    exactly one of the 3 (9, 10, 11) where it drops the last frame."""
    u = spoken("Bob, map!", "en")
    shift = 160 * u.rate // sphinx.RATE
    return [sphinx.prepare(u.samples[: len(u.samples) - k * shift], u.rate) for k in (0, 3, 6, 9)]


def given_the_samples(monkeypatch):
    monkeypatch.setattr(sphinx_feed, "blocks", lambda *a, **k: None)


def dropped(pcm: bytes) -> bool:
    layout = sphinx._layouts[
        id(sphinx._decoder("align", tuple(sorted(dialog.ALIGN_OPTIONS.items()))))
    ]
    made = layout.frames(len(pcm) // 2)
    return (made - sphinx_feed.WINDOW) % layout.feature_buffer + sphinx_feed.WINDOW + 1 > 12


def decodes(pcm: bytes):
    narrow = {"lw": 0.8, **dict(dialog.NARROW_BEAMS)}
    return (
        forced_alignment.align_words(pcm, WORDS, **dialog.ALIGN_OPTIONS),
        sphinx.word_times(pcm, WORDS, **dialog.ALIGN_OPTIONS),
        sphinx.recognise_phones(pcm, beside=dialog.ALIGN_OPTIONS, **narrow),
        sphinx.recognise_phones(pcm),  # a phone decoder of its own (the plain allphone pass)
    )


def test_the_same_alignments_and_phones_as_given_the_samples(pcms, monkeypatch):
    fed = [decodes(pcm) for pcm in pcms]
    assert {dropped(pcm) for pcm in pcms} == {True, False}  # both ends are covered
    assert all(all(made) for made in fed)
    given_the_samples(monkeypatch)
    assert [decodes(pcm) for pcm in pcms] == fed


def logged_scores(pcm: bytes, samples: bool) -> np.ndarray:
    folder = sphinx._score_dir(os.getpid())
    decoder = sphinx._decoder("allphone", (("senlogdir", folder),))
    with sphinx._lock, sphinx._logging_into(folder):
        sphinx._decode(decoder, pcm, samples=samples)
        return sphinx_model.read_senone_log(sphinx._the_log(folder, ".sen", "scores"))


def test_the_same_senone_scores_as_given_the_samples(pcms):
    """The strictest check: every frame's every senone, so every feature.  Given
    the samples, PocketSphinx closes its log before it scores the frames it makes
    when they end (the last one and the flush, where it keeps them): fed the
    cepstra, those are logged too."""
    for pcm in (next(p for p in pcms if dropped(p)), next(p for p in pcms if not dropped(p))):
        fed, given = logged_scores(pcm, False), logged_scores(pcm, True)
        assert len(given) > 50 and len(fed) == len(given) + (0 if dropped(pcm) else 4)
        assert np.array_equal(fed[: len(given)], given)
        assert np.array_equal(sphinx.senone_scores(pcm), given)  # as it always was


def test_dialog_runs_the_front_end_once_a_sound(pcms, monkeypatch):
    u = spoken("The birch canoe slid on the smooth planks.", "en-us")
    decoded = []
    real = sphinx._decode
    monkeypatch.setattr(sphinx, "_decode", lambda d, p, t=None: (decoded.append(p), real(d, p, t)))
    sphinx._front_end.cache_clear()
    text = "The birch banana slid on the planks."  # a word not said: free decodings too
    Registry().load("dialog").analyse(u.samples, u.rate, 24.0, text=text)
    assert len(decoded) >= 3 and len(set(decoded)) == 1  # the word pass and free decodings
    assert sphinx._front_end.cache_info().misses == 1


def test_the_samples_are_given_where_the_cepstra_would_not_do(pcms):
    layout = sphinx._layouts[
        id(sphinx._decoder("align", tuple(sorted(dialog.ALIGN_OPTIONS.items()))))
    ]
    with sphinx._lock:
        cepstra, _ = sphinx._front_end(pcms[0])
    samples, step = len(pcms[0]) // 2, sphinx.STEP // 2
    steps = sphinx_feed.blocks(layout, cepstra, samples, step)
    assert len(steps) == -(-samples // step) and all(steps)
    first = steps[0][0]
    assert len(first) == 4 * 13 * (2 * sphinx_feed.WINDOW + 1)  # as the front end hands them on
    assert sphinx_feed.blocks(None, cepstra, samples, step) is None  # an unknown front end
    assert sphinx_feed.blocks(layout, cepstra[:-1], samples, step) is None  # not these samples
    assert sphinx_feed.blocks(layout, cepstra[:20], 3000, step) is None  # under a step
    other = {"feat": "1s_12c_12d_3p_12dd", "ceplen": 13}
    assert sphinx_feed.Layout.of(other) is None
