"""What ``otm solve`` prints for a case of several occupants: Table 1 and the
vehicle once, then each occupant's Table 2 under its name, as text
(:func:`occupants_report`) or JSON (:func:`occupants_to_json`), built from the
single-occupant outputs of :mod:`otm.core.files.text` and
:mod:`otm.core.files.jsonout`. A case of one occupant prints as those do.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Final

from ..model.case import Case
from ..model.occupants import occupant_label
from ..model.result import Result
from ..model.units import unit_system
from .jsonout import result_to_json
from .tables import format_number
from .text import solve_report

OCCUPANT_KEYS: Final = ("solutions", "near_misses", "longitudinal_candidates",
                        "lateral_candidates", "longitudinal_bands", "lateral_bands")
"""The keys of ``otm solve --json`` that are one occupant's (the others are the vehicle's)."""

_SOLUTIONS_PART: Final = "\nLongitudinal: "
"""Where an occupant's part of :func:`solve_report` begins: its candidates line."""


def occupants_to_json(case: Case, results: Sequence[Result]) -> dict[str, Any]:
    """The solved occupants as one JSON object: the keys of a one-occupant case
    (its ``solutions``, candidates and bands being the first occupant's) and
    ``occupants``, one object per occupant with its ``name``, its point of rest
    and its own solutions, near misses, candidates and bands."""
    data = result_to_json(results[0])
    entries = []
    for i, result in enumerate(results):
        own = result_to_json(result) if i else data
        rest, slide = result.case.rest, result.case.slide
        entries.append({"name": occupant_label(case, i),
                        "rest_x_m": rest.x, "rest_y_m": rest.y,
                        "tolerance_m": rest.tolerance,
                        "mu_slide_min": slide.mu_min, "mu_slide_max": slide.mu_max,
                        **{key: own[key] for key in OCCUPANT_KEYS}})
    return {**data, "occupants": entries}


def occupant_part(result: Result) -> str:
    """One occupant's part of :func:`solve_report`: candidates, Table 2 and the
    closest rejected minima."""
    text = solve_report(result)
    start = text.find(_SOLUTIONS_PART)
    return text[start + 1:] if start >= 0 else text


def occupant_heading(case: Case, index: int, result: Result) -> str:
    """The line above an occupant's Table 2: its name, seat and portal."""
    system = unit_system(case.units)
    o = result.case.occupant
    length = system.label("length")

    def show(value: float) -> str:
        return format_number(system.from_si(value, "length"), 2)

    return (f"Occupant {occupant_label(case, index)} ({index + 1} of {len(case.others) + 1}): "
            f"seat χ {show(o.chi)}, lateral {show(o.lateral)}, height {show(o.height)} "
            f"{length}, {o.portal} portal")


def occupants_report(case: Case, results: Sequence[Result]) -> str:
    """Table 1 and the vehicle once, then each occupant's Table 2 under its name."""
    first = solve_report(results[0])
    start = first.find(_SOLUTIONS_PART)
    out = [first[:start + 1] if start >= 0 else first]
    for i, result in enumerate(results):
        out.append(("\n" if i else "") + occupant_heading(case, i, result) + "\n" +
                   occupant_part(result))
    return "".join(out)
