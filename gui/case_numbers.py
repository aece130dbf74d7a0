"""The numbers of a case that the Case tab shows, each as one spin box.

Each :class:`NumberSpec` names a field by its path in the case, its unit
(by :mod:`otm.core.model.units` quantity), its range in SI and its tooltip;
the Uncertainty tab's inputs reuse the same names and quantities.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from otm.core.model.units import Quantity


@dataclass(frozen=True)
class NumberSpec:
    """One number of the case as the panel shows it.

    path : the field's path in the case (``"vehicle.cg_height"``; the seat
        offsets ``"occupant.lateral"`` and ``"occupant.height"`` are derived
        from ρ and φ); label : the form's label; name : the undo step's text;
    quantity : decides the unit (otm.core.model.units); decimals : digits shown;
    minimum, maximum : the range [SI, radians]; step : one arrow click
        [display units]; tip : what the number is, for the tooltip.
    """

    path: str
    label: str
    name: str
    quantity: Quantity
    decimals: int
    minimum: float
    maximum: float
    step: float
    tip: str


_DEG = math.pi / 180.0

NUMBERS: tuple[NumberSpec, ...] = (
    NumberSpec("vehicle.drag_factor", "Drag factor μ", "Drag factor", "none", 3, 0.05, 2.0,
               0.01, "Vehicle drag factor μ of Eqs 1–5 (deceleration / g)"),
    NumberSpec("vehicle.cg_height", "CG height z₀", "CG height", "length", 2, 0.05, 5.0,
               0.1, "Height of the vehicle's centre of mass above the ground"),
    NumberSpec("vehicle.initial_roll_rate", "Initial roll rate θ̇₀", "Initial roll rate",
               "rate", 1, -3600 * _DEG, 3600 * _DEG, 5.0,
               "Roll rate at the trip point (first template)"),
    NumberSpec("vehicle.initial_yaw_rate", "Initial yaw rate ψ̇₀", "Initial yaw rate",
               "rate", 1, -3600 * _DEG, 3600 * _DEG, 5.0,
               "Yaw rate at the trip point (first template)"),
    NumberSpec("vehicle.length", "Length", "Vehicle length", "length", 2, 0.5, 30.0, 0.1,
               "Vehicle length, for the outline in the trajectory views (not used by the model)"),
    NumberSpec("vehicle.width", "Width", "Vehicle width", "length", 2, 0.3, 5.0, 0.1,
               "Vehicle width, for the outline in the trajectory views (not used by the model)"),
    NumberSpec("occupant.chi", "Fore–aft χ", "Occupant χ", "length", 2, -15.0, 15.0, 0.1,
               "Occupant position along the vehicle from the CG, forward + (Eq 11)"),
    NumberSpec("occupant.lateral", "Lateral (left +)", "Seat lateral offset", "length", 2,
               -5.0, 5.0, 0.1, "Seat offset to the left of the CG (ρ cos φ)"),
    NumberSpec("occupant.height", "Height (up +)", "Seat height offset", "length", 2,
               -5.0, 5.0, 0.1, "Seat offset above the CG (ρ sin φ)"),
    NumberSpec("occupant.rho", "Radius ρ", "Seat ρ", "length", 2, 0.0, 7.0, 0.1,
               "Seat distance from the vehicle's roll axis in the e_V2–e_V3 plane (Eq 11)"),
    NumberSpec("occupant.phi", "Angle φ", "Seat φ", "angle", 2, -180 * _DEG, 180 * _DEG,
               1.0, "Seat angle from e_V2 (left) towards e_V3 (roof) (Eq 11)"),
    NumberSpec("occupant.chi_dot", "Fore–aft speed χ̇", "Occupant χ̇", "speed", 2, -50.0,
               50.0, 0.5, "Occupant speed along the vehicle relative to it, forward + (Eq 16)"),
    NumberSpec("occupant.gamma", "To portal γ", "Occupant γ", "length", 2, 0.01, 10.0, 0.1,
               "Distance the occupant travels inside the vehicle to the portal (Eq 30)"),
    NumberSpec("slide.mu_min", "μ min", "Slide μ min", "none", 3, 0.05, 2.0, 0.01,
               "Lowest occupant–ground friction coefficient of the slide (Eq 38)"),
    NumberSpec("slide.mu_max", "μ max", "Slide μ max", "none", 3, 0.05, 2.0, 0.01,
               "Highest occupant–ground friction coefficient of the slide (Eq 38)"),
    NumberSpec("rest.x", "x", "Rest x", "length", 2, -5000.0, 5000.0, 1.0,
               "Occupant's point of rest along the road (e_F1)"),
    NumberSpec("rest.y", "y", "Rest y", "length", 2, -5000.0, 5000.0, 1.0,
               "Occupant's point of rest to the left (e_F2)"),
    NumberSpec("rest.tolerance", "Tolerance", "Rest tolerance", "length", 2, 0.01, 100.0,
               0.1, "Radius within which a computed point of rest matches the actual one"),
)

NUMBER_SPECS: dict[str, NumberSpec] = {spec.path: spec for spec in NUMBERS}
"""Each of :data:`NUMBERS` by its path."""
