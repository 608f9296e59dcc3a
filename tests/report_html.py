"""Read a dvatool report back with the standard library's HTML parser (for the report tests).

:func:`parse` returns every start tag with its attributes, the tables by the id of the block
that holds them (header cells, rows of cell texts), the figures (id, accessible title,
caption, the SVG element's text) and the text of the page.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from html.parser import HTMLParser


@dataclass
class ParsedTable:
    id: str
    caption: str = ""
    headers: list[str] = field(default_factory=list)
    rows: list[list[str]] = field(default_factory=list)

    def column(self, header: str) -> list[str]:
        k = self.headers.index(header)
        return [r[k] for r in self.rows]

    def records(self) -> list[dict[str, str]]:
        return [dict(zip(self.headers, r, strict=True)) for r in self.rows]


@dataclass
class ParsedFigure:
    id: str
    svg_title: str = ""
    caption: str = ""
    role: str = ""


@dataclass
class ParsedPage:
    tags: list[tuple[str, dict[str, str]]]
    tables: dict[str, ParsedTable]
    figures: list[ParsedFigure]
    text: str
    h1: str
    svgs: list[str]


class _Parser(HTMLParser):
    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.tags: list[tuple[str, dict[str, str]]] = []
        self.tables: dict[str, ParsedTable] = {}
        self.figures: list[ParsedFigure] = []
        self.text: list[str] = []
        self.h1 = ""
        self._stack: list[tuple[str, dict[str, str]]] = []
        self._table: ParsedTable | None = None
        self._row: list[str] | None = None
        self._cell: list[str] | None = None
        self._in_head = False
        self._capture: list[str] | None = None
        self._capture_tag = ""
        self._figure: ParsedFigure | None = None
        self._anonymous = 0

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        a = {k: (v or "") for k, v in attrs}
        self.tags.append((tag, a))
        void = tag in ("meta", "br", "link", "img", "input", "hr")
        if not void:
            self._stack.append((tag, a))
        if tag == "table":
            holder = next((x for t, x in reversed(self._stack[:-1]) if "id" in x), {})
            tid = holder.get("id") or f"table-{self._anonymous}"
            self._anonymous += 1
            self._table = ParsedTable(tid)
        elif tag == "thead":
            self._in_head = True
        elif tag == "tr" and self._table is not None:
            self._row = []
        elif tag in ("td", "th") and self._row is not None:
            self._cell = []
        elif tag == "figure":
            self._figure = ParsedFigure(a.get("id", ""))
        elif tag == "svg" and self._figure is not None:
            self._figure.role = a.get("role", "")
        elif tag in ("caption", "figcaption", "h1") or (tag == "title" and self._figure):
            self._capture, self._capture_tag = [], tag

    def handle_endtag(self, tag: str) -> None:
        while self._stack:
            t, _ = self._stack.pop()
            if t == tag:
                break
        if tag == self._capture_tag and self._capture is not None:
            text = " ".join("".join(self._capture).split())
            if tag == "caption" and self._table is not None:
                self._table.caption = text
            elif tag == "figcaption" and self._figure is not None:
                self._figure.caption = text
            elif tag == "title" and self._figure is not None:
                self._figure.svg_title = text
            elif tag == "h1":
                self.h1 = text
            self._capture, self._capture_tag = None, ""
        if tag in ("td", "th") and self._cell is not None and self._row is not None:
            self._row.append(" ".join("".join(self._cell).split()))
            self._cell = None
        elif tag == "tr" and self._row is not None and self._table is not None:
            if self._in_head:
                self._table.headers = self._row
            else:
                self._table.rows.append(self._row)
            self._row = None
        elif tag == "thead":
            self._in_head = False
        elif tag == "table" and self._table is not None:
            self.tables[self._table.id] = self._table
            self._table = None
        elif tag == "figure" and self._figure is not None:
            self.figures.append(self._figure)
            self._figure = None

    def handle_data(self, data: str) -> None:
        inside = [t for t, _ in self._stack]
        if "style" not in inside and "svg" not in inside:
            self.text.append(data)
        if self._cell is not None:
            self._cell.append(data)
        if self._capture is not None:
            self._capture.append(data)


_SVG = re.compile(r"<svg\b.*?</svg>", re.S)


def parse(html: str) -> ParsedPage:
    p = _Parser()
    p.feed(html)
    p.close()
    return ParsedPage(
        p.tags, p.tables, p.figures, " ".join("".join(p.text).split()), p.h1, _SVG.findall(html)
    )
