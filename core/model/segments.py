"""Drag-factor segments: a drag factor of its own for each template interval.

The paper's Eqs 1–5 hold the vehicle's deceleration μg constant from trip to
rest. Where a rollover runs partly on and partly off the road, each template
interval i (from template i − 1 to template i, i = 1…N) may have its own μ_i;
within it the deceleration is the constant μ_i g. With the vehicle at rest at
the last template (ṡ_N = 0), the speeds at the templates follow backwards:

    ṡ_{i−1}² = ṡ_i² + 2 μ_i g Δs_i,  so  ṡ_i = √(2g Σ_{j>i} μ_j Δs_j),

the time of each interval from its mean speed,

    Δt_i = 2 Δs_i / (ṡ_{i−1} + ṡ_i)   (= (ṡ_{i−1} − ṡ_i)/(μ_i g)),

and within it, τ = t − t_{i−1}:

    ṡ(t) = ṡ_{i−1} − μ_i g τ,   s(t) = s_{i−1} + ṡ_{i−1} τ − ½ μ_i g τ².

With every μ_i = μ these are Eqs 1, 3, 4 and 5: ṡ_0 = √(2μgΔs), t_f = ṡ_0/(μg).
The trip speed is ṡ_0, the roll time t_N. Every function works on the last
axis, so that one call serves one case (shape (templates,)) or many (shape
(draws, templates)); SI units.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .units import G

FloatArray = NDArray[np.float64]


def interval_drag_factors(drag_factor: ArrayLike, own: ArrayLike) -> FloatArray:
    """μ_i of each template [-], the interval arriving at it: a template's own
    drag factor where it has one (finite), else the case's ``drag_factor``.

    drag_factor : the case's μ, shape (...); own : each template's μ or NaN,
    shape (..., templates). Entry 0 (no interval arrives at the trip point)
    is the case's μ.
    """
    mu = np.asarray(drag_factor, dtype=float)[..., None]
    own = np.asarray(own, dtype=float)
    out = np.where(np.isfinite(own), own, mu)
    out[..., 0] = np.broadcast_to(mu[..., 0], out.shape[:-1])
    return np.asarray(out, dtype=float)


def template_speeds(ds: ArrayLike, mu: ArrayLike) -> FloatArray:
    """Path speed ṡ_i [m/s] at each template from Δs_i [m] and μ_i [-]:
    ṡ_i = √(2g Σ_{j>i} μ_j Δs_j), the last one 0."""
    ds, mu = np.asarray(ds, dtype=float), np.asarray(mu, dtype=float)
    work = mu[..., 1:] * ds[..., 1:]
    after = np.cumsum(work[..., ::-1], axis=-1)[..., ::-1]
    zero = np.zeros((*after.shape[:-1], 1))
    with np.errstate(invalid="ignore"):
        return np.sqrt(2.0 * G * np.concatenate([after, zero], axis=-1))


def template_times(ds: ArrayLike, speeds: ArrayLike) -> FloatArray:
    """Template times t_i [s] from Δs_i [m] and the speeds ṡ_i [m/s] at them:
    Δt_i = 2Δs_i/(ṡ_{i−1} + ṡ_i), t_0 = 0."""
    ds, v = np.asarray(ds, dtype=float), np.asarray(speeds, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        dt = 2.0 * ds[..., 1:] / (v[..., :-1] + v[..., 1:])
    zero = np.zeros((*dt.shape[:-1], 1))
    return np.asarray(np.concatenate([zero, np.cumsum(dt, axis=-1)], axis=-1), dtype=float)


def own_drag_factors(values: Sequence[float | None]) -> FloatArray:
    """Templates' own drag factors as an array, NaN where a template has none."""
    return np.array([np.nan if v is None else v for v in values], dtype=float)


def drag_factor_runs(mu: Sequence[float]) -> list[tuple[int, int, float]]:
    """The intervals of equal drag factor as (first template, last template, μ):
    consecutive intervals with the same μ_i (``mu[1:]``, as
    :func:`interval_drag_factors` gives them) joined, e.g. [(0, 7, 0.5),
    (7, 16, 0.7)] for μ 0.5 up to template 7 and 0.7 from there to rest."""
    runs: list[tuple[int, int, float]] = []
    for i in range(1, len(mu)):
        value = float(mu[i])
        if runs and runs[-1][2] == value:
            runs[-1] = (runs[-1][0], i, value)
        else:
            runs.append((i - 1, i, value))
    return runs
