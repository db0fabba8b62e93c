"""Phone posteriors: the model readers, the senone log, the phone-loop HMM and its
forward-backward pass, and shapes per animation frame."""

import os
import struct

import numpy as np
import pytest

from soundsync_tui.recognizers import sphinx, sphinx_model
from soundsync_tui.recognizers.base import Cancelled
from soundsync_tui.recognizers.phone_loop import LoopSettings, PhoneLoop, bigram
from soundsync_tui.recognizers.registry import Registry
from soundsync_tui.recognizers.shape_posteriors import (
    closure_peaks,
    frame_posteriors,
    most_probable,
    with_closures,
)
from soundsync_tui.recognizers.shapes import RHUBARB_SHAPES
from tests.recognizers import forward_backward


def test_the_model_definition_lists_the_base_phones_with_their_senones(phones):
    assert len(phones.names) == 42
    assert {"SIL", "AA", "M", "HH", "ZH", "+NSN+"} <= set(phones.names)
    assert phones.senones.shape == (42, 3)
    # the base phones' senones are the first ids, each phone its own three
    assert sorted(phones.senones.ravel().tolist()) == list(range(126))
    assert phones.tmat.tolist() == list(range(42))


def test_the_mixture_weights_are_read_once_and_shared():
    """The acoustic model's base senones and dialog's phone placement take their
    weights from one read-only array (one read of ``sendump`` a process)."""
    from pathlib import Path

    folder = sphinx.model_dir()
    weights = sphinx_model.read_mixture_weights(Path(folder) / "sendump")
    assert np.shares_memory(sphinx_model.acoustic_model(folder).weights, weights)
    assert not weights.flags.writeable
    # each senone's weights: a distribution, less what the 8-bit logs round away
    assert ((weights.sum(axis=1) > 0.9) & (weights.sum(axis=1) < 1.01)).all()


def test_transition_matrices_are_left_to_right_probabilities():
    t = sphinx_model.transition_matrices(sphinx.model_dir())
    assert t.shape == (42, 3, 4)
    assert np.allclose(t.sum(axis=2), 1.0)
    for j in range(3):  # a state stays or moves on by one, never back or by two
        assert np.all(t[:, j, :j] == 0) and np.all(t[:, j, j + 2 :] == 0)
        assert np.all(t[:, j, j] > 0) and np.all(t[:, j, j + 1] > 0)


def _senone_log(path, n_sen, frames):
    head = f"s3\nversion 0.1\nn_sen {n_sen}\nlogbase 1.000100\nendhdr\n".encode()
    body = struct.pack("<I", 0x11223344)
    for frame in frames:
        if isinstance(frame, dict):  # sparse: ids as steps, then scores
            ids = sorted(frame)
            steps = np.diff([0, *ids]).astype(np.uint8)
            body += struct.pack("<h", len(ids)) + steps.tobytes()
            body += np.array([frame[i] for i in ids], dtype="<i2").tobytes()
        else:
            body += struct.pack("<h", n_sen) + np.asarray(frame, dtype="<i2").tobytes()
    path.write_bytes(head + body)


def test_senone_logs_are_read_dense_and_sparse(tmp_path):
    p = tmp_path / "u.sen"
    _senone_log(p, 6, [[0, 5, 7, 1, 2, 3], {0: 4, 2: 0, 5: 9}, [9, 8, 7, 6, 5, 0]])
    s = sphinx_model.read_senone_log(p)
    m = sphinx_model.MISSING
    assert s.tolist() == [[0, 5, 7, 1, 2, 3], [4, m, 0, m, m, 9], [9, 8, 7, 6, 5, 0]]
    p.write_bytes(b"no header here")
    with pytest.raises(Exception, match="endhdr"):
        sphinx_model.read_senone_log(p)


def test_pocketsphinx_scores_every_base_phone_senone_of_real_speech(hello):
    pcm = sphinx.prepare(hello.samples, hello.rate)
    scores = sphinx.senone_scores(pcm)
    frames = len(pcm) // 2 // 160  # 10 ms each (the last few, in the padding, are not scored)
    assert frames - 6 <= len(scores) <= frames
    phones = sphinx_model.base_phones(sphinx.model_dir())
    speech = [i for i, n in enumerate(phones.names) if not n.startswith("+")]
    ci = scores[:, phones.senones[speech].ravel()]
    assert (ci.min(axis=1) == 0).mean() > 0.9  # the best senone of a frame is mostly a base phone's
    assert (ci >= 0).all() and (ci < sphinx_model.MISSING).mean() > 0.95
    # the same sound gives the same scores; the log's folder is gone afterwards
    assert np.array_equal(sphinx.senone_scores(pcm), scores)
    assert not os.path.exists(sphinx._score_dir(os.getpid()))


def test_a_cancelled_scoring_leaves_nothing_behind(hello):
    pcm = sphinx.prepare(hello.samples, hello.rate)

    def tick(f):
        if f > 0.3:
            raise Cancelled()

    with pytest.raises(Cancelled):
        sphinx.senone_scores(pcm, tick)
    assert not os.path.exists(sphinx._score_dir(os.getpid()))
    assert len(sphinx.senone_scores(pcm)) > 0  # and the next decode works


def _reference_posteriors(loop, scores):
    """Forward-backward in the log domain, state by state: the textbook recursion."""
    like = -scores[:, loop.columns].astype(float) * loop.scale
    post = forward_backward.state_posteriors(loop.trans, loop.start, loop.end, like)
    return post.reshape(len(like), -1, 3).sum(axis=2)


def test_the_scaled_forward_backward_equals_the_log_domain_recursion(phones):
    folder = sphinx.model_dir()
    lm = bigram(sphinx.phone_lm_path(), phones.names)
    loop = PhoneLoop(phones, sphinx_model.transition_matrices(folder), lm, LoopSettings())
    rng = np.random.default_rng(3)
    scores = rng.integers(0, 300, size=(40, 126)).astype(np.int32)
    post = loop.posteriors(scores)
    assert post.shape == (40, 42)
    assert np.allclose(post.sum(axis=1), 1.0)
    assert np.allclose(post, _reference_posteriors(loop, scores), atol=1e-9)


@pytest.mark.parametrize("which", ["bigram", "trigram"])
def test_posteriors_follow_the_phone_the_sound_favours_and_stop_when_cancelled(
    phones, loops, which
):
    loop = loops[which == "trigram"]
    m, aa = phones.names.index("M"), phones.names.index("AA")
    scores = np.full((60, 126), 200, dtype=np.int32)
    scores[:30, phones.senones[m]] = 0
    scores[30:, phones.senones[aa]] = 0
    post = loop.posteriors(scores)
    assert (post[2:28].argmax(axis=1) == m).all()
    assert (post[32:].argmax(axis=1) == aa).all()

    calls = []

    def cancel():
        calls.append(1)
        if len(calls) == 2:
            raise Cancelled()

    with pytest.raises(Cancelled):
        loop.posteriors(np.zeros((500, 126), dtype=np.int32), cancel)


def test_frame_posteriors_sum_per_animation_frame_and_hh_takes_the_next_shape():
    names = ("SIL", "HH", "AA", "M")
    post = np.zeros((20, 4))
    post[:4, 0] = 1  # silence
    post[4:8, 1] = 1  # HH, then AA (shape D)
    post[8:16, 2] = 1
    post[16:, 3] = 1  # M (shape A)
    times = np.arange(20) * 0.01 + 0.005
    frames = frame_posteriors(post, names, "rhubarb", times, 100, 22)
    assert frames.shape == (22, len(RHUBARB_SHAPES))
    assert most_probable(frames, "rhubarb")[:20] == list("XXXX" + "DDDD" + "DDDDDDDD" + "AAAA")
    assert frames[20:].sum() == 0 and most_probable(frames, "rhubarb")[20:] == ["X", "X"]
    # at 25 fps four 10 ms frames make one animation frame; times before 0 are dropped
    frames = frame_posteriors(post, names, "rhubarb", times - 0.02, 25, 5)
    assert frames.sum() == pytest.approx(18)
    assert np.allclose(frames.sum(axis=1), [4, 4, 4, 4, 2])


@pytest.mark.parametrize(
    "setting, other, wrong",
    [("decoding", "best_path", "guess"), ("phone_model", "bigram", "fourgram")],
)
def test_both_choices_of_a_setting_recognise_real_speech(hello, setting, other, wrong):
    """The default and the other choice (the one-best phone path instead of the
    posteriors; the bigram phone loop instead of the trigram) differ, both work on
    real speech, and a choice the setting does not offer is refused by name."""
    from soundsync_dev.evaluation.scoring import score_matches

    rec = Registry().load("phoneme")
    default = rec.recognize(hello.samples, hello.rate, 24)
    chosen = rec.recognize(hello.samples, hello.rate, 24, {setting: other})
    assert default != chosen
    for matches in (default, chosen):
        assert score_matches(hello, matches, 24).accuracy >= 0.6
    with pytest.raises(Exception, match=setting):
        rec.recognize(hello.samples, hello.rate, 24, {setting: wrong})


def test_closure_peaks_find_a_bilabial_that_rises_without_winning():
    names = ("SIL", "AA", "M", "B", "L")
    frames = 60
    post = np.zeros((frames, len(names)))
    post[:, 1] = 1.0  # AA throughout ...
    bump = np.array([0.05, 0.15, 0.3, 0.35, 0.3, 0.15, 0.05])  # ... M and B rise at 20-26
    post[20:27, 2] = bump / 2
    post[20:27, 3] = bump / 2
    post[20:27, 1] -= bump
    post[40:50, 4] = 0.25  # a flat L: no bilabial
    times = np.arange(frames) * 0.01 + 0.005
    # the summed M and B (0.35 at 23, 0 within 0.1 s either side) rise by 0.35: the
    # 10 ms frame at 0.235 s falls in animation frame 5 at 24 fps
    assert list(closure_peaks(post, names, times, 24, 15, 0.2)) == [5]
    assert list(closure_peaks(post, names, times, 24, 15, 0.35)) == [5]
    assert len(closure_peaks(post, names, times, 24, 15, 0.36)) == 0
    assert len(closure_peaks(post, names, times, 24, 15, 1.01)) == 0  # off
    # a high, nearly flat bilabial probability is no peak: it must rise by that much
    flat = post.copy()
    flat[:, 2] = 0.4  # M everywhere, the B bump (up to 0.175) on top
    assert len(closure_peaks(flat, names, times, 24, 15, 0.2)) == 0
    assert list(closure_peaks(flat, names, times, 24, 15, 0.15)) == [5]
    # a rise on one side is enough (a bilabial that stays: an M before a pause, a
    # stop heard as another in its burst): the closure comes where it rises
    step = post.copy()
    step[23:, 2] = 0.35
    rises = closure_peaks(step, names, times, 24, 15, 0.2)
    assert rises[0] == 5 and rises[-1] <= 7  # within 0.1 s of the rise, not later
    fall = np.zeros_like(post)
    fall[:, 1] = 1.0
    fall[:23, 2] = 0.35  # and where it falls, from the lowest after it
    falls = closure_peaks(fall, names, times, 24, 15, 0.2)
    assert falls[-1] == 5 and falls[0] >= 3  # within 0.1 s before the fall
    assert len(closure_peaks(fall[:20], names, times[:20], 24, 15, 0.2)) == 0  # no fall
    # the argmax never shows the closure (AA wins every frame), the peaks do
    shapes = most_probable(frame_posteriors(post, names, "rhubarb", times, 24, 15), "rhubarb")
    assert "A" not in shapes
    closed = with_closures(shapes, closure_peaks(post, names, times, 24, 15, 0.2), "A")
    assert closed[5] == "A" and closed.count("A") == 1
    # a closed shape already within a frame of a peak is left alone
    near = ["D"] * 15
    near[4] = "A"
    assert with_closures(near, [5], "A") == near
    assert with_closures(near, [7], "A")[7] == "A"


def test_closure_peaks_average_the_posterior_with_the_classifier():
    names = ("SIL", "AA", "M", "L")
    frames = 60
    post = np.zeros((frames, len(names)))
    post[:, 1] = 1.0
    post[20:27, 2] = np.array([0.02, 0.05, 0.1, 0.15, 0.1, 0.05, 0.02])  # a faint M at 23
    times = np.arange(frames) * 0.01 + 0.005
    assert len(closure_peaks(post, names, times, 24, 15, 0.2)) == 0  # too faint alone
    closed = np.zeros(frames)
    closed[21:26] = [0.2, 0.5, 0.6, 0.5, 0.2]  # the classifier is surer there
    # mean at 23: (0.15 + 0.6) / 2 = 0.375, a rise of 0.375 from 0 both sides
    assert list(closure_peaks(post, names, times, 24, 15, 0.2, closed)) == [5]
    assert len(closure_peaks(post, names, times, 24, 15, 0.38, closed)) == 0
    assert len(closure_peaks(post, names, times, 24, 15, 1.01, closed)) == 0  # off
    # the classifier alone, where the phones hear no bilabial at all, needs twice the rise
    quiet = closed.copy()
    quiet[21:26] = [0.1, 0.3, 0.45, 0.3, 0.1]
    lone = post.copy()
    lone[:, 2] = 0.0
    assert list(closure_peaks(lone, names, times, 24, 15, 0.2, quiet)) == [5]
    assert len(closure_peaks(lone, names, times, 24, 15, 0.23, quiet)) == 0
