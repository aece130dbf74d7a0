"""The report's plots over the roll (Figs 3–6): the roll rate, the yaw and yaw
rate, and the landing and points of rest along and across the road, with the
solutions marked."""

from __future__ import annotations

from typing import TYPE_CHECKING, Final

import numpy as np

from otm.core.files.tables import format_number

from .blocks import Anchor, Block, PageBreak, Paragraph, heading
from .canvas import DASH, DASH_DOT, DOT, SOLID, THIN_GREY, Ink
from .chart_data import Mark, Series, Span
from .charts import Chart
from .styles import SMALL

if TYPE_CHECKING:
    from .document import Report


def _solution_marks(report: Report) -> list[Mark]:
    return [Mark(abs(e.roll_number), str(i)) for i, e in enumerate(report.result.solutions, 1)]


def _roll_axis(report: Report) -> tuple[str, tuple[float, float]]:
    res = report.result
    end = float(np.nanmax(np.abs(res.curves.roll_number))) if res.curves.t.size else 1.0
    side = "left-side leading" if res.vehicle.roll_direction < 0 else "right-side leading"
    return f"roll number at ejection, |θ|/360° (rolls; {side})", (0.0, max(end, 1e-6))


PLOT_HEIGHT: Final = 222.0
"""Height of each plot area on the plot pages [pt]."""


def roll_rate_chart(report: Report) -> Chart:
    """Fig 3: the roll rate at the templates and interpolated, with and without κ."""
    res, s = report.result, report.system
    c = res.curves
    x = np.abs(c.roll_number)
    rate = s.factor("rate")
    kappa = res.vehicle.roll_rate_scale
    series = []
    if abs(kappa - 1.0) > 1e-12:
        series.append(Series(x, c.roll_rate_unscaled / rate, "θ̇ interpolated, before κ",
                             Ink(0.8, (3.0, 2.0), grey=110)))
    series.append(Series(x, c.roll_rate / rate, f"κθ̇ interpolated (κ = {kappa:.5f})", SOLID))
    series.append(Series(np.array([abs(r.roll_number) for r in res.templates]),
                         np.array([r.roll_rate for r in res.templates]) / rate,
                         "θ̇ at the templates (Table 1)", marker="square", fill=None, size=4.5))
    xlabel, xr = _roll_axis(report)
    return Chart("Fig 3 — Roll rate", xlabel, f"roll rate ({s.label('rate')})", series,
                 height=PLOT_HEIGHT, xrange=xr, marks=_solution_marks(report))


def yaw_chart(report: Report) -> Chart:
    """Fig 4: yaw (left axis) and yaw rate (right axis)."""
    res, s = report.result, report.system
    c = res.curves
    x = np.abs(c.roll_number)
    tx = np.array([abs(r.roll_number) for r in res.templates])
    angle, rate = s.factor("angle"), s.factor("rate")
    series = [
        Series(x, c.yaw / angle, "yaw ψ (left axis)", SOLID),
        Series(tx, np.array([r.yaw for r in res.templates]) / angle, "ψ at the templates",
               marker="square", fill=0, size=4.0),
        Series(x, c.yaw_rate / rate, "yaw rate ψ̇ (right axis)", DASH, right=True),
        Series(tx, np.array([r.yaw_rate for r in res.templates]) / rate,
               "ψ̇ at the templates", marker="triangle", fill=None, size=5.0, right=True),
    ]
    xlabel, xr = _roll_axis(report)
    return Chart("Fig 4 — Yaw and yaw rate", xlabel, f"yaw ψ ({s.label('angle')})", series,
                 height=PLOT_HEIGHT, ylabel_right=f"yaw rate ψ̇ ({s.label('rate')})",
                 xrange=xr, marks=_solution_marks(report))


def por_chart(report: Report, axis: str, occupant: str | None = None) -> Chart:
    """Fig 5 (``axis`` "x") or Fig 6 ("y"): landing and points of rest over the roll
    (of the named ``occupant``, for a further occupant of a case of several)."""
    res, case, s = report.result, report.case, report.system
    c = res.curves
    x = np.abs(c.roll_number)
    k = s.factor("length")
    length = s.label("length")
    rest = (case.rest.x if axis == "x" else case.rest.y) / k
    xlabel, xr = _roll_axis(report)
    cands = res.longitudinal_candidates if axis == "x" else res.lateral_candidates
    bands = res.longitudinal_bands if axis == "x" else res.lateral_bands
    sols = res.solutions
    series = [
        Series(x, getattr(c, f"vehicle_{axis}") / k, "vehicle CG", THIN_GREY),
        Series(x, getattr(c, f"land_{axis}") / k, "landing point", DOT),
        Series(x, getattr(c, f"por_min_{axis}") / k, f"POR, μ_min = {case.slide.mu_min:g}",
               SOLID),
        Series(x, getattr(c, f"por_max_{axis}") / k, f"POR, μ_max = {case.slide.mu_max:g}",
               DASH),
        Series(np.array(xr), np.array([rest, rest]),
               f"actual POR, {axis} = {format_number(rest, 1)} {length}", DASH_DOT),
        Series(np.array([abs(cd.roll_number) for cd in cands]), np.full(len(cands), rest),
               "candidates", marker="circle", fill=None, size=5.0),
        Series(np.array([abs(e.roll_number) for e in sols]),
               np.array([(e.rest_x if axis == "x" else e.rest_y) / k for e in sols]),
               "solutions (computed POR at μ*)", marker="star", fill=0, size=8.5,
               edge=Ink(0.4), halo=True, texts=[str(i) for i in range(1, len(sols) + 1)]),
    ]
    figure = "Fig 5" if axis == "x" else "Fig 6"
    if occupant is not None:
        figure += f", occupant {occupant}"
    if axis == "x":
        title, ylabel = f"{figure} — Longitudinal: along the road", f"x, along the road ({length})"
    else:
        title, ylabel = f"{figure} — Lateral: across the road", f"y, to the left ({length})"
    spans = [Span(abs(b.start_roll_number), abs(b.end_roll_number)) for b in bands]
    return Chart(title, xlabel, ylabel, series, height=PLOT_HEIGHT, xrange=xr, spans=spans,
                 span_label="band: actual POR between the two POR curves",
                 marks=_solution_marks(report))


def plots_section(report: Report) -> list[Block]:
    """Figs 3–6, two to a page."""
    res = report.result
    note = ("Gaps are roll angles at which no ejection is possible (the portal faces the "
            "ground or the seat is below it). Dotted vertical lines mark the solutions."
            if res.solutions else
            "Gaps are roll angles at which no ejection is possible (the portal faces the "
            "ground or the seat is below it). There is no solution to mark.")
    return [
        Anchor("plots"), heading("Plots over the roll (Figs 3–6)", before=0.0),
        Paragraph(note, SMALL, after=6.0),
        roll_rate_chart(report), yaw_chart(report), PageBreak(),
        por_chart(report, "x"), por_chart(report, "y"),
    ]
