"""What clicks and drags on the Scene view do.

Three tools: *Select* (a click on an outline selects its template in the table;
dragging an outline moves its template, dragging its front handle turns it,
dragging the point of rest moves it), *Add Template* (a click puts the next
template's CG there) and *Point of Rest* (a click puts the occupant's point of
rest there). Clicks near a survey point snap to it. A drag is drawn as it goes
and is one undoable edit when the button is released.

The underlay's calibration takes four clicks on the image (two a known
distance apart, then the origin and a point along the x axis), or two when a
world file gave the scale; it is one undoable step when it is done.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import pyqtgraph as pg
from PySide6.QtCore import QPointF, Qt
from PySide6.QtWidgets import QInputDialog, QWidget

from otm.core.model.scene import Affine, Pixel, Underlay, apply, framed, invert, scale_map
from otm.core.model.scene_edit import (
    add_template,
    inside_outline,
    move_template,
    nearest,
    set_rest,
    turn_template,
)

if TYPE_CHECKING:
    from .scene_view import ScenePanel

TOOLS = ("select", "add", "rest")

SNAP_PIXELS = 8.0
"""How near [screen px] a click must be to a point, a handle or the POR to take it."""

PROMPTS = {
    "scale1": "Calibrate: click the first of two points a known distance apart (Esc stops)",
    "scale2": "Calibrate: click the second point",
    "origin": "Calibrate: click the origin of the frame (the trip point)",
    "axis": "Calibrate: click a point along the x axis (the road's direction)",
}


@dataclass
class Drag:
    """A drag in progress: what it moves (``kind`` "move", "turn" or "rest", the
    template ``row``), where it started and where the pointer is [m]."""

    kind: str
    row: int
    start: tuple[float, float]
    now: tuple[float, float]


@dataclass
class Calibration:
    """A calibration in progress: the image, the clicks so far [px], the scale's
    map (once known) and the step."""

    underlay: Underlay
    step: str
    clicks: list[Pixel]
    to_plan: Affine | None = None
    scale: tuple[Pixel, Pixel, float] | None = None


class SceneViewBox(pg.ViewBox):
    """A ViewBox that hands left clicks and drags to the scene's tools first."""

    tools: SceneTools | None = None

    def mouseClickEvent(self, ev: Any) -> None:  # noqa: N802 (pyqtgraph's name)
        if ev.button() == Qt.MouseButton.LeftButton and self.tools is not None:
            if ev.double():  # its first click was one already
                ev.accept()
                return
            point = self.mapToView(ev.pos())
            if self.tools.click(point.x(), point.y()):
                ev.accept()
                return
        super().mouseClickEvent(ev)

    def mouseDragEvent(self, ev: Any, axis: int | None = None) -> None:  # noqa: N802
        if ev.button() == Qt.MouseButton.LeftButton and self.tools is not None:
            start = self.mapToView(ev.buttonDownPos())
            point = self.mapToView(ev.pos())
            if self.tools.drag((start.x(), start.y()), (point.x(), point.y()),
                               ev.isStart(), ev.isFinish()):
                ev.accept()
                return
        super().mouseDragEvent(ev, axis)


class SceneTools:
    """The tool in use, a drag or a calibration in progress, and the edits they make."""

    def __init__(self, panel: ScenePanel) -> None:
        self.panel = panel
        self.tool = "select"
        self.drag_state: Drag | None = None
        self.calibration: Calibration | None = None
        self.ask_distance: Callable[[str], float | None] = self._ask_distance
        """Asks the distance between the two scale points, in the case's length unit
        (None: cancelled); the tests give their own."""

    # State -------------------------------------------------------------------
    @property
    def document(self) -> Any:
        return self.panel.document

    def set_tool(self, tool: str) -> None:
        """Use ``tool`` ("select", "add" or "rest"); a calibration in progress stops."""
        self.tool = tool
        if self.calibration is not None:
            self.stop_calibration()
        self.panel.tool_buttons[tool].setChecked(True)
        self._prompt()

    def _prompt(self) -> None:
        if self.calibration is not None:
            text = PROMPTS[self.calibration.step]
        else:
            text = self.panel.tool_buttons[self.tool].toolTip()
        self.panel.prompt.setText(text)

    def _radius(self) -> float:
        """:data:`SNAP_PIXELS` in metres at the view's zoom."""
        w, h = self.panel.view.viewPixelSize()
        return SNAP_PIXELS * max(abs(w), abs(h)) / self.panel.per_metre

    def snapped(self, x: float, y: float) -> tuple[float, float]:
        """(x, y) [m], or the survey point within snapping distance of it."""
        points = self.panel.snap_points()
        i = nearest(points, x, y, self._radius())
        return points[i] if i is not None else (x, y)

    # Clicks ------------------------------------------------------------------
    def click(self, vx: float, vy: float) -> bool:
        """A left click at view point (vx, vy); whether it was used."""
        x, y = self.panel.to_case(vx, vy)
        if self.calibration is not None:
            self._calibration_click(x, y)
            return True
        if self.tool == "add":
            x, y = self.snapped(x, y)
            case = self.document.case
            self.document.edit(add_template(case, x, y),
                               f"Place template {len(case.templates)} on the scene")
            self.panel.template_clicked.emit(len(case.templates))
            return True
        if self.tool == "rest":
            x, y = self.snapped(x, y)
            self.document.edit(set_rest(self.document.case, x, y),
                               "Set the point of rest on the scene")
            return True
        row = self._outline_at(x, y)
        if row is None:
            return False
        self.panel.template_clicked.emit(row)
        return True

    def _outline_at(self, x: float, y: float) -> int | None:
        v = self.document.case.vehicle
        hits = [(math.hypot(x - px, y - py), i)
                for i, (px, py, yaw) in enumerate(self.panel.poses())
                if inside_outline(x, y, px, py, yaw, v.length, v.width)]
        return min(hits)[1] if hits else None

    # Drags -------------------------------------------------------------------
    def drag(self, start: tuple[float, float], now: tuple[float, float], first: bool,
             last: bool) -> bool:
        """A left drag from view point ``start`` to ``now``; whether it was used
        (a drag that takes nothing pans the view)."""
        if self.calibration is not None or self.tool != "select":
            return False
        s, n = self.panel.to_case(*start), self.panel.to_case(*now)
        if first:
            self.drag_state = self._grab(*s)
        state = self.drag_state
        if state is None:
            return False
        state.now = n
        if last:
            self.drag_state = None
            self._commit(state)
        self.panel.redraw()
        return True

    def _grab(self, x: float, y: float) -> Drag | None:
        """What a drag starting at (x, y) [m] takes: a heading handle, the point
        of rest, an outline, or nothing."""
        case, radius = self.document.case, self._radius()
        poses = self.panel.poses()
        half = case.vehicle.length / 2
        heads = [(px + half * math.cos(yaw), py + half * math.sin(yaw)) for px, py, yaw in poses]
        row = nearest(heads, x, y, radius)
        if row is not None:
            return Drag("turn", row, (x, y), (x, y))
        if nearest([(case.rest.x, case.rest.y)], x, y, radius) is not None:
            return Drag("rest", -1, (x, y), (x, y))
        row = self._outline_at(x, y)
        return Drag("move", row, (x, y), (x, y)) if row is not None else None

    def _moved(self, state: Drag, x: float, y: float) -> tuple[float, float]:
        return x + state.now[0] - state.start[0], y + state.now[1] - state.start[1]

    def dragged(self, poses: list[tuple[float, float, float]]
                ) -> list[tuple[float, float, float]]:
        """``poses`` with the template being dragged where the drag has it."""
        state = self.drag_state
        if state is None or not 0 <= state.row < len(poses):
            return poses
        out = list(poses)
        x, y, yaw = out[state.row]
        if state.kind == "move":
            out[state.row] = (*self._moved(state, x, y), yaw)
        elif state.kind == "turn":
            out[state.row] = (x, y, math.atan2(state.now[1] - y, state.now[0] - x))
        return out

    def dragged_rest(self, rest: tuple[float, float]) -> tuple[float, float]:
        """The point of rest [m], where a drag has it."""
        state = self.drag_state
        return state.now if state is not None and state.kind == "rest" else rest

    def _commit(self, state: Drag) -> None:
        case = self.document.case
        if state.kind == "rest":
            self.document.edit(set_rest(case, *self.snapped(*state.now)),
                               "Move the point of rest on the scene")
            return
        x, y, _ = self.panel.poses()[state.row]
        if state.kind == "move":
            nx, ny = self.snapped(*self._moved(state, x, y))
            self.document.edit(move_template(case, state.row, nx, ny),
                               f"Move template {state.row} on the scene")
        else:
            heading = math.atan2(state.now[1] - y, state.now[0] - x)
            self.document.edit(turn_template(case, state.row, heading),
                               f"Turn template {state.row} on the scene")
        self.panel.template_clicked.emit(state.row)

    # The underlay --------------------------------------------------------------
    def change_underlay(self, **changes: object) -> None:
        """The document's underlay with ``changes`` (opacity, visible), one undoable step."""
        scene = self.document.scene
        if scene.underlay is None:
            return
        what = "opacity" if "opacity" in changes else "visibility"
        self.document.set_scene(dataclasses.replace(
            scene, underlay=dataclasses.replace(scene.underlay, **changes)),
            f"Underlay {what}")

    def provisional_placement(self) -> Affine:
        """Where an image not yet calibrated is drawn: one pixel to one length unit
        of the case, rows downwards; once the scale is known, at that scale."""
        if self.calibration is not None and self.calibration.to_plan is not None:
            return self.calibration.to_plan
        s = self.panel.system.factor("length")
        return s, 0.0, 0.0, 0.0, -s, 0.0

    def start_calibration(self, underlay: Underlay, to_plan: Affine | None = None) -> None:
        """Calibrate ``underlay`` by clicks: from the scale (or with the world file's
        ``to_plan``, from the origin)."""
        self.drag_state = None
        self.calibration = Calibration(dataclasses.replace(underlay, placement=None),
                                       "origin" if to_plan is not None else "scale1", [],
                                       to_plan)
        self._show_pending()
        self.panel.view.autoRange()
        self._prompt()

    def stop_calibration(self) -> None:
        """Leave a calibration unfinished; the scene stays as it was."""
        self.calibration = None
        self.panel._on_scene_changed(self.document.scene)
        self._prompt()

    def _show_pending(self) -> None:
        cal = self.calibration
        assert cal is not None
        self.panel._show_underlay(cal.underlay, self.provisional_placement())
        self.panel.redraw()

    def marks(self) -> list[tuple[float, float]]:
        """The calibration's clicks so far [m], where the image is drawn now."""
        if self.calibration is None:
            return []
        m = self.provisional_placement()
        return [apply(m, *px) for px in self.calibration.clicks]

    def _calibration_click(self, x: float, y: float) -> None:
        cal = self.calibration
        assert cal is not None
        pixel = apply(invert(self.provisional_placement()), x, y)
        cal.clicks.append(pixel)
        if cal.step == "scale1":
            cal.step = "scale2"
        elif cal.step == "scale2":
            self._set_scale(cal)
        elif cal.step == "origin":
            cal.step = "axis"
        else:
            self._finish(cal)
            return
        self._show_pending()
        self._prompt()

    def _set_scale(self, cal: Calibration) -> None:
        p1, p2 = cal.clicks[-2], cal.clicks[-1]
        unit = self.panel.system.label("length")
        typed = self.ask_distance(unit)
        try:
            if typed is None:
                raise ValueError("no distance given")
            distance = typed * self.panel.system.factor("length")
            cal.to_plan = scale_map(p1, p2, distance)
        except ValueError as exc:
            self.panel.prompt.setText(f"{exc}: click the first point again")
            cal.clicks.clear()
            cal.step = "scale1"
            return
        cal.scale = (p1, p2, distance)
        cal.clicks.clear()
        cal.step = "origin"
        self.panel.view.autoRange()

    def _finish(self, cal: Calibration) -> None:
        origin, along = cal.clicks[-2], cal.clicks[-1]
        assert cal.to_plan is not None
        try:
            placement = framed(cal.to_plan, origin, along)
        except ValueError as exc:
            cal.clicks[:] = []
            cal.step = "origin"
            self.panel.prompt.setText(f"{exc}: click the origin again")
            return
        underlay = dataclasses.replace(
            cal.underlay, placement=placement, axis_points=(origin, along),
            scale_points=(cal.scale[0], cal.scale[1]) if cal.scale else None,
            scale_distance=cal.scale[2] if cal.scale else None)
        self.calibration = None
        self.document.set_scene(dataclasses.replace(self.document.scene, underlay=underlay),
                                "Place the underlay image")
        self.panel.view.autoRange()
        self._prompt()

    def _ask_distance(self, unit: str) -> float | None:
        parent: QWidget = self.panel
        value, ok = QInputDialog.getDouble(
            parent, "Scale of the image", f"Distance between the two points ({unit}):",
            10.0, 1e-6, 1e6, 3)
        return value if ok else None


def view_point(panel: ScenePanel, x: float, y: float) -> QPointF:
    """A case-frame point [m] in the plot widget's coordinates (for the tests'
    clicks and for tooltips)."""
    vx, vy = panel.to_view(x, y)
    scene_point = panel.view.mapViewToScene(QPointF(vx, vy))
    return panel.plot.mapFromScene(scene_point)
