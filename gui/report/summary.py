"""The report's first page: the case, the question and the answer (one row and
one sentence per solution, or the closest near misses), the vehicle, the
plausibility warnings and the contents (:data:`SECTIONS`)."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Final

from otm.core.analysis.plausibility import check
from otm.core.files.tables import SOLUTION_COLUMNS, format_number
from otm.core.model.result import Ejection

from .blocks import Anchor, Block, Contents, Paragraph, heading
from .inputs import vehicle_sentence
from .pages import PROGRAM
from .section_parts import column_header, near_miss_table, near_misses, plural
from .styles import H2, MONO, TITLE, Style
from .table import Col, Table

if TYPE_CHECKING:
    from .document import Report

SOLUTION_BY_KEY: Final = {c.key: c for c in SOLUTION_COLUMNS}

SECTIONS: Final = (
    ("summary", "Summary: the question and the answer"),
    ("inputs", "Inputs"),
    ("table1", "Vehicle templates (Table 1)"),
    ("scene", "The scene diagram"),
    ("plots", "Plots over the roll (Figs 3–6)"),
    ("table2", "Ejection solutions (Table 2), near misses, candidates and bands"),
    ("views", "Top and side view of each solution"),
    ("uncertainty", "How sure: Monte Carlo over the uncertain inputs"),
    ("method", "Method and the interpretations this program makes"),
    ("audit", "Audit"),
)
"""The report's sections in order: (anchor, contents entry)."""


def summary_table(report: Report) -> Table:
    """The answers, one row per solution."""
    s, c = report.system, SOLUTION_BY_KEY
    keys = [("t", None), ("vehicle_speed", "vehicle"), ("ejection_speed", "ejection"),
            ("launch_angle", "launch"), ("vertical_landing_speed", "landing"),
            ("air_distance", None), ("slide_distance", None), ("mu_slide", None)]
    cols = [Col(("#",)), Col(("θ", "(roll #)"))]
    cols += [Col(column_header(c[k], s, word)) for k, word in keys]
    rows = []
    for i, e in enumerate(report.result.solutions, 1):
        rows.append([str(i), c["roll"].text(e, s)] + [c[k].text(e, s) for k, _ in keys])
    return Table(cols, rows, caption="The ejection solutions", zebra=True)


def solution_sentence(report: Report, index: int, e: Ejection) -> str:
    """One solution in words, with every number of the summary table."""
    s, c = report.system, SOLUTION_BY_KEY

    def v(key: str) -> str:
        return c[key].text(e, s)

    length, speed = report.unit("length"), report.unit("road_speed")
    beta = s.from_si(e.launch_angle, "angle")
    beta_text = format_number(abs(beta), c["launch_angle"].decimals)
    if float(beta_text) == 0.0:
        launch = "horizontally"
    else:
        launch = f"{beta_text}° {'above' if beta > 0 else 'below'} the horizontal"
    vz = format_number(abs(s.from_si(e.vertical_landing_speed, "road_speed")), 1)
    if math.isfinite(e.slide_distance):
        slide = (f"slid {v('slide_distance')} {length} (friction μ* = {v('mu_slide')}) to a "
                 f"point of rest {v('miss')} {length} from the actual one")
    else:
        slide = f"did not slide; the landing point is {v('miss')} {length} from the point of rest"
    return (f"**Solution {index}: ejection at θ = {v('roll')} rolls** "
            f"({v('roll_angle')}°), {v('t')} s after the trip, with the "
            f"vehicle {v('vehicle_distance')} {length} along its path at "
            f"{v('vehicle_speed')} {speed}. The occupant left at {v('ejection_speed')} {speed} "
            f"{launch}, flew at most {v('max_height')} {length} above the ground, landed with "
            f"a vertical speed of {vz} {speed} after {v('air_distance')} {length} in the air "
            f"and {slide}.")


def summary_section(report: Report) -> list[Block]:
    """Page 1: the case, the question, the answer, the vehicle, the contents."""
    res, case = report.result, report.case
    tol = report.show(case.rest.tolerance, "length", 1, True)
    out: list[Block] = [
        Anchor("summary"),
        Paragraph(report.title, TITLE, after=3.0),
        Paragraph(f"Occupant trajectory report · {PROGRAM} {report.version} · "
                  f"{report.date_text}", Style(9.0, grey=70), after=8.0),
        heading("The question", H2, before=2.0),
        Paragraph(f"At what moment of the rollover could the occupant have been ejected and "
                  f"still come to rest where they were found, at "
                  f"{report.point(case.rest.x, case.rest.y)} within {tol}? For each such "
                  "moment: how fast was the vehicle going, how fast and at what angle did the "
                  "occupant leave it, how hard did they land, and how far did they fly and "
                  "slide?"),
    ]
    n = len(res.solutions)
    if n:
        out.append(heading(f"The answer: {plural(n, 'ejection solution')}", H2))
        out.append(summary_table(report))
        for i, e in enumerate(res.solutions, 1):
            out.append(Paragraph(solution_sentence(report, i, e), after=5.0))
        near = near_misses(report, 3)
        if near:
            length = report.unit("length")
            items = "; ".join(f"{format_number(abs(m.roll_number), 3)} rolls (misses by "
                              f"{report.show(m.miss, 'length', 1)} {length})" for m in near)
            out.append(Paragraph(f"Closest rejected minima, not solutions: {items}."))
    else:
        out.append(heading("The answer: no ejection solution", H2))
        out.append(Paragraph(f"**There is no solution: no ejection time brings the occupant "
                             f"to rest within {tol} of the point of rest.**"))
        near = near_misses(report, 3)
        if near:
            out.append(Paragraph("The closest near misses (local minima of the miss distance "
                                 "larger than the tolerance) are:"))
            out.append(near_miss_table(report, near, "Closest near misses (not solutions)"))
        else:
            out.append(Paragraph("The miss distance has no local minimum at any admissible "
                                 "ejection time."))
    out.append(heading("The vehicle", H2))
    out.append(Paragraph(vehicle_sentence(report)))
    lc, lb = len(res.longitudinal_candidates), len(res.longitudinal_bands)
    ac, ab = len(res.lateral_candidates), len(res.lateral_bands)
    out.append(Paragraph(f"Along the road {plural(lc, 'candidate ejection time')} in "
                         f"{plural(lb, 'band')}, across it {plural(ac, 'candidate')} in "
                         f"{plural(ab, 'band')} (Figs 5 and 6); a solution must match both "
                         "at once."))
    out += warnings_blocks(report)
    out.append(heading("Contents", H2))
    out.append(Contents([(a, t) for a, t in SECTIONS
                         if a != "uncertainty" or report.case.uncertainty]))
    out.append(Paragraph(f"Inputs SHA-256: {report.digest}", MONO, before=6.0))
    return out


def warnings_blocks(report: Report) -> list[Block]:
    """The case's plausibility warnings (otm.core.analysis.plausibility), none if it has none."""
    warnings = check(report.result)
    if not warnings:
        return []
    out: list[Block] = [
        heading(f"Plausibility: {plural(len(warnings), 'warning')}", H2),
        Paragraph("These values lie outside the usual range of a rollover (OTM's "
                  "docs/plausibility.md gives the ranges and their sources). The case was "
                  "solved as given; check them before relying on the answer.", after=3.0)]
    out += [Paragraph(f"• **{w.where}**: {w.message}.", after=2.0) for w in warnings]
    return out
