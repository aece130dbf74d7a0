"""Speed of the model core (prints figures; asserts nothing).

    python tests/benchmarks/bench_solve.py

Targets on a 2-core machine: solve of the paper case ≤ 10 ms median with the
default sampling (≤ 1 ms between ejection times); the two-occupant example at
most twice that; one million (ejection time, μ) states ≤ 0.25 s; the overrun
check ≤ 1 ms per solution; a case with drag-factor segments solves in about
the time of one without.
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

import dataclasses

from otm.core import solve
from otm.core.analysis.overrun import overrun_of
from otm.core.files.casefile import read_example
from otm.core.model.ejection import EjectionModel, rest_points
from otm.core.model.occupants import solve_occupants


def median_time(fn, repeat: int) -> float:
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main() -> None:
    case = read_example()[0]
    for _ in range(5):
        solve(case)
    solve_s = median_time(lambda: solve(case), 100)
    result = solve(case)
    samples = int(result.curves.t.size)
    print(f"solve(paper case): median {solve_s * 1e3:.2f} ms over 100 runs "
          f"({samples} sampled ejection times, {len(result.solutions)} solutions)")

    two = read_example("two-occupants")[0]
    for _ in range(5):
        solve_occupants(two)
    two_s = median_time(lambda: solve_occupants(two), 100)
    print(f"solve_occupants(two-occupant example): median {two_s * 1e3:.2f} ms over 100 runs, "
          f"{two_s / solve_s:.2f} × the one-occupant solve (at most 2 ×)")
    overrun_s = median_time(lambda: [overrun_of(result, e) for e in result.solutions], 200)
    per = overrun_s / max(len(result.solutions), 1)
    print(f"overrun check: median {per * 1e3:.3f} ms per solution over 200 runs "
          f"({len(result.solutions)} solutions)")
    # The worst case of the check: an ejection at trip, landing at once, so that
    # the whole roll (6.2 s, 3,100 samples) is checked.
    first = result.ejection_at(float(result.windows[0][0]) + 1e-3)
    if first is not None:
        long = dataclasses.replace(first, air_time=0.0, land_x=1e4, land_y=1e4)
        worst = median_time(lambda: overrun_of(result, long), 200)
        print(f"overrun check over the whole roll (no contact): median {worst * 1e3:.3f} ms")
    segmented = dataclasses.replace(case, templates=tuple(
        dataclasses.replace(tp, drag_factor=0.7 if i >= 8 else None)
        for i, tp in enumerate(case.templates)))
    for _ in range(5):
        solve(segmented)
    seg_s = median_time(lambda: solve(segmented), 100)
    print(f"solve(paper case, μ 0.7 from template 8): median {seg_s * 1e3:.2f} ms over 100 "
          f"runs ({len(solve(segmented).solutions)} solutions)")

    model = EjectionModel(case)
    n = 1_000_000
    rng = np.random.default_rng(1)
    t = np.sort(rng.uniform(0.0, model.vehicle.roll_time, n))
    mu = rng.uniform(case.slide.mu_min, case.slide.mu_max, n)
    rest_points(model, t[:50_000], mu[:50_000])
    one = median_time(lambda: rest_points(model, t, mu, workers=1), 5)
    every = median_time(lambda: rest_points(model, t, mu), 5)
    print(f"1,000,000 (ejection time, μ) states: median {every:.3f} s on all cores, "
          f"{one:.3f} s on one core")


if __name__ == "__main__":
    main()
