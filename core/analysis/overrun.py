"""Overrun: does the vehicle pass over the occupant after the ejection?

The paper suggests narrowing the solutions with the injuries: crush injuries
may point to a solution where the ejectee lands ahead of the vehicle and the
vehicle overruns them. For one solution (ejected at t_e, in the air for
Δt_air, Eqs 34–35) the occupant is on the ground from landing,
t_l = t_e + Δt_air, and the check runs from then to the vehicle's rest, t_f:

Occupant (a point on the ground). From the landing point P_l along the unit
horizontal landing direction û (Eq 38's slide direction), with the slide's
initial speed u_0 = √(2g·E), E = Δs_slide·μ* (so that u_0²/(2μ*g) = Δs_slide
at μ*), and constant deceleration μ* g:

    P(t) = P_l + û·(u_0 τ − ½ μ* g τ²),   τ = t − t_l ≤ T = u_0/(μ* g),

and P(t) = P_l + û·Δs_slide (the computed point of rest) after T. Without a
slide (no μ*, or Δs_slide = 0) the occupant stays where they land.

Vehicle footprint. The rectangle of the outline, length L along e_V1 and
width W across it, centred on the CG's path position (x(t), y(t)) (Eqs 6–9)
and turned by the yaw ψ(t):

    a(t) = (P − C)·(cos ψ, sin ψ),   b(t) = (P − C)·(−sin ψ, cos ψ),
    inside  ⇔  g(t) = max(|a| − L/2, |b| − W/2) ≤ 0.

The occupant is overrun at the first t in [t_l, t_f] with g(t) ≤ 0. The
check samples g every :data:`STEP` (2 ms: the vehicle moves at most a few
centimetres in between at rollover speeds); where the samples stay outside
but a local minimum of g lies within what g can fall in a step (the
vehicle's and the occupant's largest speeds and the yaw rate times the
outline's reach), it looks between the neighbouring samples on finer grids,
so that a contact shorter than a step (a corner of the outline sweeping over
the occupant) is found too. The first contact is then refined by bisection
to :data:`TOLERANCE`. A solution whose occupant lands after the
vehicle is at rest has no overrun (the vehicle no longer moves). SI units.
"""

from __future__ import annotations

import math
import weakref
from dataclasses import dataclass
from typing import Final

import numpy as np
from numpy.typing import NDArray

from ..model.result import Ejection, Result
from ..model.units import G
from ..model.vehicle import VehicleMotion

FloatArray = NDArray[np.float64]

STEP: Final = 0.002
"""Largest step [s] between the times at which the footprint is checked."""

TOLERANCE: Final = 1e-6
"""How closely [s] the first contact time is refined."""


@dataclass(frozen=True)
class Overrun:
    """Where and when the vehicle first covers the occupant on the ground.

    t : time from trip [s]; x, y : the occupant's position then [m];
    vehicle_x, vehicle_y, vehicle_yaw : the vehicle's CG [m] and yaw [rad]
    then (for drawing its outline); vehicle_speed : its path speed [m/s];
    after_landing : t − t_l [s]; sliding : whether the occupant was still
    sliding (else at rest).
    """

    t: float
    x: float
    y: float
    vehicle_x: float
    vehicle_y: float
    vehicle_yaw: float
    vehicle_speed: float
    after_landing: float
    sliding: bool


def occupant_on_ground(ejection: Ejection, t: FloatArray) -> tuple[FloatArray, FloatArray,
                                                                   FloatArray]:
    """The occupant's ground position (x, y) [m] at times ``t`` [s] from landing on,
    and whether they are sliding then (module docstring)."""
    t_land = ejection.t + ejection.air_time
    tau = np.maximum(np.asarray(t, dtype=float) - t_land, 0.0)
    mu = ejection.mu_slide
    distance = ejection.slide_distance if np.isfinite(mu) and ejection.slide_distance > 0 \
        else 0.0
    if distance > 0.0:
        decel = mu * G
        u0 = np.sqrt(2.0 * decel * distance)  # = √(2g·E), E = Δs·μ* (Eq 38)
        stop = u0 / decel
        along = np.where(tau < stop, u0 * tau - 0.5 * decel * tau**2, distance)
        sliding = tau < stop
    else:
        along = np.zeros_like(tau)
        sliding = np.zeros(tau.shape, dtype=bool)
    return (ejection.land_x + along * ejection.direction_x,
            ejection.land_y + along * ejection.direction_y, sliding)


def _gap(vehicle: VehicleMotion, length: float, width: float, ejection: Ejection,
         t: FloatArray) -> FloatArray:
    """g(t) of the module docstring [m]: ≤ 0 where the footprint covers the occupant."""
    state = vehicle.state(t)
    px, py, _ = occupant_on_ground(ejection, t)
    dx, dy = px - state.x, py - state.y
    c, s = np.cos(state.yaw), np.sin(state.yaw)
    along = dx * c + dy * s
    across = -dx * s + dy * c
    return np.asarray(np.maximum(np.abs(along) - 0.5 * length, np.abs(across) - 0.5 * width))


def _reach(vehicle: VehicleMotion, ejection: Ejection, length: float, width: float,
           step: float) -> float:
    """How far [m] g can fall on either side of a sample, within ``step`` [s]:
    g changes no faster than the CG and the occupant move (the trip speed and the
    slide's initial speed bound them) plus the yaw turning the outline, |ψ̇| times
    the occupant's distance from the CG; near the outline (g ≤ 1 m) that distance
    is at most half the outline's diagonal plus 1 m. Where the bound exceeds 1 m
    (a step of a second), every local minimum is searched."""
    mu = ejection.mu_slide
    slide = ejection.slide_distance if np.isfinite(mu) and ejection.slide_distance > 0 else 0.0
    u0 = float(np.sqrt(2.0 * mu * G * slide)) if slide > 0 else 0.0
    turn = float(np.max(np.abs(vehicle.yaw_rate)))
    bound = step * (vehicle.trip_speed + u0 + turn * (0.5 * float(np.hypot(length, width)) + 1.0))
    return bound if bound <= 1.0 else math.inf


def _first_contact(vehicle: VehicleMotion, length: float, width: float, ejection: Ejection,
                   t: FloatArray) -> tuple[float, float] | None:
    """A bracket (lo, hi) [s] of the first contact: g(lo) > 0 ≥ g(hi), or (t_0, t_0)
    when the occupant lands inside the outline; None without a contact.

    Besides the samples inside, every local minimum of the sampled g that could
    dip to 0 between its neighbours (within :func:`_reach`) is searched on a
    finer grid, so that a contact shorter than a step is found too."""
    g = _gap(vehicle, length, width, ejection, t)
    inside = np.flatnonzero(g <= 0.0)
    if inside.size and inside[0] == 0:
        return float(t[0]), float(t[0])
    last = int(inside[0]) if inside.size else t.size
    reach = _reach(vehicle, ejection, length, width, float(t[1] - t[0])) if t.size > 1 else 0.0
    k = np.arange(1, max(last, 1))
    k = k[k < t.size - 1]
    low = k[(g[k] <= g[k - 1]) & (g[k] <= g[k + 1]) & (g[k] <= reach)]
    for j in low.tolist():
        lo, hi = float(t[j - 1]), float(t[j + 1])
        for _ in range(4):  # zoom on the lowest point: 64 times finer each round
            fine = np.linspace(lo, hi, 129)
            gf = _gap(vehicle, length, width, ejection, fine)
            hits = np.flatnonzero(gf <= 0.0)
            if hits.size:
                return float(fine[hits[0] - 1]), float(fine[hits[0]])
            m = int(np.argmin(gf))
            lo, hi = float(fine[max(m - 1, 0)]), float(fine[min(m + 1, fine.size - 1)])
    if inside.size:
        return float(t[last - 1]), float(t[last])
    return None


def overrun_of(result: Result, ejection: Ejection, step: float = STEP) -> Overrun | None:
    """The first moment the vehicle covers the occupant ejected as ``ejection``,
    or None if it never does between landing and the vehicle's rest (sampled
    every ``step`` [s] at most, with the refinements of the module docstring)."""
    vehicle = result.model.vehicle
    length, width = result.case.vehicle.length, result.case.vehicle.width
    start, end = ejection.t + ejection.air_time, vehicle.roll_time
    if not start < end:
        return None
    count = int(np.ceil((end - start) / step)) + 1
    t = np.linspace(start, end, max(count, 2))
    bracket = _first_contact(vehicle, length, width, ejection, t)
    if bracket is None:
        return None
    lo, hi = bracket
    while hi - lo > TOLERANCE:
        mid = 0.5 * (lo + hi)
        if _gap(vehicle, length, width, ejection, np.array([mid]))[0] <= 0.0:
            hi = mid
        else:
            lo = mid
    hit = hi
    state = vehicle.state(np.array([hit]))
    px, py, sliding = occupant_on_ground(ejection, np.array([hit]))
    return Overrun(t=hit, x=float(px[0]), y=float(py[0]), vehicle_x=float(state.x[0]),
                   vehicle_y=float(state.y[0]), vehicle_yaw=float(state.yaw[0]),
                   vehicle_speed=float(state.speed[0]), after_landing=hit - start,
                   sliding=bool(sliding[0]))


def overrun_at(result: Result, ejection: Ejection) -> Overrun | None:
    """:func:`overrun_of`, taken from :func:`overruns` when ``ejection`` is one of
    the result's solutions (a view showing the selected solution asks again)."""
    for solution, found in zip(result.solutions, overruns(result), strict=True):
        if solution is ejection:
            return found
    return overrun_of(result, ejection)


def overruns(result: Result) -> tuple[Overrun | None, ...]:
    """:func:`overrun_of` for each of the result's solutions, in their order.

    The answer for the last result asked about is kept (a result is frozen, so
    its answer cannot change): the window's views ask for it several times per
    edit.
    """
    global _last
    if _last is not None and _last[0]() is result:
        return _last[1]
    found = tuple(overrun_of(result, s) for s in result.solutions)
    _last = (weakref.ref(result), found)
    return found


_last: tuple[weakref.ref[Result], tuple[Overrun | None, ...]] | None = None
