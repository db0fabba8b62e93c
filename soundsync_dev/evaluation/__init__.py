"""Measuring recognizers: synthetic speech with known phone timings (espeak-ng,
Festival, Flite), and frame scoring."""
