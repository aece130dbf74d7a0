"""The four linked plots of the paper's Figs 3–6, over the roll number.

(a) roll rate: the templates' rates before κ and the interpolated κθ̇ curve;
(b) yaw ψ (left axis) and yaw rate ψ̇ (right axis); (c) longitudinal and
(d) lateral: the vehicle, the landing point and the points of rest for μ_min
and μ_max along x and y, the actual point of rest, the candidates and the
solutions. The x axes are linked and show |θ|/360°; a vertical cursor in
every plot shows the selection's ejection time. The panel only reads the
:class:`~otm.core.model.result.Result` (SI) and converts it for display with
:mod:`otm.core.model.units`; it never computes physics.
"""

from __future__ import annotations

from functools import partial

import numpy as np
import pyqtgraph as pg
from numpy.typing import NDArray
from PySide6.QtCore import QEvent, QObject, Qt
from PySide6.QtWidgets import QGridLayout, QVBoxLayout, QWidget

from otm.core import Result
from otm.core.model.units import UnitSystem, unit_system

from .document import Document
from .legend import Legend
from .lineset import LineSet
from .pgutil import RangeFrame, cache_plot_furniture, set_data, settle, span
from .plot_items import Markers, steady_axes
from .plot_look import (
    GREY,
    INK,
    LEGEND_COLUMNS,
    LINE_TRACES,
    ORANGE,
    PLOT_NAMES,
    REST_PEN,
    ROLL_RATE_TRACE,
    ROW_STRETCH,
    STALE_INK,
    TITLES,
    VERMILLION,
    YAW_RATE_TRACE,
    YAW_TRACE,
    Trace,
    axis_labels,
    style_plot,
)
from .plot_menu import Columns, PlotMenu, columns_of
from .plots_banner import PlotsBanner
from .rest_overlays import RestOverlays
from .selection import Selection
from .selection_view import HoverLines, SelectionView

FloatArray = NDArray[np.float64]


class PlotsPanel(QWidget):
    """Figs 3–6 of the paper over the roll number, linked to one selection.

    ``plots`` maps ``"roll_rate"``, ``"yaw"``, ``"longitudinal"`` and
    ``"lateral"`` (:data:`~otm.gui.plot_look.PLOT_NAMES`) to their
    :class:`pyqtgraph.PlotWidget`; ``lines[plot]`` (and
    ``lines["yaw_rate"]``, on the yaw plot's right axis) draws the plot's lines
    from :class:`~otm.core.model.result.Curves` (:meth:`line_data` gives one back);
    ``curves[plot][key]`` holds its other items (``"rest"`` the actual point of
    rest, ``"templates"`` the template markers);
    ``candidate_markers`` maps ``"longitudinal"`` and ``"lateral"`` to their
    scatter items; ``selection_view``
    (:class:`~otm.gui.selection_view.SelectionView`) the solutions' stars, the
    vertical cursor line in each plot and the hover read-out under the plots;
    ``stale_mark`` (:class:`~otm.gui.plots_banner.PlotsBanner`) the banner shown
    while the case has problems, or while a solve takes a while (the plots
    then show the last result until the new one is done).

    ``overlays`` (:class:`~otm.gui.rest_overlays.RestOverlays`) draws on the
    two point-of-rest plots the solutions' windows, a Monte Carlo result's
    clusters and the longitudinal-only baseline, with its toggle in the
    header row over the plots.

    Clicking a solution's star selects that solution; dragging a cursor (or
    clicking an empty place in a plot) sets the selection's cursor time.
    """

    def __init__(self, document: Document, selection: Selection,
                 parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.document = document
        self.selection = selection
        self._result: Result | None = None
        self._system: UnitSystem = unit_system(document.case.units)
        self._labels_key: tuple[str, str, str, bool] | None = None

        self.plots: dict[str, pg.PlotWidget] = {}
        self.curves: dict[str, dict[str, pg.PlotDataItem | Markers]] = {}
        self.lines: dict[str, LineSet] = {}
        self.legend_samples: dict[str, pg.PlotCurveItem] = {}
        self._line_traces: dict[str, tuple[Trace, ...]] = {}
        self._line_of: dict[tuple[str, str], tuple[str, int]] = {}
        self.legends: dict[str, Legend] = {}
        self.candidate_markers: dict[str, pg.ScatterPlotItem] = {}
        self._build()

        document.result_changed.connect(self._on_result_changed)
        document.problems_changed.connect(self._on_problems_changed)
        document.case_changed.connect(self._on_case_changed)
        selection.changed.connect(self._on_selection_changed)
        if document.result is not None:
            self._on_result_changed(document.result)
        self._on_problems_changed(document.problems)
        self._on_selection_changed()

    # Building ------------------------------------------------------------
    def _build(self) -> None:
        self.stale_mark = PlotsBanner(self.document)

        grid = QGridLayout()
        grid.setSpacing(4)
        grid.setContentsMargins(0, 0, 0, 0)
        for i, name in enumerate(PLOT_NAMES):
            sides = ("left", "bottom", "right") if name == "yaw" else ("left", "bottom")
            # pyqtgraph's own menu is never built: the plot's menu is PlotMenu's.
            widget = pg.PlotWidget(axisItems=steady_axes(*sides), enableMenu=False)
            style_plot(widget, TITLES[name])
            widget.setMinimumSize(260, 180)
            self.plots[name] = widget
            self.curves[name] = {}
            self.legends[name] = self._add_legend(name)
            grid.addWidget(widget, i // 2, i % 2)
        for row, stretch in enumerate(ROW_STRETCH):
            grid.setRowStretch(row, stretch)
        first = self.plots[PLOT_NAMES[0]].getPlotItem()
        for name in PLOT_NAMES[1:]:
            self.plots[name].getPlotItem().setXLink(first)

        self._build_roll_rate()
        self._build_yaw()
        for name in ("longitudinal", "lateral"):
            self._build_rest_plot(name)
        self.selection_view = SelectionView(self.plots, self.selection, self)
        for widget in self.plots.values():
            widget.installEventFilter(self)
        self.overlays = RestOverlays(self.plots, self.legends, self)
        self.menus = {name: PlotMenu(self.plots[name], f"{name}_plot",
                                     partial(self.curve_columns, name), self.reset_views)
                      for name in PLOT_NAMES}
        # Every item above ignores its bounds: these decide each view's range.
        self.frames = {name: RangeFrame(self.plots[name].getPlotItem().vb)
                       for name in PLOT_NAMES}
        self.frames["yaw_rate"] = RangeFrame(self.yaw_rate_view)
        for widget in self.plots.values():
            cache_plot_furniture(widget.getPlotItem())

        layout = QVBoxLayout(self)
        layout.setContentsMargins(2, 2, 2, 2)
        layout.setSpacing(3)
        layout.addLayout(self.overlays.header())
        layout.addWidget(self.stale_mark)
        layout.addLayout(grid, 1)
        layout.addWidget(self.selection_view.readout)

    def _add_legend(self, name: str) -> Legend:
        """A legend under the plot's x axis, in two rows, so it never hides data."""
        item = self.plots[name].getPlotItem()
        legend = Legend(columns=LEGEND_COLUMNS[name], text_size=8.0, text_color=INK,
                        column_gap=10.0, margin=1.0)
        item.layout.addItem(legend, 4, 1, alignment=Qt.AlignmentFlag.AlignHCenter)
        item.legend = legend  # PlotItem.addItem lists named items in ``legend``
        return legend

    def _lines(self, name: str, traces: tuple[Trace, ...], view: pg.ViewBox | None = None,
               key: str | None = None) -> LineSet:
        """The lines of ``traces`` as one :class:`LineSet` in plot ``name`` (or
        ``view``), each listed in the legend by a sample item of its pen."""
        lines = LineSet([t.pen for t in traces])
        target = self.plots[name].getPlotItem() if view is None else view
        target.addItem(lines, ignoreBounds=True)
        key = key or name
        self.lines[key] = lines
        self._line_traces[key] = traces
        for index, trace in enumerate(traces):
            sample = pg.PlotCurveItem(pen=trace.pen)  # never drawn: the legend's entry
            self.legends[name].addItem(sample, trace.label)
            self.legend_samples[trace.key] = sample
            self._line_of[(name, trace.key)] = (key, index)
        return lines

    def line_data(self, name: str, key: str) -> tuple[FloatArray, FloatArray]:
        """The full samples (|roll number|, value in the case's units) of the
        line ``key`` (a :class:`~otm.core.model.result.Curves` field) of plot ``name``."""
        lines, index = self._line_of[(name, key)]
        return self.lines[lines].data(index)

    def _markers(self, name: str, key: str, label: str, colour: str, symbol: str = "o",
                 view: pg.ViewBox | None = None) -> Markers:
        item = Markers(symbol=symbol, size=8, name=label, pen=pg.mkPen(INK, width=1),
                       brush=pg.mkBrush(colour), antialias=True)
        if view is None:
            self.plots[name].getPlotItem().addItem(item, ignoreBounds=True)
        else:
            view.addItem(item, ignoreBounds=True)
            self.legends[name].addItem(item, label)
        self.curves[name][key] = item
        return item

    def _build_roll_rate(self) -> None:
        self._markers("roll_rate", "templates", "roll rate, templates (before κ)", ORANGE, "s")
        self._lines("roll_rate", (ROLL_RATE_TRACE,))

    def _build_yaw(self) -> None:
        item = self.plots["yaw"].getPlotItem()
        self._markers("yaw", "templates", "yaw at templates", GREY, "s")
        self._lines("yaw", (YAW_TRACE,))
        # Yaw rate on the right axis: a second view sharing the x axis.
        self.yaw_rate_view = pg.ViewBox()
        item.showAxis("right")
        item.scene().addItem(self.yaw_rate_view)
        item.getAxis("right").linkToView(self.yaw_rate_view)
        item.getAxis("right").setWidth(64)  # room for the ticks and the rotated label
        self.yaw_rate_view.setXLink(item)
        self._markers("yaw", "templates_rate", "rate at templates", ORANGE, "t",
                      view=self.yaw_rate_view)
        self._lines("yaw", (YAW_RATE_TRACE,), view=self.yaw_rate_view, key="yaw_rate")
        item.vb.sigResized.connect(self._on_yaw_resized)
        self._on_yaw_resized()

    def _build_rest_plot(self, name: str) -> None:
        self._lines(name, LINE_TRACES[name])
        rest = pg.PlotDataItem(pen=REST_PEN, name="actual POR", antialias=True)
        self.plots[name].getPlotItem().addItem(rest, ignoreBounds=True)
        self.curves[name]["rest"] = rest
        candidates = Markers(symbol="o", size=8, pen=pg.mkPen(INK, width=1.2),
                             brush=pg.mkBrush(255, 255, 255, 0), name="candidates",
                             antialias=True)
        self.plots[name].getPlotItem().addItem(candidates, ignoreBounds=True)
        self.candidate_markers[name] = candidates

    # Queries -------------------------------------------------------------
    def curve_columns(self, name: str) -> Columns:
        """Plot ``name``'s curves as CSV columns: |roll number| and each line
        (and the yaw plot's yaw rate), in the case's units."""
        curves: list[tuple[str, FloatArray]] = []
        keys = [name, "yaw_rate"] if name == "yaw" else [name]
        for key in keys:
            for index, trace in enumerate(self._line_traces[key]):
                _, y = self.lines[key].data(index)
                curves.append((f"{trace.label} ({self._system.label(trace.quantity)})", y))
        x = self.lines[name].data(0)[0] if self._line_traces[name] else self.selection_view.roll
        return columns_of("roll number (rolls)", x, curves)

    def reset_views(self) -> None:
        """Show every plot's data whole again (after a zoom or pan)."""
        for widget in self.plots.values():
            widget.getPlotItem().vb.enableAutoRange()
        self.yaw_rate_view.enableAutoRange()

    # Drawing -------------------------------------------------------------
    def redraw(self) -> None:
        """Put the document's last result into every plot (setData, no new items)."""
        result = self._result
        if result is None:
            return
        system = self._system
        curves = result.curves
        times = np.asarray(curves.t, dtype=float)
        x = np.abs(np.asarray(curves.roll_number, dtype=float))
        hover: HoverLines = {name: [] for name in PLOT_NAMES}
        drawn: dict[str, list[FloatArray]] = {name: [] for name in self.frames}
        values: dict[str, FloatArray] = {}
        for name, traces in LINE_TRACES.items():
            for trace in traces:
                y = np.asarray(getattr(curves, trace.key), dtype=float) / system.factor(
                    trace.quantity)
                values[trace.key] = y
                hover[name].append((trace.label, trace.quantity, y))
        self.selection_view.set_result(result, times, x, hover, system)
        rows = result.templates
        # The curves' slopes break at the templates: the samples either side of each.
        at = np.searchsorted(times, [r.t for r in rows])
        corners = np.concatenate([at - 1, at])
        for key, traces in self._line_traces.items():
            ys = [values[t.key] for t in traces]
            self.lines[key].set_data(x, ys, corners)
            drawn[key].extend(ys)

        tx = np.array([abs(r.roll_number) for r in rows], dtype=float)
        rate = system.factor("rate")
        angle = system.factor("angle")
        at_templates = {
            "roll_rate": np.array([r.roll_rate for r in rows], dtype=float) / rate,
            "yaw": np.array([r.yaw for r in rows], dtype=float) / angle,
            "yaw_rate": np.array([r.yaw_rate for r in rows], dtype=float) / rate,
        }
        set_data(self.curves["roll_rate"]["templates"], tx, at_templates["roll_rate"])
        set_data(self.curves["yaw"]["templates"], tx, at_templates["yaw"])
        set_data(self.curves["yaw"]["templates_rate"], tx, at_templates["yaw_rate"])
        for name, marks in at_templates.items():
            drawn[name].append(marks)
        kappa_text = f"roll rate, interpolated × κ = {result.vehicle.roll_rate_scale:.4f}"
        kappa_label = self.legends["roll_rate"].getLabel(self.legend_samples["roll_rate"])
        if kappa_label is not None:
            kappa_label.setText(kappa_text)  # lays the legend out again only if it differs

        length = system.factor("length")
        end = float(np.nanmax(x)) if x.size else 1.0
        rest = {"longitudinal": result.case.rest.x, "lateral": result.case.rest.y}
        candidates = {"longitudinal": result.longitudinal_candidates,
                      "lateral": result.lateral_candidates}
        for name in ("longitudinal", "lateral"):
            por = rest[name] / length
            set_data(self.curves[name]["rest"], [0.0, end], [por, por])
            set_data(self.candidate_markers[name], [abs(c.roll_number) for c in candidates[name]],
                     [por] * len(candidates[name]))
            drawn[name].append(np.array([por]))
        drawn["longitudinal"].append(np.array([s.rest_x for s in result.solutions]) / length)
        drawn["lateral"].append(np.array([s.rest_y for s in result.solutions]) / length)
        roll_span = span(x, tx, [0.0])
        for name, frame in self.frames.items():
            frame.fit(roll_span, span(*drawn[name]))
        self.selection_view.draw_stars()
        self.overlays.draw_windows(result)
        self._draw_labels()
        self.overlays.draw_baseline(result, system)
        self.selection_view.set_end(end)
        settle(*self.plots.values(), self.yaw_rate_view)

    def _draw_labels(self) -> None:
        result = self._result
        system = self._system
        direction = result.vehicle.roll_direction if result is not None else -1.0
        bottom, labels, right = axis_labels(system, direction)
        length = system.label("length")
        stale = self.document.stale and result is not None
        key = (bottom, length, system.name, stale)
        if key == self._labels_key:
            return  # a new label makes every axis lay out and paint again
        self._labels_key = key
        colour = STALE_INK if stale else INK
        for name in PLOT_NAMES:
            item = self.plots[name].getPlotItem()
            item.setLabel("bottom", bottom, color=INK)
            item.setLabel("left", labels[name], color=INK)
            title = TITLES[name] + ("  (stale)" if stale else "")
            item.setTitle(title, color=colour, size="10pt")
        self.plots["yaw"].getPlotItem().setLabel("right", right, color=VERMILLION)

    # Reacting ------------------------------------------------------------
    def _on_result_changed(self, result: Result) -> None:
        self._result = result
        self._system = unit_system(self.document.case.units)
        self.redraw()
        self._on_problems_changed(self.document.problems)

    def _on_problems_changed(self, problems: list) -> None:
        self.stale_mark.refresh()
        self._draw_labels()

    def _on_case_changed(self, case: object) -> None:
        system = unit_system(self.document.case.units)
        if system is not self._system:
            self._system = system
            self.redraw()

    def _on_selection_changed(self) -> None:
        self.selection_view.follow_selection()

    def _on_yaw_resized(self) -> None:
        main = self.plots["yaw"].getPlotItem().vb
        self.yaw_rate_view.setGeometry(main.sceneBoundingRect())
        self.yaw_rate_view.linkedViewChanged(main, self.yaw_rate_view.XAxis)

    def fit_legend(self, name: str) -> None:
        """Give plot ``name``'s legend as many columns as the plot's width holds,
        so that it takes as few rows (as little of the data's height) as it can."""
        legend = self.legends[name]
        if not legend.items:
            return
        cell = legend.cell_width() + legend.column_gap
        room = self.plots[name].width() - 70.0  # the left axis and the margins
        columns = max(1, min(len(legend.items), int(room // max(cell, 1.0))))
        if columns != legend.columnCount:
            legend.setColumnCount(columns)

    def eventFilter(self, watched: QObject, event: QEvent) -> bool:  # noqa: N802 (Qt's name)
        if event.type() == QEvent.Type.Leave and watched in self.plots.values():
            self.selection_view.show_selection()
        elif event.type() == QEvent.Type.Resize and watched in self.plots.values():
            for name, widget in self.plots.items():
                if widget is watched:
                    self.fit_legend(name)
        return super().eventFilter(watched, event)


