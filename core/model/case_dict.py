"""A case as plain data: the JSON object of a ``.otm`` file (docs/case-file.md),
in the case's own units, and the digest of a case's inputs a kept run is checked
against.

No I/O here: :mod:`otm.core.files.casefile` reads and writes the files.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
from collections.abc import Callable
from typing import Any, Final

from .case import Case, Occupant, Rest, Slide
from .uncertainty_block import convert_block, own_block, shared_block
from .units import Quantity, UnitSystem, tidy, unit_system

FORMAT = "otm-case"
VERSION = 1

_DIGEST_DIGITS: Final = 12
"""Significant digits of every number :func:`inputs_digest` hashes: a case
switched to SI and back hashes the same although its block's numbers went
through two conversions."""


def file_value(value: float, quantity: Quantity, system: UnitSystem) -> float:
    """``value`` [SI] in ``system``'s units as a file holds it: read back, exactly ``value``.

    The tidy number where that reads back exactly (30.1 ft stays 30.1 ft, not
    30.100000000000001), else the shortest of the neighbouring floats that does,
    so that a case saved and read again is equal to the one saved. A few SI
    values have no exact counterpart in feet or degrees (the conversion skips
    them); such a value is written as the nearest value that has one, so that
    saving the case read back writes the same text.
    """
    exact = _exact_file_value(value, quantity, system)
    if exact is not None:
        return exact
    shown = system.from_si(value, quantity)
    nearest = _exact_file_value(system.to_si(shown, quantity), quantity, system)
    return nearest if nearest is not None else tidy(shown)


def _exact_file_value(value: float, quantity: Quantity, system: UnitSystem) -> float | None:
    """The shortest number in ``system``'s units that converts to exactly ``value``."""
    shown = system.from_si(value, quantity)
    if not math.isfinite(shown) or shown == 0.0:
        return shown
    nice = tidy(shown)
    if system.to_si(nice, quantity) == value:
        return nice
    candidates = [shown]
    below = above = shown
    for _ in range(4):
        below, above = math.nextafter(below, -math.inf), math.nextafter(above, math.inf)
        candidates += [below, above]
    hits = [c for c in candidates if system.to_si(c, quantity) == value]
    return min(hits, key=lambda c: len(repr(c))) if hits else None


def case_to_dict(case: Case) -> dict[str, Any]:
    """The case as the JSON object of a ``.otm`` file, in the case's own units."""
    system = unit_system(case.units)

    def out(value: float, quantity: Quantity) -> float:
        return file_value(value, quantity, system)

    v, o = case.vehicle, case.occupant
    lead = "x" if case.path_input == "xy" else "ds"
    templates = []
    for tp in case.templates:
        first = tp.x if lead == "x" else tp.ds
        row = {lead: out(first if first is not None else math.nan, "length"),
               "y": out(tp.y, "length"), "roll": out(tp.roll, "roll"),
               "yaw": out(tp.yaw, "angle")}
        if tp.drag_factor is not None:  # written only when set: older files stay as they were
            row["drag_factor"] = out(tp.drag_factor, "none")
        templates.append(row)
    data: dict[str, Any] = {
        "format": FORMAT,
        "version": VERSION,
        "title": case.title,
        "units": case.units,
        "vehicle": {
            "drag_factor": out(v.drag_factor, "none"),
            "cg_height": out(v.cg_height, "length"),
            "initial_roll_rate": out(v.initial_roll_rate, "rate"),
            "initial_yaw_rate": out(v.initial_yaw_rate, "rate"),
            "scale_roll_rate": v.scale_roll_rate,
            "path_model": v.path_model,
            "length": out(v.length, "length"),
            "width": out(v.width, "length"),
        },
        "path_input": case.path_input,
        "templates": templates,
    }
    if v.known_trip_speed is not None:
        data["vehicle"]["known_trip_speed"] = out(v.known_trip_speed, "speed")
    if case.others or case.occupant_name:
        entries = [(case.occupant_name, case.occupant, case.slide, case.rest,
                    own_block(case.uncertainty))]
        entries += [(e.name, e.occupant, e.slide, e.rest, e.uncertainty) for e in case.others]
        data["occupants"] = []
        for name, occupant, slide, rest, own in entries:
            entry = {"name": name, **_occupant_blocks(occupant, slide, rest, out)}
            if own is not None:
                entry["uncertainty"] = own
            data["occupants"].append(entry)
        shared = shared_block(case.uncertainty)
        if shared or case.uncertainty == {}:
            data["uncertainty"] = shared
        return data
    data.update(_occupant_blocks(o, case.slide, case.rest, out))
    if case.uncertainty is not None:
        data["uncertainty"] = case.uncertainty
    return data


def _occupant_blocks(o: Occupant, slide: Slide, rest: Rest,
                     out: Callable[[float, Quantity], float]) -> dict[str, Any]:
    """One occupant's ``occupant``, ``slide`` and ``rest`` objects of a case file."""
    return {
        "occupant": {"chi": out(o.chi, "length"), **_seat(o, out),
                     "chi_dot": out(o.chi_dot, "speed"), "gamma": out(o.gamma, "length"),
                     "portal": o.portal},
        "slide": {"mu_min": out(slide.mu_min, "none"), "mu_max": out(slide.mu_max, "none")},
        "rest": {"x": out(rest.x, "length"), "y": out(rest.y, "length"),
                 "tolerance": out(rest.tolerance, "length")},
    }


def _seat(o: Occupant, out: Callable[[float, Quantity], float]) -> dict[str, float]:
    """The seat as it was entered: lateral and height offsets, or ρ and φ."""
    given = o.entered_offsets
    if given is not None:
        return {"lateral": out(given[0], "length"), "height": out(given[1], "length")}
    return {"rho": out(o.rho, "length"), "phi": out(o.phi, "angle")}


def _rounded(value: Any) -> Any:
    if isinstance(value, float):
        return float(f"{value:.{_DIGEST_DIGITS}g}") if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: _rounded(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_rounded(v) for v in value]
    return value


def inputs_digest(case: Case) -> str:
    """SHA-256 (hex) of what a Monte Carlo run depends on: the case's inputs
    and its uncertainty block, in SI whatever the case's units, without its
    uncertainty block's run. Equal for a case and the same case shown in other units,
    and whatever its known trip speed (a check on the model, not an input of it)."""
    block = convert_block(case.uncertainty, case.units, "si") if case.uncertainty else None
    si = dataclasses.replace(case, units="si", uncertainty=block, vehicle=dataclasses.replace(
        case.vehicle, known_trip_speed=None))
    data = _rounded(case_to_dict(si))
    text = json.dumps(data, sort_keys=True, ensure_ascii=False, separators=(",", ":"))
    return hashlib.sha256(text.encode("utf-8")).hexdigest()
