"""An ejection at any time: vehicle state, seat, ejection velocity, flight,
landing and slide, chained from Eqs 1–38 and vectorised over ejection times.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from typing import cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .case import Case
from .flight import flight, slide_energy, throw
from .occupant import (
    angular_velocity,
    attitude,
    ejection_roll_angle,
    occupant_velocity,
    radial_speed,
    relative_roll,
    seat_offset,
)
from .vehicle import VehicleMotion, VehicleState

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]
Number = float | FloatArray
"""One case's value, or one value per ejection time (many cases at once)."""


@dataclass(frozen=True)
class EjectionStates:
    """Everything about ejections at the times ``t`` [s], as arrays of one shape.

    Vehicle at ejection: ``vehicle_x``, ``vehicle_y`` [m], ``vehicle_distance``
    s(t) [m], ``vehicle_speed`` ṡ [m/s], ``roll``, ``yaw`` [rad],
    ``roll_rate`` κθ̇ [rad/s], ``yaw_rate`` [rad/s].
    Occupant: ``delta_roll`` Δθ_eject [rad] (Eqs 27–28), ``radial_speed`` ρ̇
    [m/s] (Eq 32), ejection position ``eject_x/y/z`` [m] (Eq 33), velocity
    ``vx/vy/vz`` [m/s] (Eq 13); ``admissible`` where Δθ_eject > 0 and the seat
    is above the ground. Flight: ``max_height`` [m], ``vz_land`` [m/s],
    ``air_time`` [s] (Eqs 34–35), landing point ``land_x/y`` [m] (Eqs 36–37).
    Slide: ``slide_energy`` = Δs_slide·μ_slide [m] (Eq 38) along the unit
    horizontal direction ``ux, uy``. Values where not admissible are NaN.
    """

    t: FloatArray
    vehicle_x: FloatArray
    vehicle_y: FloatArray
    vehicle_distance: FloatArray
    vehicle_speed: FloatArray
    roll: FloatArray
    yaw: FloatArray
    roll_rate: FloatArray
    yaw_rate: FloatArray
    delta_roll: FloatArray
    radial_speed: FloatArray
    eject_x: FloatArray
    eject_y: FloatArray
    eject_z: FloatArray
    vx: FloatArray
    vy: FloatArray
    vz: FloatArray
    admissible: BoolArray
    max_height: FloatArray
    vz_land: FloatArray
    air_time: FloatArray
    land_x: FloatArray
    land_y: FloatArray
    slide_energy: FloatArray
    ux: FloatArray
    uy: FloatArray

    @property
    def horizontal_speed(self) -> FloatArray:
        """‖v_h‖ at ejection and at landing [m/s]."""
        return np.hypot(self.vx, self.vy)

    @property
    def ejection_speed(self) -> FloatArray:
        """‖v_eject‖ [m/s], three-dimensional."""
        return np.sqrt(self.vx**2 + self.vy**2 + self.vz**2)

    @property
    def launch_angle(self) -> FloatArray:
        """β_eject = atan2(v_z, ‖v_h‖) [rad]."""
        return np.arctan2(self.vz, self.horizontal_speed)

    @property
    def air_distance(self) -> FloatArray:
        """Horizontal distance in the air ‖v_h‖·Δt_air [m]."""
        return self.horizontal_speed * self.air_time

    def part(self, index: slice | NDArray[np.intp]) -> EjectionStates:
        """The states at ``index`` of these (one-dimensional) arrays."""
        # vars() holds the fields in their order (the dataclass sets them so).
        return EjectionStates(*[value[index] for value in vars(self).values()])

    @staticmethod
    def join(parts: Sequence[EjectionStates]) -> EjectionStates:
        """One-dimensional states end to end, in the order given (at least one)."""
        filled = [p for p in parts if p.t.size]
        if len(filled) <= 1:
            return filled[0] if filled else parts[0]
        return EjectionStates(*[np.concatenate(values)
                                for values in zip(*(vars(p).values() for p in filled),
                                                  strict=True)])

    def rest(self, mu_slide: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """The occupant's point of rest (x, y) [m] for μ_slide [-]: landing + slide."""
        d = self.slide_energy / np.asarray(mu_slide, dtype=float)
        return self.land_x + d * self.ux, self.land_y + d * self.uy


class EjectionModel:
    """A case made ready to evaluate ejections at any time. ``vehicle``: the
    vehicle's motion, if already made from a case of the same vehicle and templates."""

    def __init__(self, case: Case, vehicle: VehicleMotion | None = None) -> None:
        self.vehicle = vehicle if vehicle is not None else VehicleMotion(case)
        o = case.occupant
        self.chi, self.rho, self.phi = o.chi, o.rho, o.phi
        self.chi_dot, self.gamma, self.portal = o.chi_dot, o.gamma, o.portal
        self.cg_height = case.vehicle.cg_height

    def admissible(self, t: ArrayLike) -> BoolArray:
        """Where an ejection can happen: the portal's window is open (Δθ > 0)
        and the seat is above the ground (model.md, Ejection 4)."""
        roll = self.vehicle.roll_angle(t)
        delta = ejection_roll_angle(relative_roll(roll, self.vehicle.roll_direction), self.portal)
        z = self.cg_height + self.rho * np.sin(roll + self.phi)
        return np.asarray((delta > 0.0) & (z > 0.0))

    def states(self, t: ArrayLike) -> EjectionStates:
        """Ejections at times ``t`` [s] (any shape)."""
        t = np.asarray(t, dtype=float)
        return ejections(t, self.vehicle.state(t), chi=self.chi, rho=self.rho, phi=self.phi,
                         chi_dot=self.chi_dot, gamma=self.gamma, portal=self.portal,
                         roll_direction=self.vehicle.roll_direction,
                         cg_height=self.cg_height)


def ejections(t: FloatArray, veh: VehicleState, *, chi: Number, rho: Number, phi: Number,
              chi_dot: Number, gamma: Number, portal: str, roll_direction: Number,
              cg_height: Number) -> EjectionStates:
    """The occupant's ejection, flight and landing (Eqs 11–38) from the vehicle's
    state ``veh`` at times ``t`` [s].

    The occupant numbers [m, rad, m/s] are one case's floats, or arrays of the
    shape of ``t`` (many cases at once, otm.core.analysis.batch): every step is elementwise.
    """
    def num(value: Number) -> float:
        return cast(float, value)  # occupant annotates floats; arrays broadcast alike

    delta = ejection_roll_angle(relative_roll(veh.roll, num(roll_direction)), portal)
    rho_dot = radial_speed(delta, veh.roll_rate, num(rho), num(gamma))
    att = attitude(veh.roll, veh.yaw, num(phi))
    seat = seat_offset(num(chi), num(rho), att)
    omega = angular_velocity(veh.roll_rate, att, veh.yaw_rate)
    vx, vy, vz = occupant_velocity((veh.vx, veh.vy), seat, omega, att, num(chi_dot), rho_dot)
    ez = cg_height + seat[2]  # Eq. (33)
    ok = (delta > 0.0) & (ez > 0.0)
    nan = np.where(ok, 1.0, np.nan)
    ex, ey = (veh.x + seat[0]) * nan, (veh.y + seat[1]) * nan  # Eq. (33)
    vx, vy, vz, ez = vx * nan, vy * nan, vz * nan, ez * nan
    h_max, vz_land, t_air = flight(ez, vz)
    dx, dy = throw(vx, vy, t_air)
    vh = np.hypot(vx, vy)
    moving = vh > 0.0
    with np.errstate(invalid="ignore", divide="ignore"):
        inv = np.where(moving, 1.0 / vh, 0.0)
    ux = np.where(moving, vx * inv, nan)
    uy = vy * inv
    return EjectionStates(
        t=t, vehicle_x=veh.x, vehicle_y=veh.y, vehicle_distance=veh.distance,
        vehicle_speed=veh.speed, roll=veh.roll, yaw=veh.yaw, roll_rate=veh.roll_rate,
        yaw_rate=veh.yaw_rate, delta_roll=delta, radial_speed=rho_dot, eject_x=ex,
        eject_y=ey, eject_z=ez, vx=vx, vy=vy, vz=vz, admissible=np.asarray(ok),
        max_height=h_max, vz_land=vz_land, air_time=t_air, land_x=ex + dx, land_y=ey + dy,
        slide_energy=slide_energy(vh, vz_land), ux=ux, uy=uy)

CHUNK = 16384
"""Ejection times per block in :func:`rest_points`: small enough that a block's
temporaries stay in the processor's cache, large enough to amortise numpy's
per-call cost."""


def rest_points(model: EjectionModel, t: ArrayLike, mu_slide: ArrayLike,
                workers: int | None = None) -> tuple[FloatArray, FloatArray]:
    """Points of rest (x, y) [m] for many (ejection time [s], μ_slide) pairs.

    The pairs are evaluated in cache-sized blocks, spread over ``workers``
    threads (default: every core; numpy releases the interpreter lock in its
    array loops). NaN where no ejection is admissible.
    """
    t = np.ravel(np.asarray(t, dtype=float))
    mu = np.broadcast_to(np.asarray(mu_slide, dtype=float), t.shape).ravel()
    x = np.empty_like(t)
    y = np.empty_like(t)

    def block(start: int) -> None:
        stop = start + CHUNK
        x[start:stop], y[start:stop] = model.states(t[start:stop]).rest(mu[start:stop])

    starts = range(0, t.size, CHUNK)
    count = workers or os.cpu_count() or 1
    if count == 1 or t.size <= CHUNK:
        for s in starts:
            block(s)
    else:
        with ThreadPoolExecutor(max_workers=count) as pool:
            list(pool.map(block, starts))
    return x, y
