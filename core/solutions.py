"""The solution search (model.md, Solutions): point-of-rest curves over
ejection time, the miss D(t) and μ*, solutions, candidates and bands.

For an admissible ejection time t the points of rest for μ_slide in
[μ_min, μ_max] form a segment S(t) along the landing direction. D(t) is the
distance from the actual POR to S(t), μ*(t) the μ_slide of the nearest point.
A solution is a local minimum of D within the tolerance.
"""

from __future__ import annotations

import dataclasses
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from .case import Case, check
from .ejection import EjectionModel, EjectionStates
from .refine import minimum_search, root_search, run_together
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
BoolArray = NDArray[np.bool_]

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
    cut = cuts.tolist()
    for a, b, ok in zip(cut[:-1], cut[1:], inside.tolist(), strict=True):
        if not ok or b - a <= 4 * EDGE:
            continue
        if windows and windows[-1][1] == a:
            windows[-1] = (windows[-1][0], b)
        else:
            windows.append((a, b))
    return windows


def sample_times(roll_time: float, windows: list[tuple[float, float]],
                 max_step: float = MAX_STEP) -> tuple[FloatArray, IntArray]:
    """Ejection times to sample [s] and the window of each (−1: none).

    A uniform grid from trip to rest no coarser than ``max_step``, plus each
    window's ends (a hair inside, so that the sample is admissible). The
    windows are sorted and apart, as :func:`admissible_windows` gives them.
    """
    n = int(np.ceil(roll_time / max_step)) + 1
    grid = np.linspace(0.0, roll_time, n)
    ends = np.array([e for a, b in windows for e in (a + EDGE, b - EDGE)], dtype=float)
    # The ends are sorted and inside [0, t_f]: insert those not on the grid.
    at = np.searchsorted(grid, ends)
    new = grid[np.minimum(at, n - 1)] != ends
    t = np.insert(grid, at[new], ends[new])
    window = np.full(t.shape, -1, dtype=np.intp)
    first = np.searchsorted(t, ends[0::2], side="left")
    stop = np.searchsorted(t, ends[1::2], side="right")
    for i, (a, b) in enumerate(zip(first.tolist(), stop.tolist(), strict=True)):
        window[a:b] = i
    return t, window


class _Runs(NamedTuple):
    """Stretches of consecutive samples in one admissible window.

    spans : (first, last + 1) index ranges; first, last : whether each sample
    is a run's first, last; joined : whether samples i and i + 1 are in one run.
    """

    spans: list[tuple[int, int]]
    first: BoolArray
    last: BoolArray
    joined: BoolArray


def _runs(window: IntArray) -> _Runs:
    """The runs of samples in each window (``window`` −1: in none)."""
    change = (np.flatnonzero(np.diff(window)) + 1).tolist()
    starts, stops = [0, *change], [*change, len(window)]
    spans = [(a, b) for a, b, w in zip(starts, stops, window[starts].tolist(), strict=True)
             if w >= 0]
    first = np.zeros(window.shape, dtype=bool)
    first[[a for a, _ in spans]] = True
    last = np.zeros(window.shape, dtype=bool)
    last[[b - 1 for _, b in spans]] = True
    return _Runs(spans=spans, first=first, last=last,
                 joined=(window[:-1] >= 0) & ~last[:-1])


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

    inner, edges = _minimum_brackets(curves, runs)
    crossing = _crossing_brackets(case, curves, runs)
    refined = _refine(model, case, curves, inner, crossing)
    solutions, near = _minima(case, st, curves, inner, edges, refined)
    long_c, lat_c, long_b, lat_b = _crossings(model, case, curves, runs, crossing,
                                              refined.roots)
    rows, summary = _templates(model)
    return Result(
        case=case, vehicle=summary, templates=rows,
        curves=curves, windows=tuple(windows), solutions=tuple(solutions),
        near_misses=tuple(near), longitudinal_candidates=tuple(long_c),
        lateral_candidates=tuple(lat_c), longitudinal_bands=tuple(long_b),
        lateral_bands=tuple(lat_b), model=model)


def _minimum_brackets(curves: Curves, runs: _Runs) -> tuple[IntArray, IntArray]:
    """Samples where D(t) has a local minimum: inside a run (refined between
    their neighbours) and at a run's end (kept as they are)."""
    d = curves.miss
    inner: list[int] = []
    edges: list[int] = []
    for a, b in runs.spans:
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
    return np.array(inner, dtype=np.intp), np.array(edges, dtype=np.intp)


AXES = ("longitudinal", "lateral")


class _Crossings(NamedTuple):
    """Sample intervals where a point-of-rest curve crosses the actual POR.

    left : the sample before each crossing; axis : 0 along x, 1 along y;
    curve : 0 for μ_min, 1 for μ_max. Ordered by axis, curve and time.
    """

    left: IntArray
    axis: IntArray
    curve: IntArray


def _crossing_brackets(case: Case, curves: Curves, runs: _Runs) -> _Crossings:
    """Where each of the four point-of-rest curves crosses the actual POR's x or y
    between two samples of one run."""
    targets = (case.rest.x, case.rest.y)
    found = []
    for k, pair in enumerate(_por_curves(curves)):
        for values in pair:
            sign = np.sign(values - targets[k])
            left = np.flatnonzero(sign[:-1] * sign[1:] < 0)
            found.append(left[runs.joined[left]])
    count = [i.size for i in found]
    return _Crossings(left=np.concatenate(found),
                      axis=np.repeat(np.array([0, 0, 1, 1]), count),
                      curve=np.repeat(np.array([0, 1, 0, 1]), count))


def _por_curves(curves: Curves) -> tuple[tuple[FloatArray, FloatArray], ...]:
    """The μ_min and μ_max point-of-rest curves [m] along x, then along y."""
    return ((curves.por_min_x, curves.por_max_x), (curves.por_min_y, curves.por_max_y))


class _Refined(NamedTuple):
    """The refined minima of D(t) and crossings (see :func:`_refine`).

    minima : times [s]; miss : D there [m] (NaN where not refined);
    states : the ejections there, one per minimum (None if none was refined);
    roots : the crossings' times [s].
    """

    minima: FloatArray
    miss: FloatArray
    states: EjectionStates | None
    roots: FloatArray


def _refine(model: EjectionModel, case: Case, curves: Curves, inner: IntArray,
            crossing: _Crossings) -> _Refined:
    """Refine the minima of D(t) and the crossings together, to TIME_TOLERANCE [s].

    Each round evaluates the model once for both searches (the model's cost
    is mostly per call, not per time); the states of the minima's last round
    are kept, so that the minima need no evaluation of their own.
    """
    t = curves.t
    rest, slide = case.rest, case.slide
    mu = np.array([slide.mu_min, slide.mu_max])[crossing.curve]
    target = np.array([rest.x, rest.y])[crossing.axis]

    def miss_at(st: EjectionStates, grid: FloatArray) -> FloatArray:
        d, _, _ = miss(st, rest.x, rest.y, slide.mu_min, slide.mu_max)
        return np.where(np.isfinite(d), d, np.inf).reshape(grid.shape)

    def offset_at(st: EjectionStates, grid: FloatArray) -> FloatArray:
        x, y = (c.reshape(grid.shape) for c in st.rest(np.repeat(mu, grid.shape[1])))
        return np.where(crossing.axis[:, None] == 0, x, y) - target[:, None]

    values = (miss_at, offset_at)
    latest: dict[int, EjectionStates] = {}

    def evaluate(grids: dict[int, FloatArray]) -> dict[int, FloatArray]:
        st = model.states(np.concatenate([g.ravel() for g in grids.values()]))
        out: dict[int, FloatArray] = {}
        start = 0
        for i, grid in grids.items():
            latest[i] = st.part(slice(start, start + grid.size))
            out[i] = values[i](latest[i], grid)
            start += grid.size
        return out

    (found, value, found_at), roots = run_together(
        [minimum_search(t[inner - 1], t[inner + 1], TIME_TOLERANCE),
         root_search(t[crossing.left], t[crossing.left + 1], TIME_TOLERANCE)], evaluate)
    states = latest[0].part(found_at) if 0 in latest else None
    return _Refined(minima=found, miss=value, states=states, roots=roots)


def _minima(case: Case, st: EjectionStates, curves: Curves, inner: IntArray, edges: IntArray,
            refined: _Refined) -> tuple[list[Ejection], list[Minimum]]:
    """Local minima of D(t): solutions (D ≤ tolerance) and near misses.

    ``st`` are the states at the samples. An ``inner`` minimum is at its
    refined time unless D is no lower there than at its sample; an edge
    minimum is at its sample, and only kept if it is a solution.
    """
    d = curves.miss
    tol = case.rest.tolerance
    better = refined.miss <= d[inner]
    sampled, kept = inner[~better], edges[d[edges] <= tol]
    parts = [st.part(np.concatenate([sampled, kept]))]
    if refined.states is not None:
        parts.append(refined.states.part(np.flatnonzero(better)))
    every = EjectionStates.join(parts)
    at_edge = np.zeros(every.t.size, dtype=bool)
    at_edge[sampled.size:sampled.size + kept.size] = True
    rows = _ejection_rows(every, case)
    solutions, near = [], []
    for i in np.argsort(every.t, kind="stable").tolist():
        if not every.admissible[i]:
            continue
        e = dict(zip(_EJECTION_FIELDS, rows[i], strict=True))
        if e["miss"] <= tol:
            solutions.append(Ejection(*rows[i]))
        elif not at_edge[i]:
            near.append(Minimum(t=e["t"], roll_number=e["roll_number"], miss=e["miss"],
                                mu_slide=e["mu_slide"], rest_x=e["rest_x"], rest_y=e["rest_y"]))
    return solutions, near


def _crossings(model: EjectionModel, case: Case, curves: Curves, runs: _Runs,
               crossing: _Crossings, roots: FloatArray
               ) -> tuple[list[Candidate], list[Candidate], list[Band], list[Band]]:
    """Candidates and bands along x (longitudinal) and y (lateral).

    A candidate is where the μ_min or μ_max point-of-rest curve meets the
    actual POR along one axis (``roots`` [s], refined from ``crossing``); a
    band is where the actual POR lies between the two curves.
    """
    targets = (case.rest.x, case.rest.y)
    mus = (case.slide.mu_min, case.slide.mu_max)
    t = curves.t
    roll_numbers = model.vehicle.roll_number(roots)
    candidates: tuple[list[Candidate], list[Candidate]] = ([], [])
    root_at: tuple[dict[int, float], dict[int, float]] = ({}, {})
    for at, k, j, r, n in zip(crossing.left.tolist(), crossing.axis.tolist(),
                              crossing.curve.tolist(), roots.tolist(), roll_numbers.tolist(),
                              strict=True):
        candidates[k].append(Candidate(axis=AXES[k], t=r, roll_number=n, mu_slide=mus[j]))
        root_at[k][at] = r
    for c in candidates:
        c.sort(key=lambda c: c.t)
    spans = [_bands(t, curves.admissible, runs, lows, highs, targets[k], root_at[k])
             for k, (lows, highs) in enumerate(_por_curves(curves))]
    ends = np.array([e for span in spans for b in span for e in b], dtype=float)
    numbers = iter(model.vehicle.roll_number(ends).tolist())
    bands = tuple([Band(axis=AXES[k], start=start, end=end, start_roll_number=next(numbers),
                        end_roll_number=next(numbers)) for start, end in span]
                  for k, span in enumerate(spans))
    return candidates[0], candidates[1], bands[0], bands[1]


def _bands(t: FloatArray, admissible: BoolArray, runs: _Runs, lows: FloatArray,
           highs: FloatArray, target: float, root_at: dict[int, float]
           ) -> list[tuple[float, float]]:
    """Intervals of admissible time [s] where ``target`` lies between the two curves.

    An interval ends at its run's end or at the crossing between its last
    sample and the next: the refined root in ``root_at`` (keyed by the sample
    before it), else the midpoint.
    """
    inside = admissible & ((lows - target) * (highs - target) <= 0.0)
    on = inside[:-1] & inside[1:] & runs.joined  # samples i and i + 1 in one interval
    starts = np.flatnonzero(inside & ~np.concatenate([[False], on]))
    stops = np.flatnonzero(inside & ~np.concatenate([on, [False]]))

    def edge(i: int) -> float:
        """The crossing between samples i and i + 1."""
        return root_at.get(i, 0.5 * (t[i] + t[i + 1]))

    first, last = runs.first, runs.last
    return [(float(t[a]) if first[a] else edge(a - 1), float(t[b]) if last[b] else edge(b))
            for a, b in zip(starts.tolist(), stops.tolist(), strict=True)]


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
            for row, ok in zip(_ejection_rows(st, case), during.tolist(), strict=True)]


_EJECTION_FIELDS = tuple(f.name for f in dataclasses.fields(Ejection))
_TEMPLATE_FIELDS = tuple(f.name for f in dataclasses.fields(TemplateRow))


def _ejection_rows(st: EjectionStates, case: Case) -> list[tuple[float, ...]]:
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
                      for name in _EJECTION_FIELDS), strict=True))


def _templates(model: EjectionModel) -> tuple[tuple[TemplateRow, ...], VehicleSummary]:
    """Table 1's rows and the rollover's summary (SI and radians), from one
    evaluation of the path at the templates (the last one is at rest, t = t_f)."""
    veh = model.vehicle
    px, py = veh.position(veh.t)
    dt = np.concatenate([[0.0], np.diff(veh.t)])
    speed = veh.speed(veh.t)
    speed[-1] = 0.0
    integrated = float(np.sum(0.5 * (veh.roll_rate[1:] + veh.roll_rate[:-1]) * dt[1:]))
    summary = VehicleSummary(
        trip_speed=veh.trip_speed, roll_time=veh.roll_time, roll_distance=veh.roll_distance,
        roll_rate_scale=veh.kappa, roll_rate_scale_eq10=veh.kappa_eq10,
        total_roll=float(veh.roll[-1] - veh.roll[0]), integrated_roll=integrated,
        path_end_x=float(px[-1]), path_end_y=float(py[-1]), rest_x=float(veh.x[-1]),
        rest_y=float(veh.y[-1]), roll_direction=veh.roll_direction)
    columns = {"t": veh.t, "dt": dt, "ds": veh.ds, "x": veh.x, "y": veh.y, "speed": speed,
               "path_angle": veh.alpha, "roll": veh.roll, "roll_rate": veh.roll_rate,
               "yaw": veh.yaw, "yaw_rate": veh.yaw_rate, "path_x": px, "path_y": py}
    # Positional, in TemplateRow's field order after ``point``: keywords cost more.
    values = zip(*(np.asarray(columns[name], dtype=float).tolist()
                   for name in _TEMPLATE_FIELDS[1:]), strict=True)
    rows = tuple(TemplateRow(i, *row) for i, row in enumerate(values))
    return rows, summary
