"""Speed of the model core (prints figures; asserts nothing).

    python tests/benchmarks/bench_solve.py

Targets on a 2-core machine: solve of the paper case ≤ 10 ms median with the
default sampling (≤ 1 ms between ejection times); the two-occupant example at
most twice that; one million (ejection time, μ) states ≤ 0.25 s.
"""

from __future__ import annotations

import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from otm.core import solve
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
