"""The built-in demo project: data (``frog/``: keyset, track, sound, images)
and its builder (:mod:`.make_frog`, which uses the core only, never the UI)."""
