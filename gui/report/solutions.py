"""The report's Table 2: the ejection solutions with every column, then the
near misses, the candidates and the bands (Figs 5 and 6)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from otm.core.files.tables import SOLUTION_COLUMNS, format_number, solution_rows
from otm.core.files.text import direction_name
from otm.core.model.occupants import occupant_label

from .blocks import Anchor, Block, Paragraph, heading
from .section_parts import column_header, near_miss_table, plural, side_by_side
from .styles import H2, SMALL
from .table import Col, Table

if TYPE_CHECKING:
    from .document import Report


def solutions_section(report: Report) -> list[Block]:
    """Table 2 with every column, the near misses, the candidates and the bands."""
    res, case, s = report.result, report.case, report.system
    out: list[Block] = [
        Anchor("table2"), heading("Ejection solutions (Table 2)" if not case.others else
                                  f"Occupant {occupant_label(case, 0)}: ejection solutions "
                                  "(Table 2)", before=0.0),
        Paragraph(f"Point of rest {report.point(case.rest.x, case.rest.y)}, tolerance "
                  f"{report.show(case.rest.tolerance, 'length', 1, True)}, occupant–ground "
                  f"friction μ_slide from {case.slide.mu_min:g} to {case.slide.mu_max:g}."),
    ]
    if res.solutions:
        cols = [Col(("#",))] + [Col(column_header(c, s)) for c in SOLUTION_COLUMNS]
        rows = [[str(i)] + [c.text(e, s) for c in SOLUTION_COLUMNS]
                for i, e in enumerate(solution_rows(res), 1)]
        out.append(Table(cols, rows, caption="Table 2: ejection solutions"))
        names = "; ".join(f"{c.symbol}: {c.name}" for c in SOLUTION_COLUMNS)
        out.append(Paragraph(f"Columns — {names}.", SMALL))
        out.append(Paragraph(f"Roll numbers and angles are magnitudes; the roll is "
                             f"{direction_name(res.vehicle.roll_direction)}. The column "
                             "v_z,land is the vertical speed at landing (the paper's Table 2 "
                             "prints it under v_z,eject).", SMALL, after=8.0))
    else:
        out.append(Paragraph(f"**There is no solution:** no ejection time brings the occupant "
                             f"to rest within "
                             f"{report.show(case.rest.tolerance, 'length', 1, True)} of the "
                             "point of rest.", after=8.0))
    out.append(heading("Near misses", H2))
    if res.near_misses:
        out.append(Paragraph("Local minima of the miss distance D(t) larger than the "
                             "tolerance, by time. None of them is a solution.", SMALL))
        out.append(near_miss_table(report, res.near_misses, "Rejected minima (near misses)"))
    else:
        out.append(Paragraph("The miss distance has no other local minimum."))
    out.append(heading("Candidates and bands (Figs 5 and 6)", H2))
    along = [[str(i), format_number(abs(b.start_roll_number), 3),
              format_number(abs(b.end_roll_number), 3), f"{format_number(b.start, 4)}–"
              f"{format_number(b.end, 4)}"] for i, b in enumerate(res.longitudinal_bands, 1)]
    across = [[str(i), format_number(abs(b.start_roll_number), 3),
               format_number(abs(b.end_roll_number), 3), f"{format_number(b.start, 4)}–"
               f"{format_number(b.end, 4)}"] for i, b in enumerate(res.lateral_bands, 1)]
    if along or across:
        band_cols = (Col(("along the road (x)", "band")), Col(("", "from", "(roll #)")),
                     Col(("", "to", "(roll #)")), Col(("", "t", "(s)")))
        out.append(side_by_side(
            band_cols, along, across, "across the road (y)",
            "Bands: ejection times at which the actual point of rest lies between the μ_min "
            "and μ_max curves"))
    for label, cands in (("Along the road (x)", res.longitudinal_candidates),
                         ("Across the road (y)", res.lateral_candidates)):
        items = "; ".join(f"{format_number(abs(cd.roll_number), 3)} ({format_number(cd.t, 4)} s, "
                          f"μ {format_number(cd.mu_slide, 2)})" for cd in cands)
        out.append(Paragraph(f"**{label}, {plural(len(cands), 'candidate')}** (roll number, "
                             f"time, the μ of the curve that meets the actual point of rest)"
                             f"{': ' + items if items else ''}.", SMALL))
    if not (res.longitudinal_bands or res.lateral_bands or res.longitudinal_candidates
            or res.lateral_candidates):
        out.append(Paragraph("No point-of-rest curve meets the actual point of rest along "
                             "either axis."))
    return out
