"""The trajectory views (the paper's Figs 7 and 8): where the occupant went.

A top view of the scene (x along the road, y to the left): the templates, the
model's vehicle path, the vehicle's outline at trip, at the ejection and at
rest, the occupant's flight and slide and the actual point of rest with its
tolerance circle. A side view of the same ejection: height over the
horizontal distance from the ejection point, the flight parabola and the
slide on the ground. A box of numbers beside them.

The ejection shown is the selected solution, else a hypothetical ejection at
the cursor time, else the first solution. Every number comes from the
:class:`~otm.core.model.result.Result`; this module only converts units and draws.
"""

from __future__ import annotations

import math
from typing import cast

import numpy as np
import pyqtgraph as pg
from numpy.typing import NDArray
from PySide6.QtCore import QEvent, QObject, QPoint, QRect, Qt, QTimer
from PySide6.QtGui import QAction, QGuiApplication, QKeySequence, QPen, QResizeEvent
from PySide6.QtWidgets import QGridLayout, QHBoxLayout, QLabel, QSplitter, QVBoxLayout, QWidget

from otm.core import Result
from otm.core.analysis.overrun import Overrun, overrun_at
from otm.core.files.tables import SOLUTION_COLUMNS, columns
from otm.core.model.result import Ejection
from otm.core.model.units import UnitSystem

from .document import Document
from .labels import SteadyLabel
from .legend import add_legend
from .pgutil import (
    RangeFrame,
    Span,
    bounds_never_count,
    cache_plot_furniture,
    set_data,
    settle,
    span,
)
from .plot_items import Markers, PointLabels, Polyline, steady_axes
from .plot_menu import PlotMenu
from .selection import Selection
from .solutions_table import display_units

FloatArray = NDArray[np.float64]

BLUE = (31, 119, 180)
PURPLE = (148, 52, 160)
RED = (214, 39, 40)
ORANGE = (230, 120, 0)
GREEN = (30, 140, 30)
GREY = (110, 110, 110)

PATH_POINTS = 800
"""About how many points of the vehicle path the top view draws (the path is
smooth; the result has ~6,000 samples of it)."""

LEGEND_MIN_HEIGHT = 230
"""Below this height [px] of the top view its legend would hide the scene: it is left out."""

NUMBER_KEYS = ("roll", "t", "vehicle_speed", "ejection_speed", "launch_angle",
               "vertical_landing_speed", "max_height", "air_distance", "slide_distance",
               "total_distance", "mu_slide", "miss")
"""The numbers shown for an ejection, as keys of ``otm.core.files.tables.SOLUTION_COLUMNS``."""

NUMBER_LABELS = {
    "roll": "roll number", "t": "time", "vehicle_speed": "vehicle speed",
    "ejection_speed": "ejection speed", "launch_angle": "launch angle",
    "vertical_landing_speed": "landing v_z", "max_height": "max. height",
    "air_distance": "in the air", "slide_distance": "slide at μ*",
    "total_distance": "air + slide", "mu_slide": "friction μ*", "miss": "miss",
}
"""Short row names of the numbers box; the tooltips give the columns' full names."""


def vehicle_outline(x: float, y: float, yaw: float, length: float,
                    width: float) -> tuple[FloatArray, FloatArray]:
    """The outline of a ``length`` × ``width`` vehicle centred on (x, y), yawed ``yaw`` [rad].

    Returns the closed rectangle (front left, rear left, rear right, front
    right, front left), a NaN break, and a line from the centre to the middle
    of the front so that the heading shows. Same unit as the inputs.
    """
    local = np.array([[0.5, 0.5], [-0.5, 0.5], [-0.5, -0.5], [0.5, -0.5], [0.5, 0.5],
                      [np.nan, np.nan], [0.0, 0.0], [0.5, 0.0]]) * [length, width]
    c, s = math.cos(yaw), math.sin(yaw)
    return x + c * local[:, 0] - s * local[:, 1], y + s * local[:, 0] + c * local[:, 1]


def circle(x: float, y: float, radius: float, points: int = 73) -> tuple[FloatArray, FloatArray]:
    """A closed circle of ``radius`` around (x, y), as polyline coordinates."""
    a = np.linspace(0.0, 2.0 * np.pi, points)
    return x + radius * np.cos(a), y + radius * np.sin(a)


def _curve(plot: pg.PlotWidget, x: list[float], y: list[float], **opts: object
           ) -> Markers | Polyline:
    """An item on ``plot`` that its range frame, not its bounds, keeps in view:
    markers (``symbol`` given, with PlotDataItem's symbolSize, symbolPen and
    symbolBrush) as :class:`Markers`, a line (``pen``, ``antialias``) as a
    :class:`Polyline`; either is listed in the plot's legend when it has a
    ``name`` (both cost a fraction of a PlotDataItem's setData and paint)."""
    item: Markers | Polyline
    name = cast("str | None", opts.get("name"))
    if "symbol" in opts:
        item = Markers(x=x, y=y, symbol=opts["symbol"], size=opts.get("symbolSize", 7),
                       pen=pg.mkPen(opts.get("symbolPen")),
                       brush=pg.mkBrush(opts.get("symbolBrush")), name=name)
    else:
        item = Polyline(cast(QPen, opts["pen"]), name=name,
                        antialias=bool(opts.get("antialias", False)))
        item.setData(x, y)
    box = plot.getPlotItem()
    box.addItem(item, ignoreBounds=True)
    if name is not None and box.legend is not None and isinstance(item, Polyline):
        box.legend.addItem(item, name)  # a PlotItem lists only its data items itself
    return item


def _pen(color: tuple[int, int, int], width: float = 1.5,
         style: Qt.PenStyle = Qt.PenStyle.SolidLine) -> QPen:
    return pg.mkPen(color=color, width=width, style=style)


class TrajectoryPanel(QWidget):
    """Top and side views of one ejection, with its numbers.

    ``ejection`` is the ejection shown (None when there is none); ``title``
    says which; ``numbers`` maps the keys of :data:`NUMBER_KEYS` to the value
    labels. Plot items are attributes (``flight_item``, ``slide_item``,
    ``outline_items['trip'|'ejection'|'rest']``, ``tolerance_item``…) whose
    data are in the case's length unit.
    """

    def __init__(self, document: Document, selection: Selection,
                 parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.document = document
        self.selection = selection
        self.ejection: Ejection | None = None
        self.overrun: Overrun | None = None
        """The overrun of the ejection shown (otm.core.analysis.overrun), if any."""
        self._system: UnitSystem = display_units(document)
        self._label_unit = ""
        self._scene_span: tuple[Span | None, Span | None] = (None, None)

        self.title = SteadyLabel()
        self.title.setObjectName("trajectoryTitle")
        bold = self.title.font()
        bold.setBold(True)
        self.title.setFont(bold)
        self.top = self._plot()
        self.top.installEventFilter(self)
        self.side = self._plot()
        self.menus = {name: PlotMenu(plot, f"trajectory_{name}", None,
                                     plot.getViewBox().enableAutoRange)
                      for name, plot in (("top", self.top), ("side", self.side))}
        self._build_top_items()
        self._build_side_items()
        self.frames = {"top": RangeFrame(self.top.getViewBox()),
                       "side": RangeFrame(self.side.getViewBox())}
        self.numbers_box, self.numbers = self._build_numbers()
        for plot in (self.top, self.side):
            cache_plot_furniture(plot.getPlotItem())
        # The legend moves to the top view's emptiest corner once the view has
        # taken its new range and data (after the paint that shows them).
        self._clear_legend = QTimer(self)
        self._clear_legend.setSingleShot(True)
        self._clear_legend.setInterval(0)
        top_view = self.top.getViewBox()
        self._clear_legend.timeout.connect(lambda: self.legend.keep_clear(top_view))
        top_view.sigTransformChanged.connect(self._clear_legend.start)

        self.splitter = QSplitter(Qt.Orientation.Vertical)
        self.splitter.addWidget(self.top)
        self.splitter.addWidget(self.side)
        self.splitter.setStretchFactor(0, 3)
        self.splitter.setStretchFactor(1, 2)
        self.splitter.setChildrenCollapsible(False)
        body = QHBoxLayout()
        body.setContentsMargins(0, 0, 0, 0)
        body.addWidget(self.splitter, 1)
        body.addWidget(self.numbers_box, 0, Qt.AlignmentFlag.AlignTop)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)
        layout.setSpacing(4)
        layout.addWidget(self.title)
        layout.addLayout(body, 1)

        selection.changed.connect(self._on_selection_changed)
        document.result_changed.connect(self._on_result_changed)
        document.problems_changed.connect(self._on_problems_changed)
        document.case_changed.connect(self._on_case_changed)
        self._on_result_changed()

    # Construction ------------------------------------------------------------
    @staticmethod
    def _plot() -> pg.PlotWidget:
        # pyqtgraph's own menu is never built: the view's menu is PlotMenu's.
        plot = pg.PlotWidget(background="w", axisItems=steady_axes(), enableMenu=False)
        plot.setAspectLocked(True, ratio=1.0)
        plot.getViewBox().setDefaultPadding(0.06)  # room for the text labels at the edges
        plot.showGrid(x=True, y=True, alpha=0.15)
        for name in ("left", "bottom"):
            axis = plot.getAxis(name)
            axis.setPen(GREY)
            axis.setTextPen((60, 60, 60))
            # The labels carry their units; with an automatic SI prefix every new
            # range would lay the label out again.
            axis.enableAutoSIPrefix(False)
        plot.setMinimumSize(160, 90)
        return plot

    def _build_top_items(self) -> None:
        top = self.top
        top.getViewBox().setDefaultPadding(0.1)  # the point numbers stand above the points
        self.legend = add_legend(top.getPlotItem(), columns=2)
        self.path_item = _curve(top, [], [], pen=_pen((150, 150, 150), 1.0),
                                  name="vehicle path (model)")
        self.templates_item = _curve(top, [], [], pen=None, symbol="o", symbolSize=4,
                                       symbolPen=None, symbolBrush=(40, 40, 40),
                                       name="templates")
        self.template_labels = PointLabels((90, 90, 90))
        top.addItem(self.template_labels, ignoreBounds=True)
        self.outline_items = {
            "trip": _curve(top, [], [], pen=_pen(GREY, 1.0), connect="finite",
                             name="vehicle at trip"),
            "ejection": _curve(top, [], [], pen=_pen(BLUE, 2.0), connect="finite",
                                 name="vehicle at ejection"),
            "rest": _curve(top, [], [], pen=_pen(GREY, 1.0, Qt.PenStyle.DashLine),
                             connect="finite", name="vehicle at rest"),
            "overrun": _curve(top, [], [], pen=_pen(PURPLE, 2.0, Qt.PenStyle.DotLine),
                                connect="finite", name="vehicle at overrun"),
        }
        self.contact_item = _curve(top, [], [], pen=None, symbol="o", symbolSize=8,
                                   symbolPen=_pen(PURPLE, 1.5), symbolBrush=None)
        self.flight_item = _curve(top, [], [], pen=_pen(RED, 2.0), name="flight", antialias=True)
        self.slide_item = _curve(top, [], [], pen=_pen(ORANGE, 2.0, Qt.PenStyle.DashLine),
                                   name="slide (μ*)")
        self.computed_rest_item = _curve(top, [], [], pen=None, symbol="x", symbolSize=9,
                                           symbolPen=_pen(RED, 1.5), symbolBrush=None,
                                           name="computed POR")
        self.actual_rest_item = _curve(top, [], [], pen=None, symbol="+", symbolSize=11,
                                         symbolPen=_pen(GREEN, 1.5), symbolBrush=None,
                                         name="actual POR")
        self.tolerance_item = _curve(top, [], [], pen=_pen(GREEN, 1.0, Qt.PenStyle.DotLine),
                                       antialias=True)

    def _build_side_items(self) -> None:
        side = self.side
        self.ground_item = _curve(side, [], [], pen=_pen((160, 160, 160), 1.0))
        self.side_flight_item = _curve(side, [], [], pen=_pen(RED, 2.0), antialias=True)
        self.side_slide_item = _curve(side, [], [], pen=_pen(ORANGE, 3.0))
        self.max_height_item = _curve(side, [], [], pen=_pen(BLUE, 1.0, Qt.PenStyle.DashLine))
        self.max_height_label = pg.TextItem("", color=BLUE, anchor=(0.0, 0.5))
        side.addItem(self.max_height_label, ignoreBounds=True)
        bounds_never_count(self.max_height_label)
        self.side_points_item = _curve(side, [], [], pen=None, symbol="o", symbolSize=5,
                                          symbolPen=None, symbolBrush=(40, 40, 40))
        self.side_message = QLabel(side)
        self.side_message.setAlignment(Qt.AlignmentFlag.AlignCenter)
        self.side_message.setStyleSheet("color: #666; background: transparent;")
        self.side_message.setAttribute(Qt.WidgetAttribute.WA_TransparentForMouseEvents)
        side.installEventFilter(self)

    def _build_numbers(self) -> tuple[QWidget, dict[str, QLabel]]:
        box = QWidget()
        box.setObjectName("trajectoryNumbers")
        grid = QGridLayout(box)
        grid.setContentsMargins(6, 0, 2, 0)
        grid.setHorizontalSpacing(8)
        grid.setVerticalSpacing(1)
        values: dict[str, QLabel] = {}
        for row, column in enumerate(columns(SOLUTION_COLUMNS, NUMBER_KEYS)):
            name = QLabel(NUMBER_LABELS[column.key])
            name.setStyleSheet("color: #555;")
            name.setToolTip(f"{column.symbol}: {column.name}")
            value = SteadyLabel("—", samples=["−000.0 km/h"])
            value.setAlignment(Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter)
            value.setToolTip(f"{column.symbol}: {column.name}")
            grid.addWidget(name, row, 0)
            grid.addWidget(value, row, 1)
            values[column.key] = value
        # Copied all at once, with their names (labels whose text can be selected
        # lay out and paint a text document each; these change on every edit).
        copy = QAction("Copy the numbers", box)
        copy.setShortcut(QKeySequence.StandardKey.Copy)
        copy.setShortcutContext(Qt.ShortcutContext.WidgetWithChildrenShortcut)
        copy.triggered.connect(self.copy_numbers)
        box.addAction(copy)
        box.setContextMenuPolicy(Qt.ContextMenuPolicy.ActionsContextMenu)
        box.setFocusPolicy(Qt.FocusPolicy.ClickFocus)  # a click, then Ctrl+C
        box.setToolTip("Right-click, or click and press Ctrl+C, to copy the numbers")
        return box, values

    def numbers_text(self) -> str:
        """The title and the numbers box, one "name<TAB>value" line each."""
        lines = [self.title.text()]
        for column in columns(SOLUTION_COLUMNS, NUMBER_KEYS):
            lines.append(f"{NUMBER_LABELS[column.key]}\t{self.numbers[column.key].text()}")
        return "\n".join(lines)

    def copy_numbers(self) -> None:
        """Put :meth:`numbers_text` on the clipboard (to paste into a report or a sheet)."""
        QGuiApplication.clipboard().setText(self.numbers_text())

    # Reactions ---------------------------------------------------------------
    def _on_result_changed(self, *_: object) -> None:
        self._system = display_units(self.document)
        self._draw_scene()
        self._on_selection_changed()

    def _on_case_changed(self, *_: object) -> None:
        if display_units(self.document) != self._system:
            self._on_result_changed()

    def _on_problems_changed(self, *_: object) -> None:
        self._show_title()

    def _on_selection_changed(self) -> None:
        self.ejection = self._chosen_ejection()
        result = self.document.result
        self.overrun = overrun_at(result, self.ejection) if (
            result is not None and self.ejection is not None) else None
        self._draw_ejection()
        self._show_numbers()
        self._show_title()
        settle(self.top, self.side)
        self._clear_legend.start()

    # What to show ------------------------------------------------------------
    def _selected_solution(self, result: Result) -> int | None:
        index = self.selection.solution
        return index if index is not None and 0 <= index < len(result.solutions) else None

    def _chosen_ejection(self) -> Ejection | None:
        result = self.document.result
        if result is None:
            return None
        index = self._selected_solution(result)
        if index is not None:
            return result.solutions[index]
        if self.selection.time is not None:
            return result.ejection_at(self.selection.time)
        return result.solutions[0] if result.solutions else None

    def _show_title(self) -> None:
        result = self.document.result
        if result is None:
            text = "Not solved yet"
        else:
            index = self._selected_solution(result)
            time = self.selection.time
            if index is None and time is None and result.solutions:
                index = 0
            if index is not None:
                roll = abs(result.solutions[index].roll_number)
                text = f"Solution {index + 1} at {roll:.2f} rolls"
            elif time is not None:
                roll = abs(self.ejection.roll_number if self.ejection else
                           float(np.interp(time, result.curves.t, result.curves.roll_number)))
                text = (f"Cursor at {roll:.2f} rolls (not a solution)" if self.ejection
                        else f"Cursor at {roll:.2f} rolls: no ejection possible at this "
                             "roll angle")
            else:
                text = "No solution: pick a time on the plots to see a hypothetical ejection"
        if result is not None and self.overrun is not None:
            text += f" · the vehicle overruns the occupant at t = {self.overrun.t:.3f} s"
        if self.document.stale:
            text += " — out of date: the case has problems"
        self.title.setText(text)

    def _show_numbers(self) -> None:
        system, e = self._system, self.ejection
        for column in columns(SOLUTION_COLUMNS, NUMBER_KEYS):
            label = self.numbers[column.key]
            if e is None:
                label.setText("—")
                continue
            unit = column.unit(system)
            text = column.text(e, system)
            label.setText(f"{text} {unit}" if unit and column.quantity != "roll" else text)

    # Drawing -----------------------------------------------------------------
    @property
    def _per_metre(self) -> float:
        """Case length units per metre: multiply an SI length by this to show it."""
        return 1.0 / self._system.factor("length")

    def _draw_scene(self) -> None:
        """What does not depend on the ejection: the path, templates and the POR."""
        result = self.document.result
        unit = self._system.label("length")
        if unit != self._label_unit:  # a new axis label lays the whole plot out again
            self._label_unit = unit
            self.top.setLabel("bottom", f"x along the road ({unit})")
            self.top.setLabel("left", f"y, left ({unit})")
            self.side.setLabel("bottom", f"horizontal distance from the ejection ({unit})")
            self.side.setLabel("left", f"height ({unit})")
        if result is None:
            for item in (self.path_item, self.templates_item, self.actual_rest_item,
                         self.tolerance_item, self.outline_items["trip"],
                         self.outline_items["rest"]):
                item.setData([], [])
            self._set_template_labels([], np.empty(0), np.empty(0))
            return
        curves, case, k = result.curves, result.case, self._per_metre
        path_x, path_y = k * curves.vehicle_x, k * curves.vehicle_y
        step = max(1, path_x.size // PATH_POINTS)  # the path has no gaps: every step-th point
        self.path_item.setData(np.append(path_x[::step], path_x[-1]),
                               np.append(path_y[::step], path_y[-1]))
        xs = np.array([row.x for row in result.templates])
        ys = np.array([row.y for row in result.templates])
        set_data(self.templates_item, k * xs, k * ys)
        self._set_template_labels([row.point for row in result.templates], k * xs, k * ys)
        outlines = []
        for key, row in (("trip", result.templates[0]), ("rest", result.templates[-1])):
            outlines.append(self._outline(row.x, row.y, row.yaw))
            set_data(self.outline_items[key], *outlines[-1], connect="finite")
        set_data(self.actual_rest_item, [k * case.rest.x], [k * case.rest.y])
        ring = circle(k * case.rest.x, k * case.rest.y, k * case.rest.tolerance)
        set_data(self.tolerance_item, *ring)
        self._scene_span = (span(path_x, k * xs, ring[0], *(o[0] for o in outlines)),
                            span(path_y, k * ys, ring[1], *(o[1] for o in outlines)))

    def _outline(self, x: float, y: float, yaw: float) -> tuple[FloatArray, FloatArray]:
        vehicle, k = self.document.result.case.vehicle, self._per_metre  # type: ignore[union-attr]
        return vehicle_outline(k * x, k * y, yaw, k * vehicle.length, k * vehicle.width)

    def _set_template_labels(self, points: list[int], xs: FloatArray,
                             ys: FloatArray) -> None:
        self.template_labels.set_labels([str(p) for p in points], xs, ys)

    def _draw_ejection(self) -> None:
        e, k = self.ejection, self._per_metre
        ejection_items = (self.outline_items["ejection"], self.flight_item, self.slide_item,
                          self.computed_rest_item, self.side_flight_item,
                          self.side_slide_item, self.max_height_item, self.ground_item,
                          self.side_points_item)
        overrun = self.overrun if e is not None else None
        if overrun is None:  # mostly none, edit after edit: nothing to set again
            set_data(self.outline_items["overrun"], [], [])
            set_data(self.contact_item, [], [])
        else:
            set_data(self.outline_items["overrun"],
                     *self._outline(overrun.vehicle_x, overrun.vehicle_y, overrun.vehicle_yaw))
            set_data(self.contact_item, [k * overrun.x], [k * overrun.y])
        if e is None:
            for item in ejection_items:
                item.setData([], [])
            self.frames["top"].fit(*self._scene_span)
            self.max_height_label.setText("")
            cursor = self.selection.time is not None and self.document.result is not None
            self.side_message.setText("no ejection possible at this roll angle" if cursor
                                      else "no ejection to show")
            self.side_message.show()
            return
        self.side_message.hide()
        outline = self._outline(e.vehicle_x, e.vehicle_y, e.yaw)
        self.outline_items["ejection"].setData(*outline)
        path = e.flight_path()
        fx, fy, fz = k * path[:, 0], k * path[:, 1], k * path[:, 2]
        self.flight_item.setData(fx, fy)
        slides = math.isfinite(e.rest_x) and math.isfinite(e.rest_y)
        if slides:
            self.slide_item.setData([fx[-1], k * e.rest_x], [fy[-1], k * e.rest_y])
            self.computed_rest_item.setData([k * e.rest_x], [k * e.rest_y])
        else:
            self.slide_item.setData([], [])
            self.computed_rest_item.setData([], [])

        along = np.hypot(fx - fx[0], fy - fy[0])
        land = float(along[-1])
        rest = land + (float(k * e.slide_distance) if slides else 0.0)
        self.side_flight_item.setData(along, fz)
        self.side_slide_item.setData([land, rest] if slides else [], [0.0, 0.0] if slides else [])
        self.ground_item.setData([min(0.0, float(along.min())), rest], [0.0, 0.0])
        self.side_points_item.setData([0.0, land] + ([rest] if slides else []),
                                      [float(fz[0]), 0.0] + ([0.0] if slides else []))
        h_max = float(k * e.max_height)
        self.max_height_item.setData([0.0, land], [h_max, h_max])
        x_span, y_span = self._scene_span
        self.frames["top"].fit(span(x_span or [], outline[0], fx, [k * e.rest_x]),
                               span(y_span or [], outline[1], fy, [k * e.rest_y]))
        self.frames["side"].fit(span(along, [rest, 0.0]), span(fz, [0.0, h_max]))
        unit = self._system.label("length")
        text = f"h_max {h_max:.2f} {unit}"
        if text != self.max_height_label.toPlainText():  # a new text lays the item out again
            self.max_height_label.setText(text)
        self.max_height_label.setPos(land, h_max)

    # Layout ------------------------------------------------------------------
    def eventFilter(self, watched: QObject, event: QEvent) -> bool:  # noqa: N802 (Qt's name)
        if isinstance(event, QResizeEvent):
            if watched is self.top:
                self.legend.setVisible(event.size().height() >= LEGEND_MIN_HEIGHT)
            elif watched is self.side:
                self.side_message.setGeometry(QRect(QPoint(0, 0), event.size()))
        return super().eventFilter(watched, event)

    def resizeEvent(self, event: QResizeEvent) -> None:  # noqa: N802 (Qt's name)
        """Plots side by side when the panel is much wider than tall, else stacked."""
        super().resizeEvent(event)
        size = self.splitter.size()
        wide = size.width() > 2.6 * max(size.height(), 1)
        orientation = Qt.Orientation.Horizontal if wide else Qt.Orientation.Vertical
        if self.splitter.orientation() != orientation:
            self.splitter.setOrientation(orientation)
