"""The report's charts: lines and markers as painter paths in black and greys
(told apart by dash pattern and marker, not colour), axes with ticks, a grid
and a legend, laid out in points."""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray
from PySide6.QtCore import QPointF, QRectF, Qt
from PySide6.QtGui import (
    QColor,
    QPainter,
    QPainterPath,
    QPen,
)

from otm.core.files.tables import format_number

from .blocks import Block
from .canvas import GRID, Canvas, Ink
from .styles import CAPTION, FRAME, LEGEND, SMALL, TICK, fonts
from .text import TextLine, parse_runs, wrap

FloatArray = NDArray[np.float64]


# Charts ----------------------------------------------------------------------
LABEL = SMALL.but(bold=True, size=7.5)
"""The markers' labels (template and solution numbers)."""
MARK = SMALL.but(bold=True)
"""The vertical marks' labels (the solutions' numbers over Figs 3–6)."""

Marker = Literal["circle", "square", "triangle", "diamond", "star", "cross", "plus", "dot"]


@dataclass
class Series:
    """Data to plot: a line, markers or both, in data units.

    fill : marker fill grey (None: open, filled white); right : on the right
    axis; texts : labels beside the markers; legend : shown in the legend.
    """

    x: FloatArray
    y: FloatArray
    label: str | None = None
    ink: Ink | None = None
    marker: Marker | None = None
    size: float = 5.0
    fill: int | None = 0
    edge: Ink = field(default_factory=lambda: Ink(0.7))
    right: bool = False
    texts: Sequence[str] = ()
    legend: bool = True
    halo: bool = False


@dataclass(frozen=True)
class Span:
    """A shaded interval of x (e.g. a candidate band)."""

    x0: float
    x1: float
    grey: int = 222


@dataclass(frozen=True)
class Mark:
    """A labelled vertical line at x (e.g. a solution's roll number)."""

    x: float
    label: str


def nice_step(span: float, count: float) -> float:
    """A 1-2-2.5-5 step giving about ``count`` intervals over ``span``."""
    if not math.isfinite(span) or span <= 0:
        return 1.0
    raw = span / max(count, 1.0)
    mag = 10.0 ** math.floor(math.log10(raw))
    for m in (1.0, 2.0, 2.5, 5.0, 10.0):
        if m * mag >= raw * (1 - 1e-9):
            return m * mag
    return 10.0 * mag


def tick_values(lo: float, hi: float, step: float) -> list[float]:
    """Multiples of ``step`` in [lo, hi]."""
    first = math.ceil(lo / step - 1e-9)
    last = math.floor(hi / step + 1e-9)
    return [k * step for k in range(first, last + 1)][:200]


def tick_text(value: float, step: float) -> str:
    """A tick label with as many decimals as the step needs."""
    decimals = 0
    while decimals < 6 and abs(round(step, decimals) - step) > 1e-9 * max(1.0, abs(step)):
        decimals += 1
    return format_number(value, decimals)


def _finite_range(arrays: Iterable[FloatArray]) -> tuple[float, float] | None:
    lo, hi = math.inf, -math.inf
    for a in arrays:
        a = np.asarray(a, dtype=float)
        a = a[np.isfinite(a)]
        if a.size:
            lo, hi = min(lo, float(a.min())), max(hi, float(a.max()))
    return (lo, hi) if lo <= hi else None


def _axis_range(span: tuple[float, float] | None, length: float, pad: float = 0.03,
                spacing: float = 40.0) -> tuple[float, float, float]:
    """An axis range a little wider than ``span`` and its tick step.

    The range is not rounded out to whole ticks: that would leave up to a
    tick's worth of empty plot on each side.
    """
    lo, hi = span if span is not None else (0.0, 1.0)
    if hi - lo < 1e-9 * max(1.0, abs(hi)):
        lo, hi = lo - 1.0, hi + 1.0
    d = hi - lo
    lo, hi = lo - pad * d, hi + pad * d
    return lo, hi, nice_step(hi - lo, length / spacing)


def _fit_step(step: float, lo: float, hi: float, scale: float) -> float:
    """The tick ``step``, made coarser until the x tick labels do not touch
    (``scale`` [pt per data unit])."""
    f = fonts()
    for _ in range(20):
        widest = max((f.width(tick_text(v, step), TICK) for v in tick_values(lo, hi, step)),
                     default=0.0)
        if widest + 8.0 <= step * scale:
            break
        step = nice_step(step * 1.01, 1.0)
    return step


def _marker_path(kind: Marker, size: float) -> QPainterPath:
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
    span = _finite_range([x])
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


class Chart(Block):
    """A plot drawn with painter paths: framed axes, ticks, grid, lines, markers, legend.

    ``height`` is the plot area's height [pt]; with ``equal`` it is the most
    the plot may take, and the ranges widen so that one unit is as long on
    both axes. Labels, ticks and the legend are set in points, never scaled.
    """

    def __init__(self, title: str, xlabel: str, ylabel: str, series: Sequence[Series], *,
                 height: float = 200.0, ylabel_right: str | None = None,
                 spans: Sequence[Span] = (), span_label: str | None = None,
                 marks: Sequence[Mark] = (), equal: bool = False,
                 min_height: float = 60.0, footnote: str | None = None,
                 xrange: tuple[float, float] | None = None,
                 window: tuple[float, float, float, float] | None = None,
                 aspect_note: bool = False, after: float = 10.0) -> None:
        self.title = title
        self.xlabel, self.ylabel, self.ylabel_right = xlabel, ylabel, ylabel_right
        self.series = list(series)
        self.spans, self.span_label = list(spans), span_label
        self.marks = list(marks)
        self.plot_height = height
        self.equal = equal
        self.min_height = min_height
        self.footnote = footnote
        self.xrange = xrange
        self.window = window
        self.aspect_note = aspect_note
        self.after = after
        self._layouts: dict[float, _ChartLayout] = {}

    # Layout
    def _legend_entries(self) -> list[tuple[str, Series | Span]]:
        seen: set[str] = set()
        out: list[tuple[str, Series | Span]] = []
        if self.spans and self.span_label:
            out.append((self.span_label, self.spans[0]))
        for s in self.series:
            if s.label and s.legend and s.label not in seen and np.size(s.x):
                seen.add(s.label)
                out.append((s.label, s))
        return out

    def _legend_rows(self, width: float) -> list[list[tuple[float, str, Series | Span]]]:
        f = fonts()
        rows: list[list[tuple[float, str, Series | Span]]] = [[]]
        x = 0.0
        for label, item in self._legend_entries():
            w = 24.0 + f.width(label, LEGEND) + 12.0
            if rows[-1] and x + w > width:
                rows.append([])
                x = 0.0
            rows[-1].append((x, label, item))
            x += w
        return [r for r in rows if r]

    def layout(self, width: float) -> _ChartLayout:
        """Where everything goes at ``width``."""
        got = self._layouts.get(width)
        if got is None:
            got = _ChartLayout.make(self, width)
            self._layouts[width] = got
        return got

    def height(self, width: float) -> float:
        return self.layout(width).total + self.after

    def draw(self, canvas: Canvas, x: float, y: float, width: float) -> None:
        self.layout(width).draw(self, canvas, x, y)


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


@dataclass
class _ChartLayout:
    """The measured geometry of a chart (points, relative to its top left)."""

    plot: QRectF
    x0: float
    x1: float
    xstep: float
    y0: float
    y1: float
    ystep: float
    r0: float
    r1: float
    rstep: float
    legend: list[list[tuple[float, str, Series | Span]]]
    title_lines: list[TextLine]
    foot_lines: list[TextLine]
    total: float
    width: float

    @staticmethod
    def make(chart: Chart, width: float) -> _ChartLayout:
        f = fonts()
        title_lines = wrap(parse_runs(chart.title, CAPTION), width)
        title_h = sum(ln.height for ln in title_lines) + 3.0
        left_series = [s for s in chart.series if not s.right]
        right_series = [s for s in chart.series if s.right]
        xspan = chart.xrange or _finite_range([s.x for s in chart.series])
        yspan = _finite_range([s.y for s in left_series])
        rspan = _finite_range([s.y for s in right_series])

        def labels_width(lo: float, hi: float, step: float) -> float:
            return max((f.width(tick_text(v, step), TICK) for v in tick_values(lo, hi, step)),
                       default=0.0)

        label_line = f.line(FRAME)
        right_w = 8.0
        ph = chart.plot_height
        y0, y1, ystep = _axis_range(yspan, ph)
        r0 = r1 = 0.0
        rstep = 1.0
        if right_series:
            r0, r1, rstep = _axis_range(rspan, ph)
            right_w = labels_width(r0, r1, rstep) + 5.0 + label_line + 4.0
        left_w = labels_width(y0, y1, ystep) + 5.0 + label_line + 4.0
        pw = width - left_w - right_w
        x0, x1, xstep = _axis_range(xspan, pw, pad=0.0 if chart.xrange else 0.03)
        if chart.xrange:
            x0, x1 = chart.xrange
        xstep = _fit_step(xstep, x0, x1, pw / (x1 - x0))
        if chart.equal:
            (x0, x1, xstep, y0, y1, ystep, ph, left_w, pw) = _ChartLayout._equal(
                chart, xspan, yspan, width, left_w, right_w, labels_width)
        legend = chart._legend_rows(width)
        footnote = chart.footnote
        if chart.aspect_note and x1 > x0 and y1 > y0:
            ratio = (ph / (y1 - y0)) / (pw / (x1 - x0))
            footnote = (f"Heights are drawn {format_number(ratio, 1)} times the scale of "
                        "horizontal distances." if abs(ratio - 1.0) > 0.05 else
                        "Heights and distances are drawn at one scale.")
        foot_lines = wrap(parse_runs(footnote, SMALL), width) if footnote else []
        below = (4.0 + f.line(TICK) + 2.0 + label_line + 2.0
                 + len(legend) * (f.line(LEGEND) + 1.0)
                 + sum(ln.height for ln in foot_lines) + (2.0 if foot_lines else 0.0))
        plot = QRectF(left_w, title_h, pw, ph)
        return _ChartLayout(plot, x0, x1, xstep, y0, y1, ystep, r0, r1, rstep, legend,
                            title_lines, foot_lines, title_h + ph + below, width)

    @staticmethod
    def _equal(chart: Chart, xspan: tuple[float, float] | None,
               yspan: tuple[float, float] | None, width: float, left_w: float,
               right_w: float, labels_width: Callable[[float, float, float], float],
               ) -> tuple[float, float, float, float, float, float, float, float, float]:
        if chart.window is not None:
            wx0, wx1, wy0, wy1 = chart.window
            xs, ys = (wx0, wx1), (wy0, wy1)
        else:
            xs = xspan or (0.0, 1.0)
            ys = yspan or (0.0, 1.0)
            dx = max(xs[1] - xs[0], 1e-9)
            dy = max(ys[1] - ys[0], 1e-9)
            d = max(dx, dy)
            xs = (xs[0] - 0.05 * max(dx, 0.02 * d), xs[1] + 0.05 * max(dx, 0.02 * d))
            ys = (ys[0] - 0.08 * max(dy, 0.02 * d), ys[1] + 0.08 * max(dy, 0.02 * d))
        for _ in range(3):
            pw = width - left_w - right_w
            scale = min(pw / (xs[1] - xs[0]), chart.plot_height / (ys[1] - ys[0]))
            ph = max(min((ys[1] - ys[0]) * scale, chart.plot_height), chart.min_height)
            cx, cy = (xs[0] + xs[1]) / 2.0, (ys[0] + ys[1]) / 2.0
            hx, hy = pw / scale / 2.0, ph / scale / 2.0
            x0, x1, y0, y1 = cx - hx, cx + hx, cy - hy, cy + hy
            step = _fit_step(nice_step(48.0 / scale, 1.0), x0, x1, scale)  # a tick per ~48 pt
            new_left = labels_width(y0, y1, step) + 5.0 + fonts().line(FRAME) + 4.0
            if abs(new_left - left_w) < 0.5:
                break
            left_w = new_left
        return x0, x1, step, y0, y1, step, ph, left_w, pw

    # Mapping
    def px(self, x: FloatArray | float) -> Any:
        """Data x to page x (relative)."""
        p = self.plot
        return p.left() + (np.asarray(x, dtype=float) - self.x0) / (self.x1 - self.x0) * p.width()

    def py(self, y: FloatArray | float, right: bool = False) -> Any:
        """Data y to page y (relative)."""
        p = self.plot
        lo, hi = (self.r0, self.r1) if right else (self.y0, self.y1)
        return p.top() + (hi - np.asarray(y, dtype=float)) / (hi - lo) * p.height()

    # Drawing
    def draw(self, chart: Chart, canvas: Canvas, ox: float, oy: float) -> None:
        f = fonts()
        painter = canvas.painter
        painter.save()
        painter.translate(ox, oy)
        canvas.lines(self.title_lines, 0.0, 0.0)
        plot = self.plot
        for span in chart.spans:
            a, b = float(self.px(span.x0)), float(self.px(span.x1))
            a, b = max(min(a, b), plot.left()), min(max(a, b), plot.right())
            if b > a:
                canvas.fill(a, plot.top(), b - a, plot.height(), span.grey)
        xt = tick_values(self.x0, self.x1, self.xstep)
        yt = tick_values(self.y0, self.y1, self.ystep)
        for v in xt:
            canvas.line(float(self.px(v)), plot.top(), float(self.px(v)), plot.bottom(), GRID)
        for v in yt:
            canvas.line(plot.left(), float(self.py(v)), plot.right(), float(self.py(v)), GRID)
        painter.save()
        painter.setClipRect(plot)
        painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
        for mark in chart.marks:
            mx = float(self.px(mark.x))
            canvas.line(mx, plot.top(), mx, plot.bottom(), Ink(0.6, (1.5, 1.5), grey=90))
        for s in chart.series:
            if s.ink is not None:
                sx, sy = thin(np.asarray(s.x, float), np.asarray(s.y, float),
                              (self.x1 - self.x0) / plot.width() / 3.0)
                painter.setPen(s.ink.pen())
                painter.setBrush(Qt.BrushStyle.NoBrush)
                painter.drawPath(polyline(self.px(sx), self.py(sy, s.right)))
        painter.setClipRect(plot.adjusted(-6.0, -6.0, 6.0, 6.0))  # whole markers at the edge
        for s in chart.series:
            if s.marker is not None:
                self._markers(canvas, s)
        # The labels last, over every marker, each where it has room.
        for x, baseline, text in self.mark_places(chart):
            canvas.text(x, baseline, text, MARK)
        for x, baseline, text in self.label_places(chart):
            canvas.text(x, baseline, text, LABEL)
        painter.setClipRect(plot)
        painter.restore()
        canvas.line(plot.left(), plot.top(), plot.right(), plot.top(), Ink(0.6))
        canvas.line(plot.left(), plot.bottom(), plot.right(), plot.bottom(), Ink(0.6))
        canvas.line(plot.left(), plot.top(), plot.left(), plot.bottom(), Ink(0.6))
        canvas.line(plot.right(), plot.top(), plot.right(), plot.bottom(), Ink(0.6))
        tick_base = plot.bottom() + 3.0 + f.ascent(TICK)
        for v in xt:
            tx = float(self.px(v))
            canvas.line(tx, plot.bottom(), tx, plot.bottom() + 2.5, Ink(0.6))
            canvas.text(tx, tick_base, tick_text(v, self.xstep), TICK, "center")
        for v in yt:
            ty = float(self.py(v))
            canvas.line(plot.left() - 2.5, ty, plot.left(), ty, Ink(0.6))
            canvas.text(plot.left() - 4.0, ty + f.ascent(TICK) * 0.35,
                        tick_text(v, self.ystep), TICK, "right")
        label_w = max((f.width(tick_text(v, self.ystep), TICK) for v in yt), default=0.0)
        canvas.text_up(plot.left() - 5.0 - label_w - 3.0, plot.center().y(), chart.ylabel,
                       FRAME)
        if chart.ylabel_right:
            rt = tick_values(self.r0, self.r1, self.rstep)
            for v in rt:
                ty = float(self.py(v, right=True))
                canvas.line(plot.right(), ty, plot.right() + 2.5, ty, Ink(0.6))
                canvas.text(plot.right() + 4.0, ty + f.ascent(TICK) * 0.35,
                            tick_text(v, self.rstep), TICK)
            rw = max((f.width(tick_text(v, self.rstep), TICK) for v in rt), default=0.0)
            canvas.text_up(plot.right() + 5.0 + rw + 3.0 + f.ascent(FRAME), plot.center().y(),
                           chart.ylabel_right, FRAME)
        y = plot.bottom() + 4.0 + f.line(TICK) + 2.0
        canvas.text(plot.center().x(), y + f.ascent(FRAME), chart.xlabel, FRAME, "center")
        y += f.line(FRAME) + 2.0
        for row in self.legend:
            self._legend_row(canvas, row, y)
            y += f.line(LEGEND) + 1.0
        if self.foot_lines:
            canvas.lines(self.foot_lines, 0.0, y + 2.0)
        painter.restore()

    def _marker_rects(self, chart: Chart) -> list[QRectF]:
        """Every marker's square on the page [pt]."""
        rects: list[QRectF] = []
        for s in chart.series:
            if s.marker is None:
                continue
            px = np.atleast_1d(self.px(s.x)).astype(float)
            py = np.atleast_1d(self.py(s.y, s.right)).astype(float)
            r = s.size * 0.5
            rects += [QRectF(a - r, b - r, 2 * r, 2 * r)
                      for a, b in zip(px.tolist(), py.tolist(), strict=True)
                      if math.isfinite(a) and math.isfinite(b)]
        return rects

    def mark_places(self, chart: Chart) -> list[tuple[float, float, str]]:
        """Where the vertical marks' labels go: (left, baseline, text) on the
        page, at the top of the plot right of the line, else left of it, else
        lower down, wherever no marker and no other mark's label is."""
        f = fonts()
        height = f.ascent(MARK)
        markers = self._marker_rects(chart)
        plot = self.plot
        placed: list[QRectF] = []
        out: list[tuple[float, float, str]] = []
        for mark in chart.marks:
            if not mark.label:
                continue
            mx = float(self.px(mark.x))
            w = f.width(mark.label, MARK)
            tops = [plot.top() + 1.0 + k * (height + 2.0) for k in range(8)]
            spots = [(left, top) for top in tops for left in (mx + 2.0, mx - 2.0 - w)]
            for left, top in [*spots, (mx + 2.0, plot.top() + 1.0)]:
                rect = QRectF(left, top, w, height)
                if not plot.contains(rect):
                    continue
                grown = rect.adjusted(-0.8, -0.8, 0.8, 0.8)
                if any(grown.intersects(o) for o in (*placed, *markers)):
                    continue
                break
            placed.append(rect)
            out.append((rect.left(), rect.top() + height, mark.label))
        return out

    def label_places(self, chart: Chart) -> list[tuple[float, float, str]]:
        """Where the markers' labels go: (left, baseline, text) on the page.

        Each label tries the places beside its marker (upper right, upper
        left, lower right, lower left, above, below) and takes the first that
        overlaps no marker, no line and no label placed before it; a label
        with no such place is left out. Series with fewer labels go first (a
        solution's number before the template numbers).
        """
        f = fonts()
        height = f.ascent(LABEL)
        markers = self._marker_rects(chart)
        points: list[tuple[Any, Any]] = []
        for s in chart.series:
            px = np.atleast_1d(self.px(s.x)).astype(float)
            py = np.atleast_1d(self.py(s.y, s.right)).astype(float)
            if s.ink is not None and px.size > 1:
                points.append(_dense(px, py))
        placed: list[QRectF] = []
        out: list[tuple[float, float, str]] = []
        labelled = sorted((s for s in chart.series if s.marker is not None and s.texts),
                          key=lambda s: len(s.texts))
        for s in labelled:
            px = np.atleast_1d(self.px(s.x)).astype(float).tolist()
            py = np.atleast_1d(self.py(s.y, s.right)).astype(float).tolist()
            d = s.size * 0.6 + 1.0
            for a, b, text in zip(px, py, s.texts, strict=False):
                if not text or not (math.isfinite(a) and math.isfinite(b)):
                    continue
                w = f.width(text, LABEL)
                for left, top in ((a + d, b - d - height), (a - d - w, b - d - height),
                                  (a + d, b + d), (a - d - w, b + d),
                                  (a - w / 2, b - d - height - 1.0), (a - w / 2, b + d + 1.0)):
                    rect = QRectF(left, top, w, height)
                    if not self.plot.adjusted(-4.0, -4.0, 4.0, 4.0).contains(rect):
                        continue
                    grown = rect.adjusted(-0.8, -0.8, 0.8, 0.8)
                    if any(grown.intersects(o) for o in (*placed, *markers)):
                        continue
                    if any(bool(np.any((lx >= grown.left()) & (lx <= grown.right())
                                       & (ly >= grown.top()) & (ly <= grown.bottom())))
                           for lx, ly in points):
                        continue
                    placed.append(rect)
                    out.append((left, top + height, text))
                    break
        return out

    def _markers(self, canvas: Canvas, s: Series) -> None:
        assert s.marker is not None
        painter = canvas.painter
        px, py = self.px(s.x), self.py(s.y, s.right)
        shape = _marker_path(s.marker, s.size)
        painter.setPen(s.edge.pen())
        if s.marker in ("cross", "plus") or (s.fill is None and s.marker == "dot"):
            painter.setBrush(Qt.BrushStyle.NoBrush)
        else:
            grey = 255 if s.fill is None else s.fill
            painter.setBrush(QColor(grey, grey, grey))
        halo = QPen(QColor(255, 255, 255))
        halo.setWidthF(2.2)
        halo.setJoinStyle(Qt.PenJoinStyle.RoundJoin)
        for a, b in zip(np.atleast_1d(px).tolist(), np.atleast_1d(py).tolist(), strict=True):
            if not (math.isfinite(a) and math.isfinite(b)):
                continue
            if s.halo:
                pen = painter.pen()
                painter.setPen(halo)
                painter.drawPath(shape.translated(a, b))
                painter.setPen(pen)
            painter.drawPath(shape.translated(a, b))

    def _legend_row(self, canvas: Canvas, row: list[tuple[float, str, Series | Span]],
                    y: float) -> None:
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
                    painter.drawPath(_marker_path(item.marker, min(item.size, 7.0)).translated(
                        x + 11.0, mid))
            canvas.text(x + 24.0, y + f.ascent(LEGEND), label, LEGEND)


