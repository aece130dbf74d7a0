"""The report's inputs: every input of the case as the case holds it (typed
values as typed, derived ones to :data:`DERIVED_DIGITS` significant figures,
marked †), each occupant's inputs, and Table 1 (the vehicle templates, in the
paper's layout with its Σ row) with the sentences on the vehicle, κ and the
path."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterable
from typing import TYPE_CHECKING, Final

from otm.core.files.casefile import case_to_dict
from otm.core.files.tables import (
    TEMPLATE_COLUMNS,
    format_number,
    table1_sum_texts,
    template_columns,
)
from otm.core.files.text import direction_name, known_speed_sentence, segments_sentence
from otm.core.model.occupants import occupant_label
from otm.core.model.units import Quantity, tidy

from .blocks import Anchor, Block, Paragraph, Row, heading
from .section_parts import column_header
from .styles import SMALL
from .table import Col, Table

if TYPE_CHECKING:
    from .document import Report


def exact_text(value: float) -> str:
    """An input number as typed (shortest form of 12 significant digits)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if not math.isfinite(value):
        return "—"
    text = repr(tidy(float(value), 12))
    text = text[:-2] if text.endswith(".0") else text
    return "0" if text == "-0" else text


DERIVED_DIGITS = 4
"""Significant figures of a value the report derives from the inputs (marked †)."""


def significant_text(value: float, digits: int = DERIVED_DIGITS) -> str:
    """``value`` to ``digits`` significant figures, without an exponent (4.100, 37.57)."""
    if not math.isfinite(value):
        return "—"
    if value == 0.0:
        return "0"
    decimals = max(0, digits - 1 - math.floor(math.log10(abs(value))))
    return format_number(round(value, decimals), decimals)


def held_text(value: float) -> str:
    """An input as the case holds it: as typed, or — where it was computed
    from other inputs (x from Δs, a unit conversion) and has more than 8
    significant digits — to :data:`DERIVED_DIGITS` significant figures, marked †."""
    if isinstance(value, bool) or not math.isfinite(value) or _is_typed(value):
        return exact_text(value)
    return f"{significant_text(value)} †"


def _is_typed(value: float) -> bool:
    """Whether a number reads as typed (few digits), not as computed from others."""
    digits = exact_text(value).lstrip("-").replace(".", "").strip("0")
    return len(digits) <= 8


TEMPLATE_BY_KEY: Final = {c.key: c for c in TEMPLATE_COLUMNS}

KV_COLS: Final = (Col(align="left", wrap=True), Col(align="left"), Col(align="right"),
                  Col(align="left"))
"""Input tables: quantity, symbol, value, unit."""


def vehicle_sentence(report: Report) -> str:
    """Trip speed, roll time, distance, rolls and direction."""
    v, case = report.result.vehicle, report.case
    return (f"Trip speed **{report.show(v.trip_speed, 'road_speed', 1, True)}**, roll time "
            f"**{report.show(v.roll_time, 'time', 2, True)}**, roll distance "
            f"{report.show(v.roll_distance, 'length', 1, True)}, "
            f"{format_number(abs(v.total_roll) / (2 * math.pi), 2)} rolls, "
            f"{direction_name(v.roll_direction)}; drag factor "
            f"{exact_text(case.vehicle.drag_factor)}.")


def kappa_sentence(report: Report) -> str:
    """Whether κ is applied, and its value."""
    v = report.result.vehicle
    total = format_number(math.degrees(v.total_roll), 1)
    integral = format_number(math.degrees(v.integrated_roll), 1)
    if report.case.vehicle.scale_roll_rate:
        return (f"Roll-rate scale κ = {v.roll_rate_scale_eq10:.5f} (Eq 10, applied): the roll "
                f"from the first to the last template, {total}°, over the integral of the "
                f"unscaled roll rate, {integral}°.")
    return (f"Roll-rate scale κ is off (κ = 1); Eq 10 would give "
            f"{v.roll_rate_scale_eq10:.5f} ({total}° over {integral}°).")


def path_sentence(report: Report) -> str:
    """Where the model's path ends against the last template."""
    v = report.result.vehicle
    apart = math.hypot(v.path_end_x - v.rest_x, v.path_end_y - v.rest_y)
    model = report.case.vehicle.path_model
    return (f"Path model {model}: the model's path ends at "
            f"{report.point(v.path_end_x, v.path_end_y)}, the last template is at "
            f"{report.point(v.rest_x, v.rest_y)}, "
            f"{report.show(apart, 'length', 1, True)} apart.")


def _kv_rows(rows: Iterable[tuple[str, str, str, str]]) -> list[list[str]]:
    return [list(r) for r in rows]


def template_inputs_exact(report: Report) -> bool:
    """Whether Table 1 shows every template input exactly as the case holds it."""
    for row in case_to_dict(report.case)["templates"]:
        for key, value in row.items():
            decimals = TEMPLATE_BY_KEY[key].decimals
            if not math.isfinite(value) or abs(round(value, decimals) - value) > 1e-9 * max(
                    1.0, abs(value)):
                return False
    return True


def inputs_section(report: Report) -> list[Block]:
    """Every input of the case, as the case holds it, in its units."""
    case, s = report.case, report.system
    # The first occupant's inputs (the others' are in their own parts of the report).
    data = case_to_dict(dataclasses.replace(case, others=(), occupant_name=""))
    veh = data["vehicle"]
    length, rate = s.label("length"), s.label("rate")
    res = report.result
    units = {"us": "US customary: lengths in ft, vehicle and occupant speeds in mph",
             "si": "SI: lengths in m, vehicle and occupant speeds in km/h"}[case.units]
    vehicle = Table(KV_COLS, _kv_rows([
        ("drag factor (Eqs 1–5)", "μ", held_text(veh["drag_factor"]), ""),
        ("height of the centre of mass", "z₀", held_text(veh["cg_height"]), length),
        ("roll rate at trip", "θ̇₀", held_text(veh["initial_roll_rate"]), rate),
        ("yaw rate at trip", "ψ̇₀", held_text(veh["initial_yaw_rate"]), rate),
        ("length (for the drawings only)", "", held_text(veh["length"]), length),
        ("width (for the drawings only)", "", held_text(veh["width"]), length),
        *([("known trip speed (a check, not an input)", "ṡ₀",
            held_text(veh["known_trip_speed"]), s.label("speed"))]
          if "known_trip_speed" in veh else []),
    ]), caption="Vehicle", zebra=False, keep=True)
    kappa = (f"applied, {res.vehicle.roll_rate_scale_eq10:.5f}" if case.vehicle.scale_roll_rate
             else "off (1)")
    given = "Δs and y" if case.path_input != "xy" else "x and y"
    options = Table(KV_COLS, _kv_rows([
        ("path model (Eqs 6–9)", "", case.vehicle.path_model, ""),
        ("roll-rate scale (Eq 10)", "κ", kappa, ""),
        ("template positions given as", "", given, ""),
        ("number of templates", "", str(len(case.templates)), ""),
        ("units", "", case.units.upper(), ""),
    ]), caption="Model options", zebra=False, keep=True)
    occupant, slide, rest = occupant_inputs(report, occupant_label(case, 0) if case.others
                                            else None)
    out: list[Block] = [
        Anchor("inputs"), heading("Inputs", before=0.0),
        Paragraph(f"{units}; angles in degrees; roll angles in roll numbers (1 roll = 360°, "
                  "negative when the left side leads). Values are shown as the case holds "
                  "them; the audit block's SHA-256 is computed from exactly these inputs. "
                  f"Values marked † are derived from the others, to {DERIVED_DIGITS} "
                  "significant figures."),
        Row([(0.5, [vehicle, options, slide]), (0.5, [occupant, rest])]),
    ]
    segments = segments_sentence(res)
    if segments is not None:
        own = ", ".join(f"{i}: {held_text(row['drag_factor'])}"
                        for i, row in enumerate(data["templates"]) if "drag_factor" in row)
        out.append(Paragraph(f"{segments} The templates' own drag factors, for the interval "
                             f"arriving at each (template: μ), as entered: {own}; the other "
                             "intervals have the vehicle's.", after=6.0))
    if template_inputs_exact(report):
        out.append(Paragraph("Table 1 below shows every template input (the columns "
                             f"{'Δs' if case.path_input != 'xy' else 'x'}, y, θ and ψ) "
                             "exactly as entered.", after=6.0))
    else:
        lead = "x" if case.path_input == "xy" else "ds"
        cols = (Col(("#",)), Col((TEMPLATE_BY_KEY[lead].symbol, f"({length})")),
                Col(("y", f"({length})")), Col(("θ", "(roll #)")), Col(("ψ", "(deg)")))
        rows = [[str(i), held_text(row[lead]), held_text(row["y"]), held_text(row["roll"]),
                 held_text(row["yaw"])] for i, row in enumerate(data["templates"])]
        out.append(Table(cols, rows, caption="Templates as entered (Table 1 rounds them)",
                         stretch=False))
    return out


def occupant_inputs(report: Report, name: str | None) -> tuple[Table, Table, Table]:
    """The tables of the report's occupant's inputs as the case holds them: its
    seat and portal, its slide and its point of rest (``name``: the occupant's,
    in a case of several)."""
    case, s = report.case, report.system
    data = case_to_dict(dataclasses.replace(case, others=(), occupant_name=""))
    occ = data["occupant"]
    length = s.label("length")
    o = case.occupant

    def seat(key: str, value: float, quantity: Quantity) -> str:
        """The seat as the file holds it where it was given so, else derived
        (to DERIVED_DIGITS significant figures, marked †)."""
        if key in occ:
            return held_text(occ[key])
        return f"{significant_text(s.from_si(value, quantity))} †"

    occupant = Table(KV_COLS, _kv_rows([
        ("seat forward of the CG", "χ", held_text(occ["chi"]), length),
        ("seat to the left of the CG", "ρ cos φ", seat("lateral", o.lateral, "length"),
         length),
        ("seat above the CG", "ρ sin φ", seat("height", o.height, "length"), length),
        ("seat radius", "ρ", seat("rho", o.rho, "length"), length),
        ("seat angle", "φ", seat("phi", o.phi, "angle"), "deg"),
        ("fore–aft speed in the vehicle", "χ̇", held_text(occ["chi_dot"]), s.label("speed")),
        ("travel to the portal (Eq 30)", "γ", held_text(occ["gamma"]), length),
        ("portal", "", f"{o.portal} side (Eq {27 if o.portal == 'leading' else 28})", ""),
    ]), caption="Occupant" if name is None else f"Occupant {name}", zebra=False, keep=True)
    slide = Table(KV_COLS, _kv_rows([
        ("least occupant–ground friction", "μ_min", held_text(data["slide"]["mu_min"]), ""),
        ("greatest occupant–ground friction", "μ_max", held_text(data["slide"]["mu_max"]),
         ""),
    ]), caption="Slide (Eq 38)" if name is None else f"Occupant {name}'s slide (Eq 38)",
        zebra=False, keep=True)
    rest = Table(KV_COLS, _kv_rows([
        ("along the road", "x", held_text(data["rest"]["x"]), length),
        ("to the left", "y", held_text(data["rest"]["y"]), length),
        ("match tolerance", "", held_text(data["rest"]["tolerance"]), length),
    ]), caption="Occupant's point of rest" if name is None else
        f"Occupant {name}'s point of rest", zebra=False, keep=True)
    return occupant, slide, rest


def table1_section(report: Report) -> list[Block]:
    """Table 1 in the paper's layout with its Σ row, then the vehicle summary."""
    res, case, s = report.result, report.case, report.system
    v = res.vehicle
    cols = template_columns(case.path_input, segments_sentence(res) is not None)
    sigma = table1_sum_texts(cols, v, s)
    rows = [[c.text(row, s) for c in cols] for row in res.templates]
    table = Table([Col(column_header(c, s)) for c in cols], rows, footer=[sigma],
                  caption="Table 1: vehicle templates (θ̇ and ψ̇ are backward differences, "
                          "before κ; Σ: roll time and roll distance)")
    return [
        Anchor("table1"), heading("Vehicle templates (Table 1)"),
        table,
        Paragraph(" ".join(filter(None, (
            vehicle_sentence(report), known_speed_sentence(res), kappa_sentence(report),
            path_sentence(report)))), SMALL),
    ]
