"""The solution search (model.md, Solutions): point-of-rest curves over
ejection time, the miss D(t) and μ*, solutions, candidates and bands.

For an admissible ejection time t the points of rest for μ_slide in
[μ_min, μ_max] form a segment S(t) along the landing direction. D(t) is the
distance from the actual POR to S(t), μ*(t) the μ_slide of the nearest point.
A solution is a local minimum of D within the tolerance.
"""

from __future__ import annotations

import itertools
from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

from .case import Case, check
from .ejection import EjectionModel, EjectionStates
from .refine import find_minima, find_roots
from .result import (
    Band,
    Candidate,
    Curves,
    Ejection,
    Minimum,
    Result,
    TemplateRow,
    VehicleSummary,
)

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]

MAX_STEP = 0.001
"""Largest spacing [s] between sampled ejection times (model.md, Solutions 4)."""

TIME_TOLERANCE = 1e-6
"""Ejection times of solutions and candidates are refined to this [s]."""

EDGE = 1e-9
"""How far inside a window its first and last samples lie [s]."""


def miss(states: EjectionStates, rest_x: float, rest_y: float, mu_min: float,
         mu_max: float) -> tuple[FloatArray, FloatArray, FloatArray]:
    """D(t) [m], μ*(t) [-] and the signed sideways offset [m] of the actual POR.

    The offset is positive where the POR lies to the left of the landing
    direction. μ* is NaN where the occupant does not slide.
    """
    px = rest_x - states.land_x
    py = rest_y - states.land_y
    along = px * states.ux + py * states.uy
    offset = py * states.ux - px * states.uy
    near = states.slide_energy / mu_max
    far = states.slide_energy / mu_min
    nearest = np.minimum(np.maximum(along, near), far)
    distance = np.hypot(offset, along - nearest)
    with np.errstate(divide="ignore", invalid="ignore"):
        mu_star = np.where(nearest > 0.0, states.slide_energy / nearest, np.nan)
    return distance, mu_star, offset


def admissible_windows(model: EjectionModel) -> list[tuple[float, float]]:
    """The intervals of time [s] in which an ejection is admissible.

    Admissibility depends on the roll angle only (the portal's window of Eqs
    27–28 and the seat above the ground), and θ(t) is piecewise linear, so the
    edges are found exactly where θ crosses a critical angle.
    """
    veh = model.vehicle
    direction = veh.roll_direction
    relative = [135.0, 0.0] if model.portal == "leading" else [0.0, 180.0, 315.0]
    critical = [direction * np.radians(a) for a in relative]
    if model.rho > model.cg_height:
        a = np.arcsin(model.cg_height / model.rho)
        critical += [np.pi + a - model.phi, 2.0 * np.pi - a - model.phi]
    ta, tb, ra, rb = veh.t[:-1], veh.t[1:], veh.roll[:-1], veh.roll[1:]
    lo, hi = np.minimum(ra, rb), np.maximum(ra, rb)
    turns = np.arange(np.floor((lo.min() - max(critical)) / (2 * np.pi)),
                      np.ceil((hi.max() - min(critical)) / (2 * np.pi)) + 1)
    angles = (np.array(critical)[:, None] + 2 * np.pi * turns[None, :]).ravel()
    # Every (angle, template segment) pair where θ(t) passes the angle.
    which, k = np.nonzero((angles[:, None] > lo[None, :]) & (angles[:, None] < hi[None, :]))
    crossings = ta[k] + (angles[which] - ra[k]) / (rb[k] - ra[k]) * (tb[k] - ta[k])
    edges = np.concatenate([[0.0, veh.roll_time], crossings, veh.t])
    cuts = np.unique(np.clip(edges, 0.0, veh.roll_time))
    mids = 0.5 * (cuts[:-1] + cuts[1:])
    inside = model.admissible(mids)
    windows: list[tuple[float, float]] = []
    for a, b, ok in zip(cuts[:-1], cuts[1:], inside, strict=True):
        if not ok or b - a <= 4 * EDGE:
            continue
        if windows and windows[-1][1] == a:
            windows[-1] = (windows[-1][0], float(b))
        else:
            windows.append((float(a), float(b)))
    return windows


def sample_times(roll_time: float, windows: list[tuple[float, float]],
                 max_step: float = MAX_STEP) -> tuple[FloatArray, IntArray]:
    """Ejection times to sample [s] and the window of each (−1: none).

    A uniform grid from trip to rest no coarser than ``max_step``, plus each
    window's ends (a hair inside, so that the sample is admissible).
    """
    n = int(np.ceil(roll_time / max_step)) + 1
    ends = [e for a, b in windows for e in (a + EDGE, b - EDGE)]
    t = np.unique(np.concatenate([np.linspace(0.0, roll_time, n), ends]))
    window = np.full(t.shape, -1, dtype=np.intp)
    for i, (a, b) in enumerate(windows):
        window[(t >= a + EDGE) & (t <= b - EDGE)] = i
    return t, window


def _runs(window: IntArray) -> list[tuple[int, int]]:
    """(first, last + 1) index ranges of consecutive samples in one window."""
    change = np.flatnonzero(np.diff(window)) + 1
    starts = np.concatenate([[0], change])
    stops = np.concatenate([change, [len(window)]])
    return [(int(a), int(b)) for a, b in zip(starts, stops, strict=True) if window[a] >= 0]


def solve(case: Case, max_step: float = MAX_STEP) -> Result:
    """Solve a case: every derived number, curve, candidate and solution.

    Pure: the same case always gives the same result. Raises CaseError if
    the case has problems (see :func:`core.case.validate`).
    """
    check(case)
    model = EjectionModel(case)
    veh = model.vehicle
    rest, slide = case.rest, case.slide
    windows = admissible_windows(model)
    t, window = sample_times(veh.roll_time, windows, max_step)
    st = model.states(t)
    st_ok = st.admissible & (window >= 0)
    d, mu_star, _ = miss(st, rest.x, rest.y, slide.mu_min, slide.mu_max)
    d = np.where(st_ok, d, np.nan)
    por_min = st.rest(slide.mu_min)
    por_max = st.rest(slide.mu_max)
    curves = Curves(
        t=t, roll_number=st.roll / (2 * np.pi), roll_rate=st.roll_rate,
        roll_rate_unscaled=st.roll_rate / veh.kappa if veh.kappa != 0 else st.roll_rate,
        yaw=st.yaw, yaw_rate=st.yaw_rate, vehicle_x=st.vehicle_x, vehicle_y=st.vehicle_y,
        vehicle_distance=st.vehicle_distance, vehicle_speed=st.vehicle_speed,
        admissible=st_ok, land_x=st.land_x, land_y=st.land_y,
        por_min_x=por_min[0], por_min_y=por_min[1], por_max_x=por_max[0],
        por_max_y=por_max[1], miss=d, mu_star=np.where(st_ok, mu_star, np.nan))
    runs = _runs(np.where(st_ok, window, -1))

    solutions, near = _minima(model, case, curves, runs)
    long_c, lat_c, long_b, lat_b = _crossings(model, case, curves, runs)
    return Result(
        case=case, vehicle=_summary(model), templates=_template_rows(model),
        curves=curves, windows=tuple(windows), solutions=tuple(solutions),
        near_misses=tuple(near), longitudinal_candidates=tuple(long_c),
        lateral_candidates=tuple(lat_c), longitudinal_bands=tuple(long_b),
        lateral_bands=tuple(lat_b), model=model)


def _miss_at(model: EjectionModel, case: Case) -> Callable[[FloatArray], FloatArray]:
    def f(t: FloatArray) -> FloatArray:
        d, _, _ = miss(model.states(t), case.rest.x, case.rest.y, case.slide.mu_min,
                       case.slide.mu_max)
        return np.where(np.isfinite(d), d, np.inf)
    return f


def _minima(model: EjectionModel, case: Case, curves: Curves,
            runs: list[tuple[int, int]]) -> tuple[list[Ejection], list[Minimum]]:
    """Local minima of D(t): solutions (D ≤ tolerance) and near misses."""
    d, t = curves.miss, curves.t
    inner: list[int] = []
    edges: list[int] = []
    for a, b in runs:
        if b - a < 2:
            edges.extend(range(a, b))
            continue
        seg = d[a:b]
        i = np.flatnonzero((seg[1:-1] <= seg[:-2]) & (seg[1:-1] <= seg[2:])
                           & ((seg[1:-1] < seg[:-2]) | (seg[1:-1] < seg[2:]))) + 1
        inner.extend((a + i).tolist())
        if seg[0] < seg[1]:
            edges.append(a)
        if seg[-1] < seg[-2]:
            edges.append(b - 1)
    times = np.array([], dtype=float)
    if inner:
        idx = np.array(inner)
        found, value = find_minima(_miss_at(model, case), t[idx - 1], t[idx + 1], TIME_TOLERANCE)
        times = np.where(value <= d[idx], found, t[idx])
    tol = case.rest.tolerance
    edge_times = np.array([t[i] for i in edges if d[i] <= tol], dtype=float)
    every = np.concatenate([times, edge_times])
    at_edge = np.concatenate([np.zeros(times.size, bool), np.ones(edge_times.size, bool)])
    order = np.argsort(every, kind="stable")
    solutions, near = [], []
    for e, edge in zip(ejections_at(model, case, every[order]), at_edge[order], strict=True):
        if e is None:
            continue
        if e.miss <= tol:
            solutions.append(e)
        elif not edge:
            near.append(Minimum(t=e.t, roll_number=e.roll_number, miss=e.miss,
                                mu_slide=e.mu_slide, rest_x=e.rest_x, rest_y=e.rest_y))
    return solutions, near


AXES = ("longitudinal", "lateral")


def _crossings(model: EjectionModel, case: Case, curves: Curves, runs: list[tuple[int, int]]
               ) -> tuple[list[Candidate], list[Candidate], list[Band], list[Band]]:
    """Candidates and bands along x (longitudinal) and y (lateral).

    A candidate is where the μ_min or μ_max point-of-rest curve meets the
    actual POR along one axis; a band is where the actual POR lies between
    the two curves. All crossings of both axes are refined together.
    """
    targets = (case.rest.x, case.rest.y)
    mus = (case.slide.mu_min, case.slide.mu_max)
    curve = {(0, 0): curves.por_min_x, (0, 1): curves.por_max_x,
             (1, 0): curves.por_min_y, (1, 1): curves.por_max_y}
    t = curves.t
    left: list[int] = []
    keys: list[tuple[int, int]] = []
    for a, b in runs:
        for (k, j), values in curve.items():
            f = values[a:b] - targets[k]
            i = np.flatnonzero(np.sign(f[:-1]) * np.sign(f[1:]) < 0)
            left.extend((a + i).tolist())
            keys.extend([(k, j)] * len(i))
    roots = np.array([], dtype=float)
    if left:
        li = np.array(left)
        axis = np.array([k for k, _ in keys])
        mu = np.array([mus[j] for _, j in keys])
        target = np.array(targets)[axis]

        def offset(time: FloatArray) -> FloatArray:
            cols = (slice(None), None) if time.ndim == 2 else (slice(None),)
            x, y = model.states(time).rest(mu[cols])
            return np.where(axis[cols] == 0, x, y) - target[cols]

        roots = find_roots(offset, t[li], t[li + 1], TIME_TOLERANCE)
    roll_numbers = model.vehicle.roll_number(roots)
    candidates: tuple[list[Candidate], list[Candidate]] = ([], [])
    root_at: tuple[dict[int, float], dict[int, float]] = ({}, {})
    for at, (k, j), r, n in zip(left, keys, roots.tolist(), roll_numbers.tolist(), strict=True):
        candidates[k].append(Candidate(axis=AXES[k], t=r, roll_number=n, mu_slide=mus[j]))
        root_at[k][at] = r
    for c in candidates:
        c.sort(key=lambda c: c.t)
    bands = tuple(_bands(model, t, runs, curve[(k, 0)], curve[(k, 1)], targets[k], root_at[k],
                         AXES[k]) for k in (0, 1))
    return candidates[0], candidates[1], bands[0], bands[1]


def _bands(model: EjectionModel, t: FloatArray, runs: list[tuple[int, int]], lows: FloatArray,
           highs: FloatArray, target: float, root_at: dict[int, float], axis: str) -> list[Band]:
    """Intervals of admissible time where ``target`` lies between the two curves."""
    def edge(i: int) -> float:
        """The crossing between samples i and i + 1."""
        return root_at.get(i, 0.5 * (t[i] + t[i + 1]))

    bands: list[Band] = []
    for a, b in runs:
        inside = (lows[a:b] - target) * (highs[a:b] - target) <= 0.0
        cuts = np.flatnonzero(np.diff(inside.astype(np.int8))) + 1
        bounds = np.concatenate([[0], cuts, [b - a]])
        for lo, hi in itertools.pairwise(bounds):
            if not inside[lo]:
                continue
            start = float(t[a]) if lo == 0 else edge(a + lo - 1)
            end = float(t[b - 1]) if hi == b - a else edge(a + hi - 1)
            bands.append(Band(axis=axis, start=start, end=end,
                              start_roll_number=float(model.vehicle.roll_number(start)),
                              end_roll_number=float(model.vehicle.roll_number(end))))
    return bands


def ejection_at(model: EjectionModel, case: Case, t: float) -> Ejection | None:
    """The ejection at time ``t`` [s] against the case's POR; None if not admissible."""
    return ejections_at(model, case, np.array([float(t)]))[0]


def ejections_at(model: EjectionModel, case: Case, t: FloatArray) -> list[Ejection | None]:
    """:func:`ejection_at` for many times [s] in one evaluation."""
    st = model.states(np.asarray(t, dtype=float))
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
    rows = np.column_stack([np.asarray(v, dtype=float) for v in columns.values()]).tolist()
    names = list(columns)
    return [Ejection(**dict(zip(names, row, strict=True))) if ok else None
            for row, ok in zip(rows, st.admissible.tolist(), strict=True)]


def _summary(model: EjectionModel) -> VehicleSummary:
    veh = model.vehicle
    end_x, end_y = veh.position(veh.roll_time)
    integrated = float(np.sum(0.5 * (veh.roll_rate[1:] + veh.roll_rate[:-1]) * np.diff(veh.t)))
    return VehicleSummary(
        trip_speed=veh.trip_speed, roll_time=veh.roll_time, roll_distance=veh.roll_distance,
        roll_rate_scale=veh.kappa, roll_rate_scale_eq10=veh.kappa_eq10,
        total_roll=float(veh.roll[-1] - veh.roll[0]), integrated_roll=integrated,
        path_end_x=float(end_x), path_end_y=float(end_y), rest_x=float(veh.x[-1]),
        rest_y=float(veh.y[-1]), roll_direction=veh.roll_direction)


def _template_rows(model: EjectionModel) -> tuple[TemplateRow, ...]:
    veh = model.vehicle
    px, py = veh.position(veh.t)
    dt = np.concatenate([[0.0], np.diff(veh.t)])
    speed = veh.speed(veh.t)
    speed[-1] = 0.0
    return tuple(
        TemplateRow(point=i, t=float(veh.t[i]), dt=float(dt[i]), ds=float(veh.ds[i]),
                    x=float(veh.x[i]), y=float(veh.y[i]), speed=float(speed[i]),
                    path_angle=float(veh.alpha[i]), roll=float(veh.roll[i]),
                    roll_rate=float(veh.roll_rate[i]), yaw=float(veh.yaw[i]),
                    yaw_rate=float(veh.yaw_rate[i]), path_x=float(px[i]), path_y=float(py[i]))
        for i in range(len(veh.t)))
