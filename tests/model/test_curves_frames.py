"""weights_at given the events' frames (as the timeline hands it a keytrack's
``frames``) answers as it does searching the events themselves."""

import random

from soundsync_tui.model.curves import weights_at
from soundsync_tui.model.keytrack import Event


def test_weights_at_with_the_frames_is_the_same_as_without():
    rng = random.Random(7)
    frames = sorted(rng.sample(range(0, 400), 60))
    events = [
        Event(f, rng.choice("abc"), rng.choice(["flat", "linear", "smooth"]), rng.random() * 2)
        for f in frames
    ]
    for k in range(-20, 420 * 4):
        frame = k / 4
        assert weights_at(events, frame, [float(f) for f in frames]) == weights_at(events, frame)
    assert weights_at(events[:0], 3.0, []) == {}
