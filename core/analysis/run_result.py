"""A Monte Carlo run's results as plain data: what
:func:`otm.core.analysis.uncertainty.run_uncertainty` gives, a case file keeps
(:mod:`otm.core.files.saved_run`) and the application shows.

A run is not a model input: a case file keeps it beside the case, in a
:class:`otm.core.files.document.CaseDocument`. SI units throughout.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Final

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.intp]

STATISTICS: Final = ("roll_number", "eject_time_s", "vehicle_speed_mps", "ejection_speed_mps",
                     "vertical_landing_speed_mps", "air_distance_m", "slide_distance_m")
"""The quantities summarised per cluster, by their JSON names (SI)."""


@dataclass(frozen=True)
class Percentiles:
    """Median, 5th and 95th percentile of a quantity over a cluster's draws (SI)."""

    median: float
    p05: float
    p95: float


@dataclass(frozen=True)
class Cluster:
    """One ejection event across draws.

    probability : share of all draws with a solution in it [-]
    draws : how many draws that is
    percentiles : quantity name (:data:`STATISTICS`, SI, units in the name)
        -> :class:`Percentiles`; a draw with two solutions in the cluster
        counts with the one that misses the POR least.
    """

    probability: float
    draws: int
    percentiles: Mapping[str, Percentiles]


@dataclass(frozen=True, eq=False)
class UncertaintyResult:
    """What :func:`otm.core.analysis.uncertainty.run_uncertainty` gives.

    draws : number of draws; seed : the seed used (drawn fresh and recorded
    when none was given); no_solution_share : share of draws with no
    solution [-]; clusters : sorted by median ejection time; units : the
    case's units (for the report); keys : the block's keys; replaced : draws
    drawn again because they were impossible cases; inputs : SHA-256 of the
    inputs the run was made on (:func:`otm.core.files.saved_run.inputs_digest`).
    Per solution of every draw (arrays of one length, SI): ``roll_numbers``
    (signed, for a histogram), ``solution_draws`` (which draw),
    ``solution_clusters`` (index into ``clusters``), ``values`` (each of
    :data:`STATISTICS`).
    """

    draws: int
    seed: int
    no_solution_share: float
    clusters: tuple[Cluster, ...]
    roll_numbers: FloatArray
    solution_draws: IntArray
    solution_clusters: IntArray
    values: Mapping[str, FloatArray]
    units: str = "us"
    keys: tuple[str, ...] = ()
    replaced: int = 0
    inputs: str = ""

    @property
    def solution_share(self) -> float:
        """Share of draws with at least one solution [-]."""
        return float(np.unique(self.solution_draws).size) / self.draws
