"""The timeline's lines for Textual's compositor, without Textual's per-line
styling pass where it would change nothing.

Textual draws each line of a widget through its styles cache
(``Widget.render_lines`` -> ``StylesCache.render``): the line from
``render_line``, then per line the border, padding, tint, opacity and hatch
of the widget's styles, then the line filters, then the crop.  The timeline
has none of those styles (:func:`plain`), so each line is the timeline's own
strip: :func:`lines` keeps the same cache of lines (and the same lines due
after a ``refresh``) and applies the same filters and crop, without the
styling pass (about a millisecond a step when zoomed in, when the
playhead's columns are redrawn on every row).  Anything else, or a Textual
whose styles cache is not as expected, goes through ``Widget.render_lines``;
the tests compare the two.
"""

from __future__ import annotations

from textual.geometry import Region
from textual.strip import Strip
from textual.widget import Widget


def plain(widget: Widget) -> bool:
    """Nothing of Textual's own styling is drawn on the widget's lines: no
    border, outline, padding, tint, opacity, text opacity, hatch or scrollbar,
    and no link under the mouse."""
    st = widget.styles
    sc = widget._styles_cache
    hover = widget.hover_style
    return (
        all(hasattr(sc, a) for a in ("_cache", "_dirty_lines", "_width", "get_inner_outer"))
        and not widget.BLANK
        and not any(edge for edge, _ in st.border)
        and not any(edge for edge, _ in st.outline)
        and not any(st.padding)
        and not st.tint.a
        and widget.opacity == 1.0
        and st.text_opacity == 1.0
        and (not st.has_rule("hatch") or st.hatch == "none")
        and widget.content_region.size == widget.region.size
        and not (widget.auto_links and hover._link_id)
    )


def lines(widget: Widget, crop: Region) -> list[Strip]:
    """``Widget.render_lines(widget, crop)`` for a :func:`plain` widget."""
    if not plain(widget):
        return Widget.render_lines(widget, crop)
    sc = widget._styles_cache
    width, height = widget.region.size
    if width != sc._width:
        sc.clear()
        sc._width = width
    base_background, background = widget.background_colors
    pad = sc.get_inner_outer(base_background, background)[0].rich_style
    cache, dirty = sc._cache, sc._dirty_lines
    filters = widget.get_line_filters()
    out = []
    for y in crop.line_range:
        strip = cache.get(y)
        if strip is None or y in dirty:
            if y < height:
                strip = widget.render_line(y).adjust_cell_length(width, pad)
            else:
                strip = Strip.blank(width, pad)
            cache[y] = strip
        for line_filter in filters:
            strip = strip.apply_filter(line_filter, background)
        out.append(strip)
    dirty.difference_update(crop.line_range)
    if crop.column_span != (0, width):
        x1, x2 = crop.column_span
        out = [strip.crop(x1, x2) for strip in out]
    return out
