"""Solving a batch of drawn cases in chunks spread over threads (numpy releases
the GIL), with progress reported and a cancel event looked at between chunks.

Each chunk is one vectorised pass of :func:`otm.core.analysis.batch.solve_batch`;
the chunks' solutions, joined, do not depend on how the draws were chunked.
"""

from __future__ import annotations

import dataclasses
import math
import os
from collections.abc import Callable
from concurrent.futures import FIRST_COMPLETED, Future, ThreadPoolExecutor, wait
from typing import Final, Protocol

import numpy as np

from ..model import limits
from ..model.solutions import MAX_STEP
from .batch import BatchSolutions, solve_batch
from .case_batch import CaseBatch

CHUNK_DRAWS: Final = 500
"""Most draws solved together in one vectorised pass; chunks run on every core."""

MIN_CHUNK_DRAWS: Final = 100
"""Fewest draws in a chunk worth a thread of its own."""

CHUNK_SAMPLES: Final = 4_000_000
"""Most draws × solve-grid samples (the roll time at 1 ms) in one chunk: a
chunk of a long roll holds fewer draws than CHUNK_DRAWS, so that its memory
stays a few hundred megabytes (500 draws of the example's 6.2 s roll are
3.1 million; 33 draws of a 120 s roll fill it)."""

_POLL_S: Final = 0.05
"""How often [s] a run on several threads looks at its cancel event while chunks run."""

Progress = Callable[[int, int], None]
"""``progress(done_draws, total_draws)``: called by
:func:`otm.core.analysis.uncertainty.run_uncertainty` on its own thread, once when
the draws are drawn (0 done) and after every chunk."""


class CancelEvent(Protocol):
    """What :func:`otm.core.analysis.uncertainty.run_uncertainty` asks of its
    ``cancel`` argument (a :class:`threading.Event` is one)."""

    def is_set(self) -> bool:
        """True once the run should stop."""
        ...


class Cancelled(Exception):  # noqa: N818 (a state, not a failure)
    """:func:`otm.core.analysis.uncertainty.run_uncertainty` stopped because its
    ``cancel`` event was set."""


def check_cancel(cancel: CancelEvent | None) -> None:
    """Raise :class:`Cancelled` once ``cancel`` is set."""
    if cancel is not None and cancel.is_set():
        raise Cancelled("the Monte Carlo run was cancelled")


def chunk_draws(batch: CaseBatch) -> int:
    """Most draws of ``batch`` solved together: :data:`CHUNK_DRAWS`, fewer for a
    long roll (:data:`CHUNK_SAMPLES`)."""
    figures = limits.template_figures(batch.lead, batch.y, batch.drag_factor,
                                      batch.base.path_input == "xy", batch.segment_mu)
    longest = float(np.max(figures.roll_time)) if batch.size else 0.0
    samples = math.ceil(longest / MAX_STEP) + 1 if math.isfinite(longest) else CHUNK_SAMPLES
    return max(1, min(CHUNK_DRAWS, CHUNK_SAMPLES // samples))


def solve_in_chunks(batch: CaseBatch, workers: int | None, progress: Progress | None = None,
                    cancel: CancelEvent | None = None) -> BatchSolutions:
    """Solve every draw, in chunks spread over threads (numpy releases the GIL).

    At most :func:`chunk_draws` draws a chunk, and at least one chunk per thread
    once there are MIN_CHUNK_DRAWS draws for each; the result does not
    depend on the chunks. ``progress(done, total)`` is called on this
    thread after each chunk; ``cancel`` is looked at between chunks (a
    running chunk finishes, the waiting ones never start) and raises
    :class:`Cancelled` once set.
    """
    count = workers or os.cpu_count() or 1
    most = chunk_draws(batch)
    chunks = max(-(-batch.size // most), min(count, batch.size // MIN_CHUNK_DRAWS), 1)
    size = -(-batch.size // chunks)
    starts = list(range(0, batch.size, size))

    def one(start: int) -> BatchSolutions:
        return solve_batch(batch.take(slice(start, start + size)))

    def report(done: int) -> None:
        if progress is not None:
            progress(done, batch.size)

    done = 0
    if count == 1 or len(starts) == 1:
        parts = []
        for s in starts:
            check_cancel(cancel)
            parts.append(one(s))
            done += parts[-1].size
            report(done)
    else:
        found: dict[int, BatchSolutions] = {}
        with ThreadPoolExecutor(max_workers=min(count, len(starts))) as pool:
            running: dict[Future[BatchSolutions], int] = {pool.submit(one, s): s
                                                         for s in starts}
            try:
                while running:
                    finished, _ = wait(running, timeout=None if cancel is None else _POLL_S,
                                       return_when=FIRST_COMPLETED)
                    check_cancel(cancel)
                    for future in finished:
                        part = future.result()
                        found[running.pop(future)] = part
                        done += part.size
                    if finished:
                        report(done)
            except BaseException:
                for future in running:
                    future.cancel()
                raise
        parts = [found[s] for s in starts]
    fields = [f.name for f in dataclasses.fields(parts[0].states)]
    states = type(parts[0].states)(**{name: np.concatenate([getattr(p.states, name)
                                                            for p in parts])
                                      for name in fields})
    return BatchSolutions(
        draw=np.concatenate([p.draw + s for p, s in zip(parts, starts, strict=True)]),
        states=states, miss=np.concatenate([p.miss for p in parts]),
        mu_slide=np.concatenate([p.mu_slide for p in parts]), size=batch.size,
        coarse_samples=sum(p.coarse_samples for p in parts),
        fine_samples=sum(p.fine_samples for p in parts), minima=sum(p.minima for p in parts))
