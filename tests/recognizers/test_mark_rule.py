"""A recognizer's proposed marks are checked with the model's one mark rule
(``model.text.mark_problem``): what the model would refuse never reaches a track."""

from __future__ import annotations

import numpy as np
import pytest

from soundsync_tui.model.text import mark_problem
from soundsync_tui.recognizers.base import (
    MarkMatch,
    Recognizer,
    RecognizerError,
    Result,
    Spec,
    Target,
)


class Marker(Recognizer):
    """Proposes one mark: the character it is made with."""

    name = "marker"

    def __init__(self, char):
        super().__init__(Spec("marker", "", (), (Target("tick"),)))
        self.char = char

    def run(self, mono, rate, fps, settings, job, *, text=None) -> Result:
        return Result([], [MarkMatch(3, self.char)])


SOUND = np.zeros(8000, dtype=np.float32)


@pytest.mark.parametrize("char", ["\u0301", "\u200b", "\xa0", " ", "\x1b", "ab", ""])
def test_a_mark_the_model_refuses_is_an_unusable_result(char):
    with pytest.raises(RecognizerError, match="proposed an unusable mark") as info:
        Marker(char).analyse(SOUND, 8000, 24)
    assert mark_problem(char) in str(info.value)


def test_a_combining_accent_is_refused_with_the_models_message():
    with pytest.raises(RecognizerError) as info:
        Marker("\u0301").analyse(SOUND, 8000, 24)
    assert "U+0301 is not a printable character" in str(info.value)


@pytest.mark.parametrize("char", ["a", "[", "\u00e9", "\u53e3"])
def test_a_mark_the_model_accepts_is_proposed(char):
    result = Marker(char).analyse(SOUND, 8000, 24)
    assert [(m.frame, m.char) for m in result.marks] == [(3, char)]
    assert mark_problem(char) is None


def test_a_mark_that_is_not_text_is_refused():
    with pytest.raises(RecognizerError, match="unusable mark"):
        Marker(7).analyse(SOUND, 8000, 24)
