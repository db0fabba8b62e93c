"""The phoneme recognizer's trigram phone loop (issue #14, accuracy): the phone
language model's trigrams, its forward-backward pass against the textbook
recursion over the explicit states, and the quiet around a piece given as
silence."""

from __future__ import annotations

import numpy as np
import pytest

from soundsync_tui.recognizers import phoneme, sphinx, sphinx_model
from soundsync_tui.recognizers.phone_loop import (
    FILLERS,
    LoopSettings,
    TrigramLoop,
    bigram,
    trigram,
)
from tests.recognizers import forward_backward


def test_the_trigram_depends_on_the_phone_two_back(phones):
    names = phones.names
    lm3 = trigram(sphinx.phone_lm_path(), names)
    lm = bigram(sphinx.phone_lm_path(), names)
    i = names.index
    assert lm3.shape == (42, 42, 42) and (lm3 > 0).all() and (lm3.sum(axis=2) <= 1.001).all()
    # after two phones, the next is a distribution (the model's back-off alone
    # leaves some rows at 0.53)
    real = [n not in FILLERS for n in names]
    assert np.allclose(lm3[np.ix_(real, real)].sum(axis=2), 1.0)
    # after "DH AH" an M and an N are not as likely as after "M AH" (the bigram cannot tell)
    after_dh = lm3[i("DH"), i("AH")]
    after_m = lm3[i("M"), i("AH")]
    assert after_dh[i("N")] / after_dh[i("M")] != pytest.approx(after_m[i("N")] / after_m[i("M")])
    # a filler before: the bigram
    assert np.allclose(lm3[i("SIL"), i("AH")], lm[i("AH")])
    fillers = [i(f) for f in FILLERS]
    assert np.allclose(lm3[i("DH"), i("AH"), fillers], lm[i("AH"), fillers])


def _reference(loop: TrigramLoop, scores: np.ndarray) -> np.ndarray:
    """Forward-backward in the log domain over the explicit ``(a, b, state)`` states
    and a dense transition matrix: the textbook recursion."""
    k = len(loop.phones.names)
    n = 3 * k * k

    def at(a, b, j):
        return (a * k + b) * 3 + j

    trans = np.zeros((n, n))
    stay, step = loop.stay, loop.step
    enter = loop.enter_from  # [b, a, c]
    for a in range(k):
        for b in range(k):
            for j in range(3):
                trans[at(a, b, j), at(a, b, j)] = stay[j, b]
                if j < 2:
                    trans[at(a, b, j), at(a, b, j + 1)] = step[j, b]
            for c in range(k):
                trans[at(a, b, 2), at(b, c, 0)] = step[2, b] * enter[b, a, c]
    start = np.array([loop.first[j, a, b] for a in range(k) for b in range(k) for j in range(3)])
    end = np.tile([0.0, 0.0, 1.0], k * k)
    like_b = -scores[:, loop.columns].astype(float) * loop.scale  # (frames, b * 3 + j)
    like = np.tile(like_b, (1, k))  # the same for every history a
    post = forward_backward.state_posteriors(trans, start, end, like)
    return post.reshape(len(scores), k, k, 3).sum(axis=(1, 3))


def test_the_forward_backward_equals_the_textbook_recursion(phones):
    """On a loop of four phones (the model's SIL, AA, M and N; their trigram
    entries renormalised), so the explicit states fit in a dense matrix."""
    keep = [phones.names.index(p) for p in ("SIL", "AA", "M", "N")]
    small = sphinx_model.BasePhones(
        tuple(phones.names[i] for i in keep), phones.senones[keep], phones.tmat[keep]
    )
    lm = bigram(sphinx.phone_lm_path(), phones.names)[np.ix_(keep, keep)]
    lm3 = trigram(sphinx.phone_lm_path(), phones.names)[np.ix_(keep, keep, keep)]
    lm, lm3 = lm / lm.sum(axis=1, keepdims=True), lm3 / lm3.sum(axis=2, keepdims=True)
    tmat = sphinx_model.transition_matrices(sphinx.model_dir())
    loop = TrigramLoop(small, tmat, lm, lm3, LoopSettings(trigram=True))
    rng = np.random.default_rng(5)
    scores = rng.integers(0, 300, size=(45, 126)).astype(np.int32)  # past a renormalisation
    post = loop.posteriors(scores)
    assert post.shape == (45, 4)
    assert np.allclose(post.sum(axis=1), 1.0)
    assert np.allclose(post, _reference(loop, scores), atol=1e-9)


def test_the_forward_sums_kept_a_segment_at_a_time_give_the_same_posteriors(loops):
    """Memory: the forward pass keeps one segment of sums and each segment's first
    frame, and works the earlier segments out again; the posteriors are the same
    to the bit as with every frame's sums kept."""
    import tracemalloc

    _, loop = loops
    rng = np.random.default_rng(3)
    scores = rng.integers(0, 3000, size=(3001, 126)).astype(np.int32)
    try:
        loop.segment = len(scores)  # every frame kept
        tracemalloc.start()
        whole = loop.posteriors(scores)
        kept_whole = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        loop.segment = 768  # the default: 32 MB of sums, 3001 frames would take 127 MB
        tracemalloc.start()
        assert loop.posteriors(scores).tobytes() == whole.tobytes()
        kept_segments = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        assert kept_whole > 127e6 and kept_segments < 60e6
        short = scores[:1001]
        loop.segment = len(short)
        expected = loop.posteriors(short).tobytes()
        for segment in (2, 7, 1000):  # short segments, and one frame left over
            loop.segment = segment
            assert loop.posteriors(short).tobytes() == expected
    finally:
        loop.segment = 768


def test_the_adaptation_s_state_posteriors_stay_the_bigram_loop_s(phones, loops):
    bigram_loop, loop = loops
    m, aa = phones.names.index("M"), phones.names.index("AA")
    scores = np.full((60, 126), 200, dtype=np.int32)
    scores[:30, phones.senones[m]] = 0
    scores[30:, phones.senones[aa]] = 0
    assert np.array_equal(loop.state_posteriors(scores), bigram_loop.state_posteriors(scores))
    assert not np.array_equal(loop.posteriors(scores), bigram_loop.posteriors(scores))


def test_the_quiet_around_a_piece_is_silence_and_only_its_inside_is_decoded(phones, loops):
    _, loop = loops
    edge = round(sphinx.PAD / sphinx.FRAME) - phoneme.PAD_KEPT
    assert edge > 0
    assert phoneme._decoded_frames(300) == (edge, 300 - edge)
    assert phoneme._decoded_frames(2 * edge + 3) == (0, 2 * edge + 3)  # too short to trim
    rng = np.random.default_rng(0)
    cepstra = rng.normal(size=(120, 13))
    post = phoneme.posteriors_of(cepstra, loop, False, lambda f: None, lambda: None)
    sil = phones.names.index("SIL")
    assert post.shape == (120, 42) and np.allclose(post.sum(axis=1), 1.0)
    assert (post[:edge, sil] == 1).all() and (post[120 - edge :, sil] == 1).all()
    assert (post[edge : 120 - edge, sil] < 1).any()
