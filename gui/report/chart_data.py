"""A report chart's data: the series it plots, the shaded spans of x and the
labelled vertical marks, all in data units."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from .canvas import Ink

FloatArray = NDArray[np.float64]

Marker = Literal["circle", "square", "triangle", "diamond", "star", "cross", "plus", "dot"]


@dataclass
class Series:
    """Data to plot: a line, markers or both, in data units.

    fill : marker fill grey (None: open, filled white); right : on the right
    axis; texts : labels beside the markers; legend : shown in the legend.
    """

    x: FloatArray
    y: FloatArray
    label: str | None = None
    ink: Ink | None = None
    marker: Marker | None = None
    size: float = 5.0
    fill: int | None = 0
    edge: Ink = field(default_factory=lambda: Ink(0.7))
    right: bool = False
    texts: Sequence[str] = ()
    legend: bool = True
    halo: bool = False


@dataclass(frozen=True)
class Span:
    """A shaded interval of x (e.g. a candidate band)."""

    x0: float
    x1: float
    grey: int = 222


@dataclass(frozen=True)
class Mark:
    """A labelled vertical line at x (e.g. a solution's roll number)."""

    x: float
    label: str
