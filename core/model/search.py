"""The solution search over sampled ejection times (model.md, Solutions 2 and 4).

One implementation for one case (:func:`otm.core.model.solutions.solve`) and for many
draws at once (:mod:`otm.core.analysis.batch`): both sample ejection times in *runs* (each
run a stretch of neighbouring samples inside one admissible window; in a batch
every draw has its own runs) and hand them here with a function that evaluates
the model at any (run, time) pairs.

The samples only bracket; the answer comes from refinement, so that it does
not depend on where the samples fall:

1. Exact hits are roots of the signed perpendicular offset o(t) of the actual
   point of rest from the landing line. Roots are bracketed where o changes
   sign between neighbours, and *pairs* of roots that hide between two samples
   of the same sign are hunted where the sampled |o| has a local minimum
   (and at a window's edge): the minimum of sign·o is refined, and where it
   is below zero the two roots either side of it are refined in turn.
2. The miss D(t) is refined wherever its samples have a local minimum, at a
   window's edge too (the lowest D can lie between the edge sample and its
   neighbour, or at the edge itself).
3. Solution windows, the maximal intervals in which D ≤ tolerance, are the
   stretches of sampled and refined points within the tolerance (a pair's
   roots belong to the window of the dip between them); their edges are
   refined as roots of D − tolerance.
4. In each window, every exact hit (a root at which the actual POR lies on
   S(t)) is a solution; a window with no exact hit has one solution, its
   lowest D. Minima of D in a window with a hit are not solutions.

Refinement zooms into all brackets at once (:mod:`otm.core.model.refine`), every
search of a stage sharing one model evaluation per round.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .ejection import EjectionStates, Number
from .refine import Search, minimum_search, root_search, run_together

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]
BoolArray = NDArray[np.bool_]

TIME_TOLERANCE = 1e-6
"""Roots, minima and window edges are refined to this [s]."""

HIT = 1e-3
"""An offset root is an exact hit if the miss there is at most this [m]: a root
refined to 1e-6 s misses by its slope × 1e-6 s, well below it; where the
offset jumps (the polyline path's angle does at each template) the bracket
closes on the jump, which misses by far more."""


def miss(states: EjectionStates, rest_x: Number, rest_y: Number, mu_min: Number,
         mu_max: Number) -> tuple[FloatArray, FloatArray, FloatArray]:
    """D(t) [m], μ*(t) [-] and the signed sideways offset [m] of the actual POR
    (model.md, Solutions 1).

    The offset is positive where the POR lies to the left of the landing
    direction. μ* is NaN where the occupant does not slide. The POR and the
    friction range are one case's floats or arrays of the states' shape.
    """
    d, mu_star, offset, _ = _miss_parts(states, rest_x, rest_y, mu_min, mu_max)
    return d, mu_star, offset


def _miss_parts(states: EjectionStates, rest_x: Number, rest_y: Number, mu_min: Number,
                mu_max: Number) -> tuple[FloatArray, FloatArray, FloatArray, BoolArray]:
    """:func:`miss` and whether the POR's foot on the landing line lies on S(t)."""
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
    return distance, mu_star, offset, (along >= near) & (along <= far)


class Probe:
    """The model at some (run, time) pairs, as the search needs it.

    miss : D [m] (+inf where no ejection is admissible); mu_star : μ* [-];
    offset : signed perpendicular offset [m]; on_segment : the actual POR's
    foot lies on S(t); states : the ejections themselves (a part's states
    are cut from the whole when first asked for: most refinements read
    only the miss and the offset); :meth:`rest` : the points of rest.
    """

    __slots__ = ("_index", "_rests", "_states", "miss", "mu_star", "offset", "on_segment")

    def __init__(self, miss: FloatArray, mu_star: FloatArray, offset: FloatArray,
                 on_segment: BoolArray, states: EjectionStates,
                 index: slice | IntArray | None = None,
                 rests: dict[float, tuple[FloatArray, FloatArray]] | None = None) -> None:
        self.miss, self.mu_star, self.offset, self.on_segment = miss, mu_star, offset, on_segment
        self._states, self._index = states, index
        # The points of rest of ``_states`` (the whole, before ``_index``) per
        # μ_slide, shared by every part cut from it.
        self._rests = {} if rests is None else rests

    @property
    def states(self) -> EjectionStates:
        """The ejections at the probe's points."""
        if self._index is not None:
            self._states, self._index, self._rests = self._states.part(self._index), None, {}
        return self._states

    def rest(self, mu_slide: float) -> tuple[FloatArray, FloatArray]:
        """The points of rest (x, y) [m] at the probe's points for μ_slide [-]
        (:meth:`EjectionStates.rest`). Computed once per μ_slide for the whole
        evaluation this probe is part of: a stage's searches each read it on
        their own part of one evaluation."""
        whole = self._rests.get(mu_slide)
        if whole is None:
            whole = self._rests[mu_slide] = self._states.rest(mu_slide)
        if self._index is None:
            return whole
        return whole[0][self._index], whole[1][self._index]

    @classmethod
    def of(cls, states: EjectionStates, rest_x: Number, rest_y: Number, mu_min: Number,
           mu_max: Number) -> Probe:
        """The probe of ``states`` against a point of rest and a friction range."""
        d, mu_star, offset, on = _miss_parts(states, rest_x, rest_y, mu_min, mu_max)
        ok = states.admissible
        return cls(miss=np.where(ok & np.isfinite(d), d, np.inf), mu_star=mu_star,
                   offset=np.where(ok, offset, np.nan), on_segment=ok & on, states=states)

    def part(self, index: slice | IntArray) -> Probe:
        """The probe at ``index``."""
        states = self.states
        return Probe(self.miss[index], self.mu_star[index], self.offset[index],
                     self.on_segment[index], states, index, self._rests)

    @staticmethod
    def join(parts: Sequence[Probe]) -> Probe:
        """Probes end to end, in the order given (at least one)."""
        return Probe(miss=np.concatenate([p.miss for p in parts]),
                     mu_star=np.concatenate([p.mu_star for p in parts]),
                     offset=np.concatenate([p.offset for p in parts]),
                     on_segment=np.concatenate([p.on_segment for p in parts]),
                     states=EjectionStates.join([p.states for p in parts]))


Evaluate = Callable[[IntArray, FloatArray], Probe]
"""The model at (run, time [s]) pairs, given as two flat arrays."""


@dataclass
class Task:
    """One refinement among those of a stage.

    search : a :mod:`otm.core.model.refine` search over some brackets; keys : the run of
    each bracket; value : the function refined, from the probe on a flattened
    grid and each grid point's bracket.
    """

    search: Search
    keys: IntArray
    value: Callable[[Probe, IntArray], FloatArray]


def run_tasks(tasks: Sequence[Task], evaluate: Evaluate) -> list[Any]:
    """Run ``tasks`` in lockstep, one model evaluation per round for all; their results."""
    # Each grid point's bracket and key, per task and grid shape: a search's grid
    # keeps its shape from round to round, so they are made once.
    layouts: dict[tuple[int, tuple[int, ...]], tuple[IntArray, IntArray]] = {}

    def layout(i: int, shape: tuple[int, ...]) -> tuple[IntArray, IntArray]:
        if (i, shape) not in layouts:
            rows = np.repeat(np.arange(shape[0]), shape[1])
            layouts[i, shape] = rows, tasks[i].keys[rows]
        return layouts[i, shape]

    def values(grids: dict[int, FloatArray]) -> dict[int, FloatArray]:
        rows = {i: layout(i, g.shape) for i, g in grids.items()}
        keys = np.concatenate([rows[i][1] for i in grids])
        probe = evaluate(keys, np.concatenate([g.ravel() for g in grids.values()]))
        out: dict[int, FloatArray] = {}
        start = 0
        for i, g in grids.items():
            part = probe.part(slice(start, start + g.size))
            out[i] = np.asarray(tasks[i].value(part, rows[i][0])).reshape(g.shape)
            start += g.size
        return out

    return run_together([task.search for task in tasks], values)


@dataclass(frozen=True, eq=False)
class Runs:
    """Samples in runs: ``t`` [s] sorted within each run, ``run`` the run of
    each sample (runs numbered 0, 1, … in order, their samples contiguous).

    first_is_edge, last_is_edge : per run, whether its first (last) sample
    lies at an edge of an admissible window; a run that starts or ends
    elsewhere (a batch's stretch cut out of a window) is not searched beyond
    its end samples, which are only the neighbours of its inner samples.

    :attr:`joined`, :meth:`neighbours` and :meth:`edges` are computed once
    (every search of the runs asks for them) and are not to be modified.
    """

    t: FloatArray
    run: IntArray
    first_is_edge: BoolArray
    last_is_edge: BoolArray

    @cached_property
    def joined(self) -> BoolArray:
        """Whether samples i and i + 1 are neighbours in one run (length n − 1)."""
        return np.asarray(self.run[1:] == self.run[:-1])

    def neighbours(self) -> tuple[BoolArray, BoolArray]:
        """Whether each sample has a neighbour before it and after it in its run."""
        return self._neighbours

    def edges(self) -> tuple[BoolArray, BoolArray]:
        """Whether each sample is its run's first (last) and at a window's edge."""
        return self._edges

    @cached_property
    def _neighbours(self) -> tuple[BoolArray, BoolArray]:
        j = self.joined
        return np.concatenate([[False], j]), np.concatenate([j, [False]])

    @cached_property
    def _edges(self) -> tuple[BoolArray, BoolArray]:
        before, after = self._neighbours
        return ~before & self.first_is_edge[self.run], ~after & self.last_is_edge[self.run]


def _local_minima(runs: Runs, f: FloatArray) -> tuple[IntArray, IntArray, IntArray]:
    """Where sampled ``f`` has a local minimum, as brackets for a minimum search.

    Inner samples lower than or equal to both neighbours (and lower than
    one) bracket from neighbour to neighbour; a run's edge sample lower than
    its neighbour brackets from itself to that neighbour; a run of one
    sample is its own bracket. Returns the samples and the samples at their
    brackets' ends.
    """
    before, after = runs.neighbours()
    first, last = runs.edges()
    prev = np.concatenate([[np.inf], f[:-1]])
    succ = np.concatenate([f[1:], [np.inf]])
    with np.errstate(invalid="ignore"):
        inner = before & after & (f <= prev) & (f <= succ) & ((f < prev) | (f < succ))
        start = first & after & (f < succ)
        stop = last & before & (f < prev)
    alone = ~before & ~after
    at = np.flatnonzero(inner | start | stop | alone)
    lo = np.where(inner[at] | stop[at], at - 1, at)
    hi = np.where(inner[at] | start[at], at + 1, at)
    return at, lo, hi


class RootHunt:
    """Every root of a function sampled in runs, pairs between two samples of
    one sign included (module docstring, 1).

    ``values`` are the function's samples [any unit]; ``value(probe, keys)``
    computes it from a probe at points of the runs ``keys``. Stage one refines
    the sign changes and the pair hunts' minima; stage two the pairs' roots.
    """

    def __init__(self, runs: Runs, values: FloatArray,
                 value: Callable[[Probe, IntArray], FloatArray]) -> None:
        self.runs, self.value = runs, value
        t, run = runs.t, runs.run
        neg = np.signbit(values)
        change = np.flatnonzero(runs.joined & (neg[:-1] != neg[1:]) & np.isfinite(values[:-1])
                                & np.isfinite(values[1:]))
        self.change_lo, self.change_hi, self.change_run = t[change], t[change + 1], run[change]
        # Pair hunts: local minima of |f| whose bracket holds no sign change.
        at, lo, hi = _local_minima(runs, np.abs(values))
        same = (neg[lo] == neg[at]) & (neg[hi] == neg[at]) & (lo < hi)
        at, lo, hi = at[same], lo[same], hi[same]
        self.hunt_lo, self.hunt_hi, self.hunt_run = t[lo], t[hi], run[at]
        self.hunt_sign = np.where(neg[at], -1.0, 1.0)
        self.roots = self.dips = self.pair_roots = np.empty(0)

    def first(self) -> list[Task]:
        """Stage one: the sign changes' roots and the pair hunts' minima."""
        sign = self.hunt_sign
        return [
            Task(root_search(self.change_lo, self.change_hi, TIME_TOLERANCE), self.change_run,
                 lambda p, rows: self.value(p, self.change_run[rows])),
            Task(minimum_search(self.hunt_lo, self.hunt_hi, TIME_TOLERANCE), self.hunt_run,
                 lambda p, rows: _finite(sign[rows] * self.value(p, self.hunt_run[rows]))),
        ]

    def take_first(self, results: Sequence[Any]) -> None:
        """The results of :meth:`first`, in its order."""
        self.roots = np.asarray(results[0], dtype=float)
        self.dips, low, _ = results[1]
        self.dips = np.asarray(self.dips, dtype=float)
        crossed = np.asarray(low) < 0.0
        self.crossed = crossed
        self.pair_at = self.dips[crossed]
        self.pair_lo, self.pair_hi = self.hunt_lo[crossed], self.hunt_hi[crossed]
        self.pair_run = self.hunt_run[crossed]

    def second(self) -> list[Task]:
        """Stage two: the two roots either side of each dip below zero."""
        lo = np.concatenate([self.pair_lo, self.pair_at])
        hi = np.concatenate([self.pair_at, self.pair_hi])
        keys = np.concatenate([self.pair_run, self.pair_run])
        return [Task(root_search(lo, hi, TIME_TOLERANCE), keys,
                     lambda p, rows: self.value(p, keys[rows]))]

    def take_second(self, results: Sequence[Any]) -> None:
        """The results of :meth:`second`."""
        self.pair_roots = np.asarray(results[0], dtype=float)
        self.pair_roots_run = np.concatenate([self.pair_run, self.pair_run])

    def all_roots(self) -> tuple[IntArray, FloatArray]:
        """Every root found: (run, time [s]), sorted by run and time."""
        run = np.concatenate([self.change_run, self.pair_roots_run])
        t = np.concatenate([self.roots, self.pair_roots])
        order = np.lexsort((t, run))
        return run[order], t[order]


def _finite(values: FloatArray) -> FloatArray:
    """``values`` with NaN as +inf, so that a minimum search never picks NaN."""
    return np.where(np.isnan(values), np.inf, values)


@dataclass(frozen=True, eq=False)
class Found:
    """The solutions of every run (sorted by run and time) and the near misses.

    run, t [s], probe : each solution and the model there; exact : whether it
    is an exact hit (D = 0 up to refinement) rather than a window's lowest D;
    window_start, window_end [s] : its solution window. near_run, near :
    refined local minima of D outside every window (with D above the
    tolerance), inner ones only, and the model there.
    """

    run: IntArray
    t: FloatArray
    probe: Probe
    exact: BoolArray
    window_start: FloatArray
    window_end: FloatArray
    near_run: IntArray
    near: Probe


class SolutionSearch:
    """The search of the module docstring over ``runs`` whose samples the
    ``sampled`` probe describes, with a ``tolerance`` [m] per run.

    Stages: :meth:`first` (offset roots and pair hunts, minima of D),
    :meth:`take_first`, :meth:`middle` (the points to evaluate before stage
    two), :meth:`take_middle`, :meth:`second` (pairs' roots and window
    edges), :meth:`take_second`, :meth:`last` (the points to evaluate at the
    end) and :meth:`found`. :func:`search` runs them all; otm.core.model.solutions runs
    them beside its own band searches, sharing each round's evaluation.

    Which points share a window, and so which solutions there are, does not
    depend on the windows' edges; ``refine_edges`` refines them for display
    (a Monte Carlo, which shows none, takes them as linear between points).
    """

    def __init__(self, runs: Runs, sampled: Probe, tolerance: FloatArray,
                 refine_edges: bool = True) -> None:
        self.runs, self.sampled, self.tolerance = runs, sampled, np.asarray(tolerance)
        self.refine_edges = refine_edges
        self.offsets = RootHunt(runs, sampled.offset, lambda p, keys: p.offset)
        at, lo, hi = _local_minima(runs, sampled.miss)
        self.minima_run = runs.run[at]
        self.minima_lo, self.minima_hi = runs.t[lo], runs.t[hi]
        self.minima_inner = (lo < at) & (hi > at)

    def first(self) -> list[Task]:
        """Stage one."""
        return [*self.offsets.first(),
                Task(minimum_search(self.minima_lo, self.minima_hi, TIME_TOLERANCE),
                     self.minima_run, lambda p, rows: p.miss)]

    def take_first(self, results: Sequence[Any]) -> None:
        """The results of :meth:`first`, in its order."""
        self.offsets.take_first(results[:2])
        found, _, _ = results[2]
        # A minimum search that needed no round keeps its bracket's middle
        # unevaluated (value NaN); the samples hold the bracket's values then.
        self.minima_t = np.asarray(found, dtype=float)

    def middle(self) -> tuple[IntArray, FloatArray]:
        """Points refined in stage one, to evaluate before stage two: (run, t)."""
        o = self.offsets
        return (np.concatenate([o.change_run, o.hunt_run, self.minima_run]),
                np.concatenate([o.roots, o.dips, self.minima_t]))

    def take_middle(self, probe: Probe) -> None:
        """The probe at :meth:`middle`'s points."""
        self.mid = probe

    def second(self) -> list[Task]:
        """Stage two: the pairs' roots, and each window edge between two points
        if the edges are refined."""
        runs, tol = self.runs, self.tolerance
        mid_run, mid_t = self.middle()
        run = np.concatenate([runs.run, mid_run])
        t = np.concatenate([runs.t, mid_t])
        d = np.concatenate([self.sampled.miss, self.mid.miss])
        order = np.lexsort((t, run))
        # Every sampled and refined point in time order, and where each refined
        # one went in it; a window is a stretch of them within the tolerance.
        self.point_of_mid = np.empty(order.size, dtype=np.intp)
        self.point_of_mid[order] = np.arange(order.size)
        self.point_of_mid = self.point_of_mid[runs.t.size:]
        self.points_run, self.points_t, self.points_miss = run[order], t[order], d[order]
        within = self.points_miss <= tol[self.points_run]
        joined = self.points_run[1:] == self.points_run[:-1]
        opens = within & ~np.concatenate([[False], joined & within[:-1]])
        self.window_of_point = np.where(within, np.cumsum(opens) - 1, -1)
        self.window_run = self.points_run[opens]
        self.edge_at = np.flatnonzero(joined & (within[1:] != within[:-1]))
        tasks = self.offsets.second()
        if self.refine_edges:
            edge, keys = self.edge_at, self.points_run[self.edge_at]
            tasks.append(Task(root_search(self.points_t[edge], self.points_t[edge + 1],
                                          TIME_TOLERANCE), keys,
                              lambda p, rows: _finite(p.miss) - tol[keys[rows]]))
        return tasks

    def take_second(self, results: Sequence[Any]) -> None:
        """The results of :meth:`second`, in its order."""
        self.offsets.take_second(results[:1])
        if self.refine_edges:
            self.edge_t = np.asarray(results[1], dtype=float)
        else:  # D − tolerance taken as linear between the two points
            i = self.edge_at
            a, b = self.points_miss[i], self.points_miss[i + 1]
            over = a - self.tolerance[self.points_run[i]]
            with np.errstate(divide="ignore", invalid="ignore"):
                w = np.clip(np.where(np.isfinite(b) & (a != b), over / (a - b), 0.5), 0.0, 1.0)
            self.edge_t = self.points_t[i] + w * (self.points_t[i + 1] - self.points_t[i])

    def last(self) -> tuple[IntArray, FloatArray]:
        """Points found in stage two, to evaluate at the end: the pairs' roots."""
        o = self.offsets
        return o.pair_roots_run, o.pair_roots

    def finish(self, evaluate: Evaluate) -> Found:
        """:meth:`found` after evaluating :meth:`last`'s points (none are, most
        often: no pair hides between two samples)."""
        run, t = self.last()
        return self.found(evaluate(run, t) if t.size else self.mid.part(slice(0, 0)))

    def found(self, probe: Probe) -> Found:
        """The solutions, from the probe at :meth:`last`'s points."""
        o = self.offsets
        n_change, n_hunt = o.change_run.size, o.hunt_run.size
        starts, ends = self._windows()
        window_of_mid = self.window_of_point[self.point_of_mid]
        # Every offset root, with the window of its own point or, for a pair's
        # roots, of the dip between them.
        dip_window = window_of_mid[n_change:n_change + n_hunt][o.crossed]
        hits_run = np.concatenate([o.change_run, o.pair_roots_run])
        hits_t = np.concatenate([o.roots, o.pair_roots])
        hits_w = np.concatenate([window_of_mid[:n_change], dip_window, dip_window])
        hits = Probe.join([self.mid.part(slice(0, n_change)), probe])
        # Exact hits: roots on S(t) (not a jump of the offset where the model's
        # path angle jumps), sorted; two roots closer than the refinement are
        # one touching hit (a tangency), not two.
        keep = np.flatnonzero(hits.on_segment & (hits.miss <= np.minimum(
            HIT, self.tolerance[hits_run])))
        keep = keep[np.lexsort((hits_t[keep], hits_run[keep]))]
        close = np.zeros(keep.size, dtype=bool)
        close[1:] = ((hits_run[keep][1:] == hits_run[keep][:-1])
                     & (np.diff(hits_t[keep]) < 2 * TIME_TOLERANCE))
        keep = keep[~close]
        hits_run, hits_t, hits_w, hits = hits_run[keep], hits_t[keep], hits_w[keep], hits.part(keep)
        window_run = self.window_run
        # A hit outside every window (its dip deeper than the tolerance) is a
        # window of its own.
        lone = np.flatnonzero(hits_w < 0)
        if lone.size:
            hits_w[lone] = starts.size + np.arange(lone.size)
            starts = np.concatenate([starts, hits_t[lone]])
            ends = np.concatenate([ends, hits_t[lone]])
            window_run = np.concatenate([window_run, hits_run[lone]])
        with_hit = np.zeros(starts.size + 1, dtype=bool)  # index −1: no window
        with_hit[hits_w] = True
        with_hit[-1] = True
        # Windows without a hit: their lowest D among the refined points.
        lows = self.mid.part(slice(n_change, None))
        lows_w = window_of_mid[n_change:]
        candidates = np.flatnonzero(~with_hit[lows_w])
        cw = lows_w[candidates]
        order = np.lexsort((lows.miss[candidates], cw))
        cw, candidates = cw[order], candidates[order]
        best = np.concatenate([[True], cw[1:] != cw[:-1]])[:cw.size]
        w = np.concatenate([hits_w, cw[best]])
        picked = Probe.join([hits, lows.part(candidates[best])])
        exact = np.concatenate([np.ones(hits_w.size, dtype=bool),
                                np.zeros(int(best.sum()), dtype=bool)])
        chosen_run = window_run[w]
        order = np.lexsort((picked.states.t, chosen_run))
        # Near misses: inner minima of D outside every window.
        lows_run = np.concatenate([o.hunt_run, self.minima_run])
        inner = np.concatenate([np.zeros(n_hunt, dtype=bool), self.minima_inner])
        near = np.flatnonzero(inner & (lows_w < 0))
        near = near[np.lexsort((lows.states.t[near], lows_run[near]))]
        return Found(run=chosen_run[order], t=picked.states.t[order], probe=picked.part(order),
                     exact=exact[order], window_start=starts[w][order],
                     window_end=ends[w][order], near_run=lows_run[near], near=lows.part(near))

    def _windows(self) -> tuple[FloatArray, FloatArray]:
        """Each window's start and end [s]: a run's end, or the edge between
        its first (last) point and the point before (after) it."""
        within = self.window_of_point >= 0
        run, t = self.points_run, self.points_t
        edge_after = np.full(t.size, np.nan)
        edge_after[self.edge_at] = self.edge_t
        before = np.concatenate([[False], run[1:] == run[:-1]])
        after = np.concatenate([run[1:] == run[:-1], [False]])
        w = self.window_of_point
        opens = np.flatnonzero(within & (~before | (np.concatenate([[-1], w[:-1]]) != w)))
        closes = np.flatnonzero(within & (~after | (np.concatenate([w[1:], [-1]]) != w)))
        start = np.where(before[opens], edge_after[np.maximum(opens - 1, 0)], t[opens])
        end = np.where(after[closes], edge_after[closes], t[closes])
        return start, end


def search(runs: Runs, sampled: Probe, tolerance: FloatArray, evaluate: Evaluate,
           refine_edges: bool = True) -> Found:
    """The solutions of ``runs`` (:class:`SolutionSearch`, every stage)."""
    s = SolutionSearch(runs, sampled, tolerance, refine_edges)
    s.take_first(run_tasks(s.first(), evaluate))
    s.take_middle(evaluate(*s.middle()))
    s.take_second(run_tasks(s.second(), evaluate))
    return s.finish(evaluate)
