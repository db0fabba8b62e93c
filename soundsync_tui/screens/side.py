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


def _shown(screen, wid: str) -> bool:
    """The layout shows this preview (by the classes fit_layout sets: the
    styles they give are applied later)."""
    if wid == "#preview":
        return not screen.query_one("#side").has_class("-hidden")
    strip = screen.query_one("#strip")
    return strip.has_class("-pose") and not strip.has_class("-hidden")


def show_pose(screen, session, frame: int) -> None:
    """The key in effect in the palette; the pose in the previews that show
    (a hidden one draws when the layout shows it, which calls this again)."""
    try:
        palette = screen.query_one("#palette")
    except NoMatches:
        return
    palette.set_active(session.active_keys(frame))
    for wid in ("#preview", "#pose"):
        try:
            preview = screen.query_one(wid)
        except NoMatches:
            continue
        if _shown(screen, wid):
            preview.show_frame(frame)


def lane_changed(screen, session) -> None:
    """The palette's current keyset, or the key list shown without images,
    follows the current lane."""
    try:
        screen.query_one("#keys").show(*key_list(session))
    except NoMatches:
        pass
    try:
        palette = screen.query_one("#palette")
    except NoMatches:
        return
    name = session.lane_name()
    if name is not None and name != palette.current_keyset:
        palette.current_keyset = name


def key_list_widget(session):
    """The side panel's key list (no images), clickable as the palette is."""
    from ..widgets.key_strip import KeyStrip

    strip = KeyStrip("", id="keys")
    strip.show(*key_list(session))
    return strip


def key_list(session):
    """The side panel without images: the current lane's keys by number, and
    where each is (``(row, first cell, end cell, keyset, key)``, as
    ``KeyStrip.show`` takes them)."""
    from rich.text import Text

    from ..model.text import shown

    text = Text()
    ks = session.keyset_of()
    if ks is None:
        marks = session.lane_name() is None  # the mark lane
        text.append("marks:\nm then a character" if marks else "no keyset", style="dim")
        return text, []
    hits = []
    for i, key in enumerate(ks.keys[:9]):
        text.append(f"{i + 1} ", style="bold")
        text.append(shown(key.name) + "\n")
        hits.append((i, 0, 1 << 16, ks.name, key.name))
    return text, hits
