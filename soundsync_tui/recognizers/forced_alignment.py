"""Forced alignment of words to a sound: PocketSphinx's word pass places the
words and pauses, :mod:`.state_align` the phones inside each word."""

from __future__ import annotations

from . import sphinx, state_align
from .shapes import normalise_phone
from .sphinx import FRAME, SHIFT, PhoneSegment, WordSegment


def align_words(pcm: bytes, words: list[str], tick=None, **options) -> list[WordSegment]:
    """Forced alignment of ``words`` (all in the dictionary) to the audio, with phones.

    PocketSphinx's word-level search places the words and pauses; the phones
    inside each word are then placed by :mod:`.state_align` over the senones
    PocketSphinx chose for them (its own state-level pass, which keeps each word
    to those frames, costs as much again).  A word's score is the word search's
    acoustic score over it.  ``tick`` as for :func:`.sphinx.recognise_phones` (the word pass).

    Returns an empty list when the alignment fails.
    """
    if not pcm or not words:
        return []
    with sphinx.word_pass(pcm, words, tick, **options) as done:
        segs = None if done is None else done.decoder.seg()
        if segs is None:
            return []
        placed = [(s.start_frame, s.end_frame + 1 - s.start_frame, s.ascore) for s in segs]
        try:
            done.decoder.set_alignment()  # the words' phones and senones, not yet timed
            alignment = done.decoder.get_alignment()
        except RuntimeError:
            return []
        if alignment is None:
            return []
        chosen = [
            (
                w.name.split("(")[0],
                [state_align.Phone(p.name, tuple(int(s.name) for s in p)) for p in w],
            )
            for w in alignment
        ]
        cepstra = done.cepstra()
    if len(chosen) != len(placed):
        return []
    feats = state_align.utterance_features(cepstra)
    with state_align.one_thread():
        timed_words = [
            state_align.align_word(feats, start, frames, phones, sphinx.model_dir())
            for (_, phones), (start, frames, _) in zip(chosen, placed, strict=True)
        ]
    out = []
    for (name, _), (start, frames, ascore), timed in zip(chosen, placed, timed_words, strict=True):
        segments = tuple(
            PhoneSegment(
                normalise_phone(p.name),
                p.start * FRAME + SHIFT,
                (p.start + p.frames) * FRAME + SHIFT,
            )
            for p in timed
        )
        score = sphinx.log_score(ascore)
        out.append(
            WordSegment(
                name, start * FRAME + SHIFT, (start + frames) * FRAME + SHIFT, segments, score
            )
        )
    return out


def pocketsphinx_phones(
    pcm: bytes, words: list[str], **options
) -> list[list[tuple[str, int, int]]]:
    """PocketSphinx's own state-level pass after its word pass: per word (pauses
    included), its phones as ``(name, start frame, frames)``.  The recognizers
    place the phones with :mod:`.state_align`; this checks that placement."""
    with sphinx.word_pass(pcm, words, **options) as done:
        if done is None:
            return []
        done.decoder.set_alignment()
        done.again()
        return [[(p.name, p.start, p.duration) for p in w] for w in done.decoder.get_alignment()]
