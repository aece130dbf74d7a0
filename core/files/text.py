"""The plain-text report that ``otm solve`` prints: Table 1 and Table 2
layouts, aligned, in the case's units."""

from __future__ import annotations

import math
from collections.abc import Sequence

from ..model.result import Result
from ..model.segments import drag_factor_runs
from ..model.units import UnitSystem, unit_system
from .tables import (
    SOLUTION_COLUMNS,
    TEMPLATE_COLUMNS,
    Column,
    SolutionRow,
    columns,
    format_number,
    solution_rows,
    table1_sum_texts,
    template_columns,
)


def table(cols: Sequence[Column], rows: Sequence[object], system_name: str,
          footer: Sequence[str] | None = None) -> list[str]:
    """Right-aligned text columns under two header lines (symbol, unit)."""
    system = unit_system(system_name)
    body = [[c.text(r, system) for c in cols] for r in rows]
    heads = [c.symbol for c in cols]
    units = [f"({c.unit(system)})" if c.unit(system) else "" for c in cols]
    if footer is not None:
        body.append(list(footer))
    widths = [max(len(x) for x in col) for col in zip(heads, units, *body, strict=True)]

    def line(cells: Sequence[str]) -> str:
        return "  ".join(cell.rjust(w) for cell, w in zip(cells, widths, strict=True)).rstrip()

    out = [line(heads), line(units), line(["-" * w for w in widths])]
    out.extend(line(cells) for cells in body)
    return out


def direction_name(direction: float) -> str:
    """How a reconstructionist names the roll: which side leads."""
    return "left-side (driver-side) leading" if direction < 0 else \
        "right-side (passenger-side) leading"


def segments_sentence(result: Result) -> str | None:
    """The drag factors of a case with segments, interval by interval ("Drag
    factors: μ 0.50 from template 0 to 7, 0.70 from 7 to 16."); None without."""
    rows = result.templates
    if all(tp.drag_factor is None for tp in result.case.templates) or len(rows) < 2:
        return None
    runs = drag_factor_runs([math.nan, *(r.drag_factor for r in rows[1:])])
    parts = [f"{mu:.2f} from template {a} to {b}" if k == 0 else f"{mu:.2f} from {a} to {b}"
             for k, (a, b, mu) in enumerate(runs)]
    return f"Drag factors: μ {', '.join(parts)}."


def known_speed_sentence(result: Result) -> str | None:
    """The reconstruction's trip speed beside the model's, with the difference,
    in the case's units; None when the case gives none."""
    known = result.case.vehicle.known_trip_speed
    if known is None:
        return None
    system = unit_system(result.case.units)
    road = system.label("road_speed")
    model = result.vehicle.trip_speed

    def show(value: float) -> str:
        return format_number(system.from_si(value, "road_speed"), 1)

    diff = model - known
    side = "above" if diff > 0 else "below"
    rel = f"{abs(diff) / known:.1%}" if known > 0 else "—"
    return (f"Known trip speed {show(known)} {road} (reconstruction); the model's is "
            f"{show(model)} {road}, {show(abs(diff))} {road} ({rel}) {side} it."
            if show(abs(diff)) != "0.0" else
            f"Known trip speed {show(known)} {road} (reconstruction); the model's is "
            f"{show(model)} {road}, the same.")


def known_speed_note(result: Result) -> str:
    """The known trip speed and the model's difference from it, short, for a
    line that already gives the model's trip speed (" (known 72.0 mph, +3.5)");
    "" when the case gives none."""
    known = result.case.vehicle.known_trip_speed
    if known is None:
        return ""
    system = unit_system(result.case.units)
    diff = system.from_si(result.vehicle.trip_speed - known, "road_speed")
    shown = format_number(diff, 1)
    sign = "+" if shown != "0.0" and diff > 0 else ""
    return (f" (known {format_number(system.from_si(known, 'road_speed'), 1)} "
            f"{system.label('road_speed')}, {sign}{shown})")


def overrun_sentence(rows: Sequence[SolutionRow], system: UnitSystem) -> str:
    """Which solutions' occupant the vehicle passes over, when, where and how fast."""
    length, road = system.label("length"), system.label("road_speed")
    hits = []
    for i, row in enumerate(rows, 1):
        o = row.overrun
        if o is None:
            continue
        hits.append(f"solution {i} at t = {o.t:.3f} s ({o.after_landing:.3f} s after landing, "
                    f"occupant {'sliding' if o.sliding else 'at rest'} at "
                    f"({format_number(system.from_si(o.x, 'length'), 1)}, "
                    f"{format_number(system.from_si(o.y, 'length'), 1)}) {length}, vehicle "
                    f"at {format_number(system.from_si(o.vehicle_speed, 'road_speed'), 1)} "
                    f"{road})")
    if not hits:
        return "Overrun: in no solution does the vehicle pass over the occupant on the ground."
    return "Overrun (the vehicle's outline covers the occupant on the ground): " + \
        "; ".join(hits) + "."


def solve_report(result: Result) -> str:
    """Table 1, the vehicle summary and Table 2 of a solved case, as text."""
    case, v = result.case, result.vehicle
    system = unit_system(case.units)
    length = system.label("length")
    road = system.label("road_speed")

    def show(value: float, quantity: str, decimals: int) -> str:
        return format_number(system.from_si(value, quantity), decimals)  # type: ignore[arg-type]

    out = [case.title or "(untitled case)", ""]
    out.append("Table 1: vehicle templates")
    segments = segments_sentence(result)
    cols = template_columns(case.path_input, segments is not None)
    out += table(cols, result.templates, case.units, table1_sum_texts(cols, v, system))
    out.append("")
    out.append(f"Trip speed {show(v.trip_speed, 'road_speed', 1)} {road}, "
               f"roll time {show(v.roll_time, 'time', 2)} s, "
               f"roll distance {show(v.roll_distance, 'length', 1)} {length}, "
               f"{abs(v.total_roll) / 6.283185307179586:.2f} rolls, "
               f"{direction_name(v.roll_direction)}.")
    out += [line for line in (segments, known_speed_sentence(result)) if line]
    kappa = (f"roll-rate scale κ = {v.roll_rate_scale_eq10:.5f} (applied)"
             if case.vehicle.scale_roll_rate else
             f"roll-rate scale κ = 1 (off; Eq 10 would give {v.roll_rate_scale_eq10:.5f})")
    out.append(f"{kappa}; path model {case.vehicle.path_model}: the path ends at "
               f"({show(v.path_end_x, 'length', 1)}, {show(v.path_end_y, 'length', 1)}) "
               f"{length}, the last template is at ({show(v.rest_x, 'length', 1)}, "
               f"{show(v.rest_y, 'length', 1)}) {length}.")
    out.append("")
    out.append(f"Longitudinal: {len(result.longitudinal_candidates)} candidates in "
               f"{len(result.longitudinal_bands)} bands; lateral: "
               f"{len(result.lateral_candidates)} candidates in {len(result.lateral_bands)} bands.")
    out.append("")
    tol = show(case.rest.tolerance, "length", 1)
    n = len(result.solutions)
    out.append(f"Table 2: ejection solutions ({n}; point of rest "
               f"({show(case.rest.x, 'length', 1)}, {show(case.rest.y, 'length', 1)}) {length}, "
               f"tolerance {tol} {length}, μ_slide {case.slide.mu_min:g}–{case.slide.mu_max:g})")
    if result.solutions:
        numbered = [("#", str(i + 1)) for i in range(n)]
        sol_cols = columns(SOLUTION_COLUMNS, tuple(c.key for c in SOLUTION_COLUMNS))
        rows = solution_rows(result)
        lines = table(sol_cols, rows, case.units)
        pad = max(len(x) for _, x in numbered)
        prefix = ["#".rjust(pad), "".rjust(pad), "-" * pad] + [x.rjust(pad) for _, x in numbered]
        out += [f"{p}  {line}" for p, line in zip(prefix, lines, strict=True)]
        out.append("Roll numbers and angles are magnitudes; "
                   f"the roll is {direction_name(v.roll_direction)}.")
        out.append(overrun_sentence(rows, system))
    else:
        out.append("No ejection time brings the occupant within the tolerance "
                   "of the point of rest.")
    if result.near_misses:
        out.append("")
        best = sorted(result.near_misses, key=lambda m: m.miss)[:3]
        items = ", ".join(f"{abs(m.roll_number):.2f} rolls (misses by "
                          f"{show(m.miss, 'length', 1)} {length})" for m in best)
        out.append(f"Closest rejected minima: {items}.")
    return "\n".join(out) + "\n"


__all__ = ["TEMPLATE_COLUMNS", "direction_name", "known_speed_note", "known_speed_sentence",
           "segments_sentence",
           "solve_report", "table"]
