"""A small corpus of English sentences (Harvard sentences, IEEE 1969) for scoring."""

from __future__ import annotations

HARVARD = (
    "The birch canoe slid on the smooth planks.",
    "Glue the sheet to the dark blue background.",
    "It's easy to tell the depth of a well.",
    "These days a chicken leg is a rare dish.",
    "Rice is often served in round bowls.",
    "The juice of lemons makes fine punch.",
    "The box was thrown beside the parked truck.",
    "The hogs were fed chopped corn and garbage.",
    "Four hours of steady work faced us.",
    "A large size in stockings is hard to sell.",
    "The boy was there when the sun rose.",
    "A rod is used to catch pink salmon.",
    "The source of the huge river is the clear spring.",
    "Kick the ball straight and follow through.",
    "Help the woman get back to her feet.",
    "A pot of tea helps to pass the evening.",
    "Smoky fires lack flame and heat.",
    "The soft cushion broke the man's fall.",
    "The salt breeze came across from the sea.",
    "The girl at the booth sold fifty bonds.",
    "The small pup gnawed a hole in the sock.",
    "The fish twisted and turned on the bent hook.",
    "Press the pants and sew a button on the vest.",
    "The swan dive was far short of perfect.",
    "The beauty of the view stunned the young boy.",
    "Two blue fish swam in the tank.",
    "Her purse was full of useless trash.",
    "The colt reared and threw the tall rider.",
    "It snowed, rained, and hailed the same morning.",
    "Read verse out loud for pleasure.",
)

VOICES = ("en-us", "en-us+m3", "en-us+f2")

# A second set (Harvard lists 3-5) and other voices, kept apart from the first: the
# recognizers' tuned settings (phoneme: acoustic scale, language weight, insertion
# bonus, adaptation prior) were chosen on this set, and the benchmark reports the
# first (``python bench/recognize.py --corpus tuning`` scores this one).
HARVARD_TUNING = (
    "The wrist was badly strained and hung limp.",
    "The stray cat gave birth to kittens.",
    "The young girl gave no clear response.",
    "The meal was cooked before the bell rang.",
    "What joy there is in living.",
    "A king ruled the state in the early days.",
    "The ship was torn apart on the sharp reef.",
    "Sickness kept him home the third week.",
    "The wide road shimmered in the hot sun.",
    "The lazy cow lay in the cool grass.",
    "Lift the square stone over the fence.",
    "The rope will bind the seven books at once.",
    "Hop over the fence and plunge in.",
    "The friendly gang left the drug store.",
    "Mesh wire keeps chicks inside.",
    "The frosty air passed through the coat.",
    "The crooked maze failed to fool the mouse.",
    "Adding fast leads to wrong sums.",
    "The show was a flop from the very start.",
    "A saw is a tool used for making boards.",
    "The wagon moved on well oiled wheels.",
    "March the soldiers past the next hill.",
    "A cup of sugar makes sweet fudge.",
    "Place a rosebush near the porch steps.",
    "Both lost their lives in the raging storm.",
    "We talked of the side show in the circus.",
    "Use a pencil to write the first draft.",
    "He ran half way to the hardware store.",
    "The clock struck to mark the third period.",
    "A small creek cut across the field.",
)

TUNING_VOICES = ("en-us+m1", "en-us+f3", "en-us+m7")

# A third set, for training the lips-closed classifier only (``train_closures``): never
# used to choose a setting, never scored.  60 sentences in neither set above (the
# first 25 Harvard sentences, the other 35 written for it, with more P, B and M than
# the Harvard lists have: the training weights each voice's closed frames back to the
# tuning set's share), each spoken by six espeak-ng variants in neither voice set
# above, three of them female (the benchmark's en-us+f2 missed the most closures).
TRAINING_SENTENCES = (
    "Cars and busses stalled in snow drifts.",
    "The set of china hit the floor with a crash.",
    "This is a grand season for hikes on the road.",
    "The dune rose from the edge of the water.",
    "Those words were the cue for the actor to leave.",
    "A yacht slid around the point into the bay.",
    "The two met while playing on the sand.",
    "The ink stain dried on the finished page.",
    "The walled town was seized without a fight.",
    "The lease ran out in sixteen weeks.",
    "A tame squirrel makes a nice pet.",
    "The horn of the car woke the sleeping cop.",
    "The heart beat strongly and with firm strokes.",
    "The pearl was worn in a thin silver ring.",
    "The fruit peel was cut in thick slices.",
    "The Navy attacked the big task force.",
    "See the cat glaring at the scared mouse.",
    "There are more than two factors here.",
    "The hat brim was wide and too droopy.",
    "The lawyer tried to lose his case.",
    "The sky that morning was clear and bright blue.",
    "Torn scraps littered the stone floor.",
    "Sunday is the best part of the week.",
    "Add the sum to the product of these three.",
    "The first part of the plan needs changing.",
    "A bent pin makes a poor hook for a big fish.",
    "My mother baked a plum pie for the picnic.",
    "The puppy jumped up to bite the rubber ball.",
    "Bring the empty box back to the shop by noon.",
    "The baby slept in a warm blanket by the lamp.",
    "Paint the map on the wall above the bench.",
    "The bump in the path made the bike wobble.",
    "We met a mob of people at the bus stop.",
    "Peel the apple and drop the pips in the bin.",
    "The moon rose above the pines at midnight.",
    "Maybe the mayor will speak at the meeting.",
    "The bishop blessed the boats in the harbour.",
    "Put the pepper back beside the bread.",
    "Most members paid before the match began.",
    "The bees buzzed past the broken pump.",
    "A brave man swam across the deep bay.",
    "The campers built a fire by the lake.",
    "He kept the spare key beneath a blue pot.",
    "Mix the butter and the brown sugar slowly.",
    "The number on the map pointed to the temple.",
    "Please bring me the big lamp from the porch.",
    "The robin hopped about the damp lawn.",
    "Bob dropped the pen and picked up a pebble.",
    "The prisoner begged for a bite of plain bread.",
    "Some people prefer maple syrup on pancakes.",
    "The drummer played a simple beat for the band.",
    "A bumpy ride made the passengers grumble.",
    "The plumber fixed the pipe above the bathtub.",
    "Mimi bought a bamboo umbrella in the market.",
    "The wind blew the papers off my table.",
    "Keep the window open while the soup simmers.",
    "The team was proud of the perfect game.",
    "Bears sleep through most of the bitter months.",
    "The spider spun a web between the posts.",
    "Tom came home from the mountains in May.",
)
TRAINING_VOICES = ("en-us+f1", "en-us+f4", "en-us+f5", "en-us+m2", "en-us+m4", "en-us+m5")

# Festival's voices (all three installed by the Debian packages): two diphone voices and
# the HTS voice built from recordings.  Festival has no more English voices here, so its
# tuning set keeps the voices and changes the sentences (Harvard lists 3-5).
FESTIVAL_VOICES = ("kal_diphone", "ked_diphone", "cmu_us_slt_arctic_hts")

# CMU Flite's voices (Debian's libflite1 2.2): the third family, in neither espeak-ng nor
# Festival, and HELD OUT: it has a benchmark corpus and no tuning corpus, so nothing can be
# tuned on it.  kal16 is a diphone voice; awb, rms and slt are clustergen (statistical
# parametric) voices of three ARCTIC speakers.
FLITE_VOICES = ("kal16", "awb", "rms", "slt")


def _in_every_voice(sentences: tuple[str, ...], voices: tuple[str, ...]):
    """A corpus of every sentence in every voice: sentence ``i // len(voices)`` in
    voice ``i % len(voices)``."""
    return tuple(t for t in sentences for _ in voices), voices


# family -> corpus -> (sentences, voices); sentence i is spoken by voice i mod len(voices).
FAMILIES: dict[str, dict[str, tuple[tuple[str, ...], tuple[str, ...]]]] = {
    "espeak": {
        "benchmark": (HARVARD, VOICES),
        "tuning": (HARVARD_TUNING, TUNING_VOICES),
        "training": _in_every_voice(TRAINING_SENTENCES, TRAINING_VOICES),
    },
    "festival": {
        "benchmark": (HARVARD, FESTIVAL_VOICES),
        "tuning": (HARVARD_TUNING, FESTIVAL_VOICES),
        # the training sentences in every Festival voice, for checking only
        # (``pooled``): no classifier is trained and no setting is chosen on them alone
        "check": _in_every_voice(TRAINING_SENTENCES, FESTIVAL_VOICES),
    },
    "flite": {"benchmark": (HARVARD, FLITE_VOICES)},
}

# Families no tuning corpus may use (they have none).
HELD_OUT = ("flite",)


def family_of(voice: str) -> str:
    """The family whose corpora ``voice`` speaks in (``ValueError`` if none)."""
    for family, corpora in FAMILIES.items():
        if any(voice in voices for _, voices in corpora.values()):
            return family
    raise ValueError(f"{voice!r} speaks in no corpus")


def corpus_of(family: str, corpus: str) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """``(sentences, voices)`` of ``family``'s ``corpus``; ``ValueError`` for a family
    that has no such corpus (a held-out family has no tuning corpus)."""
    if family not in FAMILIES:
        raise ValueError(f"unknown voice family {family!r} (known: {', '.join(FAMILIES)})")
    if corpus not in FAMILIES[family]:
        held = " (it is held out: nothing is tuned on it)" if family in HELD_OUT else ""
        raise ValueError(f"the {family} family has no {corpus} corpus{held}")
    return FAMILIES[family][corpus]


def _espeak_corpus(texts: tuple[str, ...], voices: tuple[str, ...], options: dict) -> list:
    from .espeak import synthesize

    return [synthesize(t, voice=voices[i % len(voices)], **options) for i, t in enumerate(texts)]


def speak_apart(texts, voices, **options) -> list:
    """espeak-ng's ``Utterance`` of each of ``texts`` (sentence ``i`` in voice
    ``i mod len(voices)``; ``options``: ``synthesize``'s ``rate_wpm`` and ``pitch``),
    spoken in a process of its own: libespeak-ng keeps
    some of its voice generator's state from one sentence to the next in its
    process (its pitch flutter's place, its gain), so the same sentence gives
    other samples after other sentences, and neither ``srand`` nor ending and
    starting the library again resets it.  Spoken apart, the same texts always
    give the same samples, whatever the calling process spoke before."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    spawn = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(1, mp_context=spawn) as apart:
        return apart.submit(_espeak_corpus, tuple(texts), tuple(voices), options).result()


def spoken(text: str, voice: str = "en-us", **options):
    """espeak-ng's ``Utterance`` of ``text``, spoken apart (:func:`speak_apart`): the
    same samples whatever this process spoke before (what a test should hear)."""
    return speak_apart([text], [voice], **options)[0]


def speak(family: str, corpus: str = "benchmark", sentences: int | None = None) -> list:
    """The ``Utterance`` of each sentence of ``family``'s ``corpus`` (the first
    ``sentences`` of them), each with the voice the corpus gives it; in sentence order.
    An espeak-ng corpus is spoken apart (:func:`speak_apart`), so it does not
    depend on what this process spoke before."""
    texts, voices = corpus_of(family, corpus)
    texts = texts[:sentences] if sentences is not None else texts
    if family == "espeak":
        return speak_apart(texts, voices)
    if family == "flite":
        from .flite import synthesize_many
    else:
        from .festival import synthesize_many

    out: list = [None] * len(texts)
    for k, voice in enumerate(voices):
        index = list(range(k, len(texts), len(voices)))
        for i, utt in zip(index, synthesize_many([texts[i] for i in index], voice), strict=True):
            out[i] = utt
    return out


def voice_of(family: str, corpus: str, i: int) -> str:
    """The voice that speaks sentence ``i`` of ``family``'s ``corpus``."""
    voices = corpus_of(family, corpus)[1]
    return voices[i % len(voices)]
