"""The keys of a case's ``uncertainty`` block (docs/case-file.md) and what each
measures: which unit its numbers are in, and the block re-expressed in other units.

The block is an input of the case, kept in the case's units; the Monte Carlo
that draws from it is :mod:`otm.core.analysis.uncertainty` (its cases drawn by
:mod:`otm.core.analysis.case_draws`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any, Final

from .units import Quantity, tidy, unit_system

# The scalar fields a key may name: case-file path -> (CaseBatch field, quantity, domain).
_SCALARS: Final[dict[str, tuple[str | None, Quantity, str | None]]] = {
    "vehicle.drag_factor": ("drag_factor", "none", "positive"),
    "vehicle.cg_height": ("cg_height", "length", "positive"),
    "vehicle.initial_roll_rate": ("initial_roll_rate", "rate", None),
    "vehicle.initial_yaw_rate": ("initial_yaw_rate", "rate", None),
    "vehicle.length": (None, "length", "positive"),
    "vehicle.width": (None, "length", "positive"),
    "occupant.chi": ("chi", "length", None),
    "occupant.rho": ("rho", "length", "nonneg"),
    "occupant.phi": ("phi", "angle", None),
    "occupant.lateral": (None, "length", None),
    "occupant.height": (None, "length", None),
    "occupant.chi_dot": ("chi_dot", "speed", None),
    "occupant.gamma": ("gamma", "length", "positive"),
    "slide.mu_min": ("mu_min", "none", "positive"),
    "slide.mu_max": ("mu_max", "none", "positive"),
    "rest.x": ("rest_x", "length", None),
    "rest.y": ("rest_y", "length", None),
    "rest.tolerance": ("tolerance", "length", "positive"),
}
_NOT_NUMBERS: Final = {"vehicle.scale_roll_rate", "vehicle.path_model", "occupant.portal",
                       "path_input", "units", "title", "format", "version"}
_GROUPS: Final[dict[str, Quantity]] = {"templates.position": "length", "templates.roll": "roll",
                                       "templates.yaw": "angle", "rest.position": "length"}
_TEMPLATE_QUANTITY: Final[dict[str, Quantity]] = {"ds": "length", "x": "length",
                                                  "y": "length", "roll": "roll",
                                                  "yaw": "angle", "drag_factor": "none"}


def _number(value: object) -> bool:
    """Whether ``value`` is a finite real number (not a bool, NaN, ±inf or a huge int)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return False
    try:
        return math.isfinite(float(value))
    except OverflowError:
        return False


def key_quantity(key: str) -> Quantity | None:
    """What the block's entry ``key`` measures, which decides its unit
    (``templates.<i>.<field>`` included); None for a key the block does not know."""
    if key in _SCALARS:
        return _SCALARS[key][1]
    if key in _GROUPS:
        return _GROUPS[key]
    parts = key.split(".")
    if len(parts) == 3 and parts[0] == "templates":
        return _TEMPLATE_QUANTITY.get(parts[2])
    return None


OWN_KEYS: Final = ("occupant.", "slide.", "rest.")
"""The starts of the keys that name one occupant's own inputs; the others
(``vehicle.*``, ``templates.*``) are shared by every occupant of a case."""


def is_own_key(key: str) -> bool:
    """Whether the key ``key`` names an occupant's own input."""
    return key.startswith(OWN_KEYS)


def own_block(block: Mapping[str, Any] | None) -> dict[str, Any] | None:
    """The entries of a block that belong to the occupant (None if there are none)."""
    if block is None:
        return None
    own = {k: v for k, v in block.items() if is_own_key(k)}
    return own or None


def shared_block(block: Mapping[str, Any] | None) -> dict[str, Any] | None:
    """The entries of a block that every occupant shares (None for no block)."""
    if block is None:
        return None
    return {k: v for k, v in block.items() if not is_own_key(k)}


def merged_block(shared: Mapping[str, Any] | None,
                 own: Mapping[str, Any] | None) -> dict[str, Any] | None:
    """The shared entries and one occupant's own entries as one block (None if neither)."""
    if shared is None and own is None:
        return None
    return {**(shared or {}), **(own or {})}


def convert_block(block: Mapping[str, Any], from_units: str, to_units: str) -> dict[str, Any]:
    """The uncertainty block with its numbers re-expressed in ``to_units``.

    The block is kept in the case's units, so switching a case between "us"
    and "si" must convert it too (0.25 ft of CG height is 0.0762 m, not
    0.25 m). Keys it does not know are copied as they are.
    """
    source, target = unit_system(from_units), unit_system(to_units)
    out: dict[str, Any] = {}
    for key, entry in block.items():
        quantity = key_quantity(key)
        if quantity is None or not isinstance(entry, Mapping):
            out[key] = entry
            continue
        scale = source.factor(quantity) / target.factor(quantity)
        out[key] = {name: (tidy(value * scale) if _number(value) else value)
                    for name, value in entry.items()}
    return out
