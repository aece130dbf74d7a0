"""Refining many roots or minima at once, by zooming into their brackets.

Each round evaluates the function on a fine grid inside every bracket in one
vectorised call and keeps the cell that holds the root or the minimum. The
model costs about the same for one time as for a thousand, so a few rounds
over all brackets together are far cheaper than a scalar solver per bracket
(scipy's elementwise solvers spend about 1 ms per iteration on bookkeeping,
more than the whole model evaluation). Neither assumes smoothness: a kink in
the miss D(t), where the nearest point leaves the μ segment, is handled.

The searches are generators (:func:`root_search`, :func:`minimum_search`):
each yields the grid it needs evaluated next and is sent the function's
values there. :func:`run_together` advances several searches in lockstep, so
that each round is one evaluation for all of them (solve refines its minima
and its crossings that way); :func:`find_roots` and :func:`find_minima` run
one search with a function.
"""

from __future__ import annotations

from collections.abc import Callable, Generator, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]

POINTS = 17
"""Grid points per bracket per round: a root's bracket shrinks 16-fold per round,
a minimum's 8-fold (it keeps the cells either side of the best point). A 1 ms
bracket is refined to 1e-6 s in three rounds, a 2 ms one around a minimum in
four: fewer points per round cost more rounds (each one a model evaluation,
with a cost of its own), more points cost more states per round."""

STEPS = np.linspace(0.0, 1.0, POINTS)
"""Where the grid points lie in a bracket, as fractions of its width."""

Search = Generator[FloatArray, FloatArray, Any]
"""A refinement in progress: yields (brackets, points) grids of x, is sent f there."""


def _grid(lo: FloatArray, hi: FloatArray) -> FloatArray:
    return lo[:, None] + (hi - lo)[:, None] * STEPS[None, :]


def _at(grid: FloatArray, flat: NDArray[np.intp]) -> FloatArray:
    """The values of a (brackets, points) ``grid`` at indices into it flattened
    (``take`` costs far less than indexing rows and columns)."""
    return grid.ravel().take(flat)


def _rounds(lo: FloatArray, hi: FloatArray, tolerance: float, shrink: float) -> int:
    width = float(np.max(hi - lo)) if lo.size else 0.0
    if width <= tolerance:
        return 0
    return int(np.ceil(np.log(width / tolerance) / np.log(shrink)))


def root_search(lo: FloatArray, hi: FloatArray,
                tolerance: float) -> Generator[FloatArray, FloatArray, FloatArray]:
    """The search of :func:`find_roots`; returns the roots.

    The last cell's ends are points of the last grid, so their values are
    taken from it; only a bracket that needs no round is evaluated at its ends.
    """
    lo, hi = np.array(lo, dtype=float), np.array(hi, dtype=float)
    if lo.size == 0:
        return lo
    rounds = _rounds(lo, hi, tolerance, POINTS - 1)
    if rounds == 0:
        y = yield np.stack([lo, hi], axis=1)
        y_lo, y_hi = y[:, 0], y[:, 1]
    else:
        first = np.arange(lo.size) * POINTS  # each bracket's first point in a flat grid
        for _ in range(rounds):
            x = _grid(lo, hi)
            y = yield x
            sign = np.signbit(y)
            cell = first + np.argmax(sign[:, :-1] != sign[:, 1:], axis=1)
            lo, hi = _at(x, cell), _at(x, cell + 1)
        y_lo, y_hi = _at(y, cell), _at(y, cell + 1)
    with np.errstate(divide="ignore", invalid="ignore"):
        w = np.where(y_lo != y_hi, y_lo / (y_lo - y_hi), 0.5)
    return lo + np.clip(w, 0.0, 1.0) * (hi - lo)


def minimum_search(lo: FloatArray, hi: FloatArray, tolerance: float
                   ) -> Generator[FloatArray, FloatArray,
                                  tuple[FloatArray, FloatArray, NDArray[np.intp]]]:
    """The search of :func:`find_minima`; returns the minima's x and f(x), and
    where each x lies in the last grid, as an index into the flattened grid
    (−1 for all if no grid was evaluated: x is then the bracket's middle and
    f(x) NaN)."""
    lo, hi = np.array(lo, dtype=float), np.array(hi, dtype=float)
    rounds = _rounds(lo, hi, tolerance, (POINTS - 1) / 2)
    if rounds == 0:
        return 0.5 * (lo + hi), np.full(lo.shape, np.nan), np.full(lo.shape, -1, dtype=np.intp)
    first = np.arange(lo.size) * POINTS  # each bracket's first point in a flat grid
    for _ in range(rounds):
        x = _grid(lo, hi)
        y = yield x
        i = np.argmin(y, axis=1)
        best = first + i
        lo = _at(x, first + np.maximum(i - 1, 0))
        hi = _at(x, first + np.minimum(i + 1, POINTS - 1))
    return _at(x, best), _at(y, best), best


def run_together(searches: Sequence[Search],
                 f: Callable[[dict[int, FloatArray]], dict[int, FloatArray]]) -> list[Any]:
    """Run ``searches`` in lockstep and return their results, in order.

    Each round calls ``f`` once with the grid of every search still running,
    keyed by its position in ``searches``; ``f`` returns the values on each
    grid under the same key. A search's results are those it gives alone.
    """
    results: list[Any] = [None] * len(searches)
    grids: dict[int, FloatArray] = {}

    def advance(i: int, value: FloatArray | None) -> None:
        try:
            grids[i] = next(searches[i]) if value is None else searches[i].send(value)
        except StopIteration as stop:
            results[i] = stop.value

    for i in range(len(searches)):
        advance(i, None)
    while grids:
        values = f(grids)
        current, grids = grids, {}
        for i in current:
            advance(i, values[i])
    return results


def find_roots(f: Callable[[FloatArray], FloatArray], lo: FloatArray, hi: FloatArray,
               tolerance: float) -> FloatArray:
    """Roots of ``f`` in the brackets [lo, hi], one per bracket, within ``tolerance``.

    ``f`` maps an array of x to an array of the same shape; each bracket's
    ends must have opposite signs. The root is placed by linear
    interpolation inside the last cell.
    """
    roots: FloatArray = _run(root_search(lo, hi, tolerance), f)
    return roots


def find_minima(f: Callable[[FloatArray], FloatArray], lo: FloatArray, hi: FloatArray,
                tolerance: float) -> tuple[FloatArray, FloatArray]:
    """Local minima of ``f`` in the brackets [lo, hi]: their x and f(x).

    Each bracket should hold one local minimum; the result is within
    ``tolerance`` of it.
    """
    x, y, _ = _run(minimum_search(lo, hi, tolerance), f)
    return x, y


def _run(search: Search, f: Callable[[FloatArray], FloatArray]) -> Any:
    return run_together([search], lambda grids: {i: f(x) for i, x in grids.items()})[0]
