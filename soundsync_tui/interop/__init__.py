"""Other tools' lip-sync formats: one module per format, each with a reader and
a writer, all through :mod:`.cues` (the shared intermediate) and
:mod:`.convert` (cues <-> a track's events and marks).  No Textual or Rich.

Formats: Rhubarb TSV/JSON/XML (:mod:`.rhubarb`), Moho/OpenToonz switch data
(:mod:`.moho`), Papagayo ``.pgo`` (:mod:`.papagayo`), Audacity labels
(:mod:`.audacity`), Praat TextGrid (:mod:`.textgrid`), per-frame weight curves
(:mod:`.weights`), a Blender script (:mod:`.blender`).  The conventions of each
(time base, rounding, what it cannot hold) are in ``docs/interop.md``.
"""
