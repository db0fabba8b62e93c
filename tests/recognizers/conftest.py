import pytest

from soundsync_dev.evaluation.corpus import spoken
from soundsync_tui.model import parse_keyset

KEYSET = """wire mywirefile 0

begin keyset head
    key open 0
    key closed 10
    key wide 20
end

begin keyset mouth
    key A 0
    key B 1
    key C 2
    key D 3
    key E 4
    key F 5
    key G 6
    key H 7
    key X 8
end

begin keyset foot
    key stomp 60
    key lift 70
end
"""


@pytest.fixture(scope="session")
def phones():
    """The acoustic model's base phones (``sphinx_model.base_phones``)."""
    from soundsync_tui.recognizers import sphinx, sphinx_model

    return sphinx_model.base_phones(sphinx.model_dir())


@pytest.fixture(scope="session")
def hello():
    """A short espeak-ng utterance with known phoneme timings (spoken apart: the same
    samples whatever the suite ran before)."""
    return spoken("Hello world, this is a test of the lip sync.")


@pytest.fixture
def keyset():
    return parse_keyset(KEYSET, "mouth.keyset")


@pytest.fixture
def keyset_text():
    return KEYSET


@pytest.fixture(scope="session")
def loops(phones):
    """The bigram and the trigram phone loop at the default settings."""
    from soundsync_tui.recognizers import sphinx, sphinx_model
    from soundsync_tui.recognizers.phone_loop import (
        LoopSettings,
        PhoneLoop,
        TrigramLoop,
        bigram,
        trigram,
    )

    folder = sphinx.model_dir()
    lm = bigram(sphinx.phone_lm_path(), phones.names)
    lm3 = trigram(sphinx.phone_lm_path(), phones.names)
    tmat = sphinx_model.transition_matrices(folder)
    settings = LoopSettings(acoustic_scale=0.12, language_weight=0.8, trigram=True)
    return PhoneLoop(phones, tmat, lm, settings), TrigramLoop(phones, tmat, lm, lm3, settings)
