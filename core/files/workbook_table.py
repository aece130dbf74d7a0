"""Reading a sheet laid out like Table 1: its header row found by its column
names (Δs or distance, x, y or lateral, roll or θ, yaw or ψ, an optional μ) in
the first :data:`~otm.core.files.workbook_layout.HEADER_SCAN_ROWS` rows, the
units its headers (or a row under them) give, and the template rows under it:
hidden rows skipped, reading stopped at a Σ, total or sum row, a cumulative
distance beside Δs left unread, and notes on mixed units and numbers that look
like another quantity.
"""

from __future__ import annotations

import itertools
import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Final, Literal

from openpyxl.utils import get_column_letter

from ..model.case import PATH_INPUTS, Problem
from ..model.units import Quantity, UnitSystem
from .workbook_cells import (
    _ALL_UNITS,
    _UNIT_NAMES_SHOWN,
    _norm,
    _number,
    _quote,
    _split_header,
    _unit_factor,
    _unit_text,
)
from .workbook_layout import HEADER_SCAN_ROWS, MAX_ROWS
from .workbook_open import _EMPTY, _Cell

_TOTAL_TEXT = re.compile(r"(σ|∑|sum|sums|total|totals)\b")


# -- what a header's words name --------------------------------------------------------

Field = Literal["ds", "x", "y", "roll", "yaw", "drag_factor"]
_FIELD_QUANTITY: dict[str, Quantity] = {"ds": "length", "x": "length", "y": "length",
                                        "roll": "roll", "yaw": "angle", "drag_factor": "none"}
_FIELD_NAMES = {"ds": "Δs", "x": "x", "y": "y", "roll": "roll", "yaw": "yaw",
                "drag_factor": "μ"}
_OPTIONAL: Final = ("drag_factor",)
"""Template columns a sheet may leave out, and whose cells may be blank (the
interval's drag factor: blank is the case's)."""
_FIELD_WORDS: dict[str, Field] = {
    "δs": "ds", "ds": "ds", "distance": "ds", "delta s": "ds", "deltas": "ds", "arc": "ds",
    "δ s": "ds",
    "segment": "ds", "x": "x", "longitudinal": "x", "y": "y", "lateral": "y", "θ": "roll",
    "roll": "roll", "theta": "roll", "ψ": "yaw", "yaw": "yaw", "psi": "yaw", "heading": "yaw",
    "μ": "drag_factor", "mu": "drag_factor", "drag factor": "drag_factor",
    "drag_factor": "drag_factor", "drag": "drag_factor", "μ drag": "drag_factor",
    "drag factor μ": "drag_factor", "deceleration factor": "drag_factor"}
_DERIVED_WORDS = {"#", "no", "point", "pt", "template", "t", "time", "δt", "dt", "delta t",
                  "ṡ", "speed", "velocity", "v", "α", "alpha", "path angle", "κ", "kappa",
                  "rate", "rates", "model", "note", "notes", "comment", "comments", "remarks"}
_DERIVED_TOKENS = {"rate", "speed", "velocity", "time", "model", "δt", "dt", "α", "alpha",
                   "ṡ", "κ"}


def _classify(name: str) -> Field | Literal["derived"] | None:
    """Which template input a header names, "derived" for Table 1's other columns."""
    if name in _FIELD_WORDS:
        return _FIELD_WORDS[name]
    if name in _DERIVED_WORDS or "/dt" in name or "/ dt" in name:
        return "derived"
    tokens = [t for t in re.split(r"[\s_,;/]+", name) if t]
    if any(t in _DERIVED_TOKENS or (t.startswith("d") and "/" in t) for t in tokens):
        return "derived"
    fields = {_FIELD_WORDS[t] for t in tokens if t in _FIELD_WORDS}
    if len(fields) == 1:
        return fields.pop()
    return None


@dataclass
class _Table:
    """The templates of one sheet as read: values in the header's units."""

    sheet: str
    header_row: int
    lead: Literal["ds", "x"]
    columns: dict[str, int]
    units: dict[str, tuple[str, float, bool]]  # field -> (label, SI per unit, assumed)
    rows: list[tuple[int, dict[str, float]]] = field(default_factory=list)
    problems: list[Problem] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    covered: set[tuple[int, str]] = field(default_factory=set)
    sums: dict[str, tuple[float, float, int]] = field(default_factory=dict)
    """field -> (sum, sum of magnitudes, count) of the values read so far."""

    def add(self, name: str, value: float) -> None:
        """Count ``value`` into its column's sums."""
        total, scale, count = self.sums.get(name, (0.0, 0.0, 0))
        self.sums[name] = (total + value, scale + abs(value), count + 1)

    def cell(self, index: int, name: str) -> str:
        """``Sheet!C7`` of template ``index``'s ``name`` column."""
        number = self.rows[index][0]
        column = self.columns.get(name)
        letter = get_column_letter(column + 1) if column is not None else "A"
        return f"{self.sheet}!{letter}{number}"

    def described(self) -> str:
        parts = []
        for name in (self.lead, "y", "roll", "yaw"):
            if name in self.units:
                label, _, assumed = self.units[name]
                parts.append(f"{_FIELD_NAMES[name]} ({label}{', assumed' if assumed else ''})")
        return ", ".join(parts)


# -- the header row --------------------------------------------------------------------


def _header_fields(row: Sequence[_Cell]) -> dict[int, tuple[str, str | None, Any]]:
    """Column index -> (name, unit, what it is) for the text cells of a row."""
    found: dict[int, tuple[str, str | None, Any]] = {}
    for j, cell in enumerate(row):
        if isinstance(cell.value, str) and cell.value.strip():
            name, unit = _split_header(cell.value)
            found[j] = (name, unit, _classify(name))
    return found


def _find_header(rows: Sequence[Sequence[_Cell]]) -> int | None:
    """The index of the first row that names at least three of Δs/x, y, roll, yaw."""
    for i, row in enumerate(rows[:HEADER_SCAN_ROWS]):
        kinds = {what for _, _, what in _header_fields(row).values()}
        kinds = {"lead" if k in ("ds", "x") else k for k in kinds}
        if len(kinds & {"lead", "y", "roll", "yaw"}) >= 3:
            return i
    return None


def _no_header_message() -> str:
    return (f"no header row with Δs (or x), y, roll and yaw columns in the first "
            f"{HEADER_SCAN_ROWS} rows")


def _is_weak(name: str) -> bool:
    """Whether a Δs header only says "distance" (or arc, segment): maybe cumulative."""
    tokens = set(re.split(r"[\s_,;/]+", name)) | {name}
    return not tokens & {"δs", "ds", "delta s", "deltas", "δ s"}


def _units_row(row: Sequence[_Cell], columns: dict[str, int]) -> bool:
    """Whether ``row`` gives the units of the header row above it (the paper's
    two-row header): a unit in some template column, and no number in any."""
    cells = [row[j] if j < len(row) else _EMPTY for j in columns.values()]
    if any(isinstance(c.value, (int, float)) and not isinstance(c.value, bool)
           for c in cells):
        return False
    return any(_unit_text(c) is not None and _norm(_unit_text(c) or "") in _ALL_UNITS
               for c in cells)


# -- the rows under it -----------------------------------------------------------------


def _read_table(sheet: str, rows: Sequence[Sequence[_Cell]], header: int,
                system: UnitSystem, prefer: str | None = None,
                required: str | None = None, hidden: frozenset[int] = frozenset()) -> _Table:
    """The templates under the header row ``header`` (an index into ``rows``).

    ``system`` gives the units of headers without one. The templates give Δs
    and y or x and y: as ``required`` says (a case's path_input), else as
    ``prefer`` says if the sheet has that column, else Δs if there is one.
    A row of units right under the header (the paper's two-row header) gives
    the units the header row does not. Rows in ``hidden`` (sheet row numbers)
    are skipped with a note, and so is a row that holds the sums of the rows
    above it, where reading stops.
    """
    heads = _header_fields(rows[header])
    problems: list[Problem] = []
    notes: list[str] = []
    chosen: dict[str, int] = {}
    units: dict[str, tuple[str, float, bool]] = {}
    number = header + 1
    candidates = [(j, name, what) for j, (name, _, what) in heads.items()
                  if what is not None and what != "derived"]
    # An explicit Δs column wins over one that only says "distance" (often cumulative).
    candidates.sort(key=lambda c: (c[2] == "ds" and _is_weak(c[1]), c[0]))
    below = rows[header + 1] if header + 1 < len(rows) else []
    two_rows = _units_row(below, {what: j for j, _, what in candidates})
    for j, name, what in candidates:
        where = f"{sheet}!{get_column_letter(j + 1)}{number}"
        if what in chosen:
            first = f"{sheet}!{get_column_letter(chosen[what] + 1)}{number}"
            if what == "ds" and _is_weak(name):
                notes.append(f"{where}: {_quote(heads[j][0])} is not read: the Δs column "
                             f"({first}) gives the distance from template to template")
            else:
                notes.append(f"{where}: a second {_FIELD_NAMES[what]} column; the first "
                             f"({first}) is read")
            continue
        unit = heads[j][1]
        if (unit is None or not unit.strip()) and two_rows and j < len(below):
            unit = _unit_text(below[j])
            where = f"{sheet}!{get_column_letter(j + 1)}{number + 1}"
        quantity = _FIELD_QUANTITY[what]
        if unit is None or not unit.strip():
            if quantity == "none":
                units[what] = ("", 1.0, False)
            elif quantity == "length":
                units[what] = (system.label("length"), system.factor("length"), True)
            else:
                label = "roll #" if quantity == "roll" else "deg"
                units[what] = (label, system.factor(quantity), True)
        else:
            factor = _unit_factor(quantity, unit)
            if factor is None:
                problems.append(Problem(where, f"the unit {_quote(unit)} is not one of "
                                        f"{_UNIT_NAMES_SHOWN[quantity]}"))
                factor = system.factor(quantity)
            units[what] = (unit.strip(), factor, False)
        chosen[what] = j
    head_where = f"{sheet}!A{number}"
    lead: Literal["ds", "x"]
    if required in PATH_INPUTS:
        lead = "x" if required == "xy" else "ds"
        if lead not in chosen:
            problems.append(Problem(head_where, f"the header row has no {_FIELD_NAMES[lead]} "
                                    f"column, but the case gives {_FIELD_NAMES[lead]} and y "
                                    f"(path_input {required})"))
    elif prefer == "xy" and "x" in chosen:
        lead = "x"
    elif "ds" in chosen:
        lead = "ds"
        if "x" in chosen and prefer != "ds_y":
            notes.append(f"{head_where}: both Δs and x columns; Δs and y are read "
                         "(Table 1's form), x is ignored")
    elif "x" in chosen:
        lead = "x"
    else:
        lead = "ds"
        problems.append(Problem(head_where, "the header row has no Δs (or x) column"))
    for name in ("y", "roll", "yaw"):
        if name not in chosen:
            problems.append(Problem(head_where, f"the header row has no {_FIELD_NAMES[name]} "
                                    "column"))
    columns = {k: v for k, v in chosen.items() if k in (lead, "y", "roll", "yaw", *_OPTIONAL)}
    missing = [k for k in (lead, "y", "roll", "yaw") if k not in columns]
    table = _Table(sheet, number, lead, columns,
                   {k: v for k, v in units.items() if k in columns}, problems=problems,
                   notes=notes)
    if two_rows:
        notes.append(f"{sheet}!A{number + 1}: the row under the header gives the units")
    skipped: list[int] = []
    for i in range(header + (2 if two_rows else 1), len(rows)):
        row = rows[i]
        if _is_total(row, columns):
            break
        cells = {name: row[j] if j < len(row) else _EMPTY for name, j in columns.items()}
        if all(c.blank for c in cells.values()):
            continue
        if i + 1 in hidden:
            skipped.append(i + 1)
            continue
        if _is_sum_row({k: c for k, c in cells.items() if k not in _OPTIONAL}, table):
            notes.append(f"{sheet}!A{i + 1}: row {i + 1} holds the sums of the columns above "
                         "it (a total row): it is not a template, and reading stops there")
            break
        index = len(table.rows)
        if index == MAX_ROWS:
            problems.append(Problem(f"{sheet}!A{i + 1}", f"more than {MAX_ROWS:,} templates; "
                                    "a case has far fewer. Is this the right workbook?"))
            break
        values: dict[str, float] = {}
        table.rows.append((i + 1, values))
        table.covered.update((index, name) for name in missing)
        for name, cell in cells.items():
            where = table.cell(index, name)
            got = _number(cell, where)
            if isinstance(got, Problem):
                problems.append(Problem(got.where, got.message, index, name))
                table.covered.add((index, name))
            elif got is not None:
                values[name] = got
                if name not in _OPTIONAL:
                    table.add(name, got)
            elif name in _OPTIONAL:
                continue
            elif name == "ds" and index == 0:
                values[name] = 0.0
                table.add(name, 0.0)
            else:
                problems.append(Problem(where, f"is empty; template {index} needs "
                                        f"{_FIELD_NAMES[lead]}, y, roll and yaw", index, name))
                table.covered.add((index, name))
    if skipped:
        shown = ", ".join(map(str, skipped[:20])) + (", …" if len(skipped) > 20 else "")
        notes.append(f"{sheet}: hidden row{'s' if len(skipped) > 1 else ''} {shown} "
                     f"{'are' if len(skipped) > 1 else 'is'} skipped (a superseded template?); "
                     "unhide a row to read it")
    if not table.rows and columns:
        problems.append(Problem(f"{sheet}!A{number + 1}", "no template rows under the header"))
    _mixed_units(table)
    _plausibility(table)
    return table


def _is_total(row: Sequence[_Cell], columns: dict[str, int]) -> bool:
    """Whether a row is Table 1's Σ row (or a total or sum row): the first cell that
    holds anything says so, all of it ("Total", "Σ") or at its start ("Totals of the
    roll") while the row lacks a y, roll or yaw."""
    first = next((c for c in row if not c.blank), None)
    if first is None or not isinstance(first.value, str):
        return False
    label = _norm(first.value)
    if _TOTAL_TEXT.match(label) is None:
        return False
    if _TOTAL_TEXT.fullmatch(label) is not None:
        return True
    return any(j >= len(row) or row[j].blank for name, j in columns.items()
               if name in ("y", "roll", "yaw"))


def _is_sum_row(cells: dict[str, _Cell], table: _Table) -> bool:
    """Whether a row's numbers are the sums of each column over the templates above:
    a total row without a label (=SUM() filled across every column)."""
    if len(table.rows) < 2 or len(cells) < 4:
        return False
    nonzero = 0
    for name, cell in cells.items():
        value = _number(cell, "")
        total, scale, count = table.sums.get(name, (0.0, 0.0, 0))
        if not isinstance(value, float) or count != len(table.rows):
            return False
        # Formulas sum exactly; a typed total may be rounded (to 0.5 %).
        if abs(value - total) > 1e-6 * scale + 0.005 * abs(total):
            return False
        nonzero += total != 0.0
    return nonzero >= 2


def _mixed_units(table: _Table) -> None:
    """A note where the length columns disagree: one with a unit, one without, or two
    different units."""
    lengths = [name for name in (table.lead, "y") if name in table.units]
    if len(lengths) < 2:
        return
    (label_a, factor_a, assumed_a), (label_b, factor_b, assumed_b) = (
        table.units[n] for n in lengths)
    where = f"{table.sheet}!A{table.header_row}"
    if assumed_a != assumed_b:
        given, bare = (lengths[0], lengths[1]) if assumed_b else (lengths[1], lengths[0])
        label_given = table.units[given][0]
        table.notes.append(f"{where}: mixed units: {_FIELD_NAMES[given]} is in {label_given} "
                           f"but {_FIELD_NAMES[bare]} has no unit and is read in "
                           f"{table.units[bare][0]} (the case's units); if it is in "
                           f"{label_given}, write \"({label_given})\" in its header")
    elif not assumed_a and factor_a != factor_b:
        table.notes.append(f"{where}: mixed units: {_FIELD_NAMES[lengths[0]]} is in {label_a} "
                           f"but {_FIELD_NAMES[lengths[1]]} in {label_b}; check the headers")


def _plausibility(table: _Table) -> None:
    """Notes on numbers that look like another quantity than the header says."""
    roll = [v["roll"] for _, v in table.rows if "roll" in v]
    if roll and table.units.get("roll", ("", 0.0, False))[2] and max(map(abs, roll)) > 20:
        table.notes.append(f"{table.sheet}: the roll column has no unit and reaches "
                           f"{max(map(abs, roll)):g}; it is read in roll numbers (1 = 360°). If "
                           "it is in degrees, write \"(deg)\" in its header")
    ds = [v["ds"] for _, v in table.rows if "ds" in v]
    if table.lead == "ds" and len(ds) >= 6 and all(
            b > a for a, b in itertools.pairwise(ds[1:])):
        table.notes.append(f"{table.sheet}: Δs grows from row to row; Δs is the distance "
                           "from the previous template, not from the trip. Check the column")

