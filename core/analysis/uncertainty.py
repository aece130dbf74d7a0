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

The block, in the case's units (angles in degrees, roll in roll numbers)::

    "uncertainty": {
      "vehicle.drag_factor": {"dist": "uniform", "min": 0.45, "max": 0.55},
      "vehicle.cg_height": {"dist": "normal", "sd": 0.25},
      "occupant.chi": {"dist": "triangular", "min": -4.5, "mode": -4.0, "max": -3.5},
      "templates.position": {"dist": "normal", "sd": 1.0}
    }

Keys: any numeric field by its path in the case file (``vehicle.drag_factor``,
``vehicle.cg_height``, ``vehicle.initial_roll_rate``, ``occupant.chi``,
``occupant.gamma``, ``occupant.lateral``, ``slide.mu_min``, ``rest.x``, ...;
``vehicle.length`` and ``width`` are accepted but do not change a solution;
one template's field as ``templates.3.yaw``, or the drag factor of the
interval arriving at it as ``templates.3.drag_factor``: a normal is centred
on the template's own μ, or the case's where it has none, and once drawn the
interval's μ no longer follows ``vehicle.drag_factor``), and four that jitter many
numbers at once, each independently, normal only: ``templates.position``
(every template's CG position, x and y, sd in length units),
``templates.roll`` (roll numbers), ``templates.yaw`` (degrees) and
``rest.position`` (the occupant's POR, x and y). A normal distribution is
centred on the case's value (``sd`` ≥ 0); the bounds of ``uniform`` (``min``,
``max``) and ``triangular`` (``min``, ``mode``, ``max``) are absolute values.

With ``path_input`` "ds_y" the templates' positions are not entered but
follow from Δs and y (x_i = Σ Δs cos α, model.md Vehicle 3): they are
jittered as positions and the draw's Δs and y recomputed from them
(Δs_i = the distance between the jittered positions). The trip point is the
frame's origin of such a case, so a draw that moves template 0 along e_F1 is
expressed in the frame moved with it (the POR's x moves by the opposite).

A draw that would be an impossible case (a drag factor ≤ 0, μ_min > μ_max,
...) is drawn again: the distributions are truncated to the possible cases,
and the result says how many draws were replaced.

Reproducible: each key has its own random stream from (seed, key), so the
same block and seed give the same draws whatever the order of the keys, the
number of threads or the chunking.
"""

from __future__ import annotations

import dataclasses
import difflib
import itertools
import json
import math
import os
import secrets
import zlib
from collections.abc import Callable, Mapping
from concurrent.futures import FIRST_COMPLETED, Future, ThreadPoolExecutor, wait
from dataclasses import dataclass
from typing import Any, Final, NamedTuple, Protocol

import numpy as np

from ..model import limits
from ..model.case import Case, CaseError, Problem, check
from ..model.case_dict import inputs_digest
from ..model.result import Band, Candidate, Result, Solution
from ..model.solutions import MAX_STEP, solve
from ..model.uncertainty_block import (
    _GROUPS,
    _NOT_NUMBERS,
    _SCALARS,
    _TEMPLATE_QUANTITY,
    _number,
)
from ..model.units import Quantity, UnitSystem, unit_system
from .batch import (
    DRAW_FIELDS,
    TEMPLATE_FIELDS,
    BatchSolutions,
    CaseBatch,
    draw_problems,
    solve_batch,
)
from .run_result import Cluster, FloatArray, IntArray, Percentiles, UncertaintyResult

EXAMPLE_UNCERTAINTY: Final[dict[str, dict[str, Any]]] = {
    # Drag factor: the reconstruction's μ = 0.5 is a fitted average over a
    # roll on and off the road; ±0.05 covers the usual spread of such fits.
    "vehicle.drag_factor": {"dist": "uniform", "min": 0.45, "max": 0.55},
    # CG height of a loaded mid-size SUV, 3.5 ft, known to about 3 inches.
    "vehicle.cg_height": {"dist": "normal", "sd": 0.25},
    # Third-row seat: the occupant's fore-aft position within ±6 inches.
    "occupant.chi": {"dist": "triangular", "min": -4.5, "mode": -4.0, "max": -3.5},
    # γ of Eq 30, the paper's nominal 2 ft, between 1.5 and 2.5 ft.
    "occupant.gamma": {"dist": "uniform", "min": 1.5, "max": 2.5},
    # Templates placed on the scene diagram to about a foot,
    "templates.position": {"dist": "normal", "sd": 1.0},
    # their headings to about 5 degrees;
    "templates.yaw": {"dist": "normal", "sd": 5.0},
    # the occupant's point of rest measured to about 2 ft.
    "rest.position": {"dist": "normal", "sd": 2.0},
}
"""A plausible uncertainty block for the bundled paper case (US units), the
one docs/case-file.md shows; it belongs in resources/examples/paper_case.otm."""

DISTRIBUTIONS: Final = {"uniform": ("min", "max"), "normal": ("sd",),
                        "triangular": ("min", "mode", "max")}
"""Each distribution's parameters."""

STATISTICS: Final = ("roll_number", "eject_time_s", "vehicle_speed_mps", "ejection_speed_mps",
                     "vertical_landing_speed_mps", "air_distance_m", "slide_distance_m")
"""The quantities summarised per cluster, by their JSON names (SI)."""

CLUSTER_BANDWIDTH: Final = 0.02
"""Kernel sd [rolls] of the density of solutions over roll number whose
valleys separate clusters (0.02 roll = 7.2°)."""

CLUSTER_VALLEY: Final = 0.25
"""A valley separates two clusters if its density is below 0.25 × the lower
of the peaks beside it (a shallower dip is noise within one event)."""

CHUNK_DRAWS: Final = 500
"""Most draws solved together in one vectorised pass; chunks run on every core."""

MIN_CHUNK_DRAWS: Final = 100
"""Fewest draws in a chunk worth a thread of its own."""

CHUNK_SAMPLES: Final = 4_000_000
"""Most draws × solve-grid samples (the roll time at 1 ms) in one chunk: a
chunk of a long roll holds fewer draws than CHUNK_DRAWS, so that its memory
stays a few hundred megabytes (500 draws of the example's 6.2 s roll are
3.1 million; 33 draws of a 120 s roll fill it)."""
"""Fewest draws in a chunk worth a thread of its own."""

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

_MAX_ROUNDS = 20

_POLL_S: Final = 0.05
"""How often [s] a run on several threads looks at its cancel event while chunks run."""

Progress = Callable[[int, int], None]
"""``progress(done_draws, total_draws)``: called by :func:`run_uncertainty` on its
own thread, once when the draws are drawn (0 done) and after every chunk."""


class CancelEvent(Protocol):
    """What :func:`run_uncertainty` asks of its ``cancel`` argument (a
    :class:`threading.Event` is one)."""

    def is_set(self) -> bool:
        """True once the run should stop."""
        ...


class Cancelled(Exception):  # noqa: N818 (a state, not a failure)
    """:func:`run_uncertainty` stopped because its ``cancel`` event was set."""

@dataclass(frozen=True)
class Spec:
    """One entry of the block: ``key``, ``dist`` and its parameters as the
    file gives them (the case's units)."""

    key: str
    dist: str
    params: Mapping[str, float]


# Validation ----------------------------------------------------------------
def _known_keys(case: Case) -> list[str]:
    fields = ("x" if case.path_input == "xy" else "ds", "y", "roll", "yaw", "drag_factor")
    keys = list(_SCALARS) + list(_GROUPS)
    keys += [f"templates.{i}.{f}" for i in range(len(case.templates)) for f in fields
             if not (i == 0 and f in ("ds", "drag_factor"))]
    return keys


def _template_key(case: Case, key: str) -> tuple[int, str] | str | None:
    """(template, field) of a ``templates.<i>.<field>`` key; a message if it is
    malformed; None if the key is not of that form."""
    parts = key.split(".")
    if len(parts) != 3 or parts[0] != "templates" or not parts[1].isdigit():
        return None
    i, name = int(parts[1]), parts[2]
    lead = "x" if case.path_input == "xy" else "ds"
    if name not in (lead, "y", "roll", "yaw", "drag_factor"):
        return (f"a template has no field {name!r} here (use {lead}, y, roll, yaw or "
                "drag_factor)")
    if i >= len(case.templates):
        return f"there is no template {i} (the case has {len(case.templates)})"
    if i == 0 and name == "ds":
        return "template 0 is the trip point; its ds is 0 and cannot vary"
    if i == 0 and name == "drag_factor":
        return "template 0 is the trip point; no interval arrives at it to have a drag factor"
    return i, name


def specs_of(case: Case, block: Mapping[str, Any] | None = None) -> list[Spec]:
    """The entries of ``block`` (default: the case's own), checked.

    Raises :class:`~otm.core.model.case.CaseError` listing every problem, each naming
    its key: an unknown key, an unknown distribution, a missing, unknown or
    invalid parameter, min > max (or a mode outside them), bounds outside
    the field's possible values.
    """
    block = case.uncertainty if block is None else block
    if block is None:
        return []
    problems: list[Problem] = []
    if not isinstance(block, Mapping):
        raise CaseError([Problem("uncertainty", "must be an object {...}")])
    known = _known_keys(case)
    specs: list[Spec] = []
    for key, entry in block.items():
        where = f"uncertainty.{key}"

        def bad(message: str, where: str = where, key: str = key) -> None:
            problems.append(Problem(where, message, field=key))

        tkey = _template_key(case, key) if isinstance(key, str) else None
        if isinstance(tkey, str):
            bad(tkey)
            continue
        if key in _NOT_NUMBERS:
            bad("is not a number, so it cannot vary")
            continue
        if tkey is None and key not in _SCALARS and key not in _GROUPS:
            close = difflib.get_close_matches(str(key), known, n=1)
            hint = f"; did you mean {close[0]}?" if close else ""
            bad(f"unknown key{hint}")
            continue
        if not isinstance(entry, Mapping):
            bad('must be an object such as {"dist": "normal", "sd": 1.0}')
            continue
        dist = entry.get("dist")
        if dist is None:
            bad("dist is missing (uniform, normal or triangular)")
            continue
        if not isinstance(dist, str) or dist not in DISTRIBUTIONS:
            shown = json.dumps(dist) if isinstance(dist, (list, dict)) else repr(dist)
            bad(f"unknown dist {shown[:40]} (use uniform, normal or triangular)")
            continue
        if key in _GROUPS and dist != "normal":
            bad(f"{key} jitters every value around its own: only a normal "
                "distribution (sd) is possible")
            continue
        names = DISTRIBUTIONS[dist]
        ok = True
        for extra in entry:
            if extra != "dist" and extra not in names:
                bad(f"{extra!r} is not a parameter of a {dist} distribution "
                    f"(it takes {', '.join(names)})")
                ok = False
        for name in names:
            if name not in entry:
                bad(f"{name} is missing")
                ok = False
            elif not _number(entry[name]):
                bad(f"{name} {entry[name]!r} is not a finite number")
                ok = False
        if not ok:
            continue
        params = {name: float(entry[name]) for name in names}
        if dist == "normal" and params["sd"] < 0:
            bad(f"sd must not be negative (is {params['sd']:g})")
            continue
        if dist != "normal":
            lo, hi = params["min"], params["max"]
            if lo > hi:
                bad(f"min {lo:g} is greater than max {hi:g}")
                continue
            if dist == "triangular" and not lo <= params["mode"] <= hi:
                bad(f"mode {params['mode']:g} is not between min {lo:g} and max {hi:g}")
                continue
            domain = _SCALARS[key][2] if key in _SCALARS else (
                "positive" if isinstance(tkey, tuple) and tkey[1] in ("ds", "drag_factor")
                else None)
            if domain == "positive" and lo <= 0:
                bad(f"min must be greater than 0 (is {lo:g})")
                continue
            if domain == "nonneg" and lo < 0:
                bad(f"min must not be negative (is {lo:g})")
                continue
        specs.append(Spec(str(key), str(dist), params))
    given = {s.key for s in specs}
    if given & {"occupant.lateral", "occupant.height"} and given & {"occupant.rho",
                                                                  "occupant.phi"}:
        problems.append(Problem("uncertainty.occupant.lateral",
                                "give the seat's uncertainty either as rho and phi or as "
                                "lateral and height, not both", field="occupant.lateral"))
    if problems:
        raise CaseError(problems)
    return specs


# Drawing -------------------------------------------------------------------
def _stream(seed: int, key: str) -> np.random.Generator:
    """The random stream of one key: the same for a seed whatever the other keys."""
    return np.random.default_rng(np.random.SeedSequence([seed, zlib.crc32(key.encode())]))


def _sample(spec: Spec, nominal: FloatArray | float, factor: float, rng: np.random.Generator,
            shape: tuple[int, ...]) -> FloatArray:
    """Values [SI] of one entry for ``shape`` draws."""
    p = spec.params
    if spec.dist == "normal":
        return np.asarray(nominal + p["sd"] * factor * rng.standard_normal(shape))
    lo, hi = p["min"] * factor, p["max"] * factor
    if lo == hi:
        return np.full(shape, lo)
    if spec.dist == "uniform":
        return rng.uniform(lo, hi, shape)
    return rng.triangular(lo, p["mode"] * factor, hi, shape)


def _draw_batch(case: Case, specs: list[Spec], streams: dict[str, np.random.Generator],
                size: int) -> CaseBatch:
    """``size`` draws of ``case`` (not yet checked for possibility)."""
    system = unit_system(case.units)
    batch = CaseBatch.repeat(case, size)
    arrays: dict[str, FloatArray] = {}

    def get(name: str) -> FloatArray:
        return arrays[name] if name in arrays else np.asarray(getattr(batch, name))

    by_key = {s.key: s for s in specs}
    for key, (name, quantity, _) in _SCALARS.items():
        if key in by_key and name is not None:
            arrays[name] = _sample(by_key[key], float(getattr(batch, name)[0]),
                                   system.factor(quantity), streams[key], (size,))
    if "occupant.lateral" in by_key or "occupant.height" in by_key:
        o = case.occupant
        lateral, height = np.full(size, o.lateral), np.full(size, o.height)
        if "occupant.lateral" in by_key:
            lateral = _sample(by_key["occupant.lateral"], o.lateral, system.factor("length"),
                              streams["occupant.lateral"], (size,))
        if "occupant.height" in by_key:
            height = _sample(by_key["occupant.height"], o.height, system.factor("length"),
                             streams["occupant.height"], (size,))
        arrays["rho"], arrays["phi"] = np.hypot(lateral, height), np.arctan2(height, lateral)
    table = {"ds": "lead", "x": "lead", "y": "y", "roll": "roll", "yaw": "yaw",
             "drag_factor": "segment_mu"}
    for spec in specs:
        tkey = _template_key(case, spec.key)
        if isinstance(tkey, tuple):
            i, fld = tkey
            values = get(table[fld]).copy()
            nominal = values[0, i]
            if fld == "drag_factor" and not np.isfinite(nominal):
                nominal = case.vehicle.drag_factor
            values[:, i] = _sample(spec, nominal, system.factor(_TEMPLATE_QUANTITY[fld]),
                                   streams[spec.key], (size,))
            arrays[table[fld]] = values
    n = len(case.templates)
    for key, name in (("templates.roll", "roll"), ("templates.yaw", "yaw")):
        if key in by_key:
            arrays[name] = get(name) + _sample(by_key[key], 0.0, system.factor(_GROUPS[key]),
                                               streams[key], (size, n))
    if "templates.position" in by_key and by_key["templates.position"].params["sd"] > 0:
        jitter = _sample(by_key["templates.position"], 0.0, system.factor("length"),
                         streams["templates.position"], (size, n, 2))
        y = get("y")
        if case.path_input == "xy":
            arrays["lead"] = get("lead") + jitter[..., 0]
        else:
            ds = get("lead")
            alpha = np.arcsin(np.clip(np.diff(y, axis=1) / ds[:, 1:], -1.0, 1.0))
            x = np.concatenate([np.zeros((size, 1)),
                                np.cumsum(ds[:, 1:] * np.cos(alpha), axis=1)], axis=1)
            x = x + jitter[..., 0]
            y_new = y + jitter[..., 1]
            arrays["lead"] = np.concatenate(
                [np.zeros((size, 1)), np.hypot(np.diff(x, axis=1), np.diff(y_new, axis=1))],
                axis=1)
            arrays["rest_x"] = get("rest_x") - x[:, :1].ravel()
        arrays["y"] = y + jitter[..., 1]
    if "rest.position" in by_key:
        jitter = _sample(by_key["rest.position"], 0.0, system.factor("length"),
                         streams["rest.position"], (size, 2))
        arrays["rest_x"] = get("rest_x") + jitter[:, 0]
        arrays["rest_y"] = get("rest_y") + jitter[:, 1]
    return batch.replace(**arrays)


def draw_cases(case: Case, draws: int, seed: int,
               block: Mapping[str, Any] | None = None) -> tuple[CaseBatch, int]:
    """``draws`` possible cases drawn from the block, and how many were drawn again.

    Raises CaseError if the block makes most draws impossible cases.
    """
    specs = specs_of(case, block)
    streams = {s.key: _stream(seed, s.key) for s in specs}
    return _draw(case, specs, streams, draws)


def batch_draws(case: Case) -> int:
    """How many draws of ``case`` one batch of a run holds (:data:`DRAW_BATCH_VALUES`)."""
    return max(1, min(MAX_BATCH_DRAWS, DRAW_BATCH_VALUES // max(len(case.templates), 1)))


def _draw(case: Case, specs: list[Spec], streams: dict[str, np.random.Generator],
          draws: int) -> tuple[CaseBatch, int]:
    """``draws`` possible cases from the streams (which move on), and how many
    were drawn again; see :func:`draw_cases`."""
    parts: list[CaseBatch] = []
    have = replaced = 0
    failures: dict[str, int] = {}
    for _ in range(_MAX_ROUNDS):
        want = draws - have
        if want <= 0:
            break
        # After a round with impossible draws, draw more than needed.
        batch = _draw_batch(case, specs, streams, want if not parts else 2 * want + 10)
        wrong = batch.problems()
        for where, mask in draw_problems(batch).items():
            wrong[where] = wrong[where] | mask if where in wrong else mask
        bad = np.zeros(batch.size, dtype=bool)
        for where, mask in wrong.items():
            bad |= mask
            failures[where] = failures.get(where, 0) + int(mask.sum())
        good = np.flatnonzero(~bad)[:want]
        replaced += int(bad[: good[-1] + 1].sum()) if good.size else int(bad.sum())
        parts.append(batch.take(good))
        have += good.size
    if have < draws:
        worst = sorted(failures.items(), key=lambda kv: -kv[1])[:3]
        raise CaseError([Problem("uncertainty", f"{n} draws gave an impossible {where} "
                                 "(the distributions reach values the case cannot have)")
                         for where, n in worst])
    arrays = {name: np.concatenate([getattr(p, name) for p in parts])
              for name in (*DRAW_FIELDS, *TEMPLATE_FIELDS)}
    return parts[0].replace(**arrays), replaced


# Solving and clustering ----------------------------------------------------
def _check_cancel(cancel: CancelEvent | None) -> None:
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


def _solve_all(batch: CaseBatch, workers: int | None, progress: Progress | None = None,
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
            _check_cancel(cancel)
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
                    _check_cancel(cancel)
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


def _values(sol: BatchSolutions) -> dict[str, FloatArray]:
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


class _Kept(NamedTuple):
    """What a run keeps of its solutions (SI): each one's draw, roll angle θ
    [rad], miss D [m] and the values of :data:`STATISTICS`."""

    draw: IntArray
    roll: FloatArray
    miss: FloatArray
    values: dict[str, FloatArray]


def _keep(sol: BatchSolutions, first_draw: int) -> _Kept:
    """The part of a batch's solutions a run keeps, its draws numbered from ``first_draw``."""
    return _Kept(draw=sol.draw + first_draw, roll=sol.states.roll, miss=sol.miss,
                 values=_values(sol))


def _summarise(sol: _Kept, draws: int, direction: float, portal: str
               ) -> tuple[list[Cluster], IntArray]:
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
    :class:`Cancelled`. Neither changes the result.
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
    streams = {s.key: _stream(seed, s.key) for s in specs}
    per_batch = batch_draws(case)
    kept: list[_Kept] = []
    replaced = 0
    for start in range(0, draws, per_batch):
        _check_cancel(cancel)
        batch, again = _draw(case, specs, streams, min(per_batch, draws - start))
        replaced += again
        _check_cancel(cancel)
        if progress is not None and start == 0:
            progress(0, draws)

        def report(done: int, _total: int, start: int = start) -> None:
            if progress is not None:
                progress(start + done, draws)

        kept.append(_keep(_solve_all(batch, workers, report, cancel), start))
    _check_cancel(cancel)
    sol = _Kept(draw=np.concatenate([k.draw for k in kept]),
                roll=np.concatenate([k.roll for k in kept]),
                miss=np.concatenate([k.miss for k in kept]),
                values={name: np.concatenate([k.values[name] for k in kept])
                        for name in STATISTICS})
    nominal = float(np.sign(case.templates[-1].roll - case.templates[0].roll) or 1.0)
    clusters, labels = _summarise(sol, draws, nominal, case.occupant.portal)
    with_solution = int(np.unique(sol.draw).size)
    return UncertaintyResult(
        draws=draws, seed=seed, no_solution_share=(draws - with_solution) / draws,
        clusters=tuple(clusters), roll_numbers=sol.values["roll_number"],
        solution_draws=sol.draw, solution_clusters=labels, values=sol.values,
        units=case.units, keys=tuple(s.key for s in specs), replaced=replaced, inputs=inputs)


# Output --------------------------------------------------------------------
def cluster_to_json(cluster: Cluster, with_draws: bool = False) -> dict[str, Any]:
    """One cluster as JSON: its probability (and with ``with_draws`` its
    number of draws) and each statistic's median, 5th and 95th percentile
    (SI; null where not a number)."""
    def num(value: float) -> float | None:
        return float(value) if math.isfinite(value) else None

    entry: dict[str, Any] = {"probability": cluster.probability}
    if with_draws:
        entry["draws"] = cluster.draws
    for name in STATISTICS:
        p = cluster.percentiles[name]
        entry[name] = {"median": num(p.median), "p05": num(p.p05), "p95": num(p.p95)}
    return entry


def uncertainty_to_json(result: UncertaintyResult) -> dict[str, Any]:
    """The ``otm uncertainty --json`` object (docs/command-line.md): SI, units in the keys."""
    return {"draws": result.draws, "seed": result.seed,
            "no_solution_share": result.no_solution_share,
            "clusters": [cluster_to_json(c) for c in result.clusters]}


STATISTIC_ROWS: Final[tuple[tuple[str, str, Quantity, int], ...]] = (
    ("roll_number", "roll number", "none", 3),
    ("eject_time_s", "ejection time", "time", 3),
    ("vehicle_speed_mps", "vehicle speed", "road_speed", 1),
    ("ejection_speed_mps", "ejection speed", "road_speed", 1),
    ("vertical_landing_speed_mps", "vertical landing speed", "road_speed", 1),
    ("air_distance_m", "air distance", "length", 1),
    ("slide_distance_m", "slide distance", "length", 1),
)
"""Each of :data:`STATISTICS` with its label, quantity and the decimals shown."""

REPORT_MIN_PROBABILITY: Final = 0.01
"""Clusters less likely than this are summed up in one line of the text report."""


def uncertainty_report(result: UncertaintyResult, units: str | UnitSystem | None = None) -> str:
    """The Monte Carlo result as a text table in ``units`` (default: the case's).

    One block of rows per cluster: probability, then median, 5th and 95th
    percentile of each quantity. Roll numbers are shown as magnitudes, as
    Table 2 shows them.
    """
    system = units if isinstance(units, UnitSystem) else unit_system(units or result.units)
    out = [f"Monte Carlo: {result.draws} draws (seed {result.seed}) over "
           f"{', '.join(result.keys) or 'no uncertain inputs'}."]
    if result.replaced:
        out.append(f"{result.replaced} impossible draws were drawn again.")
    none = round(100 * result.no_solution_share, 1)
    out.append(f"{100 - none:.1f}% of draws have a solution, {none:.1f}% have none; "
               f"{len(result.clusters)} clusters of solutions.")
    out.append("")
    shown = [c for c in result.clusters if c.probability >= REPORT_MIN_PROBABILITY]
    rest = [c for c in result.clusters if c.probability < REPORT_MIN_PROBABILITY]
    header = ["#", "P", "quantity", "median", "5%", "95%"]
    rows: list[list[str]] = []
    for i, c in enumerate(result.clusters):
        if c.probability < REPORT_MIN_PROBABILITY:
            continue
        for j, (name, label, quantity, decimals) in enumerate(STATISTIC_ROWS):
            p = c.percentiles[name]
            unit = "roll #" if name == "roll_number" else system.label(quantity)
            values = [system.from_si(v, quantity) for v in (p.median, p.p05, p.p95)]
            if name == "roll_number":
                values = [abs(v) for v in values]
                if values[1] > values[2]:
                    values[1], values[2] = values[2], values[1]
            cells = [f"{v:.{decimals}f}" for v in values]
            rows.append([str(i + 1) if j == 0 else "", f"{c.probability:.1%}" if j == 0 else "",
                         f"{label} ({unit})", *cells])
    if rows:
        widths = [max(len(r[k]) for r in [header, *rows]) for k in range(len(header))]
        align = [str.rjust, str.rjust, str.ljust, str.rjust, str.rjust, str.rjust]

        def line(cells: list[str]) -> str:
            return "  ".join(a(c, w) for a, c, w in zip(align, cells, widths,
                                                        strict=True)).rstrip()

        out.append(line(header))
        out.append(line(["-" * w for w in widths]))
        for k, r in enumerate(rows):
            if k and r[0]:
                out.append("")
            out.append(line(r))
    else:
        out.append("No draw has a solution.")
    if rest:
        out.append("")
        share = sum(c.probability for c in rest)
        out.append(f"{len(rest)} more cluster{'s' if len(rest) != 1 else ''}, "
                   f"{'each ' if len(rest) != 1 else ''}in less than "
                   f"{REPORT_MIN_PROBABILITY:.0%} of draws, {share:.1%} together (see --json).")
    if shown:
        out.append("")
        out.append("#: the cluster's place in time order (as in --json); P: the share of "
                   "draws with a solution in it. Roll numbers are magnitudes.")
    return "\n".join(out) + "\n"


@dataclass(frozen=True)
class Baseline:
    """What a longitudinal-only model (no yaw, no lateral match; Funk and
    Luepke's kind) reports beside the full model: its candidate bands and
    crossings along e_F1, and the solutions that also match across the road."""

    longitudinal_bands: tuple[Band, ...]
    longitudinal_candidates: tuple[Candidate, ...]
    solutions: tuple[Solution, ...]

    @property
    def summary(self) -> str:
        """One line: "longitudinal-only: 14 candidates in 7 bands; with lateral
        matching: 2 solutions" (the paper's "seven possible ejection points" are
        the seven bands)."""
        def count(n: int, word: str) -> str:
            return f"{n} {word}{'s' if n != 1 else ''}"

        return (f"longitudinal-only: {count(len(self.longitudinal_candidates), 'candidate')} "
                f"in {count(len(self.longitudinal_bands), 'band')}; with lateral matching: "
                f"{count(len(self.solutions), 'solution')}")


def baseline_candidates(result_or_case: Result | Case) -> Baseline:
    """The longitudinal-only comparison of a solved case (or of a case, solved here).

    The paper's "seven possible ejection points" are the seven longitudinal
    bands of its case (model.md, Solutions 3), against its two solutions.
    """
    result = solve(result_or_case) if isinstance(result_or_case, Case) else result_or_case
    return Baseline(longitudinal_bands=result.longitudinal_bands,
                    longitudinal_candidates=result.longitudinal_candidates,
                    solutions=result.solutions)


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
