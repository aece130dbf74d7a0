"""Many variants of one case, evaluated and solved at once (for otm.core.analysis.uncertainty).

A :class:`~otm.core.analysis.case_batch.CaseBatch` holds ``size`` variants
("draws") of one case: every number the model reads is an array over draws
(and over templates). A
:class:`BatchModel` evaluates the chain of Eqs 1–38 for any (draw, ejection
time) pairs in one vectorised pass, exactly as :class:`otm.core.model.ejection.EjectionModel`
does for one case: the same template times (Eq 5 inverted), path angles,
Hermite spline of the path with the same knots (Eqs 6–9), piecewise-linear
roll, yaw and rates, κ (Eq 10), and the functions of otm.core.model.occupant and
otm.core.model.flight (Eqs 11–38), which broadcast over per-draw parameters.

:func:`solve_batch` finds every draw's solutions as :func:`otm.core.solve` does
(model.md, Solutions), without sampling every draw at 1 ms:

1. each draw's admissible windows, exactly (θ(t) is piecewise linear);
2. screening passes over solve's own sample grid (≤ 1 ms, plus each window's
   ends a hair inside): every 64th sample, then every 16th and every 4th
   only within the intervals the pass before kept (:data:`COARSE_STRIDES`);
3. the screen: between two samples a and b the miss D can come within the
   tolerance only if ½(D_a + D_b − c) ≤ tolerance, where c bounds how far
   the ends of the point-of-rest segment S(t) move in between (D is
   1-Lipschitz in them); c is taken as :data:`CHORD_SAFETY` = 2 × the
   largest chord of the two ends over the interval and its neighbours
   (the tests find no missed solution yet at half that);
4. solve's grid in full over the stretches the last pass keeps (one sample
   more either side, which only neighbours the stretch's inner samples), and
   on it solve's own search (:func:`otm.core.model.search.search`: exact hits, pairs,
   minima, windows), every draw's runs refined together.

A draw's solutions are therefore solve's own (the same samples, the same
brackets, the same refinement) wherever the screen keeps every interval in
which D comes within the tolerance; the tests check this against
:func:`otm.core.solve` draw by draw.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass
from typing import cast

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..model.ejection import EjectionStates, ejections
from ..model.occupant import (
    ejection_roll_angle,
    relative_roll,
)
from ..model.search import Probe, Runs, miss, search
from ..model.segments import interval_drag_factors, template_speeds, template_times
from ..model.solutions import EDGE, MAX_STEP
from ..model.units import G
from ..model.vehicle import GAUSS_NODES, GAUSS_WEIGHTS, KNOT_SPACING, VehicleState, hermite_pieces
from .case_batch import DRAW_FIELDS, TEMPLATE_FIELDS, CaseBatch, draw_problems

__all__ = ["COARSE_STRIDES", "DRAW_FIELDS", "TEMPLATE_FIELDS", "BatchModel", "BatchSolutions",
           "CaseBatch", "Windows", "draw_problems", "solve_batch"]

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]
BoolArray = NDArray[np.bool_]

COARSE_STRIDES = (64, 16, 4)
"""The screening passes sample every 64th point of solve's grid (about 64 ms),
then every 16th and every 4th where the pass before keeps an interval."""

CHORD_SAFETY = 2.0
"""The screen's bound on how far the POR segment's ends move between two
samples, as a multiple of the largest chord nearby (module docstring, 3)."""


def _f(value: ArrayLike) -> float:
    """An array passed where model.occupant, model.flight or model.solutions
    annotate a float: those functions are elementwise and broadcast."""
    return cast(float, value)


def _ragged(counts: IntArray) -> tuple[IntArray, IntArray]:
    """For groups of ``counts`` items: each item's group and rank within it."""
    counts = np.asarray(counts, dtype=np.intp)
    owner = np.repeat(np.arange(counts.size), counts)
    starts = np.cumsum(counts) - counts
    return owner, np.arange(owner.size) - starts[owner]


class BatchModel:
    """A :class:`CaseBatch` made ready to evaluate ejections of any draw at any time.

    Arrays over draws and templates, as :class:`otm.core.model.vehicle.VehicleMotion`
    has them for one case: ``t`` template times [s], ``s`` arc length [m],
    ``x``/``y`` template positions [m], ``alpha`` path angles [rad],
    ``roll_rate``/``yaw_rate`` backward-difference rates before κ [rad/s];
    per draw ``trip_speed`` [m/s], ``roll_time`` [s], ``kappa``,
    ``roll_direction``.
    """

    def __init__(self, batch: CaseBatch) -> None:
        self.batch = batch
        b = batch.base
        self.portal = b.occupant.portal
        self.path_model = b.vehicle.path_model
        self.size = batch.size
        m, n = batch.lead.shape
        self.templates = n
        mu = batch.drag_factor
        y = batch.y
        dy = np.diff(y, axis=1)
        if b.path_input == "xy":
            x = batch.lead
            ds = np.concatenate([np.zeros((m, 1)), np.hypot(np.diff(x, axis=1), dy)], axis=1)
            alpha = np.unwrap(np.arctan2(dy, np.diff(x, axis=1)), axis=1)
        else:
            ds = batch.lead
            alpha = np.arcsin(np.clip(dy / ds[:, 1:], -1.0, 1.0))
            x = np.concatenate([np.zeros((m, 1)), np.cumsum(ds[:, 1:] * np.cos(alpha), axis=1)],
                               axis=1)
        self.x, self.y, self.ds = x, y, ds
        self.alpha = np.concatenate([alpha[:, :1], alpha], axis=1)
        self.s = np.cumsum(ds, axis=1)
        self.roll_distance = self.s[:, -1]
        # Segments (otm.core.model.segments) where any draw has a template μ of its own;
        # otherwise Eqs 1–5 as VehicleMotion computes them.
        self.segmented = bool(np.isfinite(batch.segment_mu[:, 1:]).any())
        self.drag_factors = interval_drag_factors(mu, batch.segment_mu)
        if self.segmented:
            speeds = template_speeds(ds, self.drag_factors)
            t = template_times(ds, speeds)
            self.trip_speed = speeds[:, 0]
            self.roll_time = t[:, -1]
        else:
            self.trip_speed = np.sqrt(2.0 * mu * G * self.roll_distance)  # Eq. (1)
            self.roll_time = self.trip_speed / (mu * G)  # Eq. (3)
            a = mu[:, None] * G
            v0 = self.trip_speed[:, None]
            t = (v0 - np.sqrt(np.maximum(v0**2 - 2.0 * a * self.s, 0.0))) / a  # Eq. (5) inv.
            t[:, -1] = self.roll_time
            speeds = v0 - a * t
        self.t = t
        self.template_speed = speeds
        self.roll, self.yaw = batch.roll, batch.yaw
        dt = np.diff(t, axis=1)
        self.roll_rate = np.concatenate([batch.initial_roll_rate[:, None],
                                         np.diff(self.roll, axis=1) / dt], axis=1)
        self.yaw_rate = np.concatenate([batch.initial_yaw_rate[:, None],
                                        np.diff(self.yaw, axis=1) / dt], axis=1)
        integral = np.sum(0.5 * (self.roll_rate[:, 1:] + self.roll_rate[:, :-1]) * dt, axis=1)
        with np.errstate(divide="ignore", invalid="ignore"):
            kappa = np.where(integral == 0.0, 1.0,
                             (self.roll[:, -1] - self.roll[:, 0]) / integral)  # Eq. (10)
        self.kappa_eq10 = kappa
        self.kappa = kappa if b.vehicle.scale_roll_rate else np.ones(m)
        self.roll_direction = np.where(self.roll[:, -1] >= self.roll[:, 0], 1.0, -1.0)
        self._dt = dt
        self._inv_dt = 1.0 / dt
        table = np.stack([self.alpha, self.roll, self.yaw, self.kappa[:, None] * self.roll_rate,
                          self.yaw_rate], axis=-1)
        slope = np.diff(table, axis=1)
        # Per template interval (draw-major, flattened): what evaluating a time needs.
        cols = [t[:, :-1], self._inv_dt, dt, *np.moveaxis(table[:, :-1], -1, 0),
                *np.moveaxis(slope, -1, 0)]
        if self.path_model == "polyline":
            cols += [self.s[:, :-1], x[:, :-1], y[:, :-1], self.alpha[:, 1:]]
        else:
            self._build_spline()
            cols += [self._knot_count, self._knot_offset]
        # Segments: each interval's start speed, start arc length and deceleration.
        self._seg_col = len(cols)
        if self.segmented:
            cols += [speeds[:, :-1], self.s[:, :-1], self.drag_factors[:, 1:] * G]
        self._interval = np.stack([np.ravel(c) for c in cols], axis=0)
        # Inner template times of all draws in one sorted array (locate()).
        self._span = float(np.max(self.roll_time)) * 2.0 + 1.0
        inner = np.arange(m)[:, None] * self._span + t[:, 1:-1]
        self._inner_keys = np.ravel(inner)

    # Locating times among each draw's templates ----------------------------
    def locate(self, draw: IntArray, t: FloatArray) -> IntArray:
        """Template interval k of each (draw, time): t_k ≤ t < t_k+1, clamped
        to the first and last interval as VehicleMotion.locate does.

        One search over every draw's inner template times, keyed by
        draw·span + t (resolution about 3e-11 s for 10,000 draws; at a
        template time both neighbouring pieces agree, the model is continuous).
        """
        tt = np.minimum(np.maximum(t, 0.0), self.roll_time[draw])
        keys = draw * self._span + tt
        inner = self.templates - 2
        return np.searchsorted(self._inner_keys, keys, side="right") - draw * inner

    def _build_spline(self) -> None:
        """The Hermite spline of Eqs 8–9 with VehicleMotion's knots, every draw's
        knot intervals one after another (ragged)."""
        m, n = self.size, self.templates
        counts = np.maximum(1, np.ceil(self._dt / KNOT_SPACING).astype(np.intp))  # (m, n-1)
        per_interval = np.ravel(counts)
        totals = counts.sum(axis=1)
        base = np.cumsum(totals) - totals  # each draw's first knot interval
        self._knot_count = counts.astype(float)
        self._knot_offset = (base[:, None] + np.cumsum(counts, axis=1) - counts).astype(float)

        def spread(values: FloatArray) -> FloatArray:
            """Per template interval -> per knot interval."""
            return np.repeat(np.ravel(values), per_interval)

        step = _ragged(per_interval)[1]
        t0, inv, a0, a1 = (spread(v) for v in (self.t[:, :-1], self._inv_dt,
                                               self.alpha[:, :-1], self.alpha[:, 1:]))
        lo = t0 + step * spread(self._dt / counts)  # knot times, as VehicleMotion's
        # α(t) = α_k + (t − t_k)/Δt_k·(α_k+1 − α_k) at each knot (model.md, Vehicle 4).
        alpha = a0 + (lo - t0) * inv * (a1 - a0)
        ca, sa = np.cos(alpha), np.sin(alpha)
        if self.segmented:  # ṡ_k − μ_{k+1} g (t − t_k) in template interval k
            decel = spread(self.drag_factors[:, 1:] * G)
            speed = spread(self.template_speed[:, :-1]) - decel * (lo - t0)
        else:
            decel = np.repeat(self.batch.drag_factor * G, totals)
            speed = np.repeat(self.trip_speed, totals) - decel * lo  # Eq. (4)
        # Over a knot interval [lo, lo + h], with τ = t − lo, the path angle is
        # α(lo) + cτ and the speed ṡ(lo) − μgτ (Eqs 4, 6–9), so
        #   ∫ẋ dt = cos α(lo)·(ṡ(lo)·I_c − μg·J_c) − sin α(lo)·(ṡ(lo)·I_s − μg·J_s),
        #   ∫ẏ dt = sin α(lo)·(ṡ(lo)·I_c − μg·J_c) + cos α(lo)·(ṡ(lo)·I_s − μg·J_s),
        # I = ∫₀ʰ (cos cτ, sin cτ) dτ, J = ∫₀ʰ τ(cos cτ, sin cτ) dτ by VehicleMotion's
        # 8-point Gauss–Legendre rule; c and h are the same in every knot interval
        # of a template interval, so the rule runs once per template interval.
        rate = self._inv_dt * np.diff(self.alpha, axis=1)  # c = dα/dt [rad/s]
        h = 0.5 * self._dt / counts
        tau = h[..., None] * (1.0 + GAUSS_NODES)
        wc, ws = np.cos(rate[..., None] * tau), np.sin(rate[..., None] * tau)
        weights = h[..., None] * GAUSS_WEIGHTS
        ic, is_, jc, js = (spread(np.sum(weights * f, axis=-1))
                           for f in (wc, ws, tau * wc, tau * ws))
        along = speed * ic - decel * jc
        across = speed * is_ - decel * js
        dx = ca * along - sa * across  # Eq. (8), per knot interval
        dy = sa * along + ca * across  # Eq. (9), per knot interval
        # Knot positions: the running sum within each draw, in VehicleMotion's order.
        draw = np.repeat(np.arange(m), totals)
        j = np.arange(draw.size) - base[draw]
        rows = np.arange(m)
        ends = []
        for start, delta in ((self.x[:, 0], dx), (self.y[:, 0], dy)):
            pad = np.zeros((m, int(totals.max()) + 1))
            pad[draw, j + 1] = delta
            run = np.cumsum(pad, axis=1)
            ends.append((start[draw] + run[draw, j], start + run[rows, totals]))
        (x_lo, x_end), (y_lo, y_end) = ends
        # The last knot of each draw is its roll time, in the last template interval.
        k = n - 2
        frac = (self.roll_time - self.t[:, k]) * self._inv_dt[:, k]
        alpha_end = self.alpha[:, k] + frac * (self.alpha[:, k + 1] - self.alpha[:, k])
        if self.segmented:
            speed_end = self.template_speed[:, k] - self.drag_factors[:, k + 1] * G * (
                self.roll_time - self.t[:, k])
        else:
            speed_end = self.trip_speed - self.batch.drag_factor * G * self.roll_time
        last = j == totals[draw] - 1
        after = np.minimum(np.arange(draw.size) + 1, draw.size - 1)

        def next_knot(values: FloatArray, end: FloatArray) -> FloatArray:
            return np.where(last, end[draw], values[after])

        hi = next_knot(lo, self.roll_time)
        vx, vy = speed * ca, speed * sa  # Eqs. (6), (7)
        with np.errstate(divide="ignore", invalid="ignore"):
            self._coef = np.column_stack([
                *hermite_pieces(hi - lo, x_lo, next_knot(x_lo, x_end), vx,
                          next_knot(vx, speed_end * np.cos(alpha_end))),
                *hermite_pieces(hi - lo, y_lo, next_knot(y_lo, y_end), vy,
                          next_knot(vy, speed_end * np.sin(alpha_end)))])

    # The chain ------------------------------------------------------------
    def vehicle_state(self, draw: IntArray, t: FloatArray) -> VehicleState:
        """x, y, ẋ, ẏ, ṡ, s, θ, ψ, κθ̇, ψ̇ of each (draw, time) pair (1-D arrays)."""
        k = self.locate(draw, t)
        row = draw * (self.templates - 1) + k
        iv = self._interval
        tk, inv_dt, dt = iv[0].take(row), iv[1].take(row), iv[2].take(row)
        frac = (t - tk) * inv_dt
        alpha, roll, yaw, roll_rate, yaw_rate = (
            iv[3 + j].take(row) + frac * iv[8 + j].take(row) for j in range(5))
        if self.segmented:  # otm.core.model.segments
            v_k, s_k, a_k = (iv[self._seg_col + j].take(row) for j in range(3))
            tau = t - tk
            speed = v_k - a_k * tau
            distance = s_k + (v_k - 0.5 * a_k * tau) * tau
        else:
            mu = self.batch.drag_factor.take(draw)
            v0 = self.trip_speed.take(draw)
            speed = v0 - mu * G * t  # Eq. (4)
            distance = v0 * t - 0.5 * mu * G * t**2  # Eq. (5)
        if self.path_model == "polyline":
            s_k, x_k, y_k, alpha = (iv[13 + j].take(row) for j in range(4))
            along = distance - s_k
            ca, sa = np.cos(alpha), np.sin(alpha)
            x, y = x_k + along * ca, y_k + along * sa
        else:
            ca, sa = np.cos(alpha), np.sin(alpha)
            count, offset = iv[13].take(row), iv[14].take(row)
            j = np.minimum(np.floor(frac * count), count - 1.0)
            g = (offset + j).astype(np.intp)
            d = (frac - j / count) * dt
            c = self._coef[g]
            x = ((c[:, 0] * d + c[:, 1]) * d + c[:, 2]) * d + c[:, 3]
            y = ((c[:, 4] * d + c[:, 5]) * d + c[:, 6]) * d + c[:, 7]
        return VehicleState(x, y, speed * ca, speed * sa, speed, distance,  # Eqs. (6), (7)
                            roll, yaw, roll_rate, yaw_rate)

    def roll_angle(self, draw: IntArray, t: FloatArray) -> FloatArray:
        """θ [rad] of each (draw, time), piecewise linear through the templates."""
        k = self.locate(draw, t)
        row = draw * (self.templates - 1) + k
        iv = self._interval
        return iv[4].take(row) + (t - iv[0].take(row)) * iv[1].take(row) * iv[9].take(row)

    def admissible(self, draw: IntArray, t: FloatArray) -> BoolArray:
        """Where an ejection can happen (model.md, Ejection 4), per (draw, time)."""
        roll = self.roll_angle(draw, t)
        delta = ejection_roll_angle(relative_roll(roll, _f(self.roll_direction.take(draw))),
                                    self.portal)
        z = self.batch.cg_height.take(draw) + self.batch.rho.take(draw) * np.sin(
            roll + self.batch.phi.take(draw))
        return np.asarray((delta > 0.0) & (z > 0.0))

    def states(self, draw: ArrayLike, t: ArrayLike) -> EjectionStates:
        """Ejections of draws ``draw`` at times ``t`` [s] (arrays of one shape),
        as :meth:`otm.core.model.ejection.EjectionModel.states` gives them for one case."""
        t = np.asarray(t, dtype=float)
        shape = t.shape
        t = t.ravel()
        draw = np.broadcast_to(np.asarray(draw, dtype=np.intp), shape).ravel()
        bt = self.batch
        states = ejections(
            t, self.vehicle_state(draw, t), chi=bt.chi.take(draw), rho=bt.rho.take(draw),
            phi=bt.phi.take(draw), chi_dot=bt.chi_dot.take(draw), gamma=bt.gamma.take(draw),
            portal=self.portal, roll_direction=self.roll_direction.take(draw),
            cg_height=bt.cg_height.take(draw))
        if len(shape) == 1:
            return states
        return EjectionStates(**{f.name: np.asarray(getattr(states, f.name)).reshape(shape)
                                 for f in dataclasses.fields(EjectionStates)})

    def miss(self, draw: IntArray, states: EjectionStates) -> tuple[FloatArray, FloatArray]:
        """D [m] and μ* [-] of each state against its draw's point of rest
        (otm.core.model.solutions.miss); D is NaN where no ejection is admissible."""
        bt = self.batch
        d, mu_star, _ = miss(states, _f(bt.rest_x.take(draw)), _f(bt.rest_y.take(draw)),
                             _f(bt.mu_min.take(draw)), _f(bt.mu_max.take(draw)))
        return np.where(states.admissible, d, np.nan), mu_star

    # Admissible windows and the sample grid -------------------------------
    def windows(self) -> Windows:
        """Every draw's admissible intervals of ejection time [s], found as
        :func:`otm.core.model.solutions.admissible_windows` finds them for one case:
        cut the roll where θ(t) crosses a critical angle (Eqs 27–28, and the
        seat meeting the ground), keep the admissible pieces, join neighbours.
        """
        m, n = self.size, self.templates
        bt = self.batch
        relative = [135.0, 0.0] if self.portal == "leading" else [0.0, 180.0, 315.0]
        critical = self.roll_direction[:, None] * np.radians(relative)[None, :]
        cut = bt.rho > bt.cg_height
        ratio = np.where(cut, bt.cg_height / np.where(cut, bt.rho, 1.0), 0.0)
        a = np.arcsin(ratio)
        critical = np.column_stack([critical, np.where(cut, np.pi + a - bt.phi, np.nan),
                                    np.where(cut, 2.0 * np.pi - a - bt.phi, np.nan)])
        ta, tb = self.t[:, :-1], self.t[:, 1:]
        ra, rb = self.roll[:, :-1], self.roll[:, 1:]
        lo, hi = np.minimum(ra, rb), np.maximum(ra, rb)
        two_pi = 2 * np.pi
        first = np.min(np.floor((lo.min(axis=1) - np.nanmax(critical, axis=1)) / two_pi))
        last = np.max(np.ceil((hi.max(axis=1) - np.nanmin(critical, axis=1)) / two_pi))
        turns = np.arange(first, last + 1)
        angles = (critical[:, :, None] + two_pi * turns[None, None, :]).reshape(m, -1)
        crossing = ((angles[:, :, None] > lo[:, None, :])
                    & (angles[:, :, None] < hi[:, None, :]))
        dd, aa, kk = np.nonzero(crossing)
        times = ta[dd, kk] + (angles[dd, aa] - ra[dd, kk]) / (rb[dd, kk] - ra[dd, kk]) * (
            tb[dd, kk] - ta[dd, kk])
        counts = np.bincount(dd, minlength=m)
        rank = _ragged(counts)[1]
        end = self.roll_time
        width = 2 + n + int(counts.max(initial=0))
        cuts = np.full((m, width), np.inf)
        cuts[:, 0] = 0.0
        cuts[:, 1] = end
        cuts[:, 2:2 + n] = np.clip(self.t, 0.0, end[:, None])
        cuts[dd, 2 + n + rank] = np.clip(times, 0.0, end[dd])
        cuts.sort(axis=1)
        cuts[:, 1:][cuts[:, 1:] == cuts[:, :-1]] = np.inf
        cuts.sort(axis=1)
        ca, cb = cuts[:, :-1], cuts[:, 1:]
        valid = np.isfinite(cb)
        mids = np.where(valid, 0.5 * (ca + np.where(valid, cb, 0.0)), 0.0)
        rows = np.broadcast_to(np.arange(m)[:, None], mids.shape)
        inside = self.admissible(rows.ravel(), mids.ravel()).reshape(mids.shape)
        with np.errstate(invalid="ignore"):
            ok = valid & inside & ~(cb - ca <= 4 * EDGE)
        padded = np.zeros((m, ok.shape[1] + 2), dtype=np.int8)
        padded[:, 1:-1] = ok
        change = np.diff(padded, axis=1)
        sd, sj = np.nonzero(change == 1)
        ed, ej = np.nonzero(change == -1)
        return Windows(self, sd.astype(np.intp), cuts[sd, sj], cuts[ed, ej])

    # Solutions ----------------------------------------------------------
    def _sample(self, win: Windows, w: IntArray, q: IntArray
                ) -> tuple[IntArray, FloatArray, FloatArray, tuple[FloatArray, ...]]:
        """Draw, time [s], D [m] and the POR segment's ends [m] at grid
        positions ``q`` of windows ``w``."""
        d = win.draw[w]
        t = win.time(w, q)
        st = self.states(d, t)
        D, _ = self.miss(d, st)
        pmin = st.rest(self.batch.mu_min.take(d))
        pmax = st.rest(self.batch.mu_max.take(d))
        return d, t, D, (*pmin, *pmax)

    def _screen(self, d: IntArray, D: FloatArray, ends: tuple[FloatArray, ...],
                run: IntArray) -> BoolArray:
        """Which intervals between neighbouring samples of one run may hold a
        time with D ≤ tolerance: ½(D_a + D_b − c) ≤ tol, c = CHORD_SAFETY × the
        largest chord of the segment's ends in the interval and its
        neighbours (D is 1-Lipschitz in the ends' positions). NaN is kept."""
        valid = run[1:] == run[:-1]
        chord = np.maximum(np.hypot(np.diff(ends[0]), np.diff(ends[1])),
                           np.hypot(np.diff(ends[2]), np.diff(ends[3])))
        chord = np.where(valid, chord, 0.0)
        near = chord.copy()
        near[1:] = np.maximum(near[1:], chord[:-1])
        near[:-1] = np.maximum(near[:-1], chord[1:])
        with np.errstate(invalid="ignore"):
            bound = 0.5 * (D[:-1] + D[1:] - CHORD_SAFETY * near)
            return valid & ~(bound > self.batch.tolerance.take(d[:-1]))

    def solutions(self, strides: Sequence[int] = COARSE_STRIDES) -> BatchSolutions:
        """Every draw's solutions as :func:`otm.core.solve` finds them (see the
        module's docstring).

        strides : the screening passes, coarse to fine, in samples of solve's
        grid (e.g. (32, 8): every 32nd sample, then every 8th where kept);
        solve's grid itself follows where the last pass keeps an interval.
        """
        bt = self.batch
        win = self.windows()
        stride = strides[0]
        inner = np.maximum(win.length - 2, 0)
        counts = 2 + -(-inner // stride)
        w, r = _ragged(counts)
        q = np.where(r == 0, 0, np.where(r == counts[w] - 1, win.length[w] - 1,
                                         1 + (r - 1) * stride))
        run = w
        evaluated = 0
        for level in range(len(strides)):
            d, t, D, ends = self._sample(win, w, q)
            evaluated += t.size
            keep = self._screen(d, D, ends, run)
            if level == len(strides) - 1:
                break
            # The kept intervals at the next stride; neighbours share their end.
            finer = strides[level + 1]
            i = np.flatnonzero(keep)
            new_run = np.ones(i.size, dtype=bool)
            new_run[1:] = i[1:] != i[:-1] + 1
            run_end = np.ones(i.size, dtype=np.intp)
            run_end[:-1] = new_run[1:]
            qa, qb = q[i], q[i + 1]
            inside = -(-(qb - qa) // finer)
            owner, rr = _ragged(inside + run_end)
            q = np.where(rr < inside[owner], qa[owner] + finer * rr, qb[owner])
            w = w[i][owner]
            run = (np.cumsum(new_run) - 1)[owner]
        # Solve's grid over each kept stretch, one sample more either side.
        flags = np.zeros(keep.size + 2, dtype=np.int8)
        flags[1:-1] = keep
        change = np.diff(flags)
        first = np.flatnonzero(change == 1)
        last = np.flatnonzero(change == -1)  # one past the last kept interval = its end sample
        sw = w[first]
        q_first, q_last = q[first], q[last]
        lo = np.maximum(q_first - 1, 0)
        hi = np.minimum(q_last + 1, win.length[sw] - 1)
        s_id, rank = _ragged(hi - lo + 1)
        fw = sw[s_id]
        fq = lo[s_id] + rank
        context = (((fq == lo[s_id]) & (lo[s_id] < q_first[s_id]) & (fq != 0))
                   | ((fq == hi[s_id]) & (hi[s_id] > q_last[s_id])
                      & (fq != win.length[fw] - 1)))
        fd = win.draw[fw]
        ft = win.time(fw, fq)
        probe = self.probe(fd, ft)
        valid = np.flatnonzero(np.isfinite(probe.miss))
        starts = np.ones(valid.size, dtype=bool)
        starts[1:] = (np.diff(valid) != 1) | (np.diff(s_id[valid]) != 0)
        run = np.cumsum(starts) - 1
        heads = valid[starts]
        tails = valid[np.concatenate([starts[1:], [True]])] if valid.size else valid
        run_draw = fd[heads]
        runs = Runs(t=ft[valid], run=run, first_is_edge=~context[heads],
                    last_is_edge=~context[tails])
        found = search(runs, probe.part(valid), bt.tolerance.take(run_draw),
                       lambda keys, times: self.probe(run_draw.take(keys), times),
                       refine_edges=False)
        return BatchSolutions(draw=run_draw.take(found.run), states=found.probe.states,
                              miss=found.probe.miss, mu_slide=found.probe.mu_star,
                              size=self.size, coarse_samples=evaluated,
                              fine_samples=int(ft.size), minima=int(found.t.size))

    def probe(self, draw: IntArray, t: FloatArray) -> Probe:
        """The search's view of the ejections of draws ``draw`` at times ``t`` [s]
        against each draw's point of rest and friction range."""
        bt = self.batch
        return Probe.of(self.states(draw, t), bt.rest_x.take(draw), bt.rest_y.take(draw),
                        bt.mu_min.take(draw), bt.mu_max.take(draw))


class Windows:
    """Admissible windows of all draws: ``draw``, ``start``, ``end`` [s], sorted
    by draw and time; and each window's part of solve's sample grid.

    Solve samples every draw at t_j = j·T/(n − 1), n = ⌈T/1 ms⌉ + 1 (the same
    numbers as numpy's linspace), plus each window's ends a hair inside. A
    window's grid is its first end (position 0), the grid points j_lo…j_hi
    inside it (positions 1…), and its last end (position ``length`` − 1).
    """

    def __init__(self, model: BatchModel, draw: IntArray, start: FloatArray,
                 end: FloatArray) -> None:
        self.draw, self.start, self.end = draw, start, end
        roll_time = model.roll_time
        self.points = np.ceil(roll_time / MAX_STEP).astype(np.intp) + 1
        self.step = roll_time / (self.points - 1)
        self._roll_time = roll_time
        lo_t, hi_t = start + EDGE, end - EDGE
        step = self.step[draw]
        j = np.ceil(lo_t / step).astype(np.intp)
        j = np.where(self._grid(draw, j - 1) >= lo_t, j - 1, j)
        self.j_lo = np.where(self._grid(draw, j) < lo_t, j + 1, j)
        j = np.floor(hi_t / step).astype(np.intp)
        j = np.where(self._grid(draw, j + 1) <= hi_t, j + 1, j)
        self.j_hi = np.where(self._grid(draw, j) > hi_t, j - 1, j)
        self.length = 2 + np.maximum(self.j_hi - self.j_lo + 1, 0)

    def _grid(self, draw: IntArray, j: IntArray) -> FloatArray:
        """Solve's grid point j of each draw [s] (the last one is exactly T)."""
        return np.where(j >= self.points[draw] - 1, self._roll_time[draw],
                        j.astype(float) * self.step[draw])

    def time(self, window: IntArray, position: IntArray) -> FloatArray:
        """The time [s] at ``position`` of window ``window``'s grid."""
        grid = self._grid(self.draw[window], self.j_lo[window] + position - 1)
        return np.where(position == 0, self.start[window] + EDGE,
                        np.where(position == self.length[window] - 1,
                                 self.end[window] - EDGE, grid))

    def of_draw(self, i: int) -> list[tuple[float, float]]:
        """Draw ``i``'s windows as (start, end) pairs [s]."""
        sel = self.draw == i
        return list(zip(self.start[sel].tolist(), self.end[sel].tolist(), strict=True))


@dataclass(frozen=True, eq=False)
class BatchSolutions:
    """The solutions of every draw of a batch, sorted by draw and time.

    ``draw`` is each solution's draw; ``states`` the ejection at its time
    (:class:`otm.core.model.ejection.EjectionStates`, SI); ``miss`` D [m]; ``mu_slide``
    μ* [-] (NaN where the occupant does not slide). ``size`` is the number
    of draws; the counts of samples and refined minima show the work done.
    """

    draw: IntArray
    states: EjectionStates
    miss: FloatArray
    mu_slide: FloatArray
    size: int
    coarse_samples: int = 0
    fine_samples: int = 0
    minima: int = 0

    @property
    def t(self) -> FloatArray:
        """Ejection time [s]."""
        return self.states.t

    @property
    def roll_number(self) -> FloatArray:
        """Roll number at ejection, signed like θ."""
        return self.states.roll / (2.0 * np.pi)

    @property
    def slide_distance(self) -> FloatArray:
        """Slide at μ* [m] (0 where the occupant does not slide), Eq. (38)."""
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(np.isfinite(self.mu_slide), self.states.slide_energy / self.mu_slide,
                            0.0)

    def of_draw(self, i: int) -> FloatArray:
        """The ejection times [s] of draw ``i``'s solutions."""
        return self.t[self.draw == i]


def solve_batch(batch: CaseBatch, strides: Sequence[int] = COARSE_STRIDES) -> BatchSolutions:
    """Every draw's solutions (:meth:`BatchModel.solutions`)."""
    return BatchModel(batch).solutions(strides)
