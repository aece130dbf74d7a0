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

from dataclasses import dataclass
from functools import partial

import numpy as np
import pyqtgraph as pg
from numpy.typing import NDArray
from pyqtgraph.GraphicsScene.mouseEvents import MouseClickEvent
from PySide6.QtCore import QEvent, QObject, QPointF, QSignalBlocker, Qt, QTimer
from PySide6.QtGui import QAction, QPen
from PySide6.QtWidgets import (
    QCheckBox,
    QGridLayout,
    QHBoxLayout,
    QLabel,
    QSizePolicy,
    QVBoxLayout,
    QWidget,
)

from otm.core import Result
from otm.core.analysis.uncertainty import UncertaintyResult, baseline_candidates
from otm.core.files.tables import TEMPLATE_COLUMNS, format_number
from otm.core.model.units import Quantity, UnitSystem, unit_system

from .document import Document
from .labels import ElidedLabel
from .legend import Legend
from .lineset import LineSet
from .pgutil import RangeFrame, cache_plot_furniture, set_data, settle, span
from .plot_items import Markers, steady_axes
from .plot_menu import Columns, PlotMenu, columns_of
from .selection import Selection

BUSY_DELAY_MS = 400
"""How long [ms] a solve runs before the plots say they wait for it."""

FloatArray = NDArray[np.float64]

PLOT_NAMES = ("roll_rate", "yaw", "longitudinal", "lateral")
"""The keys of :attr:`PlotsPanel.plots`, in reading order (Figs 3, 4, 5, 6)."""

TITLES = {
    "roll_rate": "Roll rate (Fig 3)",
    "yaw": "Yaw and yaw rate (Fig 4)",
    "longitudinal": "Longitudinal: along the road (Fig 5)",
    "lateral": "Lateral: across the road (Fig 6)",
}

# Okabe–Ito colours: distinct for colour-blind readers and in grey print.
INK = "#202020"
BLUE = "#0072B2"
VERMILLION = "#D55E00"
GREEN = "#009E73"
ORANGE = "#E69F00"
PURPLE = "#CC79A7"
GREY = "#808080"
STALE_INK = "#A0A0A0"
CURSOR = "#C00060"

DECIMALS: dict[Quantity, int] = {"length": 1, "rate": 1, "angle": 1, "time": 3, "roll": 3}
"""Digits shown by the hover read-out, per quantity."""

READOUT_AXIS = {"longitudinal": "along the road, x", "lateral": "across the road, y"}
"""What the lengths the read-out lists measure, for the two point-of-rest plots."""

_COLUMNS = {c.key: c for c in TEMPLATE_COLUMNS}


def _pen(colour: str, style: Qt.PenStyle = Qt.PenStyle.SolidLine, width: float = 2.0,
         dashes: list[float] | None = None) -> QPen:
    pen = pg.mkPen(colour, width=width, style=style)
    if dashes is not None:
        pen.setDashPattern(dashes)
    pen.setCosmetic(True)
    return pen


@dataclass(frozen=True)
class Trace:
    """One curve of a plot: a Curves field shown as a line.

    key : attribute of :class:`~otm.core.model.result.Curves` (SI); label : the legend
    entry; quantity : how it is converted for display; pen : colour and dash.
    """

    key: str
    label: str
    quantity: Quantity
    pen: QPen


def _traces(axis: str) -> tuple[Trace, ...]:
    """The lines of the longitudinal (``"x"``) or lateral (``"y"``) plot."""
    return (
        Trace(f"vehicle_{axis}", "vehicle", "length", _pen(INK)),
        Trace(f"land_{axis}", "landing", "length",
              _pen(BLUE, dashes=[1.0, 2.0])),
        Trace(f"por_min_{axis}", "POR μ_min", "length",
              _pen(VERMILLION, dashes=[6.0, 2.0, 1.5, 2.0])),
        Trace(f"por_max_{axis}", "POR μ_max", "length",
              _pen(GREEN, dashes=[3.0, 2.0])),
    )


ROLL_RATE_TRACE = Trace("roll_rate", "roll rate, interpolated × κ", "rate", _pen(BLUE))
YAW_TRACE = Trace("yaw", "yaw", "angle", _pen(INK))
YAW_RATE_TRACE = Trace("yaw_rate", "yaw rate", "rate",
                       _pen(VERMILLION, dashes=[5.0, 3.0]))
LINE_TRACES: dict[str, tuple[Trace, ...]] = {
    "roll_rate": (ROLL_RATE_TRACE,),
    "yaw": (YAW_TRACE, YAW_RATE_TRACE),
    "longitudinal": _traces("x"),
    "lateral": _traces("y"),
}

LEGEND_COLUMNS = {"roll_rate": 1, "yaw": 2, "longitudinal": 3, "lateral": 3}
"""Legend entries per row at first; each legend then takes as many columns
as its plot's width holds (:meth:`PlotsPanel.fit_legend`)."""

ROW_STRETCH = (2, 3)
"""How the grid's height is shared: Figs 5–6, where the solutions are read,
get three fifths."""

REST_PEN = _pen(PURPLE, dashes=[10.0, 5.0], width=1.5)
SOLUTION_SIZE = 16.0
SOLUTION_SELECTED_SIZE = 24.0
SOLUTION_LOOK = {
    False: (SOLUTION_SIZE, pg.mkBrush(ORANGE), pg.mkPen(INK, width=1.2)),
    True: (SOLUTION_SELECTED_SIZE, pg.mkBrush(CURSOR), pg.mkPen(INK, width=2.0)),
}
"""Size, brush and pen of a solution's star, by whether it is selected (made
once: new pens for every redraw would make pyqtgraph render the symbols again)."""

CURSOR_PENS = {
    False: _pen(CURSOR, width=1.5),
    True: _pen(GREY, width=1.0, dashes=[4.0, 4.0]),
}
"""The cursors' pen while a time is selected, and the faint one while none is
(set only when the pen changes: setting one repaints the line)."""

BAND_PLOTS = ("longitudinal", "lateral")
"""The plots that show the Monte Carlo clusters' bands."""

BAND_RGB = (0, 114, 178)
"""The clusters' bands: translucent blue, more opaque the more probable the cluster."""

UNCERTAINTY_LABEL = "MC 5–95 %"
"""The legend entry of the clusters' bands."""

WINDOW_BRUSH = (230, 159, 0, 45)
"""The solutions' windows on Figs 5–6: the solution stars' orange, translucent."""

BASELINE_GREY = "#6E6E6E"
BASELINE_BAND_BRUSH = (120, 120, 120, 38)
BASELINE_LABEL = "longitudinal-only"
"""The legend entry of the longitudinal-only baseline (Funk and Luepke's kind of model)."""


def baseline_summary(result: Result) -> str:
    """'longitudinal-only: 14 candidates in 7 bands; with lateral matching: 2 solutions'."""
    return baseline_candidates(result).summary


def _region(brush: tuple[int, int, int, int], z: float) -> pg.LinearRegionItem:
    """A fixed vertical band over the whole height of a plot (no pen, no hover)."""
    region = pg.LinearRegionItem(values=(0.0, 0.0), orientation="vertical", movable=False,
                                 brush=pg.mkBrush(*brush), pen=pg.mkPen(None))
    region.setZValue(z)
    for line in region.lines:
        line.setPen(pg.mkPen(None))
        line.setHoverPen(pg.mkPen(None))
    region.setAcceptHoverEvents(False)
    return region


def _style_plot(widget: pg.PlotWidget, title: str) -> None:
    """White background, dark axes and text, a light grid."""
    widget.setBackground("w")
    item = widget.getPlotItem()
    item.setTitle(title, color=INK, size="10pt")
    for name in ("left", "bottom", "right"):
        axis = item.getAxis(name)
        axis.setPen(pg.mkPen(INK))
        axis.setTextPen(pg.mkPen(INK))
        axis.enableAutoSIPrefix(False)
    item.showGrid(x=True, y=True, alpha=0.15)
    widget.setAntialiasing(True)


def _roll_direction_text(direction: float) -> str:
    return "left-side leading" if direction < 0 else "right-side leading"


class PlotsPanel(QWidget):
    """Figs 3–6 of the paper over the roll number, linked to one selection.

    ``plots`` maps ``"roll_rate"``, ``"yaw"``, ``"longitudinal"`` and
    ``"lateral"`` to their :class:`pyqtgraph.PlotWidget`; ``lines[plot]`` (and
    ``lines["yaw_rate"]``, on the yaw plot's right axis) draws the plot's lines
    from :class:`~otm.core.model.result.Curves` (:meth:`line_data` gives one back);
    ``curves[plot][key]`` holds its other items (``"rest"`` the actual point of
    rest, ``"templates"`` the template markers);
    ``solution_markers`` and ``candidate_markers`` map ``"longitudinal"`` and
    ``"lateral"`` to their scatter items; ``cursors`` the vertical cursor line
    of each plot; ``stale_mark`` the banner shown while the case has problems,
    or while a solve has run for longer than ``busy_delay`` [ms] (the plots
    then show the last result until the new one is done); ``readout`` the
    hover read-out under the plots.

    :meth:`show_uncertainty` draws a Monte Carlo result's clusters as bands
    (``uncertainty_bands[plot]``, one per cluster, with ``uncertainty_labels``)
    on the two point-of-rest plots. :meth:`set_baseline_visible` (the header
    row's ``baseline_toggle`` check box, or the checkable ``baseline_action``
    for a menu) overlays on the longitudinal plot what a longitudinal-only
    model reports: ``baseline_markers`` (grey triangles at the POR line, one
    per longitudinal candidate), ``baseline_bands`` (light grey, one per
    longitudinal band) and ``baseline_label`` (the one-line comparison).

    Clicking a solution marker selects that solution; dragging a cursor (or
    clicking an empty place in a plot) sets the selection's cursor time.
    """

    def __init__(self, document: Document, selection: Selection,
                 parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.document = document
        self.selection = selection
        self._result: Result | None = None
        self._system: UnitSystem = unit_system(document.case.units)
        self._roll: FloatArray = np.zeros(0)
        self._times: FloatArray = np.zeros(0)
        self._monotonic = True
        self._moving_cursor = False
        self._labels_key: tuple[str, str, str, bool] | None = None
        self._solutions_shown: tuple[int, int | None] | None = None  # stars' count, selected
        self._hover: dict[str, list[tuple[str, Quantity, FloatArray]]] = {}

        self.plots: dict[str, pg.PlotWidget] = {}
        self.curves: dict[str, dict[str, pg.PlotDataItem | Markers]] = {}
        self.lines: dict[str, LineSet] = {}
        self.legend_samples: dict[str, pg.PlotCurveItem] = {}
        self._line_traces: dict[str, tuple[Trace, ...]] = {}
        self._line_of: dict[tuple[str, str], tuple[str, int]] = {}
        self.cursors: dict[str, pg.InfiniteLine] = {}
        self.legends: dict[str, Legend] = {}
        self.solution_markers: dict[str, pg.ScatterPlotItem] = {}
        self.candidate_markers: dict[str, pg.ScatterPlotItem] = {}
        self.uncertainty_bands: dict[str, list[pg.LinearRegionItem]] = {
            name: [] for name in BAND_PLOTS}
        self.uncertainty_labels: dict[str, list[pg.TextItem]] = {name: [] for name in BAND_PLOTS}
        self.uncertainty_result: UncertaintyResult | None = None
        self.baseline_bands: list[pg.LinearRegionItem] = []
        self._baseline_visible = False
        self.window_bands: dict[str, list[pg.LinearRegionItem]] = {
            name: [] for name in BAND_PLOTS}
        # What the legends show for the bands (a sample, never drawn in a plot).
        self.uncertainty_legend_samples = {
            name: pg.BarGraphItem(x=[0.0], height=[1.0], width=1.0,
                                  brush=pg.mkBrush(*BAND_RGB, 80), pen=pg.mkPen(None))
            for name in BAND_PLOTS}
        self.busy_delay = BUSY_DELAY_MS
        self._busy_timer = QTimer(self)
        self._busy_timer.setSingleShot(True)
        self._busy_timer.timeout.connect(self._show_mark)
        self._build()

        document.result_changed.connect(self._on_result_changed)
        document.problems_changed.connect(self._on_problems_changed)
        document.busy_changed.connect(self._on_busy_changed)
        document.case_changed.connect(self._on_case_changed)
        selection.changed.connect(self._on_selection_changed)
        if document.result is not None:
            self._on_result_changed(document.result)
        self._on_problems_changed(document.problems)
        self._on_selection_changed()

    # Building ------------------------------------------------------------
    def _build(self) -> None:
        self.stale_mark = QLabel("stale — the case has problems; the plots show the last result")
        self.stale_mark.setStyleSheet(
            "QLabel { background: #FFF3CD; color: #7A4B00; border: 1px solid #E0B252;"
            " padding: 3px 6px; font-weight: bold; }")
        self.stale_mark.setAlignment(Qt.AlignmentFlag.AlignCenter)
        self.stale_mark.hide()
        self.readout = QLabel()
        self.readout.setTextFormat(Qt.TextFormat.PlainText)
        self.readout.setWordWrap(True)
        self.readout.setStyleSheet("QLabel { color: #202020; padding: 2px 4px; }")
        # Two lines, always: a read-out that grew on hover would make the plots jump.
        self.readout.setFixedHeight(2 * self.readout.fontMetrics().lineSpacing() + 8)
        self.readout.setAlignment(Qt.AlignmentFlag.AlignLeft | Qt.AlignmentFlag.AlignTop)

        grid = QGridLayout()
        grid.setSpacing(4)
        grid.setContentsMargins(0, 0, 0, 0)
        for i, name in enumerate(PLOT_NAMES):
            sides = ("left", "bottom", "right") if name == "yaw" else ("left", "bottom")
            # pyqtgraph's own menu is never built: the plot's menu is PlotMenu's.
            widget = pg.PlotWidget(axisItems=steady_axes(*sides), enableMenu=False)
            _style_plot(widget, TITLES[name])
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
            self.plots[name].getPlotItem().vb.sigRangeChanged.connect(
                lambda *_: self._place_uncertainty_labels())
        for name in PLOT_NAMES:
            self._build_cursor(name)
            widget = self.plots[name]
            widget.scene().sigMouseMoved.connect(
                lambda pos, name=name: self._on_mouse_moved(name, pos))
            widget.scene().sigMouseClicked.connect(
                lambda ev, name=name: self._on_plot_clicked(name, ev))
            widget.installEventFilter(self)

        self._build_baseline()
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
        layout.addLayout(self._build_header())
        layout.addWidget(self.stale_mark)
        layout.addLayout(grid, 1)
        layout.addWidget(self.readout)

    def _build_header(self) -> QHBoxLayout:
        """One slim row over the plots: the baseline toggle and what it says,
        and a note on the Monte Carlo bands while they are shown."""
        self.baseline_action = QAction("Longitudinal-only baseline", self)
        self.baseline_action.setCheckable(True)
        self.baseline_action.setStatusTip(
            "Show on the longitudinal plot what a longitudinal-only model (no yaw, no "
            "lateral match; Funk and Luepke's kind) would report")
        self.baseline_action.toggled.connect(self.set_baseline_visible)
        self.baseline_toggle = QCheckBox("Longitudinal-only baseline")
        self.baseline_toggle.setToolTip(self.baseline_action.statusTip())
        self.baseline_toggle.toggled.connect(self.set_baseline_visible)
        self.baseline_toggle.setSizePolicy(QSizePolicy.Policy.Fixed, QSizePolicy.Policy.Fixed)
        self.baseline_label = ElidedLabel()
        self.baseline_label.setStyleSheet(f"QLabel {{ color: {BASELINE_GREY}; }}")
        self.baseline_label.hide()
        row = QHBoxLayout()
        row.setContentsMargins(4, 0, 4, 0)
        row.setSpacing(10)
        row.addWidget(self.baseline_toggle)
        row.addWidget(self.baseline_label, 1)
        return row

    def _build_baseline(self) -> None:
        item = self.plots["longitudinal"].getPlotItem()
        self.baseline_markers = Markers(
            symbol="t", size=11, pen=pg.mkPen(BASELINE_GREY, width=1.0),
            brush=pg.mkBrush(170, 170, 170, 230), name=BASELINE_LABEL, antialias=True)
        self.baseline_markers.setZValue(15)  # over the candidates' circles, under the stars
        self.baseline_markers.setVisible(False)
        item.addItem(self.baseline_markers, ignoreBounds=True)
        self.legends["longitudinal"].removeItem(self.baseline_markers)  # listed while shown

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
        solutions = Markers(symbol="star", size=SOLUTION_SIZE,
                                       pen=pg.mkPen(INK, width=1.2), brush=pg.mkBrush(ORANGE),
                                       name="solutions", hoverable=True,
                                       tip=lambda x, y, data, name=name: self.star_tip(
                                           name, x, y, data),
                                       hoverPen=pg.mkPen(CURSOR, width=2), antialias=True)
        solutions.setZValue(20)
        solutions.sigClicked.connect(self._on_solution_clicked)
        self.plots[name].getPlotItem().addItem(solutions, ignoreBounds=True)
        self.solution_markers[name] = solutions

    def _build_cursor(self, name: str) -> None:
        line = pg.InfiniteLine(pos=0.0, angle=90, movable=True,
                               pen=_pen(CURSOR, width=1.5),
                               hoverPen=_pen(CURSOR, width=3.0))
        line.setZValue(30)
        line.sigPositionChanged.connect(self._on_cursor_moved)
        self.plots[name].getPlotItem().addItem(line, ignoreBounds=True)
        self.cursors[name] = line

    # Queries -------------------------------------------------------------
    def star_tip(self, name: str, x: float, y: float, data: object) -> str:
        """The tooltip of a solution's star: its 1-based number, roll number and
        point of rest, in the case's units."""
        number = int(data) + 1 if isinstance(data, int | np.integer) else "?"
        unit = self._system.label("length")
        axis = "x" if name == "longitudinal" else "y"
        return (f"Solution {number}\nroll number {format_number(x, 3)}\n"
                f"point of rest {axis} = {format_number(y, 1)} {unit}\nclick to select it")

    def curve_columns(self, name: str) -> Columns:
        """Plot ``name``'s curves as CSV columns: |roll number| and each line
        (and the yaw plot's yaw rate), in the case's units."""
        curves: list[tuple[str, FloatArray]] = []
        keys = [name, "yaw_rate"] if name == "yaw" else [name]
        for key in keys:
            for index, trace in enumerate(self._line_traces[key]):
                _, y = self.lines[key].data(index)
                curves.append((f"{trace.label} ({self._system.label(trace.quantity)})", y))
        x = self.lines[name].data(0)[0] if self._line_traces[name] else self._roll
        return columns_of("roll number (rolls)", x, curves)

    def reset_views(self) -> None:
        """Show every plot's data whole again (after a zoom or pan)."""
        for widget in self.plots.values():
            widget.getPlotItem().vb.enableAutoRange()
        self.yaw_rate_view.enableAutoRange()


    def cursor_roll_number(self) -> float | None:
        """The cursor's roll number |θ|/360° [rolls], or None when no time is selected."""
        if self.selection.time is None:
            return None
        return float(self.cursors[PLOT_NAMES[0]].value())

    def roll_number_at(self, t: float) -> float:
        """|roll number| [rolls] at ejection time ``t`` [s] (interpolated)."""
        if self._times.size == 0:
            return 0.0
        return float(np.interp(t, self._times, self._roll))

    def time_at(self, roll_number: float) -> float:
        """The ejection time [s] at |roll number| ``roll_number`` [rolls].

        Interpolated on the monotonic |roll number| curve; if the roll ever
        turns back, the time of the nearest sample.
        """
        if self._times.size == 0:
            return 0.0
        if self._monotonic:
            return float(np.interp(roll_number, self._roll, self._times))
        return float(self._times[int(np.argmin(np.abs(self._roll - roll_number)))])

    def click_solution(self, index: int) -> None:
        """Select solution ``index`` as a click on its marker does."""
        if self._result is None or not 0 <= index < len(self._result.solutions):
            raise IndexError(index)
        self.selection.select_solution(index, self._result.solutions[index].t)

    # The Monte Carlo bands and the baseline -----------------------------------
    def show_uncertainty(self, result: UncertaintyResult | None,
                         out_of_date: bool = False) -> None:
        """Draw each cluster's 5–95 % range of |roll number| as a translucent
        band on the longitudinal and lateral plots, with its probability over
        it; None removes them. ``out_of_date`` says so in the header's note."""
        self.uncertainty_result = result
        clusters = result.clusters if result is not None else ()
        for name in BAND_PLOTS:
            item = self.plots[name].getPlotItem()
            bands, labels = self.uncertainty_bands[name], self.uncertainty_labels[name]
            while len(bands) > len(clusters):
                item.removeItem(bands.pop())
                item.removeItem(labels.pop())
            while len(bands) < len(clusters):
                band = _region((*BAND_RGB, 40), -15.0)
                item.addItem(band, ignoreBounds=True)
                bands.append(band)
                label = pg.TextItem(color=BLUE, anchor=(0.5, 0.0), fill=(255, 255, 255, 170))
                label.setZValue(25)
                item.addItem(label, ignoreBounds=True)
                labels.append(label)
            for band, label, cluster in zip(bands, labels, clusters, strict=True):
                p = cluster.percentiles["roll_number"]
                low, high = sorted((abs(p.p05), abs(p.p95)))
                band.setRegion((low, high))
                band.setBrush(pg.mkBrush(*BAND_RGB, int(25 + 70 * cluster.probability)))
                percent = 100.0 * cluster.probability
                label.setText(f"{percent:.0f}%" if percent >= 1.0 else "<1%")
                label.setToolTip(f"{percent:.1f} % of draws eject between {low:.3f} and "
                                 f"{high:.3f} rolls (5–95 %)")
        self._place_uncertainty_labels()
        text = UNCERTAINTY_LABEL + (" (out of date)" if out_of_date else "")
        for name in BAND_PLOTS:
            legend, sample = self.legends[name], self.uncertainty_legend_samples[name]
            entry = legend.getLabel(sample)
            if result is None and entry is not None:
                legend.removeItem(sample)
            elif result is not None and entry is None:
                legend.addItem(sample, text)
            elif entry is not None:
                entry.setText(text)

    def _place_uncertainty_labels(self) -> None:
        """Keep the clusters' labels at the top of their plots (staggered in
        two rows so neighbours do not overlap)."""
        for name in BAND_PLOTS:
            labels = self.uncertainty_labels[name]
            if not labels:
                continue
            (_, _), (y0, y1) = self.plots[name].getPlotItem().vb.viewRange()
            order = np.argsort([band.getRegion()[0] for band in self.uncertainty_bands[name]])
            for rank, i in enumerate(order):
                band = self.uncertainty_bands[name][int(i)]
                low, high = band.getRegion()
                labels[int(i)].setPos(0.5 * (low + high), y1 - (0.09 if rank % 2 else 0.0)
                                      * (y1 - y0))

    @property
    def baseline_visible(self) -> bool:
        """Whether the longitudinal-only baseline is shown."""
        return self._baseline_visible

    def set_baseline_visible(self, visible: bool) -> None:
        """Show or hide the longitudinal-only baseline on the longitudinal plot."""
        visible = bool(visible)
        for control in (self.baseline_toggle, self.baseline_action):
            if control.isChecked() != visible:
                with QSignalBlocker(control):
                    control.setChecked(visible)
        if visible == self._baseline_visible:
            return
        self._baseline_visible = visible
        legend = self.legends["longitudinal"]
        if visible:
            legend.addItem(self.baseline_markers, BASELINE_LABEL)
        else:
            legend.removeItem(self.baseline_markers)
        self.baseline_markers.setVisible(visible)
        self.baseline_label.setVisible(visible)
        for band in self.baseline_bands:
            band.setVisible(visible)
        self._draw_baseline()

    def _draw_baseline(self) -> None:
        """Put the result's longitudinal candidates and bands into the
        baseline's items (only while it is shown; bands are reused)."""
        result = self._result
        if not self._baseline_visible or result is None:
            return
        item = self.plots["longitudinal"].getPlotItem()
        bands = result.longitudinal_bands
        while len(self.baseline_bands) > len(bands):
            item.removeItem(self.baseline_bands.pop())
        while len(self.baseline_bands) < len(bands):
            band = _region(BASELINE_BAND_BRUSH, -20.0)
            item.addItem(band, ignoreBounds=True)
            self.baseline_bands.append(band)
        for band, b in zip(self.baseline_bands, bands, strict=True):
            band.setRegion(sorted((abs(b.start_roll_number), abs(b.end_roll_number))))
            band.setVisible(True)
        por = result.case.rest.x / self._system.factor("length")
        candidates = result.longitudinal_candidates
        self.baseline_markers.setData([abs(c.roll_number) for c in candidates],
                                      [por] * len(candidates))
        self.baseline_label.set_full_text(baseline_summary(result))

    # Drawing -------------------------------------------------------------
    def redraw(self) -> None:
        """Put the document's last result into every plot (setData, no new items)."""
        result = self._result
        if result is None:
            return
        system = self._system
        curves = result.curves
        self._times = np.asarray(curves.t, dtype=float)
        self._roll = np.abs(np.asarray(curves.roll_number, dtype=float))
        self._monotonic = bool(np.all(np.diff(self._roll) >= 0.0))
        x = self._roll
        self._hover = {name: [] for name in PLOT_NAMES}
        drawn: dict[str, list[FloatArray]] = {name: [] for name in self.frames}
        values: dict[str, FloatArray] = {}
        for name, traces in LINE_TRACES.items():
            for trace in traces:
                y = np.asarray(getattr(curves, trace.key), dtype=float) / system.factor(
                    trace.quantity)
                values[trace.key] = y
                self._hover[name].append((trace.label, trace.quantity, y))
        rows = result.templates
        # The curves' slopes break at the templates: the samples either side of each.
        at = np.searchsorted(self._times, [r.t for r in rows])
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
        self._draw_solutions()
        self._draw_windows()
        self._draw_labels()
        self._draw_baseline()
        for line in self.cursors.values():
            line.setBounds((0.0, end))
        self._place_cursors()
        settle(*self.plots.values(), self.yaw_rate_view)

    def _draw_solutions(self) -> None:
        result = self._result
        if result is None:
            return
        length = self._system.factor("length")
        chosen = self.selection.solution
        look = [SOLUTION_LOOK[i == chosen] for i in range(len(result.solutions))]
        xs = [abs(s.roll_number) for s in result.solutions]
        shown = (len(xs), chosen)  # the stars' number and looks
        for name, attr in (("longitudinal", "rest_x"), ("lateral", "rest_y")):
            ys = [getattr(s, attr) / length for s in result.solutions]
            markers = self.solution_markers[name]
            if shown == self._solutions_shown and markers.move_to(xs, ys):
                continue  # an edit moved the stars: their looks stay
            markers.setData(
                x=xs, y=ys, size=[size for size, _, _ in look],
                brush=[brush for _, brush, _ in look], pen=[pen for _, _, pen in look],
                data=list(range(len(result.solutions))))
        self._solutions_shown = shown

    def _draw_windows(self) -> None:
        """Shade each solution's window (its roll numbers from and to) on Figs 5–6."""
        result = self._result
        spans = [] if result is None else [
            tuple(sorted((abs(s.window_start_roll_number), abs(s.window_end_roll_number))))
            for s in result.solutions]
        for name in BAND_PLOTS:
            bands = self.window_bands[name]
            item = self.plots[name].getPlotItem()
            while len(bands) > len(spans):
                item.removeItem(bands.pop())
            while len(bands) < len(spans):
                band = _region(WINDOW_BRUSH, -18.0)
                item.addItem(band, ignoreBounds=True)
                bands.append(band)
            for band, region in zip(bands, spans, strict=True):
                if tuple(band.getRegion()) != region:
                    band.setRegion(region)

    def _draw_labels(self) -> None:
        result = self._result
        system = self._system
        direction = result.vehicle.roll_direction if result is not None else -1.0
        bottom = f"roll number (rolls, {_roll_direction_text(direction)})"
        length = system.label("length")
        labels = {
            "roll_rate": f"roll rate ({_COLUMNS['roll_rate'].unit(system)})",
            "yaw": f"yaw ({_COLUMNS['yaw'].unit(system)})",
            "longitudinal": f"x, along the road ({length})",
            "lateral": f"y, to the left ({length})",
        }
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
        self.plots["yaw"].getPlotItem().setLabel(
            "right", f"yaw rate ({_COLUMNS['yaw_rate'].unit(system)})", color=VERMILLION)

    def _place_cursors(self) -> None:
        t = self.selection.time
        faint = t is None
        x = self.roll_number_at(t) if t is not None else self.cursors[PLOT_NAMES[0]].value()
        pen = CURSOR_PENS[faint]
        for line in self.cursors.values():
            if line.value() != x:
                with QSignalBlocker(line):
                    line.setValue(x)
            if line.pen != pen:  # setting a pen repaints the line
                line.setPen(pen)

    # Reacting ------------------------------------------------------------
    def _on_result_changed(self, result: Result) -> None:
        self._result = result
        self._system = unit_system(self.document.case.units)
        self.redraw()
        self._on_problems_changed(self.document.problems)

    def _on_problems_changed(self, problems: list) -> None:
        self._show_mark()
        self._draw_labels()

    def _on_busy_changed(self, busy: bool) -> None:
        if busy:
            self._busy_timer.start(self.busy_delay)
        else:
            self._busy_timer.stop()
            self._show_mark()

    def _show_mark(self) -> None:
        """The banner: the case's problems, or a solve that takes a while."""
        stale = self.document.stale
        busy = self.document.busy and not stale and not self._busy_timer.isActive()
        text = ""
        if stale and self._result is None:
            text = "the case has problems; nothing to plot yet"
        elif stale:
            text = "stale — the case has problems; the plots show the last result"
        elif busy:
            text = ("solving… the plots show the last result until it is done"
                    if self._result is not None else "solving…")
        if text and self.stale_mark.text() != text:
            self.stale_mark.setText(text)
        if self.stale_mark.isHidden() == bool(text):
            self.stale_mark.setVisible(bool(text))

    def _on_case_changed(self, case: object) -> None:
        system = unit_system(self.document.case.units)
        if system is not self._system:
            self._system = system
            self.redraw()

    def _on_selection_changed(self) -> None:
        self._draw_solutions()
        if not self._moving_cursor:
            self._place_cursors()
        self._show_selection_readout()

    def _on_cursor_moved(self, moved: pg.InfiniteLine) -> None:
        x = float(moved.value())
        for line in self.cursors.values():
            if line is not moved:
                with QSignalBlocker(line):
                    line.setValue(x)
        self._moving_cursor = True
        try:
            self.selection.set_cursor(self.time_at(x))
        finally:
            self._moving_cursor = False
        self._place_cursors_pen()

    def _place_cursors_pen(self) -> None:
        for line in self.cursors.values():
            if line.pen != CURSOR_PENS[False]:
                line.setPen(CURSOR_PENS[False])

    def _on_solution_clicked(self, item: pg.ScatterPlotItem, points: list,
                             event: object) -> None:
        if len(points) == 0 or self._result is None:
            return
        self.click_solution(int(points[0].data()))

    def _on_plot_clicked(self, name: str, ev: MouseClickEvent) -> None:
        """A left click on an empty place of a plot puts the cursor there."""
        if self._result is None or ev.isAccepted() or ev.button() != Qt.MouseButton.LeftButton:
            return
        view = self.plots[name].getPlotItem().vb
        pos = ev.scenePos()
        if not view.sceneBoundingRect().contains(pos):
            return
        x = float(view.mapSceneToView(pos).x())
        x = min(max(x, 0.0), float(self._roll[-1]) if self._roll.size else 0.0)
        self.cursors[name].setValue(x)

    def _on_yaw_resized(self) -> None:
        main = self.plots["yaw"].getPlotItem().vb
        self.yaw_rate_view.setGeometry(main.sceneBoundingRect())
        self.yaw_rate_view.linkedViewChanged(main, self.yaw_rate_view.XAxis)

    # The read-out --------------------------------------------------------
    def _on_mouse_moved(self, name: str, pos: QPointF) -> None:
        view = self.plots[name].getPlotItem().vb
        if self._result is None or not view.sceneBoundingRect().contains(pos):
            return
        x = float(view.mapSceneToView(pos).x())
        self.readout.setText(self.readout_text(name, x))

    def readout_text(self, name: str, roll_number: float) -> str:
        """What the hover read-out says for plot ``name`` at ``roll_number`` [rolls]."""
        if self._roll.size == 0:
            return ""
        i = self._nearest(roll_number)
        parts = [f"roll {format_number(self._roll[i], 3)}",
                 f"t {format_number(self._times[i], 3)} s"]
        if name in READOUT_AXIS:
            parts.append(f"{READOUT_AXIS[name]}:")
        for label, quantity, values in self._hover.get(name, []):
            unit = self._system.label(quantity)
            parts.append(f"{label} {format_number(values[i], DECIMALS.get(quantity, 2))} {unit}")
        return "  ·  ".join(parts).replace(":  ·  ", ": ")

    def _nearest(self, roll_number: float) -> int:
        if self._monotonic:
            j = int(np.searchsorted(self._roll, roll_number))
            j = min(max(j, 1), self._roll.size - 1)
            return j - 1 if roll_number - self._roll[j - 1] <= self._roll[j] - roll_number else j
        return int(np.argmin(np.abs(self._roll - roll_number)))

    def _show_selection_readout(self) -> None:
        result = self._result
        t = self.selection.time
        if result is None or t is None:
            self.readout.setText("Hover over a plot to read its values · drag the vertical "
                                 "line or click in a plot to try an ejection time · click a "
                                 "star to select a solution")
            return
        which = (f"solution {self.selection.solution + 1}"
                 if self.selection.solution is not None else "cursor")
        self.readout.setText(f"{which}: roll {format_number(self.roll_number_at(t), 3)}  ·  "
                             f"t {format_number(t, 4)} s")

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
            self._show_selection_readout()
        elif event.type() == QEvent.Type.Resize and watched in self.plots.values():
            for name, widget in self.plots.items():
                if widget is watched:
                    self.fit_legend(name)
        return super().eventFilter(watched, event)

