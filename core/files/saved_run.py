"""A Monte Carlo run kept with its case: the case file's ``uncertainty_results`` field.

A case file (and an OTM workbook) may carry the last run of the case's
uncertainty block, so that a saved case shows, and reports, the run its
author made. The field is described in docs/case-file.md; the record is SI
with the units in the key names, like ``otm uncertainty --json``:

```json
"uncertainty_results": {
  "inputs_sha256": "<inputs_digest of the case the run was made on>",
  "draws": 10000, "seed": 1, "no_solution_share": 0.134, "replaced": 0,
  "keys": ["vehicle.drag_factor", "..."],
  "clusters": [{"probability": 0.624, "draws": 6240,
                "roll_number": {"median": -1.95, "p05": -2.01, "p95": -1.90}, "...": {}}],
  "solutions": {"draw": [0, 0, 1], "cluster": [0, 1, 0],
                "roll_number": [-1.946, -3.653, -1.951]}
}
```

``solutions`` lists every solution of every draw (which draw, which
cluster, its signed roll number to 1e-6 roll): what the histogram needs.
The per-solution values of the other quantities are not kept; a loaded run
has an empty ``values`` mapping. The seed and the case reproduce them.

A run belongs to the inputs it was made on, not to the case object: it is
*current* when ``inputs_sha256`` equals :func:`inputs_digest` of the case
it is kept with (:class:`otm.core.files.document.CaseDocument` holds the
two); an edited case keeps its run, marked out of date.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from typing import Any, Final

import numpy as np

from ..analysis.run_output import cluster_to_json
from ..analysis.run_result import STATISTICS, Cluster, Percentiles, UncertaintyResult
from ..model.case import Case
from ..model.case_dict import inputs_digest
from ..model.occupants import for_occupant, occupant_count

FIELD: Final = "uncertainty_results"
"""The case file's key of the record."""

ROLL_DECIMALS: Final = 6
"""Decimals [roll numbers] of each solution's roll number in the record."""

class RecordError(ValueError):
    """A record that cannot be read; the message names the field."""


# The inputs a run was made on ------------------------------------------------------
def is_current(run: UncertaintyResult | None, case: Case) -> bool:
    """True when ``run`` was made on the inputs of ``case`` as they are now (for a
    case of several occupants: on one occupant's, :func:`run_occupant`)."""
    return run_occupant(run, case) is not None


def run_occupant(run: UncertaintyResult | None, case: Case) -> int | None:
    """The occupant of ``case`` whose inputs (:func:`~otm.core.model.occupants.for_occupant`)
    ``run`` was made on as they are now; None if none (or no run)."""
    if run is None:
        return None
    for i in range(occupant_count(case)):
        if run.inputs == inputs_digest(for_occupant(case, i)):
            return i
    return None


# Writing -------------------------------------------------------------------------
def run_to_dict(result: UncertaintyResult) -> dict[str, Any]:
    """The record of ``result`` as the case file keeps it (JSON-able, SI)."""
    rolls = np.round(np.asarray(result.roll_numbers, dtype=float), ROLL_DECIMALS)
    return {
        "inputs_sha256": result.inputs,
        "draws": result.draws,
        "seed": result.seed,
        "no_solution_share": result.no_solution_share,
        "replaced": result.replaced,
        "keys": list(result.keys),
        "clusters": [cluster_to_json(c, with_draws=True) for c in result.clusters],
        "solutions": {
            "draw": [int(d) for d in result.solution_draws],
            "cluster": [int(c) for c in result.solution_clusters],
            "roll_number": [float(r) for r in rolls],
        },
    }


def format_run(record: Mapping[str, Any], indent: str = "  ") -> str:
    """The record as indented JSON text with one cluster per line and each
    solution array on one line (a 10,000-draw run stays a few hundred kB of
    short lines instead of 60,000 lines)."""
    inner = indent * 2
    lines = []
    for key, value in record.items():
        if key == "clusters":
            rows = ",\n".join(f"{inner}{indent}{json.dumps(c, ensure_ascii=False)}"
                              for c in value)
            text = f"[\n{rows}\n{inner}]" if value else "[]"
        elif key == "solutions":
            rows = ",\n".join(f"{inner}{indent}{json.dumps(k)}: {json.dumps(v)}"
                              for k, v in value.items())
            text = f"{{\n{rows}\n{inner}}}"
        else:
            text = json.dumps(value, ensure_ascii=False)
        lines.append(f"{inner}{json.dumps(key)}: {text}")
    return "{\n" + ",\n".join(lines) + f"\n{indent}}}"


# Reading -------------------------------------------------------------------------
def _whole(data: Mapping[str, Any], key: str, least: int) -> int:
    value = data.get(key)
    if isinstance(value, bool) or not isinstance(value, int) or value < least:
        raise RecordError(f"{key}: {value!r} is not a whole number ≥ {least}")
    return value


def _share(value: object, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) \
            or not 0.0 <= value <= 1.0:
        raise RecordError(f"{where}: {value!r} is not a share between 0 and 1")
    return float(value)


def _stat(value: object, where: str) -> float:
    if value is None:
        return math.nan
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise RecordError(f"{where}: {value!r} is not a number")
    return float(value)


def _cluster(entry: object, where: str, draws: int) -> Cluster:
    if not isinstance(entry, dict):
        raise RecordError(f"{where}: must be an object")
    probability = _share(entry.get("probability"), f"{where}.probability")
    count = entry.get("draws")
    if count is None:
        count = round(probability * draws)
    if isinstance(count, bool) or not isinstance(count, int) or not 0 <= count <= draws:
        raise RecordError(f"{where}.draws: {count!r} is not a whole number of draws "
                          f"between 0 and {draws}")
    percentiles = {}
    for name in STATISTICS:
        p = entry.get(name)
        if not isinstance(p, dict):
            raise RecordError(f"{where}.{name}: is missing")
        percentiles[name] = Percentiles(*(_stat(p.get(k), f"{where}.{name}.{k}")
                                          for k in ("median", "p05", "p95")))
    return Cluster(probability=probability, draws=count, percentiles=percentiles)


def _array(data: Mapping[str, Any], key: str, whole: bool) -> np.ndarray:
    values = data.get(key)
    kinds: tuple[type, ...] = (int,) if whole else (int, float)
    if not isinstance(values, list) or not all(
            isinstance(v, kinds) and not isinstance(v, bool) for v in values):
        what = "whole numbers" if whole else "numbers"
        raise RecordError(f"solutions.{key}: must be a list of {what}")
    return np.asarray(values, dtype=np.intp if whole else float).reshape(-1)


def run_from_dict(data: object, units: str = "us") -> UncertaintyResult:
    """The run a record describes; RecordError names the first field that is wrong.

    ``units`` is the case's (the result shows itself in them).
    """
    if not isinstance(data, dict):
        raise RecordError("must be an object {...}")
    digest = data.get("inputs_sha256")
    if not isinstance(digest, str):
        raise RecordError("inputs_sha256: is missing")
    draws = _whole(data, "draws", 1)
    seed = _whole(data, "seed", 0)
    replaced = _whole(data, "replaced", 0) if "replaced" in data else 0
    none = _share(data.get("no_solution_share"), "no_solution_share")
    keys = data.get("keys", [])
    if not isinstance(keys, list) or not all(isinstance(k, str) for k in keys):
        raise RecordError("keys: must be a list of input names")
    raw = data.get("clusters")
    if not isinstance(raw, list):
        raise RecordError("clusters: must be a list")
    clusters = tuple(_cluster(c, f"clusters[{i}]", draws) for i, c in enumerate(raw))
    sol = data.get("solutions")
    if not isinstance(sol, dict):
        raise RecordError("solutions: is missing")
    draw = _array(sol, "draw", whole=True)
    cluster = _array(sol, "cluster", whole=True)
    rolls = _array(sol, "roll_number", whole=False)
    if not draw.size == cluster.size == rolls.size:
        raise RecordError("solutions: draw, cluster and roll_number differ in length")
    if draw.size and (draw.min() < 0 or draw.max() >= draws):
        raise RecordError(f"solutions.draw: a draw outside 0 to {draws - 1}")
    if cluster.size and (cluster.min() < 0 or cluster.max() >= len(clusters)):
        raise RecordError(f"solutions.cluster: a cluster outside 0 to {len(clusters) - 1}")
    if not np.isfinite(rolls).all():
        raise RecordError("solutions.roll_number: holds a value that is not a number")
    return UncertaintyResult(
        draws=draws, seed=seed, no_solution_share=none, clusters=clusters,
        roll_numbers=rolls, solution_draws=draw, solution_clusters=cluster, values={},
        units=units, keys=tuple(keys), replaced=replaced, inputs=digest)
