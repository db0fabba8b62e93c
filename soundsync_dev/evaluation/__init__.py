"""Measuring recognizers: synthetic speech with known phone timings (espeak-ng,
Festival), and frame scoring."""
