"""The selection as the four plots show it and change it: the solutions'
stars, the ejection-time cursor, and the read-out under the plots.

The stars on the point-of-rest plots (Figs 5–6) stand at each solution's
roll number and point of rest; the selected one is larger and coloured as
the cursor, and clicking a star selects its solution. A vertical line in
every plot stands at the selection's ejection time, as |roll number|
|θ|/360° [rolls] (the plots' shared x axis). Dragging one line, or clicking
an empty place in a plot, moves them all and sets the selection's cursor
time. Hovering over a plot reads its lines' values at the nearest sample;
leaving it, the read-out tells the selection again.
"""

from __future__ import annotations

import numpy as np
import pyqtgraph as pg
from numpy.typing import NDArray
from pyqtgraph.GraphicsScene.mouseEvents import MouseClickEvent
from PySide6.QtCore import QObject, QPointF, QSignalBlocker, Qt
from PySide6.QtWidgets import QLabel

from otm.core import Result
from otm.core.files.tables import format_number
from otm.core.model.units import Quantity, UnitSystem

from .pgutil import bounds_never_count
from .plot_items import Markers
from .plot_look import (
    CURSOR,
    CURSOR_PENS,
    INK,
    ORANGE,
    SOLUTION_LOOK,
    SOLUTION_SIZE,
    cosmetic_pen,
)
from .selection import Selection

FloatArray = NDArray[np.float64]

HoverLines = dict[str, list[tuple[str, Quantity, FloatArray]]]
"""Per plot, the lines the read-out lists: label, quantity and values in the case's units."""

DECIMALS: dict[Quantity, int] = {"length": 1, "rate": 1, "angle": 1, "time": 3, "roll": 3}
"""Digits shown by the hover read-out, per quantity."""

READOUT_AXIS = {"longitudinal": "along the road, x", "lateral": "across the road, y"}
"""What the lengths the read-out lists measure, for the two point-of-rest plots."""

STAR_PLOTS = {"longitudinal": "rest_x", "lateral": "rest_y"}
"""The plots with the solutions' stars, and the Solution field each plots."""


class SelectionView(QObject):
    """The solutions' stars ``stars[plot]`` on the point-of-rest plots, the
    cursor lines ``lines[plot]`` in each of ``plots`` and the two-line hover
    ``readout`` (a label for the owner to lay out), for the last result
    given to :meth:`set_result`.
    """

    def __init__(self, plots: dict[str, pg.PlotWidget], selection: Selection,
                 parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.selection = selection
        self._plots = plots
        self._first = next(iter(plots))
        self._result: Result | None = None
        self._stars_shown: tuple[int, int | None] | None = None  # stars' count, selected
        self._roll: FloatArray = np.zeros(0)
        self._times: FloatArray = np.zeros(0)
        self._monotonic = True
        self._hover: HoverLines = {}
        self._system: UnitSystem | None = None
        self._moving = False
        self.readout = QLabel()
        self.readout.setTextFormat(Qt.TextFormat.PlainText)
        self.readout.setWordWrap(True)
        self.readout.setStyleSheet("QLabel { color: #202020; padding: 2px 4px; }")
        # Two lines, always: a read-out that grew on hover would make the plots jump.
        self.readout.setFixedHeight(2 * self.readout.fontMetrics().lineSpacing() + 8)
        self.readout.setAlignment(Qt.AlignmentFlag.AlignLeft | Qt.AlignmentFlag.AlignTop)
        self.stars: dict[str, Markers] = {}
        for name in STAR_PLOTS:
            stars = Markers(symbol="star", size=SOLUTION_SIZE,
                            pen=pg.mkPen(INK, width=1.2), brush=pg.mkBrush(ORANGE),
                            name="solutions", hoverable=True,
                            tip=lambda x, y, data, name=name: self.star_tip(name, x, y, data),
                            hoverPen=pg.mkPen(CURSOR, width=2), antialias=True)
            stars.setZValue(20)
            stars.sigClicked.connect(self._on_star_clicked)
            plots[name].getPlotItem().addItem(stars, ignoreBounds=True)
            self.stars[name] = stars
        self.lines: dict[str, pg.InfiniteLine] = {}
        for name, widget in plots.items():
            line = pg.InfiniteLine(pos=0.0, angle=90, movable=True,
                                   pen=cosmetic_pen(CURSOR, width=1.5),
                                   hoverPen=cosmetic_pen(CURSOR, width=3.0))
            line.setZValue(30)
            line.sigPositionChanged.connect(self._on_moved)
            widget.getPlotItem().addItem(line, ignoreBounds=True)
            bounds_never_count(line)
            self.lines[name] = line
            widget.scene().sigMouseMoved.connect(
                lambda pos, name=name: self._on_mouse_moved(name, pos))
            widget.scene().sigMouseClicked.connect(
                lambda ev, name=name: self._on_plot_clicked(name, ev))

    # The result --------------------------------------------------------------
    @property
    def roll(self) -> FloatArray:
        """The result's samples of |roll number| [rolls]."""
        return self._roll

    def set_result(self, result: Result, times: FloatArray, roll: FloatArray,
                   hover: HoverLines, system: UnitSystem) -> None:
        """``result``, its ejection times ``times`` [s] and |roll number| ``roll``
        [rolls] at them, and the lines the read-out lists (in ``system``)."""
        self._result = result
        self._times, self._roll = times, roll
        self._monotonic = bool(np.all(np.diff(roll) >= 0.0))
        self._hover, self._system = hover, system

    def set_end(self, end: float) -> None:
        """Keep the lines within 0–``end`` [rolls] and put them at the selection."""
        for line in self.lines.values():
            if tuple(line.maxRange) != (0.0, end):  # new bounds move and repaint the line
                line.setBounds((0.0, end))
        self.place()

    def roll_number(self) -> float | None:
        """The cursor's roll number |θ|/360° [rolls], or None when no time is selected."""
        if self.selection.time is None:
            return None
        return float(self.lines[self._first].value())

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

    # The stars -----------------------------------------------------------------
    def draw_stars(self) -> None:
        """Put the result's solutions into the stars, the selected one marked."""
        result, system = self._result, self._system
        if result is None or system is None:
            return
        length = system.factor("length")
        chosen = self.selection.solution
        look = [SOLUTION_LOOK[i == chosen] for i in range(len(result.solutions))]
        xs = [abs(s.roll_number) for s in result.solutions]
        shown = (len(xs), chosen)  # the stars' number and looks
        for name, attr in STAR_PLOTS.items():
            ys = [getattr(s, attr) / length for s in result.solutions]
            markers = self.stars[name]
            if shown == self._stars_shown and markers.move_to(xs, ys):
                continue  # an edit moved the stars: their looks stay
            markers.setData(
                x=xs, y=ys, size=[size for size, _, _ in look],
                brush=[brush for _, brush, _ in look], pen=[pen for _, _, pen in look],
                data=list(range(len(result.solutions))))
        self._stars_shown = shown

    def star_tip(self, name: str, x: float, y: float, data: object) -> str:
        """The tooltip of a solution's star: its 1-based number, roll number and
        point of rest, in the case's units."""
        number = int(data) + 1 if isinstance(data, int | np.integer) else "?"
        unit = self._system.label("length") if self._system is not None else ""
        axis = "x" if name == "longitudinal" else "y"
        return (f"Solution {number}\nroll number {format_number(x, 3)}\n"
                f"point of rest {axis} = {format_number(y, 1)} {unit}\nclick to select it")

    def click_solution(self, index: int) -> None:
        """Select solution ``index`` as a click on its star does."""
        if self._result is None or not 0 <= index < len(self._result.solutions):
            raise IndexError(index)
        self.selection.select_solution(index, self._result.solutions[index].t)

    def _on_star_clicked(self, item: pg.ScatterPlotItem, points: list, event: object) -> None:
        if len(points) == 0 or self._result is None:
            return
        self.click_solution(int(points[0].data()))

    # The cursor ------------------------------------------------------------------
    def place(self) -> None:
        """Put every line at the selection's time (faint where none is selected)."""
        t = self.selection.time
        faint = t is None
        x = self.roll_number_at(t) if t is not None else self.lines[self._first].value()
        pen = CURSOR_PENS[faint]
        for line in self.lines.values():
            if line.value() != x:
                with QSignalBlocker(line):
                    line.setValue(x)
            if line.pen != pen:  # setting a pen repaints the line
                line.setPen(pen)

    def follow_selection(self) -> None:
        """Show a new selection: the stars, the lines (unless one is being dragged)
        and the read-out."""
        self.draw_stars()
        if not self._moving:
            self.place()
        self.show_selection()

    def _on_moved(self, moved: pg.InfiniteLine) -> None:
        x = float(moved.value())
        for line in self.lines.values():
            if line is not moved:
                with QSignalBlocker(line):
                    line.setValue(x)
        self._moving = True
        try:
            self.selection.set_cursor(self.time_at(x))
        finally:
            self._moving = False
        for line in self.lines.values():
            if line.pen != CURSOR_PENS[False]:
                line.setPen(CURSOR_PENS[False])

    def _on_plot_clicked(self, name: str, ev: MouseClickEvent) -> None:
        """A left click on an empty place of a plot puts the cursor there."""
        if self._result is None or ev.isAccepted() or ev.button() != Qt.MouseButton.LeftButton:
            return
        view = self._plots[name].getPlotItem().vb
        pos = ev.scenePos()
        if not view.sceneBoundingRect().contains(pos):
            return
        x = float(view.mapSceneToView(pos).x())
        x = min(max(x, 0.0), float(self._roll[-1]) if self._roll.size else 0.0)
        self.lines[name].setValue(x)

    # The read-out --------------------------------------------------------------
    def _on_mouse_moved(self, name: str, pos: QPointF) -> None:
        view = self._plots[name].getPlotItem().vb
        if self._result is None or not view.sceneBoundingRect().contains(pos):
            return
        x = float(view.mapSceneToView(pos).x())
        self.readout.setText(self.readout_text(name, x))

    def readout_text(self, name: str, roll_number: float) -> str:
        """What the hover read-out says for plot ``name`` at ``roll_number`` [rolls]."""
        if self._roll.size == 0 or self._system is None:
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

    def show_selection(self) -> None:
        """The read-out while the pointer is off the plots: the selection, or what to do."""
        t = self.selection.time
        if self._result is None or t is None:
            self.readout.setText("Hover over a plot to read its values · drag the vertical "
                                 "line or click in a plot to try an ejection time · click a "
                                 "star to select a solution")
            return
        which = (f"solution {self.selection.solution + 1}"
                 if self.selection.solution is not None else "cursor")
        self.readout.setText(f"{which}: roll {format_number(self.roll_number_at(t), 3)}  ·  "
                             f"t {format_number(t, 4)} s")
