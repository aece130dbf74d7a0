"""Refining many roots or minima at once, by zooming into their brackets.

Each round evaluates the function on a fine grid inside every bracket in one
vectorised call and keeps the cell that holds the root or the minimum. The
model costs about the same for one time as for a thousand, so a few rounds
over all brackets together are far cheaper than a scalar solver per bracket
(scipy's elementwise solvers spend about 1 ms per iteration on bookkeeping,
more than the whole model evaluation). Neither assumes smoothness: a kink in
the miss D(t), where the nearest point leaves the μ segment, is handled.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

POINTS = 33
"""Grid points per bracket per round: a root's bracket shrinks 32-fold per round,
a minimum's 16-fold (it keeps the cells either side of the best point)."""


def _grid(lo: FloatArray, hi: FloatArray) -> FloatArray:
    steps = np.linspace(0.0, 1.0, POINTS)
    return lo[:, None] + (hi - lo)[:, None] * steps[None, :]


def _rounds(lo: FloatArray, hi: FloatArray, tolerance: float, shrink: float) -> int:
    width = float(np.max(hi - lo)) if lo.size else 0.0
    if width <= tolerance:
        return 0
    return int(np.ceil(np.log(width / tolerance) / np.log(shrink)))


def find_roots(f: Callable[[FloatArray], FloatArray], lo: FloatArray, hi: FloatArray,
               tolerance: float) -> FloatArray:
    """Roots of ``f`` in the brackets [lo, hi], one per bracket, within ``tolerance``.

    ``f`` maps an array of x to an array of the same shape; each bracket's
    ends must have opposite signs. The root is placed by linear
    interpolation inside the last cell.
    """
    lo, hi = np.array(lo, dtype=float), np.array(hi, dtype=float)
    rows = np.arange(lo.size)
    for _ in range(_rounds(lo, hi, tolerance, POINTS - 1)):
        x = _grid(lo, hi)
        y = f(x)
        change = np.signbit(y[:, :-1]) != np.signbit(y[:, 1:])
        cell = np.argmax(change, axis=1)
        lo, hi = x[rows, cell], x[rows, cell + 1]
    if lo.size == 0:
        return lo
    y = f(np.stack([lo, hi], axis=1))
    with np.errstate(divide="ignore", invalid="ignore"):
        w = np.where(y[:, 0] != y[:, 1], y[:, 0] / (y[:, 0] - y[:, 1]), 0.5)
    return lo + np.clip(w, 0.0, 1.0) * (hi - lo)


def find_minima(f: Callable[[FloatArray], FloatArray], lo: FloatArray, hi: FloatArray,
                tolerance: float) -> tuple[FloatArray, FloatArray]:
    """Local minima of ``f`` in the brackets [lo, hi]: their x and f(x).

    Each bracket should hold one local minimum; the result is within
    ``tolerance`` of it.
    """
    lo, hi = np.array(lo, dtype=float), np.array(hi, dtype=float)
    rows = np.arange(lo.size)
    best_x = 0.5 * (lo + hi)
    best_y = np.full(lo.shape, np.nan)
    for _ in range(_rounds(lo, hi, tolerance, (POINTS - 1) / 2)):
        x = _grid(lo, hi)
        y = f(x)
        i = np.argmin(y, axis=1)
        best_x, best_y = x[rows, i], y[rows, i]
        lo = x[rows, np.maximum(i - 1, 0)]
        hi = x[rows, np.minimum(i + 1, POINTS - 1)]
    return best_x, best_y
