"""Cases drawn from an uncertainty block's entries
(:mod:`otm.core.analysis.uncertainty_specs`): every uncertain input drawn from
its distribution, the rest as the case has it, many draws at once as a
:class:`~otm.core.analysis.case_batch.CaseBatch`.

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

import zlib
from collections.abc import Mapping
from typing import Any

import numpy as np

from ..model.case import Case, CaseError, Problem
from ..model.uncertainty_block import _GROUPS, _SCALARS, _TEMPLATE_QUANTITY
from ..model.units import unit_system
from .case_batch import DRAW_FIELDS, TEMPLATE_FIELDS, CaseBatch, draw_problems
from .run_result import FloatArray
from .uncertainty_specs import Spec, specs_of, template_key

_MAX_ROUNDS = 20
"""Most rounds of drawing again the draws that were impossible cases."""


def _stream(seed: int, key: str) -> np.random.Generator:
    """The random stream of one key: the same for a seed whatever the other keys."""
    return np.random.default_rng(np.random.SeedSequence([seed, zlib.crc32(key.encode())]))


def key_streams(specs: list[Spec], seed: int) -> dict[str, np.random.Generator]:
    """Each entry's random stream for ``seed``, by its key."""
    return {s.key: _stream(seed, s.key) for s in specs}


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
        tkey = template_key(case, spec.key)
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
    return draw_from_streams(case, specs, key_streams(specs, seed), draws)


def draw_from_streams(case: Case, specs: list[Spec],
                      streams: dict[str, np.random.Generator], draws: int
                      ) -> tuple[CaseBatch, int]:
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
