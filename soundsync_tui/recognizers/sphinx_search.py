"""Phone searches made inside another PocketSphinx decoder (an alignment's), so that
one acoustic model serves both: a decoder loads its model, dictionary and tables
(about 0.15 s and a few megabytes of what the cache holds) and the dialog
recognizer's free decodings would otherwise need two decoders of their own.

A search reads its settings from its decoder's configuration when it is made; the
allphone search (PocketSphinx 5 ``allphone_search_init``) reads the keys in
``PHONE_SEARCH_KEYS`` and, given its language model, none while it runs.  The
acoustic scoring is the decoder's: the same model and front end in every decoder
made here (tested: the same phones and scores as a decoder of their own).
"""

from __future__ import annotations

PHONE_SEARCH_KEYS = ("allphone_ci", "ascale", "beam", "lw", "pbeam", "pip")
_searches: dict[int, tuple[object, dict[tuple, str]]] = {}  # by decoder (kept alive)


def phone_search(decoder, options: tuple[tuple[str, object], ...], lm_path: str) -> str:
    """The name of an allphone search in ``decoder`` that searches as a decoder of
    its own made with ``options`` would: made on first use, the configuration such a
    decoder has (PocketSphinx's defaults and ``options``) set while it is made and
    the decoder's own put back after.  Call with the decoder's lock held.

    Raises
    ------
    ValueError
        For an option that is not the search's (the acoustic model's settings are
        the decoder's own).
    """
    names = _searches.setdefault(id(decoder), (decoder, {}))[1]
    if options in names:
        return names[options]
    unknown = sorted(set(dict(options)) - set(PHONE_SEARCH_KEYS))
    if unknown:
        raise ValueError(f"not a phone search setting: {', '.join(unknown)}")
    from pocketsphinx import Config

    wanted = {k: Config()[k] for k in PHONE_SEARCH_KEYS}
    wanted.update(dict(options))
    config = decoder.config
    saved = {k: config[k] for k in wanted}
    name = f"_phones{len(names)}"
    try:
        for k, v in wanted.items():
            config[k] = v
        decoder.add_allphone_file(name, lm_path)
    finally:
        for k, v in saved.items():
            config[k] = v
    names[options] = name
    return name


def made() -> int:
    """How many phone searches this process made."""
    return sum(len(names) for _, names in _searches.values())
