"""Solving a case (model.md, Solutions): point-of-rest curves over ejection
time, the miss D(t) and μ*, solutions with their windows, candidates and bands.

For an admissible ejection time t the points of rest for μ_slide in
[μ_min, μ_max] form a segment S(t) along the landing direction. D(t) is the
distance from the actual POR to S(t), μ*(t) the μ_slide of the nearest point.
The ejection times are sampled (at most 1 ms apart) in runs inside the
admissible windows; :mod:`otm.core.model.search` refines from the samples to the
solutions, so that they do not depend on where the samples fall, and the
candidates and bands are refined the same way, in the same rounds.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from numpy.typing import NDArray

from .case import Case, check
from .ejection import EjectionModel
from .result import (
    EJECTION_FIELDS,
    Band,
    Candidate,
    Curves,
    Minimum,
    Result,
    Solution,
    TemplateRow,
    VehicleSummary,
    ejection_at,
    ejection_rows,
    ejections_at,
)
from .search import TIME_TOLERANCE, Found, Probe, RootHunt, Runs, SolutionSearch, miss, run_tasks

__all__ = ["EDGE", "MAX_STEP", "TIME_TOLERANCE", "admissible_windows", "ejection_at",
           "ejections_at", "miss", "sample_times", "solve", "solve_model", "vehicle_table"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]
BoolArray = NDArray[np.bool_]

MAX_STEP = 0.001
"""Largest spacing [s] between sampled ejection times (model.md, Solutions 4)."""

EDGE = 1e-9
"""How far inside a window its first and last samples lie [s]."""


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
    cuts = np.sort(np.clip(edges, 0.0, veh.roll_time))
    # np.unique would do, but its first call imports numpy.ma (~15 ms at start).
    cuts = cuts[np.concatenate([[True], cuts[1:] != cuts[:-1]])]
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
                 max_step: float = MAX_STEP, phase: float = 0.0
                 ) -> tuple[FloatArray, IntArray]:
    """Ejection times to sample [s] and the window of each (−1: none).

    A uniform grid from trip to rest no coarser than ``max_step`` (shifted by
    ``phase`` of a step, 0 ≤ phase < 1, trip and rest kept), plus each
    window's ends (a hair inside, so that the sample is admissible). The
    windows are sorted and apart, as :func:`admissible_windows` gives them.
    """
    n = int(np.ceil(roll_time / max_step)) + 1
    grid = np.linspace(0.0, roll_time, n)
    if phase:
        step = roll_time / (n - 1)
        grid = np.concatenate([[0.0], grid[:-1] + phase * step, [roll_time]])
        n = grid.size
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


def solve(case: Case, max_step: float = MAX_STEP, phase: float = 0.0) -> Result:
    """Solve a case: every derived number, curve, candidate, band and solution.

    Pure: the same case always gives the same result. ``max_step`` [s] is the
    largest spacing of the sampled ejection times and ``phase`` (0 to 1)
    shifts the samples by that fraction of a step; neither changes the
    solutions or the bands (model.md, Solutions 4), only the curves' samples.
    Raises CaseError if the case has problems (see :func:`otm.core.model.case.validate`).
    """
    check(case)
    return solve_model(case, EjectionModel(case), max_step, phase)


def solve_model(case: Case, model: EjectionModel, max_step: float = MAX_STEP,
                phase: float = 0.0,
                table1: tuple[tuple[TemplateRow, ...], VehicleSummary] | None = None) -> Result:
    """:func:`solve` of a case already checked, with its model made. The occupants
    of one case share the vehicle's motion and ``table1``, its template rows and
    summary (:func:`vehicle_table`), which depend on the vehicle alone
    (otm.core.model.occupants)."""
    veh = model.vehicle
    rest, slide = case.rest, case.slide
    windows = admissible_windows(model)
    t, window = sample_times(veh.roll_time, windows, max_step, phase)
    st = model.states(t)
    sampled = Probe.of(st, rest.x, rest.y, slide.mu_min, slide.mu_max)
    st_ok = st.admissible & (window >= 0)
    por_min = st.rest(slide.mu_min)
    por_max = st.rest(slide.mu_max)
    curves = Curves(
        t=t, roll_number=st.roll / (2 * np.pi), roll_rate=st.roll_rate,
        roll_rate_unscaled=st.roll_rate / veh.kappa if veh.kappa != 0 else st.roll_rate,
        yaw=st.yaw, yaw_rate=st.yaw_rate, vehicle_x=st.vehicle_x, vehicle_y=st.vehicle_y,
        vehicle_distance=st.vehicle_distance, vehicle_speed=st.vehicle_speed,
        admissible=st_ok, land_x=st.land_x, land_y=st.land_y,
        por_min_x=por_min[0], por_min_y=por_min[1], por_max_x=por_max[0],
        por_max_y=por_max[1], miss=np.where(st_ok, sampled.miss, np.nan),
        mu_star=np.where(st_ok, sampled.mu_star, np.nan))

    keep = np.flatnonzero(st_ok)
    run = _runs(keep, window[keep])
    ones = np.ones(int(run[-1]) + 1 if keep.size else 0, dtype=bool)
    runs = Runs(t=t[keep], run=run, first_is_edge=ones, last_is_edge=ones)

    def evaluate(_: IntArray, times: FloatArray) -> Probe:
        return Probe.of(model.states(times), rest.x, rest.y, slide.mu_min, slide.mu_max)

    search = SolutionSearch(runs, sampled.part(keep), np.full(ones.size, rest.tolerance))
    series = _series(case, curves, keep, runs)
    stage = run_tasks(search.first() + [task for s in series for task in s.first()], evaluate)
    search.take_first(stage[:3])
    for k, s in enumerate(series):
        s.take_first(stage[3 + 2 * k:5 + 2 * k])
    search.take_middle(evaluate(*search.middle()))
    stage = run_tasks(search.second() + [task for s in series for task in s.second()], evaluate)
    search.take_second(stage[:2])
    for k, s in enumerate(series):
        s.take_second(stage[2 + k:3 + k])
    found = search.finish(evaluate)

    solutions, near = _solutions(model, case, found)
    long_c, lat_c, long_b, lat_b = _candidates_and_bands(model, case, curves, keep, runs,
                                                         series)
    rows, summary = table1 if table1 is not None else vehicle_table(model)
    return Result(
        case=case, vehicle=summary, templates=rows,
        curves=curves, windows=tuple(windows), solutions=tuple(solutions),
        near_misses=tuple(near), longitudinal_candidates=tuple(long_c),
        lateral_candidates=tuple(lat_c), longitudinal_bands=tuple(long_b),
        lateral_bands=tuple(lat_b), model=model)


def _runs(index: IntArray, window: IntArray) -> IntArray:
    """Run ids of the admissible samples at ``index`` (sorted) in ``window``: a
    new run wherever the window changes or an inadmissible sample lies between."""
    new = np.ones(index.size, dtype=bool)
    new[1:] = (np.diff(index) != 1) | (np.diff(window) != 0)
    return np.cumsum(new) - 1


AXES = ("longitudinal", "lateral")

_SERIES = ((0, 0), (0, 1), (1, 0), (1, 1))
"""The four point-of-rest curves of Figs 5–6 as (axis, curve): axis 0 along x,
1 along y; curve 0 for μ_min, 1 for μ_max."""


def _series(case: Case, curves: Curves, keep: IntArray, runs: Runs) -> list[RootHunt]:
    """The roots of each point-of-rest curve minus the actual POR's coordinate
    (candidates, model.md Solutions 3), pairs between samples included."""
    targets = (case.rest.x, case.rest.y)
    mus = (case.slide.mu_min, case.slide.mu_max)
    sampled = ((curves.por_min_x, curves.por_max_x), (curves.por_min_y, curves.por_max_y))
    hunts = []
    for axis, curve in _SERIES:
        mu, target = mus[curve], targets[axis]

        def value(p: Probe, _: IntArray, mu: float = mu, axis: int = axis,
                  target: float = target) -> FloatArray:
            return p.rest(mu)[axis] - target

        hunts.append(RootHunt(runs, sampled[axis][curve][keep] - target, value))
    return hunts


def _solutions(model: EjectionModel, case: Case, found: Found
               ) -> tuple[list[Solution], list[Minimum]]:
    """The found solutions with their windows, and the near misses."""
    roll_angle = model.vehicle.roll_angle
    rows = ejection_rows(found.probe.states, case)
    starts = roll_angle(found.window_start).tolist()
    ends = roll_angle(found.window_end).tolist()
    solutions = []
    for row, a, b, na, nb in zip(rows, found.window_start.tolist(), found.window_end.tolist(),
                                 starts, ends, strict=True):
        fields = dict(zip(EJECTION_FIELDS, row, strict=True))
        solutions.append(Solution(**fields, window_start=a, window_end=b,
                                  window_start_roll=na, window_end_roll=nb))
    near = []
    for row in ejection_rows(found.near.states, case):
        e = dict(zip(EJECTION_FIELDS, row, strict=True))
        near.append(Minimum(t=e["t"], roll_number=e["roll_number"], miss=e["miss"],
                            mu_slide=e["mu_slide"], rest_x=e["rest_x"], rest_y=e["rest_y"]))
    return solutions, near


def _candidates_and_bands(model: EjectionModel, case: Case, curves: Curves, keep: IntArray,
                          runs: Runs, series: list[RootHunt]
                          ) -> tuple[list[Candidate], list[Candidate], list[Band], list[Band]]:
    """Candidates and bands along x (longitudinal) and y (lateral).

    A candidate is where the μ_min or μ_max point-of-rest curve meets the
    actual POR along one axis; a band is where the actual POR lies between
    the two curves, from one such root (or a run's end) to the next.
    """
    targets = (case.rest.x, case.rest.y)
    mus = (case.slide.mu_min, case.slide.mu_max)
    sampled = ((curves.por_min_x, curves.por_max_x), (curves.por_min_y, curves.por_max_y))
    roll_number = model.vehicle.roll_number
    candidates: tuple[list[Candidate], list[Candidate]] = ([], [])
    events: tuple[list[tuple[IntArray, FloatArray]], ...] = ([], [])
    for (axis, curve), hunt in zip(_SERIES, series, strict=True):
        run, t = hunt.all_roots()
        events[axis].append((run, t))
        candidates[axis].extend(
            Candidate(axis=AXES[axis], t=r, roll_number=n, mu_slide=mus[curve])
            for r, n in zip(t.tolist(), roll_number(t).tolist(), strict=True))
    for c in candidates:
        c.sort(key=lambda c: c.t)
    bands: tuple[list[Band], list[Band]] = ([], [])
    for axis in (0, 1):
        lows, highs = (values[keep] - targets[axis] for values in sampled[axis])
        inside = lows * highs <= 0.0
        run = np.concatenate([e[0] for e in events[axis]])
        t = np.concatenate([e[1] for e in events[axis]])
        spans = _band_spans(runs, inside, run, t)
        ends = np.array([e for span in spans for e in span], dtype=float)
        numbers = iter(roll_number(ends).tolist())
        bands[axis].extend(Band(axis=AXES[axis], start=a, end=b,
                                start_roll_number=next(numbers), end_roll_number=next(numbers))
                           for a, b in spans)
    return candidates[0], candidates[1], bands[0], bands[1]


def _band_spans(runs: Runs, inside: BoolArray, event_run: IntArray, event_t: FloatArray
                ) -> list[tuple[float, float]]:
    """Intervals [s] in which the actual POR lies between the two curves.

    ``inside`` tells it at each sample; each root of either curve (the events)
    turns it over. Between two samples the events are taken as they come
    when their count agrees with the samples (even if both samples agree,
    odd if not: a band shorter than a step has two); where it does not (two
    roots of different curves closer than the refinement), the samples
    decide and the change is placed at the middle of the step.
    """
    t, run = runs.t, runs.run
    if t.size == 0:
        return []
    before, after = runs.neighbours()
    span = float(t[-1]) + 1.0
    gap = np.searchsorted(run * span + t, event_run * span + event_t, side="right") - 1
    gap = np.clip(gap, 0, max(t.size - 2, 0))
    changes = np.flatnonzero(runs.joined & (inside[:-1] != inside[1:]))
    opens = [float(t[i]) for i in np.flatnonzero(inside & ~before).tolist()]
    closes = [float(t[i]) for i in np.flatnonzero(inside & ~after).tolist()]
    keys = [float(run[i]) * span for i in np.flatnonzero(inside & ~before).tolist()]
    close_keys = [float(run[i]) * span for i in np.flatnonzero(inside & ~after).tolist()]
    for g in sorted(set(changes.tolist()) | set(gap.tolist())):
        if g + 1 >= t.size or run[g] != run[g + 1]:
            continue
        times = np.sort(event_t[gap == g]).tolist()
        was, now = bool(inside[g]), bool(inside[g + 1])
        if len(times) % 2 != int(was != now):
            times = [0.5 * float(t[g] + t[g + 1])] if was != now else []
        state = was
        for e in times:
            (closes if state else opens).append(e)
            (close_keys if state else keys).append(float(run[g]) * span)
            state = not state
    start = sorted(zip(keys, opens, strict=True))
    stop = sorted(zip(close_keys, closes, strict=True))
    return [(a, b) for (_, a), (_, b) in zip(start, stop, strict=True)]


_TEMPLATE_FIELDS = tuple(f.name for f in dataclasses.fields(TemplateRow))


def vehicle_table(model: EjectionModel) -> tuple[tuple[TemplateRow, ...], VehicleSummary]:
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
               "yaw": veh.yaw, "yaw_rate": veh.yaw_rate, "path_x": px, "path_y": py,
               "drag_factor": np.concatenate([[np.nan], veh.drag_factors[1:]])}
    # Positional, in TemplateRow's field order after ``point``: keywords cost more.
    values = zip(*(np.asarray(columns[name], dtype=float).tolist()
                   for name in _TEMPLATE_FIELDS[1:]), strict=True)
    rows = tuple(TemplateRow(i, *row) for i, row in enumerate(values))
    return rows, summary
