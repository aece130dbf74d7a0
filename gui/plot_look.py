"""How the four plots of Figs 3–6 look: their names and titles, the
Okabe–Ito colours, the pens, the lines each plot draws (:class:`Trace`), the
legends' columns, the solution stars and the cursors.

Every pen and brush here is made once, at import: pyqtgraph renders a
symbol or line again whenever it is handed a new pen, and the plots are
redrawn on every edit.
"""

from __future__ import annotations

from dataclasses import dataclass

import pyqtgraph as pg
from PySide6.QtCore import Qt
from PySide6.QtGui import QPen

from otm.core.files.tables import TEMPLATE_COLUMNS
from otm.core.model.units import Quantity, UnitSystem

PLOT_NAMES = ("roll_rate", "yaw", "longitudinal", "lateral")
"""The keys of :attr:`~otm.gui.plots.PlotsPanel.plots`, in reading order (Figs 3, 4, 5, 6)."""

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


def cosmetic_pen(colour: str, style: Qt.PenStyle = Qt.PenStyle.SolidLine, width: float = 2.0,
         dashes: list[float] | None = None) -> QPen:
    """A pen of ``width`` pixels at every zoom (cosmetic), in ``style`` or
    with the dash pattern ``dashes`` (in pen widths)."""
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
        Trace(f"vehicle_{axis}", "vehicle", "length", cosmetic_pen(INK)),
        Trace(f"land_{axis}", "landing", "length",
              cosmetic_pen(BLUE, dashes=[1.0, 2.0])),
        Trace(f"por_min_{axis}", "POR μ_min", "length",
              cosmetic_pen(VERMILLION, dashes=[6.0, 2.0, 1.5, 2.0])),
        Trace(f"por_max_{axis}", "POR μ_max", "length",
              cosmetic_pen(GREEN, dashes=[3.0, 2.0])),
    )


ROLL_RATE_TRACE = Trace("roll_rate", "roll rate, interpolated × κ", "rate", cosmetic_pen(BLUE))
YAW_TRACE = Trace("yaw", "yaw", "angle", cosmetic_pen(INK))
YAW_RATE_TRACE = Trace("yaw_rate", "yaw rate", "rate",
                       cosmetic_pen(VERMILLION, dashes=[5.0, 3.0]))
LINE_TRACES: dict[str, tuple[Trace, ...]] = {
    "roll_rate": (ROLL_RATE_TRACE,),
    "yaw": (YAW_TRACE, YAW_RATE_TRACE),
    "longitudinal": _traces("x"),
    "lateral": _traces("y"),
}

LEGEND_COLUMNS = {"roll_rate": 1, "yaw": 2, "longitudinal": 3, "lateral": 3}
"""Legend entries per row at first; each legend then takes as many columns
as its plot's width holds (:meth:`~otm.gui.plots.PlotsPanel.fit_legend`)."""

ROW_STRETCH = (2, 3)
"""How the grid's height is shared: Figs 5–6, where the solutions are read,
get three fifths."""

REST_PEN = cosmetic_pen(PURPLE, dashes=[10.0, 5.0], width=1.5)
SOLUTION_SIZE = 16.0
SOLUTION_SELECTED_SIZE = 24.0
SOLUTION_LOOK = {
    False: (SOLUTION_SIZE, pg.mkBrush(ORANGE), pg.mkPen(INK, width=1.2)),
    True: (SOLUTION_SELECTED_SIZE, pg.mkBrush(CURSOR), pg.mkPen(INK, width=2.0)),
}
"""Size, brush and pen of a solution's star, by whether it is selected (made
once: new pens for every redraw would make pyqtgraph render the symbols again)."""

CURSOR_PENS = {
    False: cosmetic_pen(CURSOR, width=1.5),
    True: cosmetic_pen(GREY, width=1.0, dashes=[4.0, 4.0]),
}
"""The cursors' pen while a time is selected, and the faint one while none is
(set only when the pen changes: setting one repaints the line)."""


def style_plot(widget: pg.PlotWidget, title: str) -> None:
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


_COLUMNS = {c.key: c for c in TEMPLATE_COLUMNS}


def axis_labels(system: UnitSystem, roll_direction: float) -> tuple[str, dict[str, str], str]:
    """The axes' labels in ``system``'s units: the shared bottom axis (with
    the side that leads the roll, by the sign of ``roll_direction``), each
    plot's left axis, and the yaw plot's right axis."""
    side = "left-side leading" if roll_direction < 0 else "right-side leading"
    length = system.label("length")
    left = {
        "roll_rate": f"roll rate ({_COLUMNS['roll_rate'].unit(system)})",
        "yaw": f"yaw ({_COLUMNS['yaw'].unit(system)})",
        "longitudinal": f"x, along the road ({length})",
        "lateral": f"y, to the left ({length})",
    }
    return f"roll number (rolls, {side})", left, f"yaw rate ({_COLUMNS['yaw_rate'].unit(system)})"
