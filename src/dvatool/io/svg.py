"""A matplotlib figure as an SVG element to inline in an HTML page.

The figure is written by :func:`dvatool.io.files.figure_bytes` (the one deterministic figure
writer) with its text as SVG ``<text>`` (``svg.fonttype = "none"``): matplotlib lays the text
out with DejaVu Sans and anchors every string where it belongs (``text-anchor``), and the
browser draws it in the first font of matplotlib's list that it has (DejaVu Sans, Bitstream
Vera Sans, Verdana, ... - Verdana has nearly DejaVu's metrics). Writing each glyph as a path
instead took about a fifth of the time of writing a figure and half of its bytes; as text the
figures' labels can also be searched and copied, in the page and in its PDF. The XML prolog,
the DOCTYPE and matplotlib's metadata (a URL and a version) are dropped; every ``id`` gets a
per-figure prefix, because several figures in one page would otherwise share ids (``figure_1``,
``DejaVuSans-31``) and an ``url(#...)`` of one figure could resolve into another; the element
gets a ``<title>`` and ``role="img"`` for screen readers and scales to the width of the page.
"""

from __future__ import annotations

import re
from typing import Any

from markupsafe import Markup, escape

_PROLOG = re.compile(r"\A.*?(?=<svg\b)", re.S)
_METADATA = re.compile(r"\s*<metadata>.*?</metadata>", re.S)
_ID = re.compile(r'\bid="([^"]+)"')
_URL_REF = re.compile(r"url\(#([^)]+)\)")
_HREF_REF = re.compile(r'(\b(?:xlink:)?href)="#([^"]+)"')
_SIZE = re.compile(r'<svg\b([^>]*?)\swidth="([0-9.]+)pt"\s+height="([0-9.]+)pt"')


def figure_svg(figure: Any) -> str:
    """The SVG text of a matplotlib figure (closed afterwards), its text as ``<text>``."""
    import matplotlib.pyplot as plt

    from dvatool.io.files import figure_bytes

    with plt.rc_context({"svg.fonttype": "none"}):
        return figure_bytes(figure, "svg").decode("utf-8")


def inline_svg(svg: str, *, prefix: str, title: str) -> Markup:
    """``svg`` (a whole SVG file) as an element for an HTML page.

    Parameters
    ----------
    svg : the file's text, as matplotlib writes it.
    prefix : prepended to every id, unique in the page (e.g. ``"design-fig1-"``).
    title : the figure's accessible name (its ``<title>``); escaped here.
    """
    text = _METADATA.sub("", _PROLOG.sub("", svg, count=1), count=1)
    ids = set(_ID.findall(text))
    text = _ID.sub(lambda m: f'id="{prefix}{m[1]}"', text)
    text = _URL_REF.sub(lambda m: f"url(#{prefix}{m[1]})" if m[1] in ids else m[0], text)
    text = _HREF_REF.sub(
        lambda m: f'{m[1]}="#{prefix}{m[2]}"' if m[2] in ids else m[0],
        text,
    )
    size = _SIZE.search(text)
    if size is None:
        raise ValueError("not a matplotlib SVG: no width/height in pt on the <svg> element")
    width_pt = float(size[2])
    # the drawing keeps its aspect ratio (viewBox); the page decides its width, at most its own
    text = _SIZE.sub(
        lambda m: (
            f'<svg{m[1]} width="100%" role="img" aria-labelledby="{prefix}title" '
            f'style="max-width: {width_pt / 0.75:.0f}px"'
        ),
        text,
        count=1,
    )
    head_end = text.index(">", text.index("<svg")) + 1
    title_el = f'\n <title id="{prefix}title">{escape(title)}</title>'
    return Markup(text[:head_end] + title_el + text[head_end:].rstrip() + "\n")
