"""The solutions of a run's draws grouped into clusters, one per ejection event,
and each cluster's probability and percentiles of :data:`STATISTICS`.

A cluster is one mode of the solutions' density over roll number within one
portal window; its probability is the share of draws with a solution in it, and
a draw with two solutions in it counts with the one that misses the POR least.
"""

from __future__ import annotations

import itertools
from typing import Final, NamedTuple

import numpy as np

from .batch import BatchSolutions
from .run_result import STATISTICS, Cluster, FloatArray, IntArray, Percentiles

CLUSTER_BANDWIDTH: Final = 0.02
"""Kernel sd [rolls] of the density of solutions over roll number whose
valleys separate clusters (0.02 roll = 7.2°)."""

CLUSTER_VALLEY: Final = 0.25
"""A valley separates two clusters if its density is below 0.25 × the lower
of the peaks beside it (a shallower dip is noise within one event)."""


def _values(sol: BatchSolutions) -> dict[str, FloatArray]:
    """Each of :data:`STATISTICS` for every solution of a batch (SI)."""
    st = sol.states
    return {
        "roll_number": sol.roll_number,
        "eject_time_s": st.t,
        "vehicle_speed_mps": st.vehicle_speed,
        "ejection_speed_mps": st.ejection_speed,
        "vertical_landing_speed_mps": st.vz_land,
        "air_distance_m": st.air_distance,
        "slide_distance_m": sol.slide_distance,
    }


def _density_cuts(values: FloatArray, bandwidth: float, ratio: float) -> FloatArray:
    """Where to cut sorted ``values`` [rolls] into modes: the valleys of their
    Gaussian-smoothed histogram (kernel sd ``bandwidth``) that are lower than
    ``ratio`` × the lower of the two peaks beside them."""
    step = bandwidth / 4.0
    lo, hi = values[0] - 4 * bandwidth, values[-1] + 4 * bandwidth
    edges = lo + step * np.arange(int(np.ceil((hi - lo) / step)) + 2)
    counts, _ = np.histogram(values, bins=edges)
    taps = np.arange(-16, 17) * step
    density = np.convolve(counts, np.exp(-0.5 * (taps / bandwidth) ** 2))[16:16 + counts.size]
    centres = 0.5 * (edges[:-1] + edges[1:])
    # Peaks and valleys of the density (a flat stretch counts once, at its middle).
    change = np.flatnonzero(np.diff(density) != 0.0)
    if change.size == 0:
        return np.zeros(0)
    level = density[np.concatenate([change, [change[-1] + 1]])]
    where = np.concatenate([change, [change[-1] + 1]])
    slope = np.sign(np.diff(level))
    turn = np.flatnonzero(slope[1:] != slope[:-1]) + 1
    cuts: list[float] = []
    peak_left = 0.0
    for k, i in enumerate(turn):
        if slope[i - 1] > 0:  # a peak
            peak_left = max(peak_left, level[i])
            continue
        right = turn[k + 1] if k + 1 < turn.size else level.size - 1
        peak_right = float(level[right]) if k + 1 < turn.size else 0.0
        if level[i] < ratio * min(peak_left, peak_right):
            a, b = where[i - 1] + 1, where[i]  # the valley's flat stretch
            cuts.append(float(centres[(a + b) // 2]))
            peak_left = 0.0
    return np.array(cuts)


def cluster_solutions(roll: FloatArray, direction: float, portal: str,
                      bandwidth: float = CLUSTER_BANDWIDTH,
                      ratio: float = CLUSTER_VALLEY) -> IntArray:
    """A cluster label for each solution from its roll angle θ [rad].

    Solutions are first split by the portal window they fall in (one turn of
    the relative roll of Eqs 27–28: from 135° for a leading portal, from 315°
    for a trailing one), then within a window at the valleys of their
    density over roll number (:func:`_density_cuts`): each cluster is one
    mode, one ejection event. Labels count from 0 in order of roll.
    """
    if roll.size == 0:
        return np.zeros(0, dtype=np.intp)
    start = np.radians(135.0 if portal == "leading" else 315.0)
    relative = direction * roll
    turn = np.floor((relative - start) / (2 * np.pi))
    rolls = relative / (2 * np.pi)
    order = np.lexsort((rolls, turn))
    r, w = rolls[order], turn[order]
    split = np.zeros(r.size, dtype=bool)
    split[1:] = np.diff(w) != 0
    bounds = np.concatenate([np.flatnonzero(split), [r.size]])
    for a, b in itertools.pairwise(np.concatenate([[0], bounds[bounds > 0]])):
        cuts = _density_cuts(r[a:b], bandwidth, ratio)
        if cuts.size:
            at = a + np.searchsorted(r[a:b], cuts)
            split[at[(at > a) & (at < b)]] = True
    labels = np.empty(roll.size, dtype=np.intp)
    labels[order] = np.cumsum(split)
    return labels


class KeptSolutions(NamedTuple):
    """What a run keeps of its solutions (SI): each one's draw, roll angle θ
    [rad], miss D [m] and the values of :data:`STATISTICS`."""

    draw: IntArray
    roll: FloatArray
    miss: FloatArray
    values: dict[str, FloatArray]


def keep_solutions(sol: BatchSolutions, first_draw: int) -> KeptSolutions:
    """The part of a batch's solutions a run keeps, its draws numbered from ``first_draw``."""
    return KeptSolutions(draw=sol.draw + first_draw, roll=sol.states.roll, miss=sol.miss,
                         values=_values(sol))


def join_kept(parts: list[KeptSolutions]) -> KeptSolutions:
    """The kept solutions of a run's batches as one, in the order given."""
    return KeptSolutions(draw=np.concatenate([k.draw for k in parts]),
                         roll=np.concatenate([k.roll for k in parts]),
                         miss=np.concatenate([k.miss for k in parts]),
                         values={name: np.concatenate([k.values[name] for k in parts])
                                 for name in STATISTICS})


def summarise(sol: KeptSolutions, draws: int, direction: float, portal: str
              ) -> tuple[list[Cluster], IntArray]:
    """The clusters of a run's ``draws`` draws, sorted by median ejection time, and
    each solution's index into them; ``direction`` (±1) and ``portal`` as
    :func:`cluster_solutions` takes them."""
    values = sol.values
    labels = cluster_solutions(sol.roll, direction, portal)
    clusters: list[tuple[float, Cluster, int]] = []
    for label in range(int(labels.max()) + 1 if labels.size else 0):
        members = np.flatnonzero(labels == label)
        # One solution per draw: the one that misses least.
        order = members[np.lexsort((sol.miss[members], sol.draw[members]))]
        first = np.concatenate([[True], np.diff(sol.draw[order]) != 0])
        pick = order[first]
        pct = {name: Percentiles(*(float(v) for v in np.percentile(values[name][pick],
                                                                   [50, 5, 95])))
               for name in STATISTICS}
        clusters.append((pct["eject_time_s"].median,
                         Cluster(probability=pick.size / draws, draws=int(pick.size),
                                 percentiles=pct), label))
    clusters.sort(key=lambda c: c[0])
    renumber = np.empty(len(clusters), dtype=np.intp)
    for new, (_, _, old) in enumerate(clusters):
        renumber[old] = new
    return [c for _, c, _ in clusters], renumber[labels] if labels.size else labels
