"""A report chart's shapes as painter paths: markers centred on the origin and
lines through data broken at gaps, with long curves thinned to what a point
of paper can show."""

from __future__ import annotations

import math

import numpy as np
from PySide6.QtCore import QPointF, QRectF
from PySide6.QtGui import QPainterPath

from .chart_axes import finite_range
from .chart_data import FloatArray, Marker


def marker_path(kind: Marker, size: float) -> QPainterPath:
    """A marker of ``size`` [pt] centred on the origin."""
    r = size / 2.0
    path = QPainterPath()
    if kind in ("circle", "dot"):
        path.addEllipse(QPointF(0.0, 0.0), r, r)
    elif kind == "square":
        path.addRect(QRectF(-r * 0.85, -r * 0.85, 1.7 * r, 1.7 * r))
    elif kind == "triangle":
        path.moveTo(0.0, -r * 1.1)
        path.lineTo(r, r * 0.75)
        path.lineTo(-r, r * 0.75)
        path.closeSubpath()
    elif kind == "diamond":
        path.moveTo(0.0, -r)
        path.lineTo(r, 0.0)
        path.lineTo(0.0, r)
        path.lineTo(-r, 0.0)
        path.closeSubpath()
    elif kind == "star":
        for k in range(10):
            a = -math.pi / 2 + k * math.pi / 5
            rr = r * 1.25 if k % 2 == 0 else r * 0.5
            pt = QPointF(rr * math.cos(a), rr * math.sin(a))
            if k == 0:
                path.moveTo(pt)
            else:
                path.lineTo(pt)
        path.closeSubpath()
    elif kind == "cross":
        path.moveTo(-r, -r)
        path.lineTo(r, r)
        path.moveTo(-r, r)
        path.lineTo(r, -r)
    elif kind == "plus":
        path.moveTo(-r, 0.0)
        path.lineTo(r, 0.0)
        path.moveTo(0.0, -r)
        path.lineTo(0.0, r)
    return path


def polyline(px: FloatArray, py: FloatArray) -> QPainterPath:
    """A path through the points, broken where a coordinate is NaN."""
    path = QPainterPath()
    finite = np.flatnonzero(np.isfinite(px) & np.isfinite(py))
    if finite.size == 0:
        return path
    cuts = np.flatnonzero(np.diff(finite) > 1)
    starts = np.concatenate(([0], cuts + 1))
    ends = np.concatenate((cuts, [finite.size - 1]))
    for s, e in zip(starts.tolist(), ends.tolist(), strict=True):
        idx = finite[s:e + 1]
        xs, ys = px[idx].tolist(), py[idx].tolist()
        path.moveTo(xs[0], ys[0])
        for a, b in zip(xs[1:], ys[1:], strict=True):
            path.lineTo(a, b)
    return path


def thin(x: FloatArray, y: FloatArray, per_point: float) -> tuple[FloatArray, FloatArray]:
    """Every k-th sample of a long curve so that samples are ``per_point`` apart in x,
    keeping the first and last samples of every finite run (gaps stay exact)."""
    n = x.size
    if n < 3 or per_point <= 0:
        return x, y
    span = finite_range([x])
    if span is None:
        return x, y
    k = int(per_point * n / max(span[1] - span[0], 1e-12))
    if k <= 1:
        return x, y
    finite = np.isfinite(x) & np.isfinite(y)
    keep = np.zeros(n, dtype=bool)
    keep[::k] = True
    edge = np.zeros(n, dtype=bool)
    edge[:-1] |= finite[:-1] & ~finite[1:]
    edge[1:] |= finite[1:] & ~finite[:-1]
    edge[0] = edge[-1] = True
    keep |= edge
    keep |= ~finite  # the gaps themselves
    return x[keep], y[keep]
