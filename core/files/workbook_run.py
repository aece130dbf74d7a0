"""The Monte Carlo run kept with a case, as two sheets of an OTM workbook.

- **Monte Carlo**: the run (inputs' SHA-256, draws, seed, share of draws
  without a solution, impossible draws drawn again, the uncertain inputs),
  each with the key :mod:`otm.core.files.saved_run` gives it, then one row per cluster:
  its probability, its draws and the median, 5th and 95th percentile of
  each statistic in the case's units.
- **Monte Carlo solutions**: every solution of every draw: draw, cluster
  (both counted from 1, as the application shows them) and signed roll number.

:func:`write_run_sheets` writes them through the workbook writer's cell
helpers; :func:`read_run_sheets` reads them back into the run, or gives a
note saying why the run was left out (a run is derived data: a damaged
one never stops the case from opening).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, Final

from openpyxl.styles import Font
from openpyxl.utils import get_column_letter

from ..analysis.run_output import STATISTIC_ROWS
from ..analysis.run_result import UncertaintyResult
from ..model.units import UnitSystem
from .saved_run import RecordError, run_from_dict, run_to_dict

SHEET_RUN: Final = "Monte Carlo"
SHEET_RUN_SOLUTIONS: Final = "Monte Carlo solutions"

MAX_SOLUTION_ROWS: Final = 500_000
"""Most solution rows read back (a 100,000-draw run has about 200,000)."""

_SUMMARY: Final = (
    ("SHA-256 of the inputs it was run on", "inputs_sha256"),
    ("Draws", "draws"),
    ("Seed", "seed"),
    ("Share of draws with no solution", "no_solution_share"),
    ("Impossible draws drawn again", "replaced"),
    ("Uncertain inputs", "keys"),
)
_CLUSTER_HEAD: Final = "Cluster"
_STAT_PARTS: Final = ("median", "p05", "p95")


def _stat_unit(quantity: Any, system: UnitSystem) -> str:
    return "roll #" if quantity == "none" else system.label(quantity)


def write_run_sheets(writer: Any, run: UncertaintyResult, summary_ws: Any,
                     solutions_ws: Any, header_row: int) -> None:
    """Fill the two sheets of ``run`` with ``writer``'s cell helpers
    (``text``, ``number``, ``title_block``, ``header``; otm.core.files.workbook's writer)."""
    system: UnitSystem = writer.system
    writer.title_block(summary_ws, f"The Monte Carlo run kept with the case: {run.draws:,} "
                       f"draws, seed {run.seed}; statistics in the case's units; the Key "
                       "column is what OTM reads back")
    writer.header(summary_ws, ["Run", "Value", "Key"], [38, 70, 20])
    row = header_row + 1
    for label, key in _SUMMARY:
        writer.text(summary_ws, row, 1, label)
        if key == "inputs_sha256":
            writer.text(summary_ws, row, 2, run.inputs)
        elif key == "keys":
            writer.text(summary_ws, row, 2, ", ".join(run.keys))
        elif key == "no_solution_share":
            writer.number(summary_ws, row, 2, run.no_solution_share, "0.0%")
        else:
            writer.number(summary_ws, row, 2, getattr(run, key), "0")
        writer.text(summary_ws, row, 3, key)
        row += 1
    row += 1
    heads = [_CLUSTER_HEAD, "Probability", "Draws"]
    for _, label, quantity, _ in STATISTIC_ROWS:
        unit = _stat_unit(quantity, system)
        heads += [f"{label} median ({unit})", f"{label} 5 %", f"{label} 95 %"]
    for j, head in enumerate(heads, 1):
        writer.text(summary_ws, row, j, head).font = Font(bold=True)
    for k, cluster in enumerate(run.clusters, 1):
        r = row + k
        writer.number(summary_ws, r, 1, k, "0")
        writer.number(summary_ws, r, 2, cluster.probability, "0.0%")
        writer.number(summary_ws, r, 3, cluster.draws, "0")
        column = 4
        for name, _, quantity, decimals in STATISTIC_ROWS:
            p = cluster.percentiles[name]
            for value in (p.median, p.p05, p.p95):
                fmt = "0." + "0" * (decimals + 1)
                writer.number(summary_ws, r, column, system.from_si(value, quantity), fmt)
                column += 1

    writer.title_block(solutions_ws, "Every solution of every draw of the Monte Carlo run: "
                       "the draw, its cluster (as on the Monte Carlo sheet) and its roll "
                       "number")
    writer.header(solutions_ws, ["Draw", "Cluster", "Roll number (roll #)"], [10, 10, 22])
    # Written plain, without a style per cell: a 10,000-draw run has some
    # 14,000 rows, and styling each cell would triple the save time. The numbers
    # are the .otm record's (roll numbers to 1e-6 roll), exact as written.
    solutions = run_to_dict(run)["solutions"]
    cell = solutions_ws.cell
    for row, (draw, cluster_index, roll) in enumerate(zip(
            solutions["draw"], solutions["cluster"], solutions["roll_number"], strict=True),
            start=header_row + 1):
        cell(row=row, column=1, value=draw + 1)
        cell(row=row, column=2, value=cluster_index + 1)
        cell(row=row, column=3, value=roll)


def _value(row: Sequence[Any], column: int) -> object:
    return row[column].value if column < len(row) else None


def _number(value: object, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise RecordError(f"{where}: {value!r} is not a number")
    return float(value)


def _whole(value: object, where: str) -> int:
    number = _number(value, where)
    if number != round(number):
        raise RecordError(f"{where}: {value!r} is not a whole number")
    return int(number)


def _share_of(value: object, draws: int) -> object:
    """A share of the draws as the run holds it: the ratio of whole draws (k / draws)
    that the 16 significant digits of the cell stand for, exactly."""
    if draws > 0 and isinstance(value, float) and math.isfinite(value):
        count = round(value * draws)
        if abs(value - count / draws) <= 1e-12:
            return count / draws
    return value


def read_run_sheets(summary: Sequence[Sequence[Any]], solutions: Sequence[Sequence[Any]] | None,
                    header_row: int, system: UnitSystem, units: str) -> UncertaintyResult:
    """The run the two sheets' rows hold (cells with a ``value``; the data
    below row ``header_row``); RecordError names the sheet and the cell of the
    first thing that is wrong."""
    data: dict[str, Any] = {}
    clusters: list[dict[str, Any]] = []
    head = None
    for i, row in enumerate(summary):
        if i < header_row:
            continue
        key, value = _value(row, 2), _value(row, 1)
        first = _value(row, 0)
        if head is None and isinstance(first, str) and first.strip() == _CLUSTER_HEAD:
            head = i
            continue
        if head is None:
            if isinstance(key, str) and key.strip() in {k for _, k in _SUMMARY}:
                data[key.strip()] = value
            continue
        if first is None:
            break
        where = f"{SHEET_RUN}!{{}}{i + 1}"
        entry: dict[str, Any] = {
            "probability": _number(value, where.format("B")),
            "draws": _whole(_value(row, 2), where.format("C")),
        }
        column = 3
        for name, _, quantity, _ in STATISTIC_ROWS:
            entry[name] = {}
            for part in _STAT_PARTS:
                cell = _value(row, column)
                letter = get_column_letter(column + 1)
                entry[name][part] = None if cell is None else system.to_si(
                    _number(cell, where.format(letter)), quantity)
                column += 1
        clusters.append(entry)
    if head is None:
        raise RecordError(f"{SHEET_RUN}: no row headed {_CLUSTER_HEAD!r}")
    for label, key in _SUMMARY:
        if key not in data:
            raise RecordError(f"{SHEET_RUN}: no {label.lower()} (key {key})")
    keys = data["keys"]
    data["keys"] = [k.strip() for k in keys.split(",") if k.strip()] \
        if isinstance(keys, str) else []
    for key in ("draws", "seed", "replaced"):
        data[key] = _whole(data[key], f"{SHEET_RUN}: {key}")
    data["no_solution_share"] = _share_of(data["no_solution_share"], data["draws"])
    for entry in clusters:
        entry["probability"] = _share_of(entry["probability"], data["draws"])
    data["clusters"] = clusters
    draws, cluster_numbers, rolls = [], [], []
    for i, row in enumerate(solutions or ()):
        if i < header_row:
            continue
        cells = [_value(row, j) for j in range(3)]
        if all(c is None for c in cells):
            continue
        where = f"{SHEET_RUN_SOLUTIONS}!{{}}{i + 1}"
        draws.append(_whole(cells[0], where.format("A")) - 1)
        cluster_numbers.append(_whole(cells[1], where.format("B")) - 1)
        rolls.append(_number(cells[2], where.format("C")))
    data["solutions"] = {"draw": draws, "cluster": cluster_numbers, "roll_number": rolls}
    try:
        return run_from_dict(data, units)
    except RecordError as exc:
        raise RecordError(f"{SHEET_RUN}: {exc}") from None
