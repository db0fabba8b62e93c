"""soundsync-tui: a terminal editor for SoundSync lip-sync files."""

__version__ = "0.1.0"
