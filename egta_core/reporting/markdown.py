"""The Markdown egtakit writes (headings, paragraphs, lists, pipe tables, code, emphasis, links), as HTML.

Enough for the pages ``egta reproduce`` writes (``suite.md``, ``claims.md``, ``teams.md``, ``costs.md``);
not a general Markdown implementation. An image whose file lies beside the page is embedded; a link
to a file of the run is kept as text (the report is one file: it cannot follow it); a web link stays a
link (the page fetches nothing — following it is the reader's choice).
"""

from __future__ import annotations

import re
from pathlib import Path

from egta_core.reporting.page import escape, image

_INLINE = re.compile(r"(`[^`]+`)|(\*\*[^*]+\*\*)|(\[([^\]]+)\]\(([^)]+)\))|(?<![\w*])\*([^*\s][^*]*)\*(?![\w*])")


def inline(text: str) -> str:
    """Code spans, bold, italics and links of one line, escaped."""
    out, last = [], 0
    for match in _INLINE.finditer(text):
        out.append(escape(text[last : match.start()]))
        code, bold, link, label, target, italic = match.group(1, 2, 3, 4, 5, 6)
        if code:
            out.append(f"<code>{escape(code[1:-1])}</code>")
        elif bold:
            out.append(f"<strong>{inline(bold[2:-2])}</strong>")
        elif link:
            if target.startswith(("http://", "https://")):
                out.append(f'<a href="{escape(target)}">{inline(label)}</a>')
            else:
                out.append(inline(label))
        elif italic:
            out.append(f"<em>{inline(italic)}</em>")
        last = match.end()
    out.append(escape(text[last:]))
    return "".join(out)


def _cells(line: str) -> list[str]:
    return [c.strip() for c in line.strip().strip("|").split("|")]


def to_html(text: str, folder: Path | None = None) -> str:
    """HTML of ``text``; images are read from ``folder``."""
    lines = text.splitlines()
    out: list[str] = []
    paragraph: list[str] = []
    i = 0

    def flush() -> None:
        if paragraph:
            out.append(f"<p>{inline(' '.join(paragraph))}</p>")
            paragraph.clear()

    while i < len(lines):
        line = lines[i]
        stripped = line.strip()
        if not stripped:
            flush()
            i += 1
            continue
        if stripped.startswith("```"):
            flush()
            body = []
            i += 1
            while i < len(lines) and not lines[i].strip().startswith("```"):
                body.append(lines[i])
                i += 1
            out.append(f"<pre><code>{escape(chr(10).join(body))}</code></pre>")
            i += 1
            continue
        heading = re.match(r"^(#{1,6})\s+(.*)$", stripped)
        if heading:
            flush()
            level = min(6, len(heading.group(1)) + 2)  # h1 and h2 are the report's own title and sections
            out.append(f"<h{level}>{inline(heading.group(2))}</h{level}>")
            i += 1
            continue
        picture = re.match(r"^!\[([^\]]*)\]\(([^)]+)\)$", stripped)
        if picture:
            flush()
            path = (folder / picture.group(2)) if folder is not None else None
            if path is not None and path.is_file():
                out.append(image(path, picture.group(1), picture.group(1)))
            else:
                out.append(f'<p class="note">(figure {escape(picture.group(2))} is not in the run)</p>')
            i += 1
            continue
        if stripped.startswith("|") and i + 1 < len(lines) and re.match(r"^\|?\s*:?-{2,}", lines[i + 1].strip()):
            flush()
            headers = _cells(stripped)
            i += 2
            rows = []
            while i < len(lines) and lines[i].strip().startswith("|"):
                rows.append(_cells(lines[i]))
                i += 1
            head = "".join(f"<th>{inline(h)}</th>" for h in headers)
            cells = "".join(
                "<tr>"
                + "".join(
                    f'<td class="num">{inline(c)}</td>'
                    if re.fullmatch(r"[-+−]?[\d.,]+%?", c)
                    else f"<td>{inline(c)}</td>"
                    for c in row
                )
                + "</tr>"
                for row in rows
            )
            out.append(f'<table class="sortable"><thead><tr>{head}</tr></thead><tbody>{cells}</tbody></table>')
            continue
        if re.match(r"^[-*]\s+", stripped):
            flush()
            items = []
            while i < len(lines) and re.match(r"^\s*[-*]\s+", lines[i]):
                item = re.sub(r"^\s*[-*]\s+", "", lines[i])
                i += 1
                while i < len(lines) and lines[i].startswith("  ") and not re.match(r"^\s*[-*]\s+", lines[i]):
                    item += " " + lines[i].strip()
                    i += 1
                items.append(f"<li>{inline(item)}</li>")
            out.append(f"<ul>{''.join(items)}</ul>")
            continue
        paragraph.append(stripped)
        i += 1
    flush()
    return "".join(out)
