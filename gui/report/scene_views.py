"""The report's top and side view of each solution (and of the closest near miss
when there is none): the scene, the detail, the side view and the numbers."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from otm.core.analysis.overrun import Overrun, overrun_of
from otm.core.files.tables import (
    SOLUTION_COLUMNS,
    format_number,
)
from otm.core.model.result import Ejection

from .blocks import Anchor, Block, PageBreak, Paragraph, Row, heading
from .canvas import DASH, SOLID, THIN_GREY, Ink
from .chart_data import FloatArray, Series
from .charts import Chart
from .section_parts import near_misses
from .styles import H2
from .table import Col, Table

if TYPE_CHECKING:
    from .document import Report


def _outline(report: Report, x: float, y: float, yaw: float) -> tuple[FloatArray, FloatArray]:
    """The vehicle's outline and heading line at (x, y) [m], yaw [rad], in display units."""
    k = 1.0 / report.system.factor("length")
    v = report.case.vehicle
    local = np.array([[0.5, 0.5], [-0.5, 0.5], [-0.5, -0.5], [0.5, -0.5], [0.5, 0.5],
                      [np.nan, np.nan], [0.0, 0.0], [0.5, 0.0]]) * [v.length, v.width]
    c, s = math.cos(yaw), math.sin(yaw)
    return (k * (x + c * local[:, 0] - s * local[:, 1]),
            k * (y + s * local[:, 0] + c * local[:, 1]))


def _scene_series(report: Report, e: Ejection, overrun: Overrun | None = None) -> list[Series]:
    """Everything the top view draws, in display units."""
    res, case = report.result, report.case
    k = 1.0 / report.system.factor("length")
    first, last = res.templates[0], res.templates[-1]
    path = e.flight_path(61)
    a = e.rest_for(case.slide.mu_min)
    b = e.rest_for(case.slide.mu_max)
    ring = np.linspace(0.0, 2.0 * np.pi, 97)
    tol = case.rest.tolerance
    series = [
        Series(np.array([a[0], b[0]]) * k, np.array([a[1], b[1]]) * k,
               f"POR for μ {case.slide.mu_min:g}–{case.slide.mu_max:g}",
               Ink(3.2, grey=195)),
        Series(res.curves.vehicle_x * k, res.curves.vehicle_y * k, "vehicle path (model)",
               THIN_GREY),
        Series(*_outline(report, first.x, first.y, first.yaw), "vehicle at trip",
               Ink(0.7, grey=90)),
        Series(*_outline(report, last.x, last.y, last.yaw), "vehicle at rest (last template)",
               Ink(0.8, (2.5, 1.5), grey=60)),
        Series(*_outline(report, e.vehicle_x, e.vehicle_y, e.yaw), "vehicle at ejection",
               Ink(1.3)),
        Series(np.array([r.x for r in res.templates]) * k,
               np.array([r.y for r in res.templates]) * k, "templates", marker="dot",
               size=2.6, fill=0, edge=Ink(0.3), texts=[str(r.point) for r in res.templates]),
        Series(path[:, 0] * k, path[:, 1] * k, "flight", SOLID),
    ]
    if math.isfinite(e.rest_x) and math.isfinite(e.rest_y):
        series.append(Series(np.array([path[-1, 0], e.rest_x]) * k,
                             np.array([path[-1, 1], e.rest_y]) * k, "slide at μ*", DASH))
        series.append(Series(np.array([e.rest_x * k]), np.array([e.rest_y * k]),
                             "computed POR (μ*)", marker="cross", size=6.0, edge=Ink(1.1)))
    series += [
        Series(np.array([path[-1, 0] * k]), np.array([path[-1, 1] * k]), "landing",
               marker="circle", fill=0, size=3.5),
        Series((case.rest.x + tol * np.cos(ring)) * k, (case.rest.y + tol * np.sin(ring)) * k,
               "tolerance circle", Ink(0.9, (0.01, 1.8), round=True)),
        Series(np.array([case.rest.x * k]), np.array([case.rest.y * k]), "actual POR",
               marker="plus", size=8.0, edge=Ink(1.1)),
    ]
    if overrun is not None:
        series += [
            Series(*_outline(report, overrun.vehicle_x, overrun.vehicle_y, overrun.vehicle_yaw),
                   f"vehicle at overrun (t = {format_number(overrun.t, 3)} s)",
                   Ink(1.6, (1.2, 1.0))),
            Series(np.array([overrun.x * k]), np.array([overrun.y * k]), "first contact",
                   marker="circle", size=4.5, fill=0, edge=Ink(1.4)),
        ]
    return series


def overrun_text(report: Report, overrun: Overrun | None) -> str:
    """The overrun check of one solution in words."""
    if overrun is None:
        return "none: the vehicle does not pass over the occupant on the ground"
    state = "sliding" if overrun.sliding else "at rest"
    return (f"at t = {format_number(overrun.t, 3)} s, {format_number(overrun.after_landing, 3)} "
            f"s after landing, occupant {state} at {report.point(overrun.x, overrun.y)}, "
            f"vehicle at {report.show(overrun.vehicle_speed, 'road_speed', 1, True)}")


def top_view(report: Report, e: Ejection, label: str, overrun: Overrun | None = None) -> Chart:
    """The scene from above at one scale on both axes (with the vehicle's outline at
    the overrun, if there is one)."""
    length = report.unit("length")
    return Chart(f"Top view — {label}", f"x, along the road ({length})",
                 f"y, to the left ({length})", _scene_series(report, e, overrun), equal=True,
                 height=165.0, min_height=120.0, after=6.0)


def detail_view(report: Report, e: Ejection) -> Chart:
    """The point of rest close up: the μ segment, μ*, the tolerance circle."""
    case = report.case
    k = 1.0 / report.system.factor("length")
    length = report.unit("length")
    cx, cy = case.rest.x, case.rest.y
    half = 3.0 * case.rest.tolerance
    if math.isfinite(e.rest_x) and math.isfinite(e.rest_y):
        half = max(half, 1.3 * math.hypot(e.rest_x - cx, e.rest_y - cy))
    series = [s for s in _scene_series(report, e) if s.label not in ("templates",)]
    for s in series:
        s.legend = False
    window = ((cx - half) * k, (cx + half) * k, (cy - half) * k, (cy + half) * k)
    return Chart("Detail at the point of rest", f"x ({length})", f"y ({length})", series,
                 equal=True, height=175.0, min_height=120.0, window=window, after=4.0)


def side_view(report: Report, e: Ejection) -> Chart:
    """Height over the horizontal distance along the flight, then the slide."""
    k = 1.0 / report.system.factor("length")
    length = report.unit("length")
    path = e.flight_path(81)
    along = np.hypot(path[:, 0] - path[0, 0], path[:, 1] - path[0, 1]) * k
    z = path[:, 2] * k
    land = float(along[-1])
    slides = math.isfinite(e.slide_distance)
    end = land + (e.slide_distance * k if slides else 0.0)
    h_max = e.max_height * k
    series = [
        Series(np.array([min(0.0, float(along.min())), end]), np.zeros(2), "ground",
               Ink(0.6, grey=120)),
        Series(along, z, "flight", SOLID),
        Series(np.array([0.0, land]), np.array([h_max, h_max]),
               f"h_max = {format_number(h_max, 2)} {length}", Ink(0.7, (2.0, 2.0))),
        Series(np.array([0.0]), np.array([float(z[0])]), "ejection", marker="circle",
               fill=None, size=5.0),
        Series(np.array([land]), np.array([0.0]), "landing", marker="circle", fill=0,
               size=4.0),
    ]
    if slides:
        series.insert(2, Series(np.array([land, end]), np.zeros(2), "slide at μ*",
                                Ink(1.8, (4.5, 2.2))))
        series.append(Series(np.array([end]), np.array([0.0]), "point of rest",
                             marker="cross", size=6.0, edge=Ink(1.1)))
    return Chart("Side view — height along the flight", f"horizontal distance from the "
                 f"ejection point ({length})", f"height ({length})", series, height=130.0,
                 aspect_note=True, after=4.0)


def numbers_table(report: Report, e: Ejection, overrun: Overrun | None = None,
                  solution: bool = False) -> Table:
    """All of Table 2's numbers for one ejection, and where things are (for a
    solution, its overrun check)."""
    s = report.system
    case = report.case
    items = []
    for c in SOLUTION_COLUMNS:
        if c.key == "overrun_time" and not solution:
            continue
        unit = c.unit(s)
        value = c.text(e, s) if c.key != "overrun_time" else \
            format_number(overrun.t if overrun is not None else math.nan, c.decimals)
        items.append((f"{c.name} ({c.symbol})",
                      f"{value} {unit}" if unit and c.quantity != "roll" else value))
    k = 1.0 / s.factor("length")
    length = s.label("length")
    items += [
        ("vehicle CG at ejection", report.point(e.vehicle_x, e.vehicle_y)),
        ("ejection point (x, y, z)",
         f"({format_number(e.eject_x * k, 1)}, {format_number(e.eject_y * k, 1)}, "
         f"{format_number(e.eject_z * k, 2)}) {length}"),
        ("radial speed out of the portal (Eq 32)", report.show(e.radial_speed, "road_speed",
                                                                1, True)),
        ("time in the air", f"{format_number(e.air_time, 3)} s"),
        ("landing point", report.point(e.land_x, e.land_y)),
        ("computed point of rest at μ*", report.point(e.rest_x, e.rest_y)),
        ("actual point of rest", report.point(case.rest.x, case.rest.y)),
    ]
    if solution:
        items.append(("overrun (the vehicle over the occupant)", overrun_text(report, overrun)))
    half = (len(items) + 1) // 2
    left, right = items[:half], items[half:]
    right += [("", "")] * (len(left) - len(right))
    rows = [[a, b, c, d] for (a, b), (c, d) in zip(left, right, strict=True)]
    cols = (Col(align="left", wrap=True), Col(align="right"), Col(align="left", wrap=True),
            Col(align="right"))
    return Table(cols, rows, caption="The numbers of this ejection", keep=True)


def ejection_page(report: Report, e: Ejection, title: str, label: str,
                  solution: bool = False) -> list[Block]:
    """One ejection: top view, side view with the detail, its numbers; a
    solution's with its overrun check (:mod:`otm.core.analysis.overrun`)."""
    overrun = overrun_of(report.result, e) if solution else None
    return [
        heading(title, H2, before=0.0),
        top_view(report, e, label, overrun),
        Row([(0.62, [side_view(report, e)]), (0.38, [detail_view(report, e)])], after=2.0),
        numbers_table(report, e, overrun, solution),
    ]


def views_section(report: Report) -> list[Block]:
    """A page per solution; without any, the closest near miss marked as not one."""
    res = report.result
    out: list[Block] = []
    for i, e in enumerate(res.solutions, 1):
        out.append(PageBreak())
        if i == 1:
            out.append(Anchor("views"))
        rolls = format_number(abs(e.roll_number), 3)
        out += ejection_page(report, e, f"Solution {i}: ejection at {rolls} rolls "
                             f"(t = {format_number(e.t, 4)} s)", f"solution {i}",
                             solution=True)
    if not res.solutions:
        out += [PageBreak(), Anchor("views")]
        near = near_misses(report, 1)
        closest = res.ejection_at(near[0].t) if near else None
        if closest is None:
            out += [heading("Top and side views", before=0.0),
                    Paragraph("There is no solution and no near miss to draw.")]
        else:
            rolls = format_number(abs(near[0].roll_number), 3)
            miss = report.show(near[0].miss, "length", 1, True)
            out += ejection_page(report, closest, f"There is no solution. Drawn for "
                                 f"reference: the closest near miss, at {rolls} rolls",
                                 f"closest near miss at {rolls} rolls, NOT a solution: its "
                                 f"point of rest misses the actual one by {miss}")
    return out
