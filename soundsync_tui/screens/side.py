"""The side panel of the editor: the keyshape palette and the pose preview
(from the image widgets), kept in step with the playhead and current lane."""

from __future__ import annotations

from textual.css.query import NoMatches


def side_widgets(services, session):
    from ..widgets.palette import KeyPalette
    from ..widgets.preview import PosePreview

    mode = "ascii" if services.ascii_only else "truecolor"
    current = session.lane_name()
    protocol = services.graphics
    yield PosePreview(
        session.keysets,
        session.project,
        session.track,
        current_keyset=current,
        image_size=(10, 5),
        mode=mode,
        protocol=protocol,
        id="preview",
    )
    yield KeyPalette(
        session.keysets,
        session.project,
        current,
        thumb_size=(8, 4),
        mode=mode,
        protocol=protocol,
        id="palette",
    )


def show_pose(screen, session, frame: int) -> None:
    try:
        palette = screen.query_one("#palette")
    except NoMatches:
        return
    palette.set_active(session.active_keys(frame))
    try:
        screen.query_one("#preview").show_frame(frame)
    except NoMatches:
        pass


def lane_changed(screen, session) -> None:
    try:
        palette = screen.query_one("#palette")
    except NoMatches:
        return
    name = session.lane_name()
    if name is not None and name != palette.current_keyset:
        palette.current_keyset = name


def key_strip(session, width: int, ascii_only: bool):
    """The one-line key strip shown when the side panel does not fit: the
    current lane's keys by number and name, the key in effect at the playhead
    highlighted; cut to ``width`` cells."""
    from rich.text import Text

    from ..model.text import cells, shown

    text = Text(no_wrap=True, overflow="crop")
    ks = session.keyset_of()
    name = session.lane_name()
    if ks is None:
        text.append(" no keyset for this lane" if name else " marks: m then a character", "dim")
        return text
    active = session.active_keys().get(name)
    text.append(f" {cells(shown(ks.name), ascii_only)}:", style="bold")
    for i, key in enumerate(ks.keys[:9]):
        label = f" {i + 1} {cells(shown(key.name), ascii_only)} "
        text.append(" ")
        text.append(label, style="reverse bold" if key.name == active else "")
    text.truncate(max(0, width), overflow="crop")
    return text


def fit_layout(screen, width: int, height: int) -> None:
    """The editor's layout for its size: the side panel (palette and preview,
    or a key list) or, when it does not fit, the one-line key strip; the
    problems panel only when there are problems and 20 rows; the waveform in
    the rows the lanes leave (up to half the screen)."""
    from ..widgets.diagnostics_panel import DiagnosticsPanel

    side = screen.query_one("#side")
    # the threshold of the panel it will hold (the images arrive after the first
    # frame): deciding by what it holds now made it show, then hide, at 70-109
    images = side.has_class("-images") or screen._shows_images
    narrow = width < (110 if images else 70)
    side.set_class(narrow, "-hidden")
    screen.query_one("#keystrip").set_class(not narrow, "-hidden")
    panel = screen.query_one(DiagnosticsPanel)
    panel.set_class(height < 20, "-hidden")
    used = 2 + (1 if narrow else 0)  # the information bar, the footer, the key strip
    if height >= 20 and panel.items:
        used += 5
    lanes = 3 + 2 * len(screen.session.lane_names)  # ruler, marks, two rows a lane
    wave = max(2, min(height - used - lanes, max(6, height // 2)))
    if height < 20:
        wave = min(wave, 4 if height >= 12 else 2)
    timeline = screen.timeline
    timeline.wave_height = wave
    timeline.refresh_all()
    timeline.refresh(layout=True)
    show_key_strip(screen)


def show_key_strip(screen) -> None:
    strip = screen.query_one("#keystrip")
    if not strip.has_class("-hidden"):
        strip.update(key_strip(screen.session, screen.size.width, screen.services.ascii_only))


def key_list(session):
    """The side panel without images: the current lane's keys by number."""
    from rich.text import Text

    from ..model.text import shown

    text = Text()
    ks = session.keyset_of()
    if ks is None:
        text.append("no keyset", style="dim")
        return text
    for i, key in enumerate(ks.keys[:9]):
        text.append(f"{i + 1} ", style="bold")
        text.append(shown(key.name) + "\n")
    return text
