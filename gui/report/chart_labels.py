"""Placing a report chart's labels without overlap: the markers' numbers and
the vertical marks' labels each go to the first place beside their marker or
line with room for them (no marker, line or earlier label under them), and a
number with no such place is left out, in points."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from PySide6.QtCore import QRectF

from .chart_data import FloatArray, Mark, Series
from .chart_layout import ChartLayout
from .styles import SMALL, fonts

LABEL = SMALL.but(bold=True, size=7.5)
"""The markers' labels (template and solution numbers)."""
MARK = SMALL.but(bold=True)
"""The vertical marks' labels (the solutions' numbers over Figs 3–6)."""

Place = tuple[float, float, str]
"""Where a label goes: (left, baseline, text) on the page [pt]."""


def _dense(x: FloatArray, y: FloatArray, step: float = 1.5) -> tuple[FloatArray, FloatArray]:
    """Points along the polyline (x, y) [pt] no more than ``step`` apart (NaN
    breaks it), so that a rectangle the line crosses holds one of them."""
    ok = np.isfinite(x) & np.isfinite(y)
    x0, y0, x1, y1 = x[:-1], y[:-1], x[1:], y[1:]
    both = ok[:-1] & ok[1:]
    length = np.nan_to_num(np.hypot(x1 - x0, y1 - y0))
    n = np.where(both, np.ceil(length / step).astype(int) + 1, 0)
    if n.sum() == 0:
        return x[ok], y[ok]
    seg = np.repeat(np.arange(n.size), n)
    first = np.repeat(np.cumsum(n) - n, n)  # each point's segment starts here
    t = (np.arange(seg.size) - first) / np.repeat(np.maximum(n - 1, 1), n)
    return x0[seg] + t * (x1 - x0)[seg], y0[seg] + t * (y1 - y0)[seg]


def _clear(rect: QRectF, room: QRectF, taken: Sequence[QRectF]) -> QRectF | None:
    """``rect`` grown by 0.8 pt if it lies in ``room`` and the grown rectangle
    meets nothing ``taken``; else None."""
    if not room.contains(rect):
        return None
    grown = rect.adjusted(-0.8, -0.8, 0.8, 0.8)
    if any(grown.intersects(o) for o in taken):
        return None
    return grown


def marker_rects(layout: ChartLayout, series: Sequence[Series]) -> list[QRectF]:
    """Every marker's square on the page [pt]."""
    rects: list[QRectF] = []
    for s in series:
        if s.marker is None:
            continue
        px, py = layout.points(s)
        r = s.size * 0.5
        rects += [QRectF(a - r, b - r, 2 * r, 2 * r)
                  for a, b in zip(px.tolist(), py.tolist(), strict=True)
                  if math.isfinite(a) and math.isfinite(b)]
    return rects


def mark_places(layout: ChartLayout, marks: Sequence[Mark],
                series: Sequence[Series]) -> list[Place]:
    """Where the vertical marks' labels go: (left, baseline, text) on the
    page, at the top of the plot right of the line, else left of it, else
    lower down, wherever no marker and no other mark's label is."""
    f = fonts()
    height = f.ascent(MARK)
    markers = marker_rects(layout, series)
    plot = layout.plot
    placed: list[QRectF] = []
    out: list[Place] = []
    for mark in marks:
        if not mark.label:
            continue
        mx = float(layout.px(mark.x))
        w = f.width(mark.label, MARK)
        tops = [plot.top() + 1.0 + k * (height + 2.0) for k in range(8)]
        spots = [(left, top) for top in tops for left in (mx + 2.0, mx - 2.0 - w)]
        for left, top in [*spots, (mx + 2.0, plot.top() + 1.0)]:
            rect = QRectF(left, top, w, height)
            if _clear(rect, plot, (*placed, *markers)) is not None:
                break
        placed.append(rect)
        out.append((rect.left(), rect.top() + height, mark.label))
    return out


def label_places(layout: ChartLayout, series: Sequence[Series]) -> list[Place]:
    """Where the markers' labels go: (left, baseline, text) on the page.

    Each label tries the places beside its marker (upper right, upper
    left, lower right, lower left, above, below) and takes the first that
    overlaps no marker, no line and no label placed before it; a label
    with no such place is left out. Series with fewer labels go first (a
    solution's number before the template numbers).
    """
    f = fonts()
    height = f.ascent(LABEL)
    markers = marker_rects(layout, series)
    points: list[tuple[Any, Any]] = []
    for s in series:
        px, py = layout.points(s)
        if s.ink is not None and px.size > 1:
            points.append(_dense(px, py))
    placed: list[QRectF] = []
    out: list[Place] = []
    labelled = sorted((s for s in series if s.marker is not None and s.texts),
                      key=lambda s: len(s.texts))
    room = layout.plot.adjusted(-4.0, -4.0, 4.0, 4.0)
    for s in labelled:
        pxs, pys = layout.points(s)
        d = s.size * 0.6 + 1.0
        for a, b, text in zip(pxs.tolist(), pys.tolist(), s.texts, strict=False):
            if not text or not (math.isfinite(a) and math.isfinite(b)):
                continue
            w = f.width(text, LABEL)
            for left, top in ((a + d, b - d - height), (a - d - w, b - d - height),
                              (a + d, b + d), (a - d - w, b + d),
                              (a - w / 2, b - d - height - 1.0), (a - w / 2, b + d + 1.0)):
                rect = QRectF(left, top, w, height)
                grown = _clear(rect, room, (*placed, *markers))
                if grown is None:
                    continue
                if any(bool(np.any((lx >= grown.left()) & (lx <= grown.right())
                                   & (ly >= grown.top()) & (ly <= grown.bottom())))
                       for lx, ly in points):
                    continue
                placed.append(rect)
                out.append((left, top + height, text))
                break
    return out
