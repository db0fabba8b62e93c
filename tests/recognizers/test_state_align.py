"""The phones inside force-aligned words are placed in NumPy (issue #14, batch
speed): the same words as PocketSphinx's word pass, and phones where
PocketSphinx's own state-level pass puts them, on real speech of two voices."""

from __future__ import annotations

import numpy as np
import pytest

from soundsync_dev.evaluation.corpus import speak_apart
from soundsync_tui.recognizers import dialog, forced_alignment, sphinx, state_align
from soundsync_tui.recognizers.text import words_of

LINES = [
    ("The birch canoe slid on the smooth planks.", "en-us"),
    ("Glue the sheet to the dark blue background.", "en-us+f3"),
    ("A pot of tea helps to pass the evening.", "en"),
]


@pytest.fixture(scope="module")
def aligned():
    out = []
    # spoken apart: in this process the samples would depend on what it spoke before
    spoken = speak_apart([t for t, _ in LINES], [v for _, v in LINES])
    for (text, _voice), u in zip(LINES, spoken, strict=True):
        known, _ = dialog.dictionary_words(words_of(text))
        words = [spoken for _, spoken in known]
        pcm = sphinx.prepare(u.samples, u.rate)
        ours = forced_alignment.align_words(pcm, words, **dialog.ALIGN_OPTIONS)
        theirs = forced_alignment.pocketsphinx_phones(pcm, words, **dialog.ALIGN_OPTIONS)
        out.append((words, ours, theirs))
    return out


def frame(seconds: float) -> int:
    return round((seconds - sphinx.SHIFT) / sphinx.FRAME)


def test_words_are_the_word_pass_and_phones_as_pocketsphinx_places_them(aligned):
    starts = []
    for words, ours, theirs in aligned:
        assert [w.word for w in ours if not dialog._is_filler(w.word)] == words
        assert len(ours) == len(theirs)
        for word, phones in zip(ours, theirs, strict=True):
            # the word keeps the frames PocketSphinx's passes give it
            assert frame(word.start) == phones[0][1]
            assert frame(word.end) == phones[-1][1] + phones[-1][2]
            assert [p.phone for p in word.phones] == [
                sphinx.normalise_phone(name) for name, _, _ in phones
            ]
            for p, (_, start, _n) in zip(word.phones, phones, strict=True):
                starts.append(abs(frame(p.start) - start))
                assert frame(p.end) - frame(p.start) >= 1
    starts = np.array(starts)
    assert len(starts) > 60
    assert (starts == 0).mean() >= 0.85  # measured 0.94 over the 200 batch lines
    assert (starts <= 1).mean() >= 0.97  # one 10 ms frame: 0.99 there
    assert starts.max() <= 6


def test_the_word_score_is_the_word_pass_score(aligned):
    for _, ours, _ in aligned:
        for w in ours:
            frames = frame(w.end) - frame(w.start)
            assert -200 * frames < w.score <= 0  # log units per 10 ms, as before


def test_a_chain_follows_its_best_states():
    # two phones, six states; each state is best for two frames in turn
    emit = np.full((12, 6), -50.0)
    for s in range(6):
        emit[2 * s : 2 * s + 2, s] = 0.0
    stay, step = np.full(6, -1.0), np.full(6, -1.0)
    skip = np.array([-1.0, -1.0, -np.inf] * 2)
    path = state_align._viterbi(emit, stay, step, skip)
    assert path.tolist() == [0, 0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5]


def test_a_skip_passes_a_state_the_sound_does_not_hold():
    emit = np.full((4, 3), -50.0)
    emit[:2, 0] = emit[2:, 2] = 0.0
    path = state_align._viterbi(emit, np.zeros(3), np.full(3, -1.0), np.array([-1, -1, -np.inf]))
    assert path.tolist() == [0, 0, 2, 2]
    no_skips = np.full(3, -np.inf)
    path = state_align._viterbi(emit, np.zeros(3), np.full(3, -1.0), no_skips)
    assert path[0] == 0 and path[-1] == 2 and list(np.unique(path)) == [0, 1, 2]
    assert (np.diff(path) >= 0).all()


def test_too_few_frames_for_the_states_are_shared_out_evenly():
    emit = np.zeros((2, 6))
    no_skips = np.full(6, -np.inf)
    assert state_align._viterbi(emit, np.zeros(6), np.zeros(6), no_skips) is None
    feats = [np.zeros((10, 13)) for _ in range(3)]
    phones = [state_align.Phone("B", (0, 1, 2)), state_align.Phone("AA", (3, 4, 5))]
    # the senone ids here are only looked up, not meaningful for these phones
    placed = state_align.align_word(feats, 4, 1, phones, sphinx.model_dir())
    assert sum(p.frames for p in placed) == 1 and placed[0].start == 4
