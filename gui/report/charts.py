"""Drawing the report's charts: the :class:`Chart` block and how it paints its
layout, lines and markers as painter paths in black and greys (told apart by
dash pattern and marker, not colour), axes with ticks, a grid and a legend, in
points.

The parts: :mod:`.chart_data` (series, spans, marks), :mod:`.chart_axes`
(ranges and ticks), :mod:`.chart_paths` (marker shapes, lines),
:mod:`.chart_legend`, :mod:`.chart_layout` (the measured geometry) and
:mod:`.chart_labels` (placing labels without overlap)."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from PySide6.QtCore import Qt
from PySide6.QtGui import QColor, QPainter, QPen

from .blocks import Block
from .canvas import GRID, Canvas, Ink
from .chart_axes import tick_labels_width, tick_text, tick_values
from .chart_data import Mark, Series, Span
from .chart_labels import LABEL, MARK, label_places, mark_places
from .chart_layout import ChartLayout
from .chart_legend import draw_legend_row
from .chart_paths import marker_path, polyline, thin
from .styles import FRAME, LEGEND, TICK, fonts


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
        self._layouts: dict[float, ChartLayout] = {}

    def layout(self, width: float) -> ChartLayout:
        """Where everything goes at ``width``."""
        got = self._layouts.get(width)
        if got is None:
            got = ChartLayout.make(self, width)
            self._layouts[width] = got
        return got

    def height(self, width: float) -> float:
        return self.layout(width).total + self.after

    def draw(self, canvas: Canvas, x: float, y: float, width: float) -> None:
        layout = self.layout(width)
        painter = canvas.painter
        painter.save()
        painter.translate(x, y)
        canvas.lines(layout.title_lines, 0.0, 0.0)
        _draw_plot(self, layout, canvas)
        _draw_axes(self, layout, canvas)
        painter.restore()


def _draw_plot(chart: Chart, layout: ChartLayout, canvas: Canvas) -> None:
    """What is inside the plot area: spans, grid, marks, lines, markers, labels."""
    painter = canvas.painter
    plot = layout.plot
    for span in chart.spans:
        a, b = float(layout.px(span.x0)), float(layout.px(span.x1))
        a, b = max(min(a, b), plot.left()), min(max(a, b), plot.right())
        if b > a:
            canvas.fill(a, plot.top(), b - a, plot.height(), span.grey)
    for v in tick_values(layout.x0, layout.x1, layout.xstep):
        canvas.line(float(layout.px(v)), plot.top(), float(layout.px(v)), plot.bottom(), GRID)
    for v in tick_values(layout.y0, layout.y1, layout.ystep):
        canvas.line(plot.left(), float(layout.py(v)), plot.right(), float(layout.py(v)), GRID)
    painter.save()
    painter.setClipRect(plot)
    painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
    for mark in chart.marks:
        mx = float(layout.px(mark.x))
        canvas.line(mx, plot.top(), mx, plot.bottom(), Ink(0.6, (1.5, 1.5), grey=90))
    for s in chart.series:
        if s.ink is not None:
            sx, sy = thin(np.asarray(s.x, float), np.asarray(s.y, float),
                          (layout.x1 - layout.x0) / plot.width() / 3.0)
            painter.setPen(s.ink.pen())
            painter.setBrush(Qt.BrushStyle.NoBrush)
            painter.drawPath(polyline(layout.px(sx), layout.py(sy, s.right)))
    painter.setClipRect(plot.adjusted(-6.0, -6.0, 6.0, 6.0))  # whole markers at the edge
    for s in chart.series:
        if s.marker is not None:
            _draw_markers(layout, canvas, s)
    # The labels last, over every marker, each where it has room.
    for x, baseline, text in mark_places(layout, chart.marks, chart.series):
        canvas.text(x, baseline, text, MARK)
    for x, baseline, text in label_places(layout, chart.series):
        canvas.text(x, baseline, text, LABEL)
    painter.setClipRect(plot)
    painter.restore()


def _draw_axes(chart: Chart, layout: ChartLayout, canvas: Canvas) -> None:
    """The frame, ticks and their labels, the axis labels, legend and footnote."""
    f = fonts()
    plot = layout.plot
    canvas.line(plot.left(), plot.top(), plot.right(), plot.top(), Ink(0.6))
    canvas.line(plot.left(), plot.bottom(), plot.right(), plot.bottom(), Ink(0.6))
    canvas.line(plot.left(), plot.top(), plot.left(), plot.bottom(), Ink(0.6))
    canvas.line(plot.right(), plot.top(), plot.right(), plot.bottom(), Ink(0.6))
    tick_base = plot.bottom() + 3.0 + f.ascent(TICK)
    for v in tick_values(layout.x0, layout.x1, layout.xstep):
        tx = float(layout.px(v))
        canvas.line(tx, plot.bottom(), tx, plot.bottom() + 2.5, Ink(0.6))
        canvas.text(tx, tick_base, tick_text(v, layout.xstep), TICK, "center")
    for v in tick_values(layout.y0, layout.y1, layout.ystep):
        ty = float(layout.py(v))
        canvas.line(plot.left() - 2.5, ty, plot.left(), ty, Ink(0.6))
        canvas.text(plot.left() - 4.0, ty + f.ascent(TICK) * 0.35,
                    tick_text(v, layout.ystep), TICK, "right")
    label_w = tick_labels_width(layout.y0, layout.y1, layout.ystep)
    canvas.text_up(plot.left() - 5.0 - label_w - 3.0, plot.center().y(), chart.ylabel, FRAME)
    if chart.ylabel_right:
        for v in tick_values(layout.r0, layout.r1, layout.rstep):
            ty = float(layout.py(v, right=True))
            canvas.line(plot.right(), ty, plot.right() + 2.5, ty, Ink(0.6))
            canvas.text(plot.right() + 4.0, ty + f.ascent(TICK) * 0.35,
                        tick_text(v, layout.rstep), TICK)
        rw = tick_labels_width(layout.r0, layout.r1, layout.rstep)
        canvas.text_up(plot.right() + 5.0 + rw + 3.0 + f.ascent(FRAME), plot.center().y(),
                       chart.ylabel_right, FRAME)
    y = plot.bottom() + 4.0 + f.line(TICK) + 2.0
    canvas.text(plot.center().x(), y + f.ascent(FRAME), chart.xlabel, FRAME, "center")
    y += f.line(FRAME) + 2.0
    for row in layout.legend:
        draw_legend_row(canvas, row, y)
        y += f.line(LEGEND) + 1.0
    if layout.foot_lines:
        canvas.lines(layout.foot_lines, 0.0, y + 2.0)


def _draw_markers(layout: ChartLayout, canvas: Canvas, s: Series) -> None:
    """A series' markers, each with a white halo if the series asks for one."""
    assert s.marker is not None
    painter = canvas.painter
    px, py = layout.px(s.x), layout.py(s.y, s.right)
    shape = marker_path(s.marker, s.size)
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
