"""The Scene view: the scene diagram where templates are placed.

A top view in the case frame (x along the road, y to the left, the case's
length unit): the underlay image, the road frame's axes, the survey points,
the templates as vehicle outlines (the case's length and width) at their
positions and yaws, numbered like Table 1, each with a heading handle at its
front; the model's path, the trip point, the vehicle at rest and the
occupant's point of rest with its tolerance circle.

The tools (:mod:`otm.gui.scene_tools`) turn clicks and drags into edits; the
File › Scene menu (:mod:`otm.gui.scene_dialogs`) loads the underlay and the
points. The view only draws what the document holds.
"""

from __future__ import annotations

import math

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import Qt, Signal
from PySide6.QtGui import QKeyEvent, QPen, QPixmap, QResizeEvent, QShowEvent, QTransform
from PySide6.QtWidgets import (
    QButtonGroup,
    QCheckBox,
    QGraphicsPixmapItem,
    QHBoxLayout,
    QLabel,
    QSlider,
    QToolButton,
    QVBoxLayout,
    QWidget,
)

from otm.core.model.scene import Affine, Scene, Underlay
from otm.core.model.scene_edit import template_positions
from otm.core.model.units import UnitSystem

from .document import Document
from .labels import SteadyLabel
from .legend import add_legend
from .plot_items import PointLabels, Polyline, steady_axes
from .plot_menu import PlotMenu
from .scene_tools import TOOLS, SceneTools, SceneViewBox
from .solutions_table import display_units
from .trajectory import circle, vehicle_outline

BLUE = (31, 119, 180)
ORANGE = (230, 120, 0)
GREEN = (30, 140, 30)
GREY = (120, 120, 120)
PURPLE = (130, 60, 160)
RED = (200, 30, 30)

LEGEND_MIN_HEIGHT = 300
"""Below this height [px] of the view its legend would hide the scene: it is left out."""

TOOL_LABELS = {"select": ("Select", "Click an outline to select its template; drag it to "
                          "move it, drag its front handle to turn it"),
               "add": ("Add Template", "Click where the next template's CG is (points snap); "
                       "turn it by its front handle, type its roll in the table"),
               "rest": ("Point of Rest", "Click where the occupant came to rest (points snap)")}


class Marks(pg.ScatterPlotItem):
    """Markers that leave every click to the tools (a ScatterPlotItem takes a click
    on its points)."""

    def mouseClickEvent(self, ev: object) -> None:  # noqa: N802 (pyqtgraph's name)
        ev.ignore()  # type: ignore[attr-defined]


def _pen(color: tuple[int, int, int], width: float = 1.5,
         style: Qt.PenStyle = Qt.PenStyle.SolidLine) -> QPen:
    return pg.mkPen(color=color, width=width, style=style)


class ScenePanel(QWidget):
    """The Scene view of the document.

    ``template_clicked(int)`` asks the table to select a template; :meth:`show_rows`
    highlights the templates selected there. Items are attributes in the case's
    length unit: ``outlines_item``, ``handles_item``, ``path_item``,
    ``rest_item``, ``points_item``, ``underlay_item``.
    """

    template_clicked = Signal(int)
    wanted = Signal()
    """The view is to be shown (a calibration or an import starts on it)."""

    def __init__(self, document: Document, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.document = document
        self.system: UnitSystem = display_units(document)
        self.selected_rows: list[int] = []
        self.last_notes: list[str] = []
        self._pixmap_path: str | None = None
        self._label_unit = ""
        self.plot = pg.PlotWidget(background="w", viewBox=SceneViewBox(enableMenu=False),
                                  axisItems=steady_axes(), enableMenu=False)
        self.view: SceneViewBox = self.plot.getViewBox()
        # The project's menu (copy, export, reset), not pyqtgraph's generic one.
        self.menu = PlotMenu(self.plot, "scene", None, self.view.enableAutoRange)
        self.plot.setAspectLocked(True, ratio=1.0)
        self.plot.showGrid(x=True, y=True, alpha=0.12)
        for name in ("left", "bottom"):
            self.plot.getAxis(name).enableAutoSIPrefix(False)
        self.plot.setMinimumSize(240, 160)
        self._build_items()
        self.tools = SceneTools(self)
        self.view.tools = self.tools
        self.prompt = SteadyLabel()
        self.prompt.setObjectName("scenePrompt")
        self.prompt.setStyleSheet("color: #444;")
        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)
        layout.setSpacing(3)
        layout.addLayout(self._build_bar())
        layout.addWidget(self.prompt)
        layout.addWidget(self.plot, 1)

        self._redraw_pending = False
        document.case_changed.connect(self._on_document_changed)
        document.result_changed.connect(self._on_document_changed)
        document.scene_changed.connect(self._on_scene_changed)
        self._on_scene_changed(document.scene)
        self.tools.set_tool("select")

    # Construction ------------------------------------------------------------
    def _build_bar(self) -> QHBoxLayout:
        bar = QHBoxLayout()
        bar.setSpacing(4)
        self.tool_buttons: dict[str, QToolButton] = {}
        group = QButtonGroup(self)
        group.setExclusive(True)
        for key in TOOLS:
            text, tip = TOOL_LABELS[key]
            button = QToolButton()
            button.setText(text)
            button.setToolTip(tip)
            button.setCheckable(True)
            button.clicked.connect(lambda _=False, k=key: self.tools.set_tool(k))
            group.addButton(button)
            bar.addWidget(button)
            self.tool_buttons[key] = button
        bar.addStretch(1)
        self.underlay_check = QCheckBox("Underlay")
        self.underlay_check.setToolTip("Show the underlay image")
        self.underlay_check.toggled.connect(self._on_visible_toggled)
        self.opacity_slider = QSlider(Qt.Orientation.Horizontal)
        self.opacity_slider.setRange(0, 100)
        self.opacity_slider.setFixedWidth(90)
        self.opacity_slider.setToolTip("The underlay's opacity")
        self.opacity_slider.sliderReleased.connect(self._on_opacity_released)
        self.opacity_slider.valueChanged.connect(self._preview_opacity)
        bar.addWidget(self.underlay_check)
        bar.addWidget(QLabel("opacity"))
        bar.addWidget(self.opacity_slider)
        return bar

    def _build_items(self) -> None:
        view = self.view
        self.underlay_item = QGraphicsPixmapItem()
        self.underlay_item.setZValue(-100)
        self.underlay_item.setTransformationMode(Qt.TransformationMode.SmoothTransformation)
        view.addItem(self.underlay_item, ignoreBounds=False)
        self.x_axis_item = pg.InfiniteLine(pos=0, angle=0, pen=_pen(GREY, 1, Qt.PenStyle.DashLine))
        self.y_axis_item = pg.InfiniteLine(pos=0, angle=90,
                                           pen=_pen(GREY, 1, Qt.PenStyle.DashLine))
        for line in (self.x_axis_item, self.y_axis_item):
            line.setZValue(-50)
            view.addItem(line, ignoreBounds=True)
        self.frame_label = pg.TextItem("origin", color=GREY, anchor=(1, 0))
        view.addItem(self.frame_label, ignoreBounds=True)
        self.path_item = Polyline(_pen((150, 150, 150), 1.0))
        self.outlines_item = Polyline(_pen(BLUE, 1.5), antialias=True)
        self.rest_outline_item = Polyline(_pen((60, 60, 60), 1.5, Qt.PenStyle.DashLine),
                                          antialias=True)
        self.selected_item = Polyline(_pen(ORANGE, 3.0), antialias=True)
        self.tolerance_item = Polyline(_pen(GREEN, 1.0, Qt.PenStyle.DotLine), antialias=True)
        self.calibration_item = Polyline(_pen(RED, 1.5, Qt.PenStyle.DashLine))
        for item in (self.path_item, self.outlines_item, self.rest_outline_item,
                     self.selected_item, self.tolerance_item, self.calibration_item):
            view.addItem(item)
        self.points_item = Marks(size=6, symbol="x", pen=_pen(PURPLE, 1.2),
                                              brush=None)
        self.point_labels = PointLabels(PURPLE)
        self.handles_item = Marks(size=8, symbol="o", pen=_pen(BLUE, 1.2),
                                               brush=pg.mkBrush(255, 255, 255))
        self.cg_item = Marks(size=4, symbol="o", pen=None,
                                          brush=pg.mkBrush(40, 40, 40))
        self.trip_item = Marks(size=11, symbol="t1", pen=_pen(GREEN, 1.5),
                                            brush=None)
        self.rest_item = Marks(size=13, symbol="+", pen=_pen(GREEN, 2.0),
                                            brush=None)
        self.marks_item = Marks(size=9, symbol="o", pen=_pen(RED, 1.5), brush=None)
        self.template_labels = PointLabels((20, 20, 20))
        for item in (self.points_item, self.point_labels, self.cg_item, self.handles_item,
                     self.trip_item, self.rest_item, self.marks_item, self.template_labels):
            view.addItem(item)
        self.legend = add_legend(self.plot.getPlotItem(), columns=3)
        for item, name in ((self.outlines_item, "templates"),
                           (self.rest_outline_item, "vehicle at rest"),
                           (self.path_item, "vehicle path (model)"),
                           (self.trip_item, "trip point"),
                           (self.rest_item, "occupant's point of rest"),
                           (self.points_item, "survey points")):
            self.legend.addItem(item, name)

    def show_scene_tab(self) -> None:
        """Ask the window to bring the view to the front."""
        self.wanted.emit()

    def resizeEvent(self, event: QResizeEvent) -> None:  # noqa: N802 (Qt's name)
        """The legend only where it leaves the scene room."""
        super().resizeEvent(event)
        self.legend.setVisible(self.plot.height() >= LEGEND_MIN_HEIGHT)

    def keyPressEvent(self, event: QKeyEvent) -> None:  # noqa: N802 (Qt's name)
        if event.key() == Qt.Key.Key_Escape and self.tools.calibration is not None:
            self.tools.stop_calibration()
            return
        super().keyPressEvent(event)

    # Units -------------------------------------------------------------------
    @property
    def per_metre(self) -> float:
        """Display length units per metre."""
        return 1.0 / self.system.factor("length")

    def to_view(self, x: float, y: float) -> tuple[float, float]:
        """A case-frame point [m] in the view's units."""
        return x * self.per_metre, y * self.per_metre

    def to_case(self, x: float, y: float) -> tuple[float, float]:
        """A view point (display units) in the case frame [m]."""
        return x / self.per_metre, y / self.per_metre

    # Reactions ---------------------------------------------------------------
    def _on_scene_changed(self, scene: Scene) -> None:
        self._show_underlay(scene.underlay)
        self._show_points(scene)
        self.redraw()

    def _show_underlay(self, underlay: Underlay | None, placement: Affine | None = None) -> None:
        """Draw ``underlay`` (or none) at ``placement`` (default: its own)."""
        item = self.underlay_item
        if underlay is None:
            item.setPixmap(QPixmap())
            self._pixmap_path = None
            self.underlay_check.setEnabled(False)
            self.opacity_slider.setEnabled(False)
            return
        if underlay.path != self._pixmap_path:
            item.setPixmap(QPixmap(underlay.path))
            self._pixmap_path = underlay.path
        m = placement or underlay.placement or self.tools.provisional_placement()
        k = self.per_metre
        a, b, c, d, e, f = (v * k for v in m)
        # QTransform maps (u, v) to (m11·u + m21·v + dx, m12·u + m22·v + dy).
        item.setTransform(QTransform(a, d, b, e, c, f))
        item.setOpacity(underlay.opacity)
        item.setVisible(underlay.visible)
        self.underlay_check.setEnabled(True)
        self.opacity_slider.setEnabled(True)
        self.underlay_check.blockSignals(True)
        self.underlay_check.setChecked(underlay.visible)
        self.underlay_check.blockSignals(False)
        self.opacity_slider.blockSignals(True)
        self.opacity_slider.setValue(round(underlay.opacity * 100))
        self.opacity_slider.blockSignals(False)

    def _show_points(self, scene: Scene) -> None:
        pts = [p for layer in scene.layers for p in layer.case_points()]
        k = self.per_metre
        xs = np.array([p[0] for p in pts]) * k
        ys = np.array([p[1] for p in pts]) * k
        self.points_item.setData(xs, ys)
        self._label_points()

    def _label_points(self) -> None:
        """The survey points' descriptions, but for a front point (T1F) and a template
        point where its template is (the outline's number names it)."""
        pts = [p for layer in self.document.scene.layers for p in layer.case_points()]
        at = template_positions(self.document.case)
        k, keep = self.per_metre, []
        for x, y, text in pts:
            name = text.strip().upper()
            if name.startswith("T") and name.endswith("F") and name[1:-1].isdigit():
                continue
            if name.startswith("T") and name[1:].isdigit() and int(name[1:]) < len(at) and \
                    math.hypot(at[int(name[1:])][0] - x, at[int(name[1:])][1] - y) < 0.01:
                continue
            keep.append((k * x, k * y, text))
        self.point_labels.set_labels([t for _, _, t in keep], [x for x, _, _ in keep],
                                     [y for _, y, _ in keep])

    def snap_points(self) -> list[tuple[float, float]]:
        """The survey points' positions [m] in the case frame (for snapping)."""
        return [(x, y) for layer in self.document.scene.layers
                for x, y, _ in layer.case_points()]

    def _on_visible_toggled(self, on: bool) -> None:
        underlay = self.document.scene.underlay
        if underlay is not None and underlay.visible != on:
            self.tools.change_underlay(visible=on)

    def _preview_opacity(self, value: int) -> None:
        self.underlay_item.setOpacity(value / 100)
        if not self.opacity_slider.isSliderDown():
            self._on_opacity_released()

    def _on_opacity_released(self) -> None:
        underlay = self.document.scene.underlay
        value = self.opacity_slider.value() / 100
        if underlay is not None and abs(underlay.opacity - value) > 1e-9:
            self.tools.change_underlay(opacity=value)

    def show_rows(self, rows: list[int]) -> None:
        """Highlight the templates ``rows`` (selected in the table)."""
        if rows != self.selected_rows:
            self.selected_rows = list(rows)
            self.redraw()

    # Drawing -----------------------------------------------------------------
    def outline(self, x: float, y: float, yaw: float) -> tuple[np.ndarray, np.ndarray]:
        """A template's outline at (x, y) [m], yaw [rad], in view units."""
        v, k = self.document.case.vehicle, self.per_metre
        return vehicle_outline(k * x, k * y, yaw, k * v.length, k * v.width)

    def poses(self) -> list[tuple[float, float, float]]:
        """Each template's (x, y) [m] and yaw [rad], as the scene shows them (a
        drag in progress moves or turns one)."""
        case = self.document.case
        poses = [(x, y, tp.yaw) for (x, y), tp in zip(template_positions(case),
                                                       case.templates, strict=True)]
        return self.tools.dragged(poses)

    def _on_document_changed(self, *_: object) -> None:
        """An edit or a new result: drawn now if the view can be seen, else when it
        is shown (a Scene tab behind the plots costs an edit nothing)."""
        if self.isVisibleTo(self.window()):
            self.redraw()
        else:
            self._redraw_pending = True

    def showEvent(self, event: QShowEvent) -> None:  # noqa: N802 (Qt's name)
        if self._redraw_pending:
            self.redraw()
        super().showEvent(event)

    def redraw(self, *_: object) -> None:
        """Draw the case and its result again (after an edit, a solve, a drag step)."""
        self._redraw_pending = False
        system = display_units(self.document)
        if system != self.system:
            self.system = system
            self._on_scene_changed(self.document.scene)
            return
        unit = system.label("length")
        if unit != self._label_unit:  # a new axis label lays the whole plot out again
            self._label_unit = unit
            self.plot.setLabel("bottom", f"x along the road ({unit})")
            self.plot.setLabel("left", f"y, left ({unit})")
        case, k = self.document.case, self.per_metre
        poses = self.poses()
        xs, ys, heads_x, heads_y, lines_x, lines_y = [], [], [], [], [], []
        for x, y, yaw in poses[:-1] if len(poses) > 1 else poses:
            ox, oy = self.outline(x, y, yaw)
            lines_x += [*ox, np.nan]
            lines_y += [*oy, np.nan]
        for x, y, yaw in poses:
            xs.append(k * x)
            ys.append(k * y)
            heads_x.append(k * (x + 0.5 * case.vehicle.length * math.cos(yaw)))
            heads_y.append(k * (y + 0.5 * case.vehicle.length * math.sin(yaw)))
        self.outlines_item.setData(lines_x, lines_y)
        self._label_points()
        if len(poses) > 1:
            self.rest_outline_item.setData(*self.outline(*poses[-1]))
        else:
            self.rest_outline_item.setData([], [])
        chosen = [i for i in self.selected_rows if 0 <= i < len(poses)]
        sel_x: list[float] = []
        sel_y: list[float] = []
        for i in chosen:
            ox, oy = self.outline(*poses[i])
            sel_x += [*ox, np.nan]
            sel_y += [*oy, np.nan]
        self.selected_item.setData(sel_x, sel_y)
        self.cg_item.setData(xs, ys)
        self.handles_item.setData(heads_x, heads_y)
        self.template_labels.set_labels([str(i) for i in range(len(poses))], xs, ys)
        self.trip_item.setData(xs[:1], ys[:1])
        rx, ry = self.tools.dragged_rest((case.rest.x, case.rest.y))
        self.rest_item.setData([k * rx], [k * ry])
        self.tolerance_item.setData(*circle(k * rx, k * ry, k * case.rest.tolerance))
        result = self.document.result
        if result is not None:
            curves = result.curves
            step = max(1, curves.vehicle_x.size // 800)
            self.path_item.setData(k * curves.vehicle_x[::step], k * curves.vehicle_y[::step])
        else:
            self.path_item.setData([], [])
        marks = self.tools.marks()
        self.marks_item.setData([k * x for x, _ in marks], [k * y for _, y in marks])
        self.frame_label.setPos(0, 0)
