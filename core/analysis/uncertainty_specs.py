"""The entries of a case's ``uncertainty`` block (docs/case-file.md), checked:
which input each varies, by which distribution, with which parameters.

The block, in the case's units (angles in degrees, roll in roll numbers)::

    "uncertainty": {
      "vehicle.drag_factor": {"dist": "uniform", "min": 0.45, "max": 0.55},
      "vehicle.cg_height": {"dist": "normal", "sd": 0.25},
      "occupant.chi": {"dist": "triangular", "min": -4.5, "mode": -4.0, "max": -3.5},
      "templates.position": {"dist": "normal", "sd": 1.0}
    }


Keys: any numeric field by its path in the case file (``vehicle.drag_factor``,
``vehicle.cg_height``, ``vehicle.initial_roll_rate``, ``occupant.chi``,
``occupant.gamma``, ``occupant.lateral``, ``slide.mu_min``, ``rest.x``, ...;
``vehicle.length`` and ``width`` are accepted but do not change a solution;
one template's field as ``templates.3.yaw``, or the drag factor of the
interval arriving at it as ``templates.3.drag_factor``: a normal is centred
on the template's own μ, or the case's where it has none, and once drawn the
interval's μ no longer follows ``vehicle.drag_factor``), and four that jitter many
numbers at once, each independently, normal only: ``templates.position``
(every template's CG position, x and y, sd in length units),
``templates.roll`` (roll numbers), ``templates.yaw`` (degrees) and
``rest.position`` (the occupant's POR, x and y). A normal distribution is
centred on the case's value (``sd`` ≥ 0); the bounds of ``uniform`` (``min``,
``max``) and ``triangular`` (``min``, ``mode``, ``max``) are absolute values.

Drawing cases from the entries is :mod:`otm.core.analysis.case_draws`.
"""

from __future__ import annotations

import difflib
import json
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Final

from ..model.case import Case, CaseError, Problem
from ..model.uncertainty_block import _GROUPS, _NOT_NUMBERS, _SCALARS, _number

EXAMPLE_UNCERTAINTY: Final[dict[str, dict[str, Any]]] = {
    # Drag factor: the reconstruction's μ = 0.5 is a fitted average over a
    # roll on and off the road; ±0.05 covers the usual spread of such fits.
    "vehicle.drag_factor": {"dist": "uniform", "min": 0.45, "max": 0.55},
    # CG height of a loaded mid-size SUV, 3.5 ft, known to about 3 inches.
    "vehicle.cg_height": {"dist": "normal", "sd": 0.25},
    # Third-row seat: the occupant's fore-aft position within ±6 inches.
    "occupant.chi": {"dist": "triangular", "min": -4.5, "mode": -4.0, "max": -3.5},
    # γ of Eq 30, the paper's nominal 2 ft, between 1.5 and 2.5 ft.
    "occupant.gamma": {"dist": "uniform", "min": 1.5, "max": 2.5},
    # Templates placed on the scene diagram to about a foot,
    "templates.position": {"dist": "normal", "sd": 1.0},
    # their headings to about 5 degrees;
    "templates.yaw": {"dist": "normal", "sd": 5.0},
    # the occupant's point of rest measured to about 2 ft.
    "rest.position": {"dist": "normal", "sd": 2.0},
}
"""A plausible uncertainty block for the bundled paper case (US units), the
one docs/case-file.md shows; it belongs in resources/examples/paper_case.otm."""

DISTRIBUTIONS: Final = {"uniform": ("min", "max"), "normal": ("sd",),
                        "triangular": ("min", "mode", "max")}
"""Each distribution's parameters."""


@dataclass(frozen=True)
class Spec:
    """One entry of the block: ``key``, ``dist`` and its parameters as the
    file gives them (the case's units)."""

    key: str
    dist: str
    params: Mapping[str, float]



def _known_keys(case: Case) -> list[str]:
    fields = ("x" if case.path_input == "xy" else "ds", "y", "roll", "yaw", "drag_factor")
    keys = list(_SCALARS) + list(_GROUPS)
    keys += [f"templates.{i}.{f}" for i in range(len(case.templates)) for f in fields
             if not (i == 0 and f in ("ds", "drag_factor"))]
    return keys


def template_key(case: Case, key: str) -> tuple[int, str] | str | None:
    """(template, field) of a ``templates.<i>.<field>`` key; a message if it is
    malformed; None if the key is not of that form."""
    parts = key.split(".")
    if len(parts) != 3 or parts[0] != "templates" or not parts[1].isdigit():
        return None
    i, name = int(parts[1]), parts[2]
    lead = "x" if case.path_input == "xy" else "ds"
    if name not in (lead, "y", "roll", "yaw", "drag_factor"):
        return (f"a template has no field {name!r} here (use {lead}, y, roll, yaw or "
                "drag_factor)")
    if i >= len(case.templates):
        return f"there is no template {i} (the case has {len(case.templates)})"
    if i == 0 and name == "ds":
        return "template 0 is the trip point; its ds is 0 and cannot vary"
    if i == 0 and name == "drag_factor":
        return "template 0 is the trip point; no interval arrives at it to have a drag factor"
    return i, name


def specs_of(case: Case, block: Mapping[str, Any] | None = None) -> list[Spec]:
    """The entries of ``block`` (default: the case's own), checked.

    Raises :class:`~otm.core.model.case.CaseError` listing every problem, each naming
    its key: an unknown key, an unknown distribution, a missing, unknown or
    invalid parameter, min > max (or a mode outside them), bounds outside
    the field's possible values.
    """
    block = case.uncertainty if block is None else block
    if block is None:
        return []
    problems: list[Problem] = []
    if not isinstance(block, Mapping):
        raise CaseError([Problem("uncertainty", "must be an object {...}")])
    known = _known_keys(case)
    specs: list[Spec] = []
    for key, entry in block.items():
        where = f"uncertainty.{key}"

        def bad(message: str, where: str = where, key: str = key) -> None:
            problems.append(Problem(where, message, field=key))

        tkey = template_key(case, key) if isinstance(key, str) else None
        if isinstance(tkey, str):
            bad(tkey)
            continue
        if key in _NOT_NUMBERS:
            bad("is not a number, so it cannot vary")
            continue
        if tkey is None and key not in _SCALARS and key not in _GROUPS:
            close = difflib.get_close_matches(str(key), known, n=1)
            hint = f"; did you mean {close[0]}?" if close else ""
            bad(f"unknown key{hint}")
            continue
        if not isinstance(entry, Mapping):
            bad('must be an object such as {"dist": "normal", "sd": 1.0}')
            continue
        dist = entry.get("dist")
        if dist is None:
            bad("dist is missing (uniform, normal or triangular)")
            continue
        if not isinstance(dist, str) or dist not in DISTRIBUTIONS:
            shown = json.dumps(dist) if isinstance(dist, (list, dict)) else repr(dist)
            bad(f"unknown dist {shown[:40]} (use uniform, normal or triangular)")
            continue
        if key in _GROUPS and dist != "normal":
            bad(f"{key} jitters every value around its own: only a normal "
                "distribution (sd) is possible")
            continue
        names = DISTRIBUTIONS[dist]
        ok = True
        for extra in entry:
            if extra != "dist" and extra not in names:
                bad(f"{extra!r} is not a parameter of a {dist} distribution "
                    f"(it takes {', '.join(names)})")
                ok = False
        for name in names:
            if name not in entry:
                bad(f"{name} is missing")
                ok = False
            elif not _number(entry[name]):
                bad(f"{name} {entry[name]!r} is not a finite number")
                ok = False
        if not ok:
            continue
        params = {name: float(entry[name]) for name in names}
        if dist == "normal" and params["sd"] < 0:
            bad(f"sd must not be negative (is {params['sd']:g})")
            continue
        if dist != "normal":
            lo, hi = params["min"], params["max"]
            if lo > hi:
                bad(f"min {lo:g} is greater than max {hi:g}")
                continue
            if dist == "triangular" and not lo <= params["mode"] <= hi:
                bad(f"mode {params['mode']:g} is not between min {lo:g} and max {hi:g}")
                continue
            domain = _SCALARS[key][2] if key in _SCALARS else (
                "positive" if isinstance(tkey, tuple) and tkey[1] in ("ds", "drag_factor")
                else None)
            if domain == "positive" and lo <= 0:
                bad(f"min must be greater than 0 (is {lo:g})")
                continue
            if domain == "nonneg" and lo < 0:
                bad(f"min must not be negative (is {lo:g})")
                continue
        specs.append(Spec(str(key), str(dist), params))
    given = {s.key for s in specs}
    if given & {"occupant.lateral", "occupant.height"} and given & {"occupant.rho",
                                                                  "occupant.phi"}:
        problems.append(Problem("uncertainty.occupant.lateral",
                                "give the seat's uncertainty either as rho and phi or as "
                                "lateral and height, not both", field="occupant.lateral"))
    if problems:
        raise CaseError(problems)
    return specs
