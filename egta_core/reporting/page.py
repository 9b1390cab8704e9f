"""One self-contained HTML page: sections, tables, figures — styles and the one small script inline.

Nothing on the page is fetched: figures are inline SVG or ``data:`` URIs, the style sheet and the
table-sorting script are in the page, and no font is named that a browser would download. It prints
sensibly (sections do not split a figure; interactive touches are hidden or harmless on paper).
"""

from __future__ import annotations

import base64
import html
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

#: Okabe & Ito's colour-blind-safe palette, for lines and categories.
PALETTE = ("#0072B2", "#E69F00", "#009E73", "#D55E00", "#CC79A7", "#56B4E9", "#F0E442", "#000000")

_STYLE = """
:root { color-scheme: light; }
body { font: 16px/1.5 system-ui, -apple-system, "Segoe UI", Roboto, "Helvetica Neue", Arial, sans-serif;
       color: #1a1a1a; background: #fff; margin: 0 auto; max-width: 72rem; padding: 1.5rem 2rem 4rem; }
h1 { font-size: 1.9rem; margin: 0 0 .3rem; } h2 { font-size: 1.4rem; margin: 2.2rem 0 .6rem;
     border-bottom: 1px solid #ccc; padding-bottom: .2rem; } h3 { font-size: 1.1rem; margin: 1.4rem 0 .4rem; }
p.lead { color: #444; margin-top: 0; } nav { font-size: .95rem; margin: .8rem 0 1.2rem; }
nav a { margin-right: 1rem; white-space: nowrap; } a { color: #0b5cad; }
table { border-collapse: collapse; margin: .6rem 0 1rem; font-size: .9rem; display: block; overflow-x: auto; }
th, td { border: 1px solid #d0d0d0; padding: .25rem .5rem; text-align: left; vertical-align: top; }
th { background: #f2f2f2; } td.num, th.num { text-align: right; font-variant-numeric: tabular-nums; }
table.sortable th { cursor: pointer; } table.sortable th::after { content: " \\2195"; color: #999; }
code { font-family: ui-monospace, SFMono-Regular, Menlo, Consolas, monospace; font-size: .88em;
       background: #f4f4f4; padding: 0 .2em; }
pre { background: #f6f6f6; padding: .6rem .8rem; overflow-x: auto; font-size: .85rem; }
figure { margin: 1rem 0; break-inside: avoid; } figcaption { color: #444; font-size: .9rem; margin-top: .3rem; }
figure img, figure svg { max-width: 100%; height: auto; }
.note { color: #555; font-style: italic; } .ok { color: #006d2c; } .bad { color: #a50f15; }
details { margin: .4rem 0; } summary { cursor: pointer; font-weight: 600; }
section { break-inside: auto; }
@media print { nav, table.sortable th::after { display: none; } body { max-width: none; padding: 0; }
               details { display: block; } a { color: inherit; text-decoration: none; } }
"""

_SCRIPT = """
document.querySelectorAll("table.sortable").forEach(function (table) {
  table.querySelectorAll("th").forEach(function (header, column) {
    header.addEventListener("click", function () {
      var body = table.tBodies[0];
      var rows = Array.prototype.slice.call(body.rows);
      var up = header.getAttribute("data-order") !== "up";
      rows.sort(function (a, b) {
        var x = a.cells[column] ? a.cells[column].textContent.trim() : "";
        var y = b.cells[column] ? b.cells[column].textContent.trim() : "";
        var nx = parseFloat(x.replace(/[,%]/g, "")), ny = parseFloat(y.replace(/[,%]/g, ""));
        var order = (!isNaN(nx) && !isNaN(ny)) ? nx - ny : x.localeCompare(y);
        return up ? order : -order;
      });
      rows.forEach(function (row) { body.appendChild(row); });
      header.setAttribute("data-order", up ? "up" : "down");
    });
  });
});
"""


def escape(text: object) -> str:
    """HTML-escaped text."""
    return html.escape(str(text), quote=True)


def _number(value: object) -> bool:
    if isinstance(value, bool):
        return False
    if isinstance(value, int | float):
        return True
    text = str(value).strip().replace(",", "").rstrip("%")
    try:
        float(text)
    except ValueError:
        return False
    return True


def table(headers: Sequence[str], rows: Sequence[Sequence[object]], *, sortable: bool = True) -> str:
    """An HTML table (numbers right-aligned; sortable by a click on a header)."""
    head = "".join(f"<th>{escape(h)}</th>" for h in headers)
    body = []
    for row in rows:
        cells = "".join(
            f'<td class="num">{escape(_format(v))}</td>' if _number(v) else f"<td>{escape(_format(v))}</td>"
            for v in row
        )
        body.append(f"<tr>{cells}</tr>")
    css = ' class="sortable"' if sortable else ""
    return f"<table{css}><thead><tr>{head}</tr></thead><tbody>{''.join(body)}</tbody></table>"


def _format(value: object) -> str:
    if isinstance(value, float):
        return f"{value:.6g}"
    return str(value)


def image(path: Path, alt: str, caption: str = "") -> str:
    """A PNG (or SVG) file embedded as a ``data:`` URI, in a figure."""
    suffix = path.suffix.lower()
    mime = {".png": "image/png", ".svg": "image/svg+xml", ".jpg": "image/jpeg", ".jpeg": "image/jpeg"}.get(suffix)
    if mime is None:
        raise ValueError(f"{path}: not an image the report embeds (.png, .svg, .jpg)")
    data = base64.b64encode(path.read_bytes()).decode("ascii")
    return figure(f'<img src="data:{mime};base64,{data}" alt="{escape(alt)}">', caption)


def figure(body: str, caption: str = "") -> str:
    """A figure around ``body`` (an ``<img>`` or an inline ``<svg>``)."""
    text = f"<figcaption>{escape(caption)}</figcaption>" if caption else ""
    return f"<figure>{body}{text}</figure>"


@dataclass
class Page:
    """A report page: a title, a lead paragraph and sections, written as one HTML file."""

    title: str
    lead: str = ""
    sections: list[tuple[str, str, str]] = field(default_factory=list)  # (anchor, heading, body html)

    def add(self, heading: str, body: str) -> None:
        """Append a section (its anchor made from the heading)."""
        anchor = "".join(c if c.isalnum() else "-" for c in heading.lower()).strip("-")
        while any(a == anchor for a, _, _ in self.sections):
            anchor += "-x"
        self.sections.append((anchor, heading, body))

    def html(self) -> str:
        """The whole page."""
        nav = "".join(f'<a href="#{a}">{escape(h)}</a>' for a, h, _ in self.sections)
        body = "".join(
            f'<section id="{a}" data-section="{escape(h)}"><h2>{escape(h)}</h2>{b}</section>'
            for a, h, b in self.sections
        )
        lead = f'<p class="lead">{escape(self.lead)}</p>' if self.lead else ""
        return (
            '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
            '<meta name="viewport" content="width=device-width, initial-scale=1">'
            f"<title>{escape(self.title)}</title><style>{_STYLE}</style></head><body>"
            f"<header><h1>{escape(self.title)}</h1>{lead}<nav>{nav}</nav></header>{body}"
            f"<script>{_SCRIPT}</script></body></html>\n"
        )
