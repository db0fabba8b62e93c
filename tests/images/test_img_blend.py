"""The Mixed window's blend in the core: exact integer cross-fades, cached."""

from __future__ import annotations

import threading

import numpy as np
import pytest

from soundsync_tui.images import blend as blend_mod
from soundsync_tui.images.blend import QUANTUM, BlendCache, blend, fit_in_box, mix_layers, quantise
from soundsync_tui.images.demo_art import DEMO_PIX
from soundsync_tui.images.load import Thumbnail
from soundsync_tui.model import Project, load_keyset, parse_track

DEMO = DEMO_PIX.parent


def flat(value, h=2, w=2):
    return np.full((h, w, 3), value, dtype=np.uint8)


def test_one_layer_is_the_weighted_mean():
    out = blend([[(1.0, flat(0)), (3.0, flat(200))]])
    assert out.dtype == np.uint8 and out.shape == (2, 2, 3)
    assert (out == 150).all()  # 0 * 1/4 + 200 * 3/4


def test_layers_are_averaged_and_weights_normalised_per_layer():
    # layer 1: 100 alone (weight 0.2 is its whole pose); layer 2: 0 and 60 half each
    out = blend([[(0.2, flat(100))], [(0.5, flat(0)), (0.5, flat(60))]])
    assert (out == 65).all()  # (100 + 30) / 2


def test_halves_round_to_even_exactly():
    assert (blend([[(1, flat(0)), (1, flat(1))]]) == 0).all()  # 0.5 -> 0
    assert (blend([[(1, flat(2)), (1, flat(3))]]) == 2).all()  # 2.5 -> 2
    assert (blend([[(1, flat(3)), (1, flat(4))]]) == 4).all()  # 3.5 -> 4
    assert (blend([[(1, flat(3)), (2, flat(4))]]) == 4).all()  # 3.67 -> 4


def test_thirds_keep_white_white_and_per_pixel_values():
    img = np.array([[[255, 0, 30]]], dtype=np.uint8)
    assert (blend([[(1, img), (1, img), (1, img)]]) == img).all()
    assert quantise([1, 1, 1]) == (21846, 21845, 21845) and sum(quantise([1, 1, 1])) == QUANTUM


def test_zero_and_negative_weights_count_as_absent():
    assert blend([[(0.0, flat(9))], [(-0.5, flat(9))]]) is None
    assert blend([]) is None
    out = blend([[(-1.0, flat(250)), (0.5, flat(10))], []])
    assert (out == 10).all()


def test_pictures_fit_into_the_first_and_are_centred_on_black():
    first = flat(0, 2, 4)
    square = flat(200, 4, 4)  # fitted to 2x2 in the 2x4 box, centred
    out = blend([[(1, first)], [(1, square)]])
    assert out.shape == (2, 4, 3)
    assert (out[:, 1:3] == 100).all() and (out[:, [0, 3]] == 0).all()
    box = fit_in_box(flat(200, 1, 3), 3, 3)  # fits already: one row, centred
    assert box.dtype == np.uint8 and (box[1] == 200).all() and (box[[0, 2]] == 0).all()


def test_cache_returns_the_same_object_for_the_same_pose():
    a, b = Thumbnail(flat(0)), Thumbnail(flat(200))
    cache = BlendCache()
    first = cache.blended([[(0.25, a), (0.75, b)]])
    assert isinstance(first, Thumbnail) and (first.rgb == 150).all()
    again = cache.blended([[(0.25, a), (0.75, b)]])
    assert again is first and (cache.hits, cache.misses) == (1, 1)
    # weights in the same proportion quantise alike: the same blend
    assert cache.blended([[(1.0, a), (3.0, b)]]) is first
    other = cache.blended([[(0.5, a), (0.5, b)]])
    assert other is not first and (other.rgb == 100).all()
    # another picture with equal pixels is another key (identity, not content)
    assert cache.blended([[(0.25, Thumbnail(flat(0))), (0.75, b)]]) is not first
    assert cache.peek([[(0.25, a), (0.75, b)]]) == (True, first)


def test_cache_skips_pictures_that_failed_and_forgets_the_oldest():
    good, bad = Thumbnail(flat(80)), Thumbnail(flat(255), "PNG: corrupt")
    cache = BlendCache(max_entries=2)
    assert (cache.blended([[(0.5, good), (0.5, bad)]]).rgb == 80).all()
    assert cache.blended([[(1.0, bad)]]) is None
    assert cache.peek([[(1.0, bad)]]) == (True, None)  # "nothing to show" is cached too
    cache.blended([[(1.0, Thumbnail(flat(1)))]])
    assert cache.peek([[(0.5, good), (0.5, bad)]]) == (False, None)


def test_cache_is_shared_between_threads():
    pics = [Thumbnail(flat(i)) for i in range(8)]
    cache = BlendCache(max_entries=4)
    results, errors = [], []

    def work():
        try:
            for i in range(200):
                pair = (i % 8, (i + 1) % 8)
                results.append((pair, cache.blended([[(1, pics[pair[0]]), (1, pics[pair[1]])]])))
        except Exception as exc:  # pragma: no cover - the failure is the assertion below
            errors.append(exc)

    threads = [threading.Thread(target=work) for _ in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors and len(results) == 800
    for (a, b), r in results:
        assert (r.rgb == int(np.rint((a + b) / 2))).all()


def test_mix_layers_names_paths_and_weights_of_each_keyset():
    kf = load_keyset(DEMO / "frog.keyset")
    project = Project(DEMO)
    track = parse_track(
        "fps 24\nbegin keytrack head\n    event 0 closed flat 1.0\n    event 4 open flat 1.0\n"
        "end\nbegin keytrack foot\n    event 0 lift flat -1.0\nend\n"
    )
    layers = mix_layers(kf, track, ["head", "foot"], 2, project.image_path)
    head = kf.sets["head"]
    assert [(round(w, 6), p) for w, p in layers[0]] == [
        (0.5, project.image_path(head.key("closed").image)),
        (0.5, project.image_path(head.key("open").image)),
    ]
    assert layers[1] == []  # a negative weight shows nothing
    assert mix_layers(kf, None, ["head"], 2, project.image_path) == [[]]


def test_the_blend_matches_a_float_reference_within_rounding():
    rng = np.random.default_rng(7)
    imgs = [rng.integers(0, 256, (5, 4, 3), dtype=np.uint8) for _ in range(3)]
    weights = [0.123, 0.456, 0.789]
    want = sum(w / sum(weights) * i.astype(float) for w, i in zip(weights, imgs, strict=True))
    got = blend([list(zip(weights, imgs, strict=True))])
    assert np.abs(got.astype(float) - want).max() <= 0.5 + 1e-9 + 255 / QUANTUM


@pytest.mark.parametrize("weights", [[1.0], [0.3, 0.7], [1e-9, 1.0], [5, 5, 5, 5, 5, 5, 5]])
def test_quantised_weights_sum_to_the_quantum(weights):
    steps = quantise(weights)
    assert sum(steps) == QUANTUM and len(steps) == len(weights)
    assert all(
        abs(s / QUANTUM - w / sum(weights)) <= 1 / QUANTUM
        for s, w in zip(steps, weights, strict=True)
    )
    assert blend_mod.quantise(()) == ()
