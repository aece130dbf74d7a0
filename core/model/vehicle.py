"""The vehicle model, Eqs 1–10: path speed and distance, template times,
path angle and position, roll and yaw angles and rates, roll-rate scale κ.

A case whose templates give drag factors of their own (drag-factor
segments, :mod:`otm.core.model.segments`) decelerates at μ_i g in each
interval instead of Eqs 1–5's single μg; a case without them is computed by
Eqs 1–5 exactly as written.

Every function takes and returns SI and radians. Times run from trip (t = 0)
to rest (t = t_f). All time functions accept scalars or numpy arrays.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .case import Case
from .segments import interval_drag_factors, own_drag_factors, template_speeds, template_times
from .units import G

FloatArray = NDArray[np.float64]

GAUSS_NODES, GAUSS_WEIGHTS = np.polynomial.legendre.leggauss(8)
KNOT_SPACING = 0.02
"""Largest gap [s] between knots of the interpolated path's Hermite spline."""


def trip_speed(drag_factor: float, roll_distance: float) -> float:
    """Trip speed ṡ0 [m/s] from μ [-] and roll distance Δs [m], Eq. (1)."""
    return float(np.sqrt(2.0 * drag_factor * G * roll_distance))  # Eq. (1)


def roll_time(drag_factor: float, trip_speed: float) -> float:
    """Roll time Δt_roll [s] from μ [-] and trip speed ṡ0 [m/s], Eq. (3)."""
    return trip_speed / (drag_factor * G)  # Eq. (3)


def path_speed(t: ArrayLike, drag_factor: float, trip_speed: float) -> FloatArray:
    """Speed along the path ṡ(t) [m/s], Eq. (4)."""
    return trip_speed - drag_factor * G * np.asarray(t, dtype=float)  # Eq. (4)


def path_distance(t: ArrayLike, drag_factor: float, trip_speed: float) -> FloatArray:
    """Arc length from trip s(t) [m], Eq. (5)."""
    t = np.asarray(t, dtype=float)
    return trip_speed * t - 0.5 * drag_factor * G * t**2  # Eq. (5)


def time_at_distance(s: ArrayLike, drag_factor: float, trip_speed: float) -> FloatArray:
    """Time [s] at which the vehicle has covered arc length ``s`` [m]: Eq. (5) inverted.

    t = (ṡ0 − √(ṡ0² − 2μgs)) / (μg); the radicand is clipped at 0 so that the
    full roll distance gives exactly the roll time.
    """
    s = np.asarray(s, dtype=float)
    a = drag_factor * G
    return (trip_speed - np.sqrt(np.maximum(trip_speed**2 - 2.0 * a * s, 0.0))) / a


def backward_rates(t: FloatArray, angle: FloatArray, initial_rate: float) -> FloatArray:
    """Discrete rates at the templates [rad/s]: (θ_i − θ_{i−1}) / Δt_i, θ̇_0 given."""
    rates = np.empty_like(angle)
    rates[0] = initial_rate
    rates[1:] = np.diff(angle) / np.diff(t)
    return rates


def roll_rate_scale(t: FloatArray, roll: FloatArray, roll_rate: FloatArray) -> float:
    """κ of Eq. (10): the roll from first to last template over ∫θ̇ dt [-].

    The integral is exact for the piecewise-linear rate (trapezoids). A
    case with no roll rate at all has κ = 1.
    """
    integral = float(np.sum(0.5 * (roll_rate[1:] + roll_rate[:-1]) * np.diff(t)))
    if integral == 0.0:
        return 1.0
    return float(roll[-1] - roll[0]) / integral  # Eq. (10)


@dataclass(frozen=True)
class TemplatePath:
    """The templates as the model reads them [m, rad].

    x, y : CG positions on the diagram
    ds : arc length from the previous template (ds[0] = 0)
    alpha : path angle of the line arriving at each template (alpha[0] = alpha[1])
    """

    x: FloatArray
    y: FloatArray
    ds: FloatArray
    alpha: FloatArray


def template_path(case: Case) -> TemplatePath:
    """Template positions, arc lengths and path angles (model.md, Vehicle 3).

    With ``path_input`` "ds_y" the path angle is α_i = asin(Δy_i/Δs_i) and the
    templates advance by Δs_i cos α_i along e_F1 from x = 0; with "xy" the
    arc length is the distance between positions and α_i = atan2(Δy_i, Δx_i).
    """
    y = np.array([tp.y for tp in case.templates], dtype=float)
    dy = np.diff(y)
    if case.path_input == "xy":
        x = np.array([tp.x for tp in case.templates], dtype=float)
        dx = np.diff(x)
        ds = np.concatenate([[0.0], np.hypot(dx, dy)])
        alpha = np.unwrap(np.arctan2(dy, dx))
    else:
        ds = np.array([tp.ds for tp in case.templates], dtype=float)
        alpha = np.arcsin(np.clip(dy / ds[1:], -1.0, 1.0))
        x = np.concatenate([[0.0], np.cumsum(ds[1:] * np.cos(alpha))])
    return TemplatePath(x=x, y=y, ds=ds, alpha=np.concatenate([alpha[:1], alpha]))


def hermite_coefficients(t: FloatArray, value: FloatArray, slope: FloatArray) -> FloatArray:
    """Cubic Hermite pieces through ``value`` with ``slope`` at the knots ``t``.

    Returns (n − 1, 4) coefficients (c3, c2, c1, c0) of each piece in powers of
    (t − t_i), the same as scipy's CubicHermiteSpline gives; written out here
    because importing scipy.interpolate costs half a second at start-up.
    """
    return np.column_stack(hermite_pieces(np.diff(t), value[:-1], value[1:], slope[:-1],
                                          slope[1:]))


def hermite_pieces(h: FloatArray, y0: FloatArray, y1: FloatArray, m0: FloatArray,
                   m1: FloatArray) -> tuple[FloatArray, ...]:
    """Cubic Hermite pieces of width ``h`` from (y0, slope m0) to (y1, slope m1):
    their coefficients (c3, c2, c1, c0) in powers of (t − t0)."""
    dy = y1 - y0
    c2 = (3.0 * dy / h - 2.0 * m0 - m1) / h
    c3 = (m0 + m1 - 2.0 * dy / h) / (h * h)
    return c3, c2, m0, y0


class VehicleState(NamedTuple):
    """The vehicle at some times [m, m/s, rad, rad/s]; ``roll_rate`` is κθ̇."""

    x: FloatArray
    y: FloatArray
    vx: FloatArray
    vy: FloatArray
    speed: FloatArray
    distance: FloatArray
    roll: FloatArray
    yaw: FloatArray
    roll_rate: FloatArray
    yaw_rate: FloatArray


class VehicleMotion:
    """The vehicle's motion from trip to rest, built from a case's templates.

    Attributes (arrays over templates, SI and radians):
    ``t`` template times, ``s`` cumulative arc length, ``x``/``y`` diagram
    positions, ``alpha`` path angles, ``roll``/``yaw`` angles,
    ``roll_rate``/``yaw_rate`` the discrete backward-difference rates (before
    κ), ``drag_factors`` μ_i of the interval arriving at each template
    (entry 0: the case's μ), ``template_speed`` ṡ_i. Scalars: ``drag_factor``
    (the case's μ), ``segmented`` (whether any template has a μ of its own),
    ``trip_speed`` ṡ0, ``roll_time`` t_f, ``roll_distance`` Δs, ``kappa`` (1
    when scaling is off), ``kappa_eq10`` (κ of Eq 10 whether applied or not),
    ``path_model``.
    """

    def __init__(self, case: Case) -> None:
        v = case.vehicle
        path = template_path(case)
        self.path_model = v.path_model
        self.drag_factor = v.drag_factor
        self.cg_height = v.cg_height
        self.x, self.y, self.ds, self.alpha = path.x, path.y, path.ds, path.alpha
        self.s = np.cumsum(self.ds)
        self.roll_distance = float(self.s[-1])
        own = own_drag_factors([tp.drag_factor for tp in case.templates])
        self.segmented = bool(np.isfinite(own[1:]).any())
        self.drag_factors = interval_drag_factors(v.drag_factor, own)
        if self.segmented:
            speeds = template_speeds(self.ds, self.drag_factors)
            t = template_times(self.ds, speeds)
            self.trip_speed = float(speeds[0])
            self.roll_time = float(t[-1])
        else:
            self.trip_speed = trip_speed(v.drag_factor, self.roll_distance)
            self.roll_time = roll_time(v.drag_factor, self.trip_speed)
            t = time_at_distance(self.s, v.drag_factor, self.trip_speed)
            t[-1] = self.roll_time
            speeds = path_speed(t, v.drag_factor, self.trip_speed)
        self.t = t
        self.template_speed = speeds
        # Per interval k (template k to k + 1): speed, arc length and time at its
        # start, and its deceleration μ_{k+1} g [m/s²].
        self._seg_v, self._seg_s, self._seg_t = speeds[:-1], self.s[:-1], t[:-1]
        self._seg_a = self.drag_factors[1:] * G
        self.roll = np.array([tp.roll for tp in case.templates], dtype=float)
        self.yaw = np.array([tp.yaw for tp in case.templates], dtype=float)
        self.roll_rate = backward_rates(t, self.roll, v.initial_roll_rate)
        self.yaw_rate = backward_rates(t, self.yaw, v.initial_yaw_rate)
        self.kappa_eq10 = roll_rate_scale(t, self.roll, self.roll_rate)
        self.kappa = self.kappa_eq10 if v.scale_roll_rate else 1.0
        self.roll_direction = 1.0 if self.roll[-1] >= self.roll[0] else -1.0
        self._dt = np.diff(t)
        self._inner_t = t[1:-1]
        self._inv_dt = 1.0 / self._dt
        # The piecewise-linear quantities α, θ, ψ, κθ̇, ψ̇ as rows: their values at
        # the templates and their changes over each interval.
        self._lines = np.vstack([self.alpha, self.roll, self.yaw,
                                 self.kappa * self.roll_rate, self.yaw_rate])
        self._slopes = np.diff(self._lines, axis=1)
        if self.path_model != "polyline":
            self._build_spline()

    # Locating a time among the templates ---------------------------------
    def locate(self, t: ArrayLike) -> tuple[NDArray[np.intp], FloatArray]:
        """Template interval k (t_k ≤ t ≤ t_k+1) and fraction through it, for each t.

        Times outside [0, t_f] are clamped to the first or last interval.
        """
        t = np.asarray(t, dtype=float)
        k = np.searchsorted(self._inner_t, t, side="right")
        frac = (t - self.t[k]) * self._inv_dt[k]
        return k, frac

    def state(self, t: ArrayLike) -> VehicleState:
        """Everything about the vehicle at times ``t`` [s] in one pass."""
        t = np.asarray(t, dtype=float)
        shape = t.shape
        t = t.ravel()
        k, frac = self.locate(t)
        # One gather for all piecewise-linear quantities: α, θ, ψ, κθ̇, ψ̇ (``take``
        # along rows is several times faster than fancy indexing of columns).
        lin = self._lines.take(k, axis=1) + frac * self._slopes.take(k, axis=1)
        alpha, roll, yaw, roll_rate, yaw_rate = lin
        speed = self.speed(t)
        distance = self.distance(t)
        if self.path_model == "polyline":
            alpha = self.alpha[k + 1]
            along = distance - self.s[k]
            ca, sa = np.cos(alpha), np.sin(alpha)
            x, y = self.x[k] + along * ca, self.y[k] + along * sa
        else:
            ca, sa = np.cos(alpha), np.sin(alpha)
            x, y = self._spline_position(k, frac)
        parts = (x, y, speed * ca, speed * sa, speed, distance,  # Eqs. (6), (7)
                 roll, yaw, roll_rate, yaw_rate)
        if len(shape) == 1:
            return VehicleState(*parts)
        return VehicleState(*(np.ascontiguousarray(p).reshape(shape) for p in parts))

    # Eqs 4–5 ---------------------------------------------------------------
    def speed(self, t: ArrayLike) -> FloatArray:
        """Path speed ṡ(t) [m/s], Eq. (4); with segments ṡ_{k} − μ_{k+1} g (t − t_k)."""
        if not self.segmented:
            return path_speed(t, self.drag_factor, self.trip_speed)
        t = np.asarray(t, dtype=float)
        k, _ = self.locate(t)
        return self._seg_v[k] - self._seg_a[k] * (t - self._seg_t[k])

    def distance(self, t: ArrayLike) -> FloatArray:
        """Arc length from trip s(t) [m], Eq. (5); with segments
        s_k + ṡ_k τ − ½ μ_{k+1} g τ², τ = t − t_k."""
        if not self.segmented:
            return path_distance(t, self.drag_factor, self.trip_speed)
        t = np.asarray(t, dtype=float)
        k, _ = self.locate(t)
        tau = t - self._seg_t[k]
        return self._seg_s[k] + (self._seg_v[k] - 0.5 * self._seg_a[k] * tau) * tau

    # Eqs 6–9 ---------------------------------------------------------------
    def path_angle(self, t: ArrayLike) -> FloatArray:
        """Path angle α(t) [rad]: piecewise linear in time ("interpolated") or
        constant along each path line ("polyline")."""
        k, frac = self.locate(t)
        if self.path_model == "polyline":
            return self.alpha[k + 1]
        return self.alpha[k] + frac * (self.alpha[k + 1] - self.alpha[k])

    def velocity(self, t: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """CG velocity (ẋ, ẏ) [m/s], Eqs. (6)–(7)."""
        speed = self.speed(t)
        alpha = self.path_angle(t)
        return speed * np.cos(alpha), speed * np.sin(alpha)  # Eqs. (6), (7)

    def position(self, t: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """CG position (x, y) [m], Eqs. (8)–(9).

        "interpolated": a cubic Hermite spline through exact values (8-point
        Gauss–Legendre per knot interval) with exact slopes ẋ, ẏ, its knots
        at every template and no more than 20 ms apart; error below 1e-5 m.
        "polyline": exact, along the straight line between templates.
        """
        state = self.state(t)
        return state.x, state.y

    def _build_spline(self) -> None:
        """Knots: each template interval cut into equal steps ≤ KNOT_SPACING."""
        counts = np.maximum(1, np.ceil(np.diff(self.t) / KNOT_SPACING).astype(int))
        self._knot_count = counts.astype(float)
        self._knot_offset = np.concatenate([[0], np.cumsum(counts)[:-1]])
        interval = np.repeat(np.arange(len(counts)), counts)
        step = np.arange(interval.size) - self._knot_offset[interval]
        tk = np.concatenate([self.t[interval] + step * (self._dt / counts)[interval],
                             self.t[-1:]])
        lo, hi = tk[:-1], tk[1:]
        half = 0.5 * (hi - lo)
        nodes = (lo + half)[:, None] + half[:, None] * GAUSS_NODES[None, :]
        # One evaluation of ẋ, ẏ at the Gauss nodes and at the knots; rows x, y.
        velocity = np.vstack(self.velocity(np.concatenate([nodes.ravel(), tk])))
        at_nodes = velocity[:, :nodes.size].reshape(2, *nodes.shape)
        at_knots = velocity[:, nodes.size:]
        step_xy = np.sum(at_nodes * GAUSS_WEIGHTS, axis=2) * half  # Eqs. (8), (9) per interval
        start = np.array([[self.x[0]], [self.y[0]]])
        knots_xy = start + np.concatenate([np.zeros((2, 1)), np.cumsum(step_xy, axis=1)], axis=1)
        self._knots = tk
        # Rows: the x, then the y cubic coefficients (highest power first) of each
        # knot interval, as hermite_coefficients gives them.
        pieces = hermite_pieces(np.diff(tk), knots_xy[:, :-1], knots_xy[:, 1:],
                                at_knots[:, :-1], at_knots[:, 1:])
        self._coef = np.vstack([p[axis] for axis in (0, 1) for p in pieces])

    def _spline_position(self, k: NDArray[np.intp],
                         frac: FloatArray) -> tuple[FloatArray, FloatArray]:
        # The knot interval follows from the template interval without a search.
        n = self._knot_count[k]
        # Clipped: a time before trip stays on the first knot interval (one
        # after rest on the last) instead of indexing another interval's cubic.
        j = np.clip(np.floor(frac * n), 0.0, n - 1.0)
        g = self._knot_offset[k] + j.astype(np.intp)
        d = (frac - j / n) * self._dt[k]
        c = self._coef.take(g, axis=1)
        x = ((c[0] * d + c[1]) * d + c[2]) * d + c[3]
        y = ((c[4] * d + c[5]) * d + c[6]) * d + c[7]
        return x, y

    # Roll and yaw ------------------------------------------------------------
    def roll_angle(self, t: ArrayLike) -> FloatArray:
        """Roll θ(t) [rad], piecewise linear through the templates."""
        return np.interp(np.asarray(t, dtype=float), self.t, self.roll)

    def yaw_angle(self, t: ArrayLike) -> FloatArray:
        """Yaw ψ(t) [rad], piecewise linear through the templates."""
        return np.interp(np.asarray(t, dtype=float), self.t, self.yaw)

    def roll_rate_at(self, t: ArrayLike, scaled: bool = True) -> FloatArray:
        """Roll rate [rad/s] interpolated from the discrete rates; × κ if ``scaled``."""
        rate = np.interp(np.asarray(t, dtype=float), self.t, self.roll_rate)
        return rate * self.kappa if scaled else rate

    def yaw_rate_at(self, t: ArrayLike) -> FloatArray:
        """Yaw rate ψ̇ [rad/s] interpolated from the discrete rates (never scaled)."""
        return np.interp(np.asarray(t, dtype=float), self.t, self.yaw_rate)

    def roll_number(self, t: ArrayLike) -> FloatArray:
        """Roll number n(t) = θ(t)/360°, signed like θ."""
        return self.roll_angle(t) / (2.0 * np.pi)
