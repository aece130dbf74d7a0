"""A report chart's legend: one entry a shaded span or named series, laid out
in rows as wide as the chart and drawn below it, in points."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from PySide6.QtCore import QPointF, Qt
from PySide6.QtGui import QColor

from .canvas import Canvas
from .chart_data import Series, Span
from .chart_paths import marker_path
from .styles import LEGEND, fonts

LegendRow = list[tuple[float, str, Series | Span]]
"""A legend row's entries: (left [pt], label, what its sample shows)."""


def legend_entries(series: Sequence[Series], spans: Sequence[Span],
                   span_label: str | None) -> list[tuple[str, Series | Span]]:
    """The legend's entries in order: the spans' (one for all) first, then each
    label of a series with data once."""
    seen: set[str] = set()
    out: list[tuple[str, Series | Span]] = []
    if spans and span_label:
        out.append((span_label, spans[0]))
    for s in series:
        if s.label and s.legend and s.label not in seen and np.size(s.x):
            seen.add(s.label)
            out.append((s.label, s))
    return out


def legend_rows(entries: Sequence[tuple[str, Series | Span]], width: float) -> list[LegendRow]:
    """The entries in rows no wider than ``width`` [pt] (a wider entry has a row
    of its own): 24 pt of sample, the label, 12 pt to the next."""
    f = fonts()
    rows: list[LegendRow] = [[]]
    x = 0.0
    for label, item in entries:
        w = 24.0 + f.width(label, LEGEND) + 12.0
        if rows[-1] and x + w > width:
            rows.append([])
            x = 0.0
        rows[-1].append((x, label, item))
        x += w
    return [r for r in rows if r]


def draw_legend_row(canvas: Canvas, row: LegendRow, y: float) -> None:
    """One row of the legend with its top at ``y`` [pt]."""
    f = fonts()
    painter = canvas.painter
    mid = y + f.line(LEGEND) / 2.0
    for x, label, item in row:
        if isinstance(item, Span):
            canvas.fill(x + 2.0, mid - 4.0, 18.0, 8.0, item.grey)
        else:
            if item.ink is not None:
                painter.setPen(item.ink.pen())
                painter.drawLine(QPointF(x + 1.0, mid), QPointF(x + 21.0, mid))
            if item.marker is not None:
                painter.setPen(item.edge.pen())
                if item.marker in ("cross", "plus"):
                    painter.setBrush(Qt.BrushStyle.NoBrush)
                else:
                    grey = 255 if item.fill is None else item.fill
                    painter.setBrush(QColor(grey, grey, grey))
                painter.drawPath(marker_path(item.marker, min(item.size, 7.0)).translated(
                    x + 11.0, mid))
        canvas.text(x + 24.0, y + f.ascent(LEGEND), label, LEGEND)
