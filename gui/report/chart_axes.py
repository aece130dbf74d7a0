"""A report chart's axes: data ranges, axis ranges a little wider, tick steps
of 1-2-2.5-5 and tick labels that do not touch, in points."""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np

from otm.core.files.tables import format_number

from .chart_data import FloatArray
from .styles import TICK, fonts


def nice_step(span: float, count: float) -> float:
    """A 1-2-2.5-5 step giving about ``count`` intervals over ``span``."""
    if not math.isfinite(span) or span <= 0:
        return 1.0
    raw = span / max(count, 1.0)
    mag = 10.0 ** math.floor(math.log10(raw))
    for m in (1.0, 2.0, 2.5, 5.0, 10.0):
        if m * mag >= raw * (1 - 1e-9):
            return m * mag
    return 10.0 * mag


def tick_values(lo: float, hi: float, step: float) -> list[float]:
    """Multiples of ``step`` in [lo, hi]."""
    first = math.ceil(lo / step - 1e-9)
    last = math.floor(hi / step + 1e-9)
    return [k * step for k in range(first, last + 1)][:200]


def tick_text(value: float, step: float) -> str:
    """A tick label with as many decimals as the step needs."""
    decimals = 0
    while decimals < 6 and abs(round(step, decimals) - step) > 1e-9 * max(1.0, abs(step)):
        decimals += 1
    return format_number(value, decimals)


def tick_labels_width(lo: float, hi: float, step: float) -> float:
    """The widest tick label of an axis from ``lo`` to ``hi`` [pt]."""
    f = fonts()
    return max((f.width(tick_text(v, step), TICK) for v in tick_values(lo, hi, step)),
               default=0.0)


def finite_range(arrays: Iterable[FloatArray]) -> tuple[float, float] | None:
    """The least and greatest finite value of the arrays (None: there is none)."""
    lo, hi = math.inf, -math.inf
    for a in arrays:
        a = np.asarray(a, dtype=float)
        a = a[np.isfinite(a)]
        if a.size:
            lo, hi = min(lo, float(a.min())), max(hi, float(a.max()))
    return (lo, hi) if lo <= hi else None


def axis_range(span: tuple[float, float] | None, length: float, pad: float = 0.03,
               spacing: float = 40.0) -> tuple[float, float, float]:
    """An axis range a little wider than ``span`` and its tick step.

    The range is not rounded out to whole ticks: that would leave up to a
    tick's worth of empty plot on each side.
    """
    lo, hi = span if span is not None else (0.0, 1.0)
    if hi - lo < 1e-9 * max(1.0, abs(hi)):
        lo, hi = lo - 1.0, hi + 1.0
    d = hi - lo
    lo, hi = lo - pad * d, hi + pad * d
    return lo, hi, nice_step(hi - lo, length / spacing)


def fit_step(step: float, lo: float, hi: float, scale: float) -> float:
    """The tick ``step``, made coarser until the x tick labels do not touch
    (``scale`` [pt per data unit])."""
    for _ in range(20):
        if tick_labels_width(lo, hi, step) + 8.0 <= step * scale:
            break
        step = nice_step(step * 1.01, 1.0)
    return step
