"""Measuring recognizers: espeak-ng speech with known phoneme timings, and frame scoring."""
