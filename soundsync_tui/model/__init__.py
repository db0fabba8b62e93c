"""The core model: lossless block files, keyset and track views, validation,
time, curves and undoable edits.  Knows nothing of audio, images or Textual."""
