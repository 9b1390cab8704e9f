"""Inline SVG figures for reports: line charts, heatmaps and graphs, drawn without any library.

Every figure labels its axes (with units where the data has them), uses colour-blind-safe colours
(Okabe & Ito for lines, a cividis-like ramp for heatmaps) and carries ``<title>`` elements, so a
hover shows a cell's or a point's value in any browser.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from egta_core.reporting.page import PALETTE, escape

#: A cividis-like ramp (dark blue to yellow), perceptually ordered and readable with colour-blindness.
_RAMP = ((0, 32, 77), (49, 68, 107), (102, 105, 112), (149, 143, 120), (203, 186, 105), (255, 234, 70))
MISSING = "#ffffff"


def ramp(t: float) -> str:
    """The ramp's colour at ``t`` in [0, 1] (as ``#rrggbb``)."""
    t = min(max(float(t), 0.0), 1.0) * (len(_RAMP) - 1)
    i = min(int(t), len(_RAMP) - 2)
    f = t - i
    rgb = [round(a + (b - a) * f) for a, b in zip(_RAMP[i], _RAMP[i + 1], strict=True)]
    return "#{:02x}{:02x}{:02x}".format(*rgb)


def _ink(t: float) -> str:
    return "#ffffff" if t < 0.55 else "#1a1a1a"


def _ticks(low: float, high: float, count: int = 5, *, integer: bool = False) -> list[float]:
    if not (math.isfinite(low) and math.isfinite(high)) or high <= low:
        return [low]
    step = 10 ** math.floor(math.log10((high - low) / count))
    if integer:
        step = max(step, 1)
    for factor in (1, 2, 5, 10):
        if (high - low) / (step * factor) <= count:
            step *= factor
            break
    first = math.ceil(low / step) * step
    return [first + k * step for k in range(int((high - first) / step + 1e-9) + 1)]


def _label(value: float) -> str:
    return f"{value:.3g}"


def line_chart(
    series: Sequence[tuple[str, Sequence[float], Sequence[float]]],
    *,
    x_label: str,
    y_label: str,
    log_y: bool = False,
    width: int = 640,
    height: int = 320,
) -> str:
    """Lines (name, xs, ys) on shared axes; with ``log_y`` non-positive values sit on the axis' floor."""
    left, right, top, bottom = 72, 16, 16, 48
    xs = [x for _, sx, _ in series for x in sx]
    ys = [y for _, _, sy in series for y in sy if math.isfinite(y) and (y > 0 or not log_y)]
    if not xs or not ys:
        return '<p class="note">(nothing to plot)</p>'
    x0, x1 = min(xs), max(xs)
    if x1 == x0:
        x1 = x0 + 1
    if log_y:
        y0, y1 = float(math.floor(math.log10(min(ys)))), float(math.ceil(math.log10(max(ys))))
        if y1 == y0:
            y1 = y0 + 1
    else:
        y0, y1 = min(0.0, min(ys)), max(ys)
        if y1 == y0:
            y1 = y0 + 1

    def px(x: float) -> float:
        return left + (x - x0) / (x1 - x0) * (width - left - right)

    def py(y: float) -> float:
        v = (math.log10(y) if y > 0 else y0) if log_y else y
        return top + (1 - (v - y0) / (y1 - y0)) * (height - top - bottom)

    parts = [
        f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {width} {height}" width="{width}" height="{height}" '
        f'role="img" aria-label="{escape(y_label)} against {escape(x_label)}" font-family="system-ui, sans-serif" '
        'font-size="12">'
    ]
    if log_y:
        every = max(1, math.ceil((y1 - y0) / 6))  # at most about seven decades labelled
        yticks = [10.0**k for k in range(int(y0), int(y1) + 1, every)]
    else:
        yticks = _ticks(y0, y1)
    for t in yticks:
        y = py(t)
        parts.append(f'<line x1="{left}" x2="{width - right}" y1="{y:.1f}" y2="{y:.1f}" stroke="#e6e6e6"/>')
        text = f"1e{round(math.log10(t))}" if log_y else _label(t)
        parts.append(f'<text x="{left - 6}" y="{y + 4:.1f}" text-anchor="end">{text}</text>')
    for t in _ticks(x0, x1, integer=all(float(x).is_integer() for x in xs)):
        x = px(t)
        parts.append(
            f'<line x1="{x:.1f}" x2="{x:.1f}" y1="{height - bottom}" y2="{height - bottom + 4}" stroke="#333"/>'
        )
        parts.append(f'<text x="{x:.1f}" y="{height - bottom + 18}" text-anchor="middle">{_label(t)}</text>')
    parts.append(
        f'<line x1="{left}" x2="{width - right}" y1="{height - bottom}" y2="{height - bottom}" stroke="#333"/>'
        f'<line x1="{left}" x2="{left}" y1="{top}" y2="{height - bottom}" stroke="#333"/>'
        f'<text x="{(left + width - right) / 2:.1f}" y="{height - 8}" text-anchor="middle">{escape(x_label)}</text>'
        f'<text transform="translate(16 {(top + height - bottom) / 2:.1f}) rotate(-90)" text-anchor="middle">'
        f"{escape(y_label)}</text>"
    )
    for k, (name, sx, sy) in enumerate(series):
        colour = PALETTE[k % len(PALETTE)]
        points = [(px(x), py(y)) for x, y in zip(sx, sy, strict=True) if math.isfinite(y)]
        if len(points) > 1:
            path = " ".join(f"{x:.1f},{y:.1f}" for x, y in points)
            parts.append(f'<polyline points="{path}" fill="none" stroke="{colour}" stroke-width="2"/>')
        for (x, y), xv, yv in zip(points, sx, sy, strict=False):
            parts.append(
                f'<circle cx="{x:.1f}" cy="{y:.1f}" r="3" fill="{colour}"><title>{escape(name)}: '
                f"{escape(x_label)} {_label(xv)}, {escape(y_label)} {yv:.4g}</title></circle>"
            )
        if len(series) > 1:
            ly = top + 14 + 16 * k
            parts.append(
                f'<rect x="{width - right - 150}" y="{ly - 9}" width="12" height="12" fill="{colour}"/>'
                f'<text x="{width - right - 133}" y="{ly + 1}">{escape(name)}</text>'
            )
    parts.append("</svg>")
    return "".join(parts)


def heatmap(
    values: Sequence[Sequence[float]],
    rows: Sequence[str],
    columns: Sequence[str],
    *,
    row_label: str,
    column_label: str,
    value_label: str,
    cell: int = 0,
) -> str:
    """A matrix of values coloured on the ramp (NaN: a missing cell, white with a cross), hover for values."""
    finite = [v for r in values for v in r if math.isfinite(v)]
    low, high = (min(finite), max(finite)) if finite else (0.0, 1.0)
    span = high - low or 1.0
    n_rows, n_cols = len(rows), len(columns)
    size = cell or max(6, min(44, 560 // max(n_rows, n_cols, 1)))
    labels = size >= 16
    left = 12 + (min(max((len(r) for r in rows), default=1), 18) * 7 if labels else 0) + 24
    top = 12 + (min(max((len(c) for c in columns), default=1), 18) * 7 if labels else 0) + 24
    width, height = left + n_cols * size + 110, top + n_rows * size + 16
    parts = [
        f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {width} {height}" width="{width}" height="{height}" '
        f'role="img" aria-label="{escape(value_label)} heatmap" font-family="system-ui, sans-serif" font-size="11">'
    ]
    for i, row in enumerate(values):
        for j, v in enumerate(row):
            x, y = left + j * size, top + i * size
            where = f"{escape(row_label)} {escape(rows[i])}, {escape(column_label)} {escape(columns[j])}"
            if not math.isfinite(v):
                parts.append(
                    f'<g><rect x="{x}" y="{y}" width="{size}" height="{size}" fill="{MISSING}" stroke="#999"/>'
                    f'<path d="M{x} {y}L{x + size} {y + size}M{x + size} {y}L{x} {y + size}" stroke="#999"/>'
                    f"<title>{where}: missing</title></g>"
                )
                continue
            t = (v - low) / span
            text = (
                f'<text x="{x + size / 2:.1f}" y="{y + size / 2 + 4:.1f}" text-anchor="middle" fill="{_ink(t)}">'
                f"{v:.3g}</text>"
                if size >= 40
                else ""
            )
            parts.append(
                f'<g><rect x="{x}" y="{y}" width="{size}" height="{size}" fill="{ramp(t)}"/>{text}'
                f"<title>{where}: {escape(value_label)} {v:.6g}</title></g>"
            )
    if labels:
        for i, name in enumerate(rows):
            parts.append(
                f'<text x="{left - 4}" y="{top + i * size + size / 2 + 4:.1f}" text-anchor="end">'
                f"{escape(name[:18])}</text>"
            )
        for j, name in enumerate(columns):
            centre = left + j * size + size / 2 + 4
            parts.append(f'<text transform="translate({centre:.1f} {top - 4}) rotate(-60)">{escape(name[:18])}</text>')
    parts.append(
        f'<text x="{left + n_cols * size / 2:.1f}" y="12" text-anchor="middle" font-weight="600">'
        f"{escape(column_label)}</text>"
        f'<text transform="translate(12 {top + n_rows * size / 2:.1f}) rotate(-90)" text-anchor="middle" '
        f'font-weight="600">{escape(row_label)}</text>'
    )
    bar_x, bar_h = left + n_cols * size + 24, max(80, min(240, n_rows * size))
    for k in range(32):
        t = 1 - k / 31
        parts.append(
            f'<rect x="{bar_x}" y="{top + k * bar_h / 32:.1f}" width="14" height="{bar_h / 32 + 0.5:.1f}" '
            f'fill="{ramp(t)}"/>'
        )
    parts.append(
        f'<text x="{bar_x + 20}" y="{top + 10}">{high:.3g}</text>'
        f'<text x="{bar_x + 20}" y="{top + bar_h}">{low:.3g}</text>'
        f'<text x="{bar_x}" y="{top + bar_h + 14}">{escape(value_label)}</text>'
    )
    parts.append("</svg>")
    return "".join(parts)


def graph(
    positions: Sequence[tuple[float, float]],
    labels: Sequence[str],
    edges: Sequence[tuple[int, int]],
    highlighted: set[int],
    *,
    width: int = 640,
    height: int = 480,
) -> str:
    """Nodes at ``positions`` (in [0, 1]^2) with arrows for ``edges``; ``highlighted`` nodes filled orange."""
    margin = 40

    def place(p: tuple[float, float]) -> tuple[float, float]:
        return margin + p[0] * (width - 2 * margin), margin + p[1] * (height - 2 * margin)

    radius = max(4.0, min(14.0, 220.0 / max(1, len(positions)) ** 0.5))
    parts = [
        f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {width} {height}" width="{width}" height="{height}" '
        'role="img" aria-label="response graph" font-family="system-ui, sans-serif" font-size="10">'
        '<defs><marker id="arrow" viewBox="0 0 10 10" refX="9" refY="5" markerWidth="6" markerHeight="6" '
        'orient="auto-start-reverse"><path d="M0 0L10 5L0 10z" fill="#666"/></marker></defs>'
    ]
    points = [place(p) for p in positions]
    for a, b in edges:
        (x0, y0), (x1, y1) = points[a], points[b]
        length = math.hypot(x1 - x0, y1 - y0) or 1.0
        ux, uy = (x1 - x0) / length, (y1 - y0) / length
        bend = 0.12 * length
        cx, cy = (x0 + x1) / 2 - uy * bend, (y0 + y1) / 2 + ux * bend
        sx, sy = x0 + ux * radius, y0 + uy * radius
        ex, ey = x1 - ux * (radius + 2), y1 - uy * (radius + 2)
        parts.append(
            f'<path d="M{sx:.1f} {sy:.1f}Q{cx:.1f} {cy:.1f} {ex:.1f} {ey:.1f}" fill="none" stroke="#888" '
            f'stroke-width="1" marker-end="url(#arrow)"><title>{escape(labels[a])} to {escape(labels[b])}</title>'
            "</path>"
        )
    for k, (x, y) in enumerate(points):
        fill = PALETTE[1] if k in highlighted else "#ffffff"
        parts.append(
            f'<g><circle cx="{x:.1f}" cy="{y:.1f}" r="{radius:.1f}" fill="{fill}" stroke="{PALETTE[0]}" '
            f'stroke-width="1.5"/><title>{escape(labels[k])}{" (sink)" if k in highlighted else ""}</title></g>'
        )
        if radius >= 9:
            parts.append(f'<text x="{x:.1f}" y="{y - radius - 3:.1f}" text-anchor="middle">{escape(labels[k])}</text>')
    parts.append("</svg>")
    return "".join(parts)
