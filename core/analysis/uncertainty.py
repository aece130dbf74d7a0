"""Monte Carlo over a case's ``uncertainty`` block (docs/case-file.md): how sure
is the answer?

Each draw is a whole case: every uncertain input drawn from its
distribution, the rest as the case has it. Every draw is solved in the sense
of the model (model.md, Solutions: the same admissible windows, the same
D(t) ≤ tolerance local-minimum rule), all draws at once by
:mod:`otm.core.analysis.batch`. The solutions of all draws are grouped into clusters, one
per ejection event; each cluster has a probability (the share of draws with
a solution in it) and the median, 5th and 95th percentile of its ejection
time, roll number, vehicle speed, ejection speed, vertical landing speed,
air and slide distance.

The block's entries are checked in :mod:`otm.core.analysis.uncertainty_specs`,
the cases drawn in :mod:`otm.core.analysis.case_draws`, solved in chunks over
threads in :mod:`otm.core.analysis.chunked_solve` and their solutions
clustered in :mod:`otm.core.analysis.solution_clusters`; a run is drawn and
solved in batches of at most :data:`DRAW_BATCH_VALUES` template values.
"""

from __future__ import annotations

import dataclasses
import secrets
from collections.abc import Mapping
from typing import Any, Final

import numpy as np

from ..model.case import Case, CaseError, Problem, check
from ..model.case_dict import inputs_digest
from .case_draws import draw_from_streams, key_streams
from .chunked_solve import CancelEvent, Progress, check_cancel, solve_in_chunks
from .run_result import UncertaintyResult
from .solution_clusters import KeptSolutions, join_kept, keep_solutions, summarise
from .uncertainty_specs import specs_of

MAX_DRAWS: Final = 1_000_000
"""Most draws of one run. Memory grows with the draws' solutions (about
100 bytes each, kept for the clusters and the histogram): a million draws
of the example take a few hundred megabytes and about four minutes."""

DRAW_BATCH_VALUES: Final = 1_000_000
"""Most template values (draws × templates) drawn and solved at a time: a run
of any size is drawn and solved in batches of at most this many, so its
working memory does not grow with the number of draws."""

MAX_BATCH_DRAWS: Final = 50_000
"""Most draws in one batch, however few templates a case has."""


def batch_draws(case: Case) -> int:
    """How many draws of ``case`` one batch of a run holds (:data:`DRAW_BATCH_VALUES`)."""
    return max(1, min(MAX_BATCH_DRAWS, DRAW_BATCH_VALUES // max(len(case.templates), 1)))


def run_uncertainty(case: Case, draws: int, seed: int | None = None, *,
                    block: Mapping[str, Any] | None = None,
                    workers: int | None = None, progress: Progress | None = None,
                    cancel: CancelEvent | None = None) -> UncertaintyResult:
    """Monte Carlo over the case's uncertainty block (or ``block``), ``draws`` cases.

    Pure and reproducible: the same case, block, draws and seed give the
    same result. With ``seed`` None a seed is drawn and recorded in the
    result. Raises CaseError for a case or block with problems, ValueError
    for fewer than one draw or a negative seed.

    For a caller on another thread (the application's Monte Carlo panel):
    ``progress(done_draws, total_draws)`` is called on the calling thread
    once the draws are drawn and after every solved chunk of them;
    ``cancel`` (e.g. a :class:`threading.Event`) is looked at before the
    draws and between chunks, and once set the run stops and raises
    :class:`~otm.core.analysis.chunked_solve.Cancelled`. Neither changes the result.
    """
    if isinstance(draws, bool) or not isinstance(draws, int) or not 1 <= draws <= MAX_DRAWS:
        raise ValueError(f"draws must be a whole number from 1 to {MAX_DRAWS:,} (is {draws!r})")
    if seed is None:
        seed = secrets.randbits(31)  # fits the application's seed box (a signed int)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ValueError(f"seed must be a whole number ≥ 0 (is {seed!r})")
    check(case)
    specs = specs_of(case, block)
    inputs = inputs_digest(case if block is None else
                           dataclasses.replace(case, uncertainty=dict(block)))
    streams = key_streams(specs, seed)
    per_batch = batch_draws(case)
    kept: list[KeptSolutions] = []
    replaced = 0
    for start in range(0, draws, per_batch):
        check_cancel(cancel)
        batch, again = draw_from_streams(case, specs, streams, min(per_batch, draws - start))
        replaced += again
        check_cancel(cancel)
        if progress is not None and start == 0:
            progress(0, draws)

        def report(done: int, _total: int, start: int = start) -> None:
            if progress is not None:
                progress(start + done, draws)

        kept.append(keep_solutions(solve_in_chunks(batch, workers, report, cancel), start))
    check_cancel(cancel)
    sol = join_kept(kept)
    nominal = float(np.sign(case.templates[-1].roll - case.templates[0].roll) or 1.0)
    clusters, labels = summarise(sol, draws, nominal, case.occupant.portal)
    with_solution = int(np.unique(sol.draw).size)
    return UncertaintyResult(
        draws=draws, seed=seed, no_solution_share=(draws - with_solution) / draws,
        clusters=tuple(clusters), roll_numbers=sol.values["roll_number"],
        solution_draws=sol.draw, solution_clusters=labels, values=sol.values,
        units=case.units, keys=tuple(s.key for s in specs), replaced=replaced, inputs=inputs)


def cli_run(case: Case, draws: int, seed: int | None = None,
            block: Mapping[str, Any] | None = None,
            progress: Progress | None = None) -> UncertaintyResult:
    """The run ``otm uncertainty`` makes (errors as :func:`run_cli`);
    ``progress`` as :func:`run_uncertainty` takes it."""
    if block is None and case.uncertainty is None:
        raise CaseError([Problem("uncertainty", "the case has no uncertainty block; add one "
                                 "(docs/case-file.md, The uncertainty block) to run a "
                                 "Monte Carlo")])
    return run_uncertainty(case, draws, seed, block=block, progress=progress)
