"""Speed of the Monte Carlo (prints figures; asserts nothing).

    python tests/benchmarks/bench_uncertainty.py [DRAWS]

Target on a 2-core machine: 10,000 draws of the paper case with
otm.core.analysis.uncertainty_specs.EXAMPLE_UNCERTAINTY in at most 5 s wall time (aim: 2 s),
every draw a full solve in the sense of the model (otm.core.analysis.batch).
"""

from __future__ import annotations

import dataclasses
import os
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2]))

from otm.core.analysis.batch import BatchModel
from otm.core.analysis.case_draws import draw_cases
from otm.core.analysis.uncertainty import run_uncertainty
from otm.core.analysis.uncertainty_specs import EXAMPLE_UNCERTAINTY
from otm.core.files.casefile import read_example


def timed(fn, repeat: int) -> list[float]:
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return times


def main() -> None:
    draws = int(sys.argv[1]) if len(sys.argv) > 1 else 10_000
    case = dataclasses.replace(read_example()[0], uncertainty=EXAMPLE_UNCERTAINTY)
    run_uncertainty(case, 500, seed=0)  # warm up
    every = timed(lambda: run_uncertainty(case, draws, seed=1), 5)
    one = timed(lambda: run_uncertainty(case, draws, seed=1, workers=1), 3)
    best, median = min(every), statistics.median(every)
    print(f"{draws:,} draws of the paper case, {os.cpu_count()} cores: "
          f"median {median:.2f} s ({draws / median:,.0f} draws/s), best {best:.2f} s "
          f"({draws / best:,.0f} draws/s); one thread: median {statistics.median(one):.2f} s")

    result = run_uncertainty(case, draws, seed=1)
    print(f"  {result.no_solution_share:.1%} of draws without a solution; clusters "
          + ", ".join(f"{abs(c.percentiles['roll_number'].median):.3f} rolls "
                      f"({c.probability:.1%})" for c in result.clusters))
    batch, _ = draw_cases(case, 1000, 1)
    model = BatchModel(batch)
    sol = model.solutions()
    print(f"  per draw: {sol.coarse_samples / 1000:.0f} screening samples, "
          f"{sol.fine_samples / 1000:.0f} samples on solve's 1 ms grid, "
          f"{sol.minima / 1000:.2f} minima refined (solve samples about 6,200)")


if __name__ == "__main__":
    main()
