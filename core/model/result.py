"""What solving a case gives: the derived template table, the curves over
ejection time, candidates, bands and solutions. Everything a view shows is
here, in SI and radians, so no view computes physics.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from .case import Case
from .ejection import EjectionModel, EjectionStates
from .flight import flight_path
from .search import miss

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]


@dataclass(frozen=True)
class TemplateRow:
    """One row of Table 1, inputs and derived columns.

    point : template number (0 = trip); t : time from trip [s]; dt : Δt from
    the previous template [s]; ds : Δs [m]; x, y : diagram position [m];
    speed : ṡ [m/s]; path_angle : α [rad]; roll : θ [rad]; roll_rate : θ̇,
    backward difference before κ [rad/s]; yaw : ψ [rad]; yaw_rate : ψ̇ [rad/s];
    path_x, path_y : the model's integrated CG position at t [m];
    drag_factor : μ_i of the interval arriving at the template [-] (the
    case's μ unless the template has its own; NaN for the trip point).
    """

    point: int
    t: float
    dt: float
    ds: float
    x: float
    y: float
    speed: float
    path_angle: float
    roll: float
    roll_rate: float
    yaw: float
    yaw_rate: float
    path_x: float
    path_y: float
    drag_factor: float = math.nan

    @property
    def roll_number(self) -> float:
        """θ in rolls (360° = 1), signed."""
        return self.roll / (2.0 * np.pi)


@dataclass(frozen=True)
class VehicleSummary:
    """The rollover as a whole.

    trip_speed : ṡ0 [m/s] (Eq 1); roll_time : t_f [s] (Eq 3); roll_distance :
    Δs [m]; roll_rate_scale : κ as applied (1 when off); roll_rate_scale_eq10 :
    κ of Eq 10 whether applied or not; total_roll : θ_N − θ_0 [rad];
    integrated_roll : ∫θ̇ dt before κ [rad]; path_end_x, path_end_y : where
    the model's path ends [m]; rest_x, rest_y : the last template [m];
    roll_direction : −1 left-side leading, +1 right-side leading.
    """

    trip_speed: float
    roll_time: float
    roll_distance: float
    roll_rate_scale: float
    roll_rate_scale_eq10: float
    total_roll: float
    integrated_roll: float
    path_end_x: float
    path_end_y: float
    rest_x: float
    rest_y: float
    roll_direction: float


@dataclass(frozen=True)
class Ejection:
    """An ejection at time ``t`` and where it leaves the occupant.

    Vehicle: roll, yaw [rad], roll_number, vehicle_x/y [m], vehicle_distance
    s [m], vehicle_speed ṡ [m/s]. Occupant at ejection: eject_x/y/z [m]
    (Eq 33), vx/vy/vz [m/s] (Eq 13), ejection_speed ‖v‖ [m/s],
    launch_angle β [rad], radial_speed ρ̇ [m/s] (Eq 32). Air: max_height
    [m], vertical_landing_speed v_z,land [m/s], air_time [s], air_distance
    [m], land_x/y [m]. Slide: direction_x/y (unit), slide_energy
    Δs_slide·μ [m]. Against the case's point of rest: mu_slide μ* [-] (NaN
    where no slide), miss D [m], slide_distance and total_distance [m] at μ*,
    rest_x/y the computed point of rest at μ* [m].
    """

    t: float
    roll: float
    roll_number: float
    yaw: float
    vehicle_x: float
    vehicle_y: float
    vehicle_distance: float
    vehicle_speed: float
    eject_x: float
    eject_y: float
    eject_z: float
    vx: float
    vy: float
    vz: float
    ejection_speed: float
    launch_angle: float
    radial_speed: float
    max_height: float
    vertical_landing_speed: float
    air_time: float
    air_distance: float
    land_x: float
    land_y: float
    direction_x: float
    direction_y: float
    slide_energy: float
    mu_slide: float
    miss: float
    slide_distance: float
    total_distance: float
    rest_x: float
    rest_y: float

    @property
    def roll_angle(self) -> float:
        """θ at ejection [rad] (alias of ``roll``, as Table 2 names it)."""
        return self.roll

    def rest_for(self, mu_slide: float) -> tuple[float, float]:
        """Point of rest [m] if the occupant slid with friction ``mu_slide``."""
        d = self.slide_energy / mu_slide
        return self.land_x + d * self.direction_x, self.land_y + d * self.direction_y

    def flight_path(self, samples: int = 41) -> FloatArray:
        """(samples, 3) points [m] of the flight from ejection to landing (Eq 24)."""
        return flight_path((self.eject_x, self.eject_y, self.eject_z),
                           (self.vx, self.vy, self.vz), self.air_time, samples)


@dataclass(frozen=True)
class Solution(Ejection):
    """An ejection whose point of rest matches the case's (model.md, Solutions 2),
    and its solution window: the times window_start … window_end [s], and the
    roll angles window_start_roll, window_end_roll [rad] there, from and to
    which an ejection brings the occupant within the tolerance of the actual
    point of rest."""

    window_start: float
    window_end: float
    window_start_roll: float
    window_end_roll: float

    @property
    def window_start_roll_number(self) -> float:
        """θ at the window's start in rolls (360° = 1), signed."""
        return self.window_start_roll / (2.0 * np.pi)

    @property
    def window_end_roll_number(self) -> float:
        """θ at the window's end in rolls (360° = 1), signed."""
        return self.window_end_roll / (2.0 * np.pi)


@dataclass(frozen=True)
class Candidate:
    """A time where one point-of-rest curve meets the actual POR along one axis.

    axis : "longitudinal" (x, Fig 5) or "lateral" (y, Fig 6); t [s];
    roll_number; mu_slide : the curve's μ (μ_min or μ_max).
    """

    axis: str
    t: float
    roll_number: float
    mu_slide: float


@dataclass(frozen=True)
class Band:
    """An interval of ejection times [s] where the actual POR lies between the
    μ_min and μ_max curves along one axis; roll numbers at its ends."""

    axis: str
    start: float
    end: float
    start_roll_number: float
    end_roll_number: float


@dataclass(frozen=True)
class Minimum:
    """A local minimum of the miss D(t) that is not a solution (a near miss).

    t [s]; roll_number; miss D [m]; mu_slide μ*; rest_x/y the nearest
    computed point of rest [m].
    """

    t: float
    roll_number: float
    miss: float
    mu_slide: float
    rest_x: float
    rest_y: float


@dataclass(frozen=True, eq=False)
class Curves:
    """Arrays over sampled times ``t`` [s] from trip to rest.

    Vehicle (every sample): roll_number, roll_rate κθ̇ and roll_rate_unscaled θ̇
    [rad/s], yaw [rad], yaw_rate [rad/s], vehicle_x/y [m], vehicle_distance
    [m], vehicle_speed [m/s]. Occupant (NaN where no ejection is admissible,
    so plots show gaps): land_x/y [m], por_min_x/y and por_max_x/y the
    points of rest for μ_min and μ_max [m], miss D [m], mu_star μ* [-];
    ``admissible`` marks the samples where an ejection is possible.
    """

    t: FloatArray
    roll_number: FloatArray
    roll_rate: FloatArray
    roll_rate_unscaled: FloatArray
    yaw: FloatArray
    yaw_rate: FloatArray
    vehicle_x: FloatArray
    vehicle_y: FloatArray
    vehicle_distance: FloatArray
    vehicle_speed: FloatArray
    admissible: BoolArray
    land_x: FloatArray
    land_y: FloatArray
    por_min_x: FloatArray
    por_min_y: FloatArray
    por_max_x: FloatArray
    por_max_y: FloatArray
    miss: FloatArray
    mu_star: FloatArray


@dataclass(frozen=True, eq=False)
class Result:
    """Everything that solving ``case`` gives (see :func:`otm.core.solve`).

    windows : the admissible intervals of ejection time [s]; solutions,
    near_misses, candidates and bands are sorted by time.
    """

    case: Case
    vehicle: VehicleSummary
    templates: tuple[TemplateRow, ...]
    curves: Curves
    windows: tuple[tuple[float, float], ...]
    solutions: tuple[Solution, ...]
    near_misses: tuple[Minimum, ...]
    longitudinal_candidates: tuple[Candidate, ...]
    lateral_candidates: tuple[Candidate, ...]
    longitudinal_bands: tuple[Band, ...]
    lateral_bands: tuple[Band, ...]
    model: EjectionModel

    def ejection_at(self, t: float) -> Ejection | None:
        """The ejection at time ``t`` [s], or None where none is admissible."""
        return ejection_at(self.model, self.case, t)


def ejection_at(model: EjectionModel, case: Case, t: float) -> Ejection | None:
    """The ejection at time ``t`` [s] against the case's POR; None if not admissible
    or if ``t`` is not in the roll, from trip (0) to rest (t_f)."""
    return ejections_at(model, case, np.array([float(t)]))[0]


def ejections_at(model: EjectionModel, case: Case, t: FloatArray) -> list[Ejection | None]:
    """:func:`ejection_at` for many times [s] in one evaluation."""
    t = np.asarray(t, dtype=float)
    st = model.states(t)
    # The vehicle's motion is defined from trip to rest only (Eqs 1–10).
    during = st.admissible & (t >= 0.0) & (t <= model.vehicle.roll_time)
    return [Ejection(*row) if ok else None
            for row, ok in zip(ejection_rows(st, case), during.tolist(), strict=True)]


EJECTION_FIELDS = tuple(f.name for f in dataclasses.fields(Ejection))


def ejection_rows(st: EjectionStates, case: Case) -> list[tuple[float, ...]]:
    """The fields of an :class:`Ejection` at each time of ``st``, in their order,
    against the case's POR: μ* and the miss D, and the slide and rest at μ* (Eq 38)."""
    d, mu, _ = miss(st, case.rest.x, case.rest.y, case.slide.mu_min, case.slide.mu_max)
    with np.errstate(divide="ignore", invalid="ignore"):
        slide = np.where(np.isfinite(mu), st.slide_energy / mu, 0.0)
    air = st.air_distance
    columns = {
        "t": st.t, "roll": st.roll, "roll_number": st.roll / (2 * np.pi), "yaw": st.yaw,
        "vehicle_x": st.vehicle_x, "vehicle_y": st.vehicle_y,
        "vehicle_distance": st.vehicle_distance, "vehicle_speed": st.vehicle_speed,
        "eject_x": st.eject_x, "eject_y": st.eject_y, "eject_z": st.eject_z,
        "vx": st.vx, "vy": st.vy, "vz": st.vz, "ejection_speed": st.ejection_speed,
        "launch_angle": st.launch_angle, "radial_speed": st.radial_speed,
        "max_height": st.max_height, "vertical_landing_speed": st.vz_land,
        "air_time": st.air_time, "air_distance": air, "land_x": st.land_x, "land_y": st.land_y,
        "direction_x": st.ux, "direction_y": st.uy, "slide_energy": st.slide_energy,
        "mu_slide": mu, "miss": d, "slide_distance": slide, "total_distance": air + slide,
        "rest_x": st.land_x + slide * st.ux, "rest_y": st.land_y + slide * st.uy,
    }
    return list(zip(*(np.asarray(columns[name], dtype=float).tolist()
                      for name in EJECTION_FIELDS), strict=True))
