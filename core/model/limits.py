"""Hard limits: the numbers no rollover can have, refused before any solve.

They are not plausibility checks (a trip speed of 200 mph is odd, not
impossible to compute): each sits far outside any real rollover, and exists
so that no case, however mistyped, makes :func:`otm.core.solve` sample more
than a bounded number of ejection times, allocate more than a few hundred
megabytes, or run for more than a few seconds, and so that every number it
derives stays finite. :func:`otm.core.model.case.validate` applies them to a case and
:mod:`otm.core.analysis.case_draws` to each Monte Carlo draw, both through
:func:`template_figures` and the constants here (SI units, radians).
"""

from __future__ import annotations

import math
from typing import Final, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .segments import interval_drag_factors, template_speeds, template_times
from .units import G

FloatArray = NDArray[np.float64]

MAX_TEMPLATES: Final = 1000
"""Most templates a case may have. A scene diagram has tens; solve's work
and the workbook's Templates sheet grow with their number."""

MIN_DRAG_FACTOR: Final = 0.01
"""Least drag factor μ [-]. Below it the roll time of Eq 3 grows without
bound (0.01 is ice under a sled; a rollover's μ is 0.3 or more)."""

MAX_DRAG_FACTOR: Final = 5.0
"""Largest drag factor μ [-]: five times any tyre or roof on any road."""

MIN_FRICTION: Final = 0.01
"""Least slide friction μ_slide [-] of Eq 38; below it the slide is
unbounded (a body slides with μ of 0.3 to 1.3)."""

MAX_FRICTION: Final = 5.0
"""Largest slide friction μ_slide [-]."""

MAX_ROLL_DISTANCE: Final = 2000.0
"""Longest roll distance Δs [m] from trip to rest (the sum of the templates'
Δs): 2 km, more than ten times the longest recorded rollover."""

MAX_ROLL_TIME: Final = 120.0
"""Longest roll time Δt_roll [s] of Eq 3. solve samples every 1 ms from
trip to rest, so this bounds its samples at 120,000 (a real roll lasts
seconds, rarely over 15 s)."""

MIN_TEMPLATE_SPACING: Final = 0.001
"""Least distance [m] between consecutive templates (Δs, or the distance
between positions): 1 mm. Closer templates make the intervals of Eqs 5–9 so
short that the path's spline and the rates lose every digit."""

MAX_COORDINATE: Final = 10_000.0
"""Largest |x| or |y| [m] of a template or of the point of rest: 10 km
from the trip point, five times the longest roll distance."""

MAX_TRIP_SPEED: Final = 200.0
"""Largest known trip speed [m/s] (720 km/h, 447 mph): a check value only."""

MAX_REST_TOLERANCE: Final = 100.0
"""Largest match radius [m] around the point of rest."""

MAX_CG_HEIGHT: Final = 10.0
"""Highest centre of mass [m] above the ground (a bus's is about 1.5 m)."""

MAX_VEHICLE_SIZE: Final = 50.0
"""Longest vehicle length or width [m] for the trajectory views (a road
train is about 50 m)."""

MAX_SEAT_OFFSET: Final = 25.0
"""Largest |χ|, ρ and γ [m]: an occupant's place in (and way out of) the
vehicle, half the largest vehicle."""

MAX_SEAT_ANGLE: Final = 10.0 * 2.0 * math.pi
"""Largest |φ| [rad] of the seat (Eq 11): ten turns (3,600°) either way;
one turn says all, but the admissible windows only grow with more."""

MAX_RELATIVE_SPEED: Final = 100.0
"""Largest |χ̇| [m/s] (Eq 16), the occupant's speed along the vehicle."""

MAX_ROLL: Final = 100.0 * 2.0 * math.pi
"""Largest |θ| [rad] of a template: 100 roll numbers (36,000°). The
admissible windows grow with the number of turns the roll passes (a real
rollover has at most about 15)."""

MAX_YAW: Final = 100.0 * 2.0 * math.pi
"""Largest |ψ| [rad] of a template: 100 turns (36,000°)."""

MAX_RATE: Final = math.radians(36_000.0)
"""Largest initial roll or yaw rate [rad/s]: 36,000°/s, 100 turns a second
(a rollover turns at up to about 1,000°/s). The rates between templates
follow from the roll, yaw and spacing limits."""


class TemplateFigures(NamedTuple):
    """What the templates of some cases imply (arrays over cases, or over
    cases and templates), as :class:`otm.core.model.vehicle.VehicleMotion` finds them.

    spacing : distance from the previous template [m] (spacing[..., 0] = 0)
    roll_distance : Δs [m]; roll_time : Δt_roll [s] (Eqs 1 and 3)
    """

    spacing: FloatArray
    roll_distance: FloatArray
    roll_time: FloatArray


def template_figures(lead: ArrayLike, y: ArrayLike, drag_factor: ArrayLike,
                     xy: bool, own: ArrayLike | None = None) -> TemplateFigures:
    """Spacing, roll distance and roll time of cases.

    lead : Δs (``xy`` False) or x (``xy`` True) of each template [m], shape
    (..., templates); y : lateral positions [m], same shape; drag_factor :
    μ [-], shape (...); own : the templates' own drag factors (NaN where none,
    :mod:`otm.core.model.segments`), shape (..., templates), or None. A drag
    factor ≤ 0 gives a NaN roll time.
    """
    lead, y = np.asarray(lead, dtype=float), np.asarray(y, dtype=float)
    mu = np.asarray(drag_factor, dtype=float)
    with np.errstate(all="ignore"):
        step = np.hypot(np.diff(lead, axis=-1), np.diff(y, axis=-1)) if xy else lead[..., 1:]
        spacing = np.concatenate([np.zeros((*step.shape[:-1], 1)), step], axis=-1)
        distance = np.sum(spacing, axis=-1)
        a = np.where(mu > 0, mu * G, np.nan)
        roll_time = np.sqrt(2.0 * a * distance) / a  # Eqs 1 and 3
        if own is not None and np.isfinite(np.asarray(own, dtype=float)).any():
            mu_i = interval_drag_factors(mu, own)
            mu_i = np.where(mu_i > 0, mu_i, np.nan)
            segmented = template_times(spacing, template_speeds(spacing, mu_i))[..., -1]
            roll_time = np.where(np.isfinite(np.asarray(own, dtype=float)).any(axis=-1),
                                 segmented, roll_time)
    return TemplateFigures(spacing=spacing, roll_distance=distance, roll_time=roll_time)


class Limit(NamedTuple):
    """The range a field's value [SI] must lie in: ``least`` ≤ value (if given)
    and |value| ≤ ``largest``; ``signed`` if the value may be negative."""

    least: float | None
    largest: float
    signed: bool = False


FIELD_LIMITS: Final[dict[str, Limit]] = {
    "vehicle.drag_factor": Limit(MIN_DRAG_FACTOR, MAX_DRAG_FACTOR),
    "vehicle.cg_height": Limit(None, MAX_CG_HEIGHT),
    "vehicle.initial_roll_rate": Limit(None, MAX_RATE, signed=True),
    "vehicle.initial_yaw_rate": Limit(None, MAX_RATE, signed=True),
    "vehicle.length": Limit(None, MAX_VEHICLE_SIZE),
    "vehicle.width": Limit(None, MAX_VEHICLE_SIZE),
    "vehicle.known_trip_speed": Limit(None, MAX_TRIP_SPEED),
    "occupant.chi": Limit(None, MAX_SEAT_OFFSET, signed=True),
    "occupant.rho": Limit(None, MAX_SEAT_OFFSET),
    "occupant.phi": Limit(None, MAX_SEAT_ANGLE, signed=True),
    "occupant.chi_dot": Limit(None, MAX_RELATIVE_SPEED, signed=True),
    "occupant.gamma": Limit(None, MAX_SEAT_OFFSET),
    "slide.mu_min": Limit(MIN_FRICTION, MAX_FRICTION),
    "slide.mu_max": Limit(MIN_FRICTION, MAX_FRICTION),
    "rest.x": Limit(None, MAX_COORDINATE, signed=True),
    "rest.y": Limit(None, MAX_COORDINATE, signed=True),
    "rest.tolerance": Limit(None, MAX_REST_TOLERANCE),
}
"""The limit of each scalar field of a case, by its path in the case file."""

TEMPLATE_LIMITS: Final[dict[str, Limit]] = {
    "ds": Limit(None, MAX_ROLL_DISTANCE),
    "x": Limit(None, MAX_COORDINATE, signed=True),
    "y": Limit(None, MAX_COORDINATE, signed=True),
    "roll": Limit(None, MAX_ROLL, signed=True),
    "yaw": Limit(None, MAX_YAW, signed=True),
    "drag_factor": Limit(MIN_DRAG_FACTOR, MAX_DRAG_FACTOR),
}
"""The limit of each field of a template."""


def beyond(limit: Limit, value: float) -> bool:
    """Whether the one number ``value`` [SI] breaks ``limit`` (NaN does): as
    :func:`outside`, without an array's cost (validation asks it some ninety
    times a case, on every edit)."""
    if not abs(value) <= limit.largest:  # written so that NaN is beyond
        return True
    return limit.least is not None and value < limit.least


def outside(limit: Limit, value: ArrayLike) -> NDArray[np.bool_]:
    """Where ``value`` [SI] breaks ``limit`` (NaN counts as outside)."""
    v = np.asarray(value, dtype=float)
    with np.errstate(invalid="ignore"):
        ok = np.abs(v) <= limit.largest
        if limit.least is not None:
            ok &= v >= limit.least
    return ~ok
