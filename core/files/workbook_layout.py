"""What OTM's workbooks hold, for the writer and the reader alike: the sheets'
names and header row, the row limits both keep, and the Case sheet's rows (each
key of the ``.otm`` file with its label, the quantity of its value and a note).
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass
from typing import Literal

from ..model.case import PATH_INPUTS, Case
from ..model.case_dict import case_to_dict
from ..model.units import UNIT_NAMES, Quantity

PROGRAM = "OTM — Occupant Trajectory Model"

SHEET_CASE = "Case"
SHEET_TEMPLATES = "Templates"
SHEET_SOLUTIONS = "Solutions"
SHEET_CURVES = "POR curves"

MAX_ROWS = 10_000
"""Most template rows (rows under a header) a sheet may have; a workbook of a case
with more templates is not written (OTM could not read it back)."""


HEADER_SCAN_ROWS = 200
"""How many rows from the top of a sheet are searched for its header row."""

HEADER_ROW = 6
"""The header row of every sheet this module writes (below the title block)."""

SHEET_ROWS = MAX_ROWS + HEADER_SCAN_ROWS + 40
"""Most rows a sheet that is read may have: :data:`MAX_ROWS` rows of templates under
a header in the first :data:`HEADER_SCAN_ROWS` rows, and a Σ row and notes below."""

_SECTIONS = ("vehicle", "occupant", "slide", "rest")


def number_format(decimals: int) -> str:
    """Excel's number format for ``decimals`` digits after the point (``0.00``)."""
    return "0" if decimals <= 0 else "0." + "0" * decimals


def input_format(decimals: int) -> str:
    """Excel's number format for a typed input: ``decimals`` digits, up to two more."""
    return number_format(decimals) + ("##" if decimals > 0 else ".##")


# -- the Case sheet's rows -------------------------------------------------------------

Kind = Literal["number", "flag", "choice", "text", "json"]


@dataclass(frozen=True)
class _Param:
    """One row of the Case sheet: its label, what its value measures, its note."""

    label: str
    kind: Kind
    quantity: Quantity = "none"
    note: str = ""
    options: tuple[str, ...] = ()


_PARAMS: dict[str, _Param] = {
    "format": _Param("File format", "text", note="always otm-case"),
    "version": _Param("File format version", "number"),
    "title": _Param("Title", "text"),
    "units": _Param("Units", "choice", note="us: ft, ft/s; si: m, m/s. Angles in degrees, "
                    "rates in deg/s, roll in roll numbers", options=UNIT_NAMES),
    "vehicle.drag_factor": _Param("Drag factor μ", "number", "none", "Eqs 1–5, > 0"),
    "vehicle.cg_height": _Param("CG height above the ground z₀", "number", "length"),
    "vehicle.initial_roll_rate": _Param("Initial roll rate θ̇₀", "number", "rate",
                                        "at the first template"),
    "vehicle.initial_yaw_rate": _Param("Initial yaw rate ψ̇₀", "number", "rate",
                                       "at the first template"),
    "vehicle.scale_roll_rate": _Param("Scale the roll rate by κ (Eq 10)", "flag",
                                      note="TRUE or FALSE"),
    "vehicle.path_model": _Param("Path model", "choice",
                                 note="interpolated (Eqs 6–9) or polyline",
                                 options=("interpolated", "polyline")),
    "vehicle.length": _Param("Vehicle length", "number", "length", "for the drawings only"),
    "vehicle.width": _Param("Vehicle width", "number", "length", "for the drawings only"),
    "vehicle.known_trip_speed": _Param("Known trip speed (reconstruction)", "number", "speed",
                                       "optional; a check on Eq 1, not a model input"),
    "path_input": _Param("Templates give", "choice",
                         note="ds_y: Δs and y (Table 1); xy: x and y",
                         options=PATH_INPUTS),
    "occupant.chi": _Param("Seat χ, fore–aft from the CG", "number", "length", "forward +"),
    "occupant.rho": _Param("Seat ρ, from the CG across the vehicle", "number", "length",
                           "in the e_V2–e_V3 plane (Eq 11)"),
    "occupant.phi": _Param("Seat φ, from e_V2 (left) towards e_V3 (roof)", "number", "angle"),
    "occupant.lateral": _Param("Seat offset to the left of the CG", "number", "length",
                               "instead of ρ and φ"),
    "occupant.height": _Param("Seat offset above the CG", "number", "length",
                              "instead of ρ and φ"),
    "occupant.chi_dot": _Param("Fore–aft ejection speed χ̇", "number", "speed", "Eq 16"),
    "occupant.gamma": _Param("Distance to the portal γ", "number", "length", "Eq 30"),
    "occupant.portal": _Param("Portal", "choice", note="leading (Eq 27) or trailing (Eq 28)",
                              options=("leading", "trailing")),
    "slide.mu_min": _Param("Slide friction μ_min", "number", "none", "Eq 38"),
    "slide.mu_max": _Param("Slide friction μ_max", "number", "none", "Eq 38"),
    "rest.x": _Param("Point of rest x", "number", "length"),
    "rest.y": _Param("Point of rest y", "number", "length"),
    "rest.tolerance": _Param("Match tolerance", "number", "length",
                             "radius within which a computed POR matches"),
}
_UNCERTAINTY = _Param("Uncertainty", "json", note="JSON, in the case's units "
                      "(docs/case-file.md)")


_KNOWN_KEYS = [*_PARAMS, "uncertainty", "templates"]


_OCCUPANT_KEY = re.compile(r"occupants\[(\d{1,6})\]\.(.+)")
_NAME = _Param("Occupant's name", "text", note="each occupant's own")


def occupant_key(key: str) -> tuple[int | None, str]:
    """A Case-sheet key split into its occupant (``occupants[1].rest.x``: 1,
    ``rest.x``) and the key within it; (None, key) for a key of no occupant."""
    found = _OCCUPANT_KEY.fullmatch(key)
    return (int(found[1]), found[2]) if found else (None, key)


def _known_key(key: str) -> bool:
    """Whether a Case-sheet key is one a .otm file has (or an uncertainty entry)."""
    index, inner = occupant_key(key)
    if index is not None:
        return inner == "name" or inner.startswith("uncertainty.") or (
            inner in _PARAMS and inner.split(".")[0] in ("occupant", "slide", "rest"))
    return key in _PARAMS or key in ("uncertainty", "templates") or \
        key.startswith("uncertainty.")


def _param(key: str) -> _Param | None:
    index, key = occupant_key(key)
    if index is not None and key == "name":
        return _NAME
    if key == "uncertainty" or key.startswith("uncertainty."):
        return _UNCERTAINTY
    return _PARAMS.get(key)


def case_items(case: Case) -> list[tuple[str, object]]:
    """The Case sheet's (key, value) rows: the ``.otm`` file's fields but the
    templates, flattened to dotted keys, in the file's order and units.

    The uncertainty block gives one row per uncertain input, its value the
    JSON text of the input's distribution.
    """
    items: list[tuple[str, object]] = []
    for key, value in case_to_dict(case).items():
        if key == "templates":
            continue
        if key == "uncertainty":
            if not value:
                items.append(("uncertainty", json.dumps(value)))
            items += [(f"uncertainty.{name}", json.dumps(spec, ensure_ascii=False))
                      for name, spec in value.items()]
        elif key == "occupants":
            for i, entry in enumerate(value):
                items += [(f"occupants[{i}].{k}", v) for k, v in _entry_items(entry)]
        elif isinstance(value, dict):
            items += [(f"{key}.{name}", item) for name, item in value.items()]
        else:
            items.append((key, value))
    return items


def _entry_items(entry: dict[str, object]) -> list[tuple[str, object]]:
    """The rows of one entry of the ``occupants`` list, keys within the entry."""
    items: list[tuple[str, object]] = []
    for key, value in entry.items():
        if key == "uncertainty" and isinstance(value, dict):
            items += [(f"uncertainty.{name}", json.dumps(spec, ensure_ascii=False))
                      for name, spec in value.items()]
        elif isinstance(value, dict):
            items += [(f"{key}.{name}", item) for name, item in value.items()]
        else:
            items.append((key, value))
    return items


