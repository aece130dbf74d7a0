"""A report chart's measured geometry: the title, the plot area, the axes'
ranges and tick steps (at one scale on both axes where asked), the legend's
rows and the footnote, in points, and the mapping from data to the page."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from PySide6.QtCore import QRectF

from otm.core.files.tables import format_number

from .chart_axes import axis_range, finite_range, fit_step, nice_step, tick_labels_width
from .chart_data import FloatArray, Series
from .chart_legend import LegendRow, legend_entries, legend_rows
from .styles import CAPTION, FRAME, LEGEND, SMALL, TICK, fonts
from .text import TextLine, parse_runs, wrap

if TYPE_CHECKING:
    from .charts import Chart


@dataclass
class ChartLayout:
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
    legend: list[LegendRow]
    title_lines: list[TextLine]
    foot_lines: list[TextLine]
    total: float
    width: float

    @staticmethod
    def make(chart: Chart, width: float) -> ChartLayout:
        """Where everything of ``chart`` goes at ``width`` [pt]."""
        f = fonts()
        title_lines = wrap(parse_runs(chart.title, CAPTION), width)
        title_h = sum(ln.height for ln in title_lines) + 3.0
        left_series = [s for s in chart.series if not s.right]
        right_series = [s for s in chart.series if s.right]
        xspan = chart.xrange or finite_range([s.x for s in chart.series])
        yspan = finite_range([s.y for s in left_series])
        rspan = finite_range([s.y for s in right_series])

        label_line = f.line(FRAME)
        right_w = 8.0
        ph = chart.plot_height
        y0, y1, ystep = axis_range(yspan, ph)
        r0 = r1 = 0.0
        rstep = 1.0
        if right_series:
            r0, r1, rstep = axis_range(rspan, ph)
            right_w = tick_labels_width(r0, r1, rstep) + 5.0 + label_line + 4.0
        left_w = tick_labels_width(y0, y1, ystep) + 5.0 + label_line + 4.0
        pw = width - left_w - right_w
        x0, x1, xstep = axis_range(xspan, pw, pad=0.0 if chart.xrange else 0.03)
        if chart.xrange:
            x0, x1 = chart.xrange
        xstep = fit_step(xstep, x0, x1, pw / (x1 - x0))
        if chart.equal:
            (x0, x1, xstep, y0, y1, ystep, ph, left_w, pw) = ChartLayout._equal(
                chart, xspan, yspan, width, left_w, right_w)
        legend = legend_rows(legend_entries(chart.series, chart.spans, chart.span_label), width)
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
        return ChartLayout(plot, x0, x1, xstep, y0, y1, ystep, r0, r1, rstep, legend,
                           title_lines, foot_lines, title_h + ph + below, width)

    @staticmethod
    def _equal(chart: Chart, xspan: tuple[float, float] | None,
               yspan: tuple[float, float] | None, width: float, left_w: float,
               right_w: float,
               ) -> tuple[float, float, float, float, float, float, float, float, float]:
        """The ranges, step, plot height and width and left margin at one scale
        on both axes: the chart's window, else the data with a margin, centred."""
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
            step = fit_step(nice_step(48.0 / scale, 1.0), x0, x1, scale)  # a tick per ~48 pt
            new_left = tick_labels_width(y0, y1, step) + 5.0 + fonts().line(FRAME) + 4.0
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

    def points(self, s: Series) -> tuple[FloatArray, FloatArray]:
        """A series' points on the page (relative), as arrays of at least one."""
        return (np.atleast_1d(self.px(s.x)).astype(float),
                np.atleast_1d(self.py(s.y, s.right)).astype(float))
