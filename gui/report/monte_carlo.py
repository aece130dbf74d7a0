"""The report's Monte Carlo section: how sure the answer is over the case's
uncertain inputs, with the histogram of the ejection roll numbers."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from otm.core.model.occupants import occupant_label
from otm.core.model.units import Quantity

from .blocks import Anchor, Block, PageBreak, Paragraph, heading
from .canvas import Ink
from .chart_data import Mark, Series
from .charts import Chart
from .section_parts import MC_DRAWS, MC_SEED
from .table import Col, Table

if TYPE_CHECKING:
    from .document import Report


def uncertainty_section(report: Report) -> list[Block]:
    """The Monte Carlo over the case's uncertainty block (none without one):
    the run kept with the case when it was made on these inputs, otherwise
    a seeded run of :data:`MC_DRAWS` draws made for the report."""
    case = report.case
    if not case.uncertainty:
        return []
    from otm.core import CaseError
    from otm.core.analysis.longitudinal_baseline import baseline_candidates
    from otm.core.analysis.uncertainty import run_uncertainty
    from otm.core.files.saved_run import run_occupant

    head: list[Block] = [PageBreak(), Anchor("uncertainty"),
                         heading("How sure: Monte Carlo over the uncertain inputs",
                                 before=0.0)]
    kept = report.kept_run
    index = run_occupant(kept, case)
    if kept is not None and index is not None:
        mc = kept
        origin = (f"{mc.draws:,} variants of the case were drawn (seed {mc.seed}, the run "
                  "kept with the case; the same seed gives these numbers again)")
        if case.others:
            origin += f", for the ejection of occupant {occupant_label(case, index)}"
    else:
        try:
            mc = run_uncertainty(case, MC_DRAWS, MC_SEED)
        except CaseError as exc:
            return [*head, Paragraph("The case's uncertainty block cannot be used: "
                                     + "; ".join(str(p) for p in exc.problems))]
        origin = (f"{MC_DRAWS:,} variants of the case were drawn (seed {MC_SEED}, so the "
                  "same case always gives these numbers)")
        if case.others:
            origin += f", for the ejection of occupant {occupant_label(case, 0)}"
        if kept is not None:
            origin += (f"; the run kept with the case ({kept.draws:,} draws, seed "
                       f"{kept.seed}) was made on other inputs and is not shown")
    keys = ", ".join(case.uncertainty)
    rows = []
    road, length = report.unit("road_speed"), report.unit("length")

    def spread(name: str, quantity: Quantity, decimals: int, cluster: Any) -> str:
        p = cluster.percentiles[name]
        values = [abs(v) if name == "roll_number" else v for v in (p.median, p.p05, p.p95)]
        if name == "roll_number":
            lo, hi = sorted(values[1:])
            return f"{values[0]:.3f} ({lo:.3f} to {hi:.3f})"
        shown = [report.show(v, quantity, decimals) for v in values]
        return f"{shown[0]} ({shown[1]} to {shown[2]})"

    for i, cluster in enumerate(mc.clusters, 1):
        rows.append([str(i), f"{100 * cluster.probability:.1f} %",
                     spread("roll_number", "none", 3, cluster),
                     spread("eject_time_s", "time", 3, cluster),
                     spread("ejection_speed_mps", "road_speed", 1, cluster),
                     spread("vertical_landing_speed_mps", "road_speed", 1, cluster),
                     spread("air_distance_m", "length", 1, cluster),
                     spread("slide_distance_m", "length", 1, cluster)])
    cols = (Col(("#",)), Col(("share of", "draws")), Col(("roll number",)),
            Col(("t", "(s)")), Col(("ejection speed", f"({road})")),
            Col(("v_z,land", f"({road})")), Col(("air", f"({length})")),
            Col(("slide", f"({length})")))
    table = Table(cols, rows, caption="Ejection events over all draws: median (5 % to 95 %)",
                  stretch=True)
    return [
        *head,
        Paragraph(f"{origin}, from the distributions of its "
                  f"uncertainty block ({keys}); each was solved as the case itself. "
                  f"{100 * mc.solution_share:.1f} % of the draws have a solution, "
                  f"{100 * mc.no_solution_share:.1f} % have none. Solutions of different "
                  "draws that are the same ejection event form one row; its share is the "
                  "share of draws with a solution in it."),
        table,
        *roll_histogram(mc),
        Paragraph(f"Nominal case, {baseline_candidates(report.result).summary}: matching "
                  "the point of rest across the road as well as along it is what removes "
                  "the other candidates a longitudinal-only model would report."),
    ]


HISTOGRAM_BIN = 0.02
"""Width [rolls] of a bin of the report's histogram of ejection roll numbers (7.2°)."""


def roll_histogram(mc: Any) -> list[Block]:
    """The ejection roll number of every solution of every draw, as a histogram
    (share of draws per bin of :data:`HISTOGRAM_BIN` rolls), each cluster's
    median marked with its row number; nothing when no draw has a solution."""
    rolls = np.abs(np.asarray(mc.roll_numbers, dtype=float))
    rolls = rolls[np.isfinite(rolls)]
    if rolls.size == 0 or mc.draws <= 0:
        return []
    first = math.floor(rolls.min() / HISTOGRAM_BIN) - 1
    last = math.ceil(rolls.max() / HISTOGRAM_BIN) + 1
    edges = np.arange(first, last + 1) * HISTOGRAM_BIN
    counts, _ = np.histogram(rolls, bins=edges)
    share = 100.0 * counts / mc.draws
    x = np.repeat(edges, 2)[1:-1]
    y = np.repeat(share, 2)
    bars = Series(np.concatenate([[x[0]], x, [x[-1]]]), np.concatenate([[0.0], y, [0.0]]),
                  label="solutions of all draws", ink=Ink(0.9))
    marks = [Mark(abs(c.percentiles["roll_number"].median), str(i))
             for i, c in enumerate(mc.clusters, 1)]
    return [Chart("Ejection roll number over all draws",
                  f"|roll number| at ejection (rolls; bins of {HISTOGRAM_BIN})",
                  "% of draws", [bars], height=130.0, marks=marks,
                  footnote="Dotted lines: each row's median, numbered as in the table.")]
