"""A Monte Carlo run's result as the ``otm uncertainty`` command shows it: the
JSON object (SI, units in the keys) and the text table in the case's units.
"""

from __future__ import annotations

import math
from typing import Any, Final

from ..model.units import Quantity, UnitSystem, unit_system
from .run_result import STATISTICS, Cluster, UncertaintyResult


def cluster_to_json(cluster: Cluster, with_draws: bool = False) -> dict[str, Any]:
    """One cluster as JSON: its probability (and with ``with_draws`` its
    number of draws) and each statistic's median, 5th and 95th percentile
    (SI; null where not a number)."""
    def num(value: float) -> float | None:
        return float(value) if math.isfinite(value) else None

    entry: dict[str, Any] = {"probability": cluster.probability}
    if with_draws:
        entry["draws"] = cluster.draws
    for name in STATISTICS:
        p = cluster.percentiles[name]
        entry[name] = {"median": num(p.median), "p05": num(p.p05), "p95": num(p.p95)}
    return entry


def uncertainty_to_json(result: UncertaintyResult) -> dict[str, Any]:
    """The ``otm uncertainty --json`` object (docs/command-line.md): SI, units in the keys."""
    return {"draws": result.draws, "seed": result.seed,
            "no_solution_share": result.no_solution_share,
            "clusters": [cluster_to_json(c) for c in result.clusters]}


STATISTIC_ROWS: Final[tuple[tuple[str, str, Quantity, int], ...]] = (
    ("roll_number", "roll number", "none", 3),
    ("eject_time_s", "ejection time", "time", 3),
    ("vehicle_speed_mps", "vehicle speed", "road_speed", 1),
    ("ejection_speed_mps", "ejection speed", "road_speed", 1),
    ("vertical_landing_speed_mps", "vertical landing speed", "road_speed", 1),
    ("air_distance_m", "air distance", "length", 1),
    ("slide_distance_m", "slide distance", "length", 1),
)
"""Each of :data:`STATISTICS` with its label, quantity and the decimals shown."""

REPORT_MIN_PROBABILITY: Final = 0.01
"""Clusters less likely than this are summed up in one line of the text report."""


def uncertainty_report(result: UncertaintyResult, units: str | UnitSystem | None = None) -> str:
    """The Monte Carlo result as a text table in ``units`` (default: the case's).

    One block of rows per cluster: probability, then median, 5th and 95th
    percentile of each quantity. Roll numbers are shown as magnitudes, as
    Table 2 shows them.
    """
    system = units if isinstance(units, UnitSystem) else unit_system(units or result.units)
    out = [f"Monte Carlo: {result.draws} draws (seed {result.seed}) over "
           f"{', '.join(result.keys) or 'no uncertain inputs'}."]
    if result.replaced:
        out.append(f"{result.replaced} impossible draws were drawn again.")
    none = round(100 * result.no_solution_share, 1)
    out.append(f"{100 - none:.1f}% of draws have a solution, {none:.1f}% have none; "
               f"{len(result.clusters)} clusters of solutions.")
    out.append("")
    shown = [c for c in result.clusters if c.probability >= REPORT_MIN_PROBABILITY]
    rest = [c for c in result.clusters if c.probability < REPORT_MIN_PROBABILITY]
    header = ["#", "P", "quantity", "median", "5%", "95%"]
    rows: list[list[str]] = []
    for i, c in enumerate(result.clusters):
        if c.probability < REPORT_MIN_PROBABILITY:
            continue
        for j, (name, label, quantity, decimals) in enumerate(STATISTIC_ROWS):
            p = c.percentiles[name]
            unit = "roll #" if name == "roll_number" else system.label(quantity)
            values = [system.from_si(v, quantity) for v in (p.median, p.p05, p.p95)]
            if name == "roll_number":
                values = [abs(v) for v in values]
                if values[1] > values[2]:
                    values[1], values[2] = values[2], values[1]
            cells = [f"{v:.{decimals}f}" for v in values]
            rows.append([str(i + 1) if j == 0 else "", f"{c.probability:.1%}" if j == 0 else "",
                         f"{label} ({unit})", *cells])
    if rows:
        widths = [max(len(r[k]) for r in [header, *rows]) for k in range(len(header))]
        align = [str.rjust, str.rjust, str.ljust, str.rjust, str.rjust, str.rjust]

        def line(cells: list[str]) -> str:
            return "  ".join(a(c, w) for a, c, w in zip(align, cells, widths,
                                                        strict=True)).rstrip()

        out.append(line(header))
        out.append(line(["-" * w for w in widths]))
        for k, r in enumerate(rows):
            if k and r[0]:
                out.append("")
            out.append(line(r))
    else:
        out.append("No draw has a solution.")
    if rest:
        out.append("")
        share = sum(c.probability for c in rest)
        out.append(f"{len(rest)} more cluster{'s' if len(rest) != 1 else ''}, "
                   f"{'each ' if len(rest) != 1 else ''}in less than "
                   f"{REPORT_MIN_PROBABILITY:.0%} of draws, {share:.1%} together (see --json).")
    if shown:
        out.append("")
        out.append("#: the cluster's place in time order (as in --json); P: the share of "
                   "draws with a solution in it. Roll numbers are magnitudes.")
    return "\n".join(out) + "\n"
