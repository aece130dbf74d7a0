"""Reading workbooks: OTM's own (the Case sheet by its keys, the Templates sheet)
and a colleague's sheet laid out like Table 1, found by its header's words, with
the units its headers (or a row under them) give; what is skipped or assumed is
said in a note, and every cell that cannot be read is a problem naming its cell.
"""

from __future__ import annotations

import dataclasses
import datetime as dt
import difflib
import itertools
import json
import math
import os
import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Final, Literal

from openpyxl.utils import column_index_from_string, get_column_letter

from ..model.case import (
    PATH_INPUTS,
    Case,
    CaseError,
    Occupant,
    Problem,
    Rest,
    Slide,
    Template,
    Vehicle,
    validate,
)
from ..model.case_dict import FORMAT, VERSION
from ..model.edit import with_path_input
from ..model.units import FOOT, UNIT_NAMES, Quantity, UnitSystem, unit_system
from ..model.vehicle import trip_speed
from .case_json import UnsolvableCaseError, case_from_dict
from .document import CaseDocument
from .occupant_json import MAX_OCCUPANTS
from .saved_run import RecordError
from .workbook_layout import (
    _KNOWN_KEYS,
    _SECTIONS,
    HEADER_ROW,
    HEADER_SCAN_ROWS,
    MAX_ROWS,
    SHEET_CASE,
    SHEET_TEMPLATES,
    _known_key,
    _param,
    occupant_key,
)
from .workbook_open import _EMPTY, _Book, _Cell, _open
from .workbook_run import (
    MAX_SOLUTION_ROWS,
    SHEET_RUN,
    SHEET_RUN_SOLUTIONS,
    read_run_sheets,
)

_NUMBER_TEXT = re.compile(r"[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?")
_TOTAL_TEXT = re.compile(r"(σ|∑|sum|sums|total|totals)\b")


# -- reading: cells --------------------------------------------------------------------


def _quote(value: object) -> str:
    """A cell's value as a message shows it: "abc", 12.5, TRUE, 2024-01-31."""
    if isinstance(value, str):
        text = json.dumps(value, ensure_ascii=False)
    elif isinstance(value, bool):
        text = "TRUE" if value else "FALSE"
    elif isinstance(value, (dt.date, dt.time)):
        text = value.isoformat()
    else:
        text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


def _no_saved_value(cell: _Cell) -> str:
    return (f"holds the formula ={cell.formula} but no saved result; open the workbook in "
            "Excel or LibreOffice and save it (so the result is stored), or type the number")


def _number(cell: _Cell, where: str) -> float | Problem | None:
    """A cell's number, None if blank, or the Problem with it."""
    if cell.formula is not None and cell.value is None:
        return Problem(where, _no_saved_value(cell))
    value = cell.value
    if cell.blank:
        return None
    if cell.error:
        return Problem(where, f"{_quote(value)} is an Excel error, not a number")
    if isinstance(value, bool):
        return Problem(where, f"{_quote(value)} is not a number")
    if isinstance(value, (int, float)):
        try:
            number = float(value)
        except OverflowError:
            number = math.inf
        if not math.isfinite(number):
            return Problem(where, f"{_quote(value)} is not a finite number")
        return number
    if isinstance(value, str):
        text = value.strip().replace("\u2212", "-")
        if _NUMBER_TEXT.fullmatch(text):
            return float(text)
        return Problem(where, f"{_quote(value)} is not a number")
    if isinstance(value, (dt.date, dt.time, dt.timedelta)):
        return Problem(where, f"{_quote(value)} is a date or a time, not a number")
    return Problem(where, f"{_quote(value)} is not a number")


def _norm(text: str) -> str:
    """Header text compared: lower case, single spaces, no trailing colon or dot;
    the increment sign ∆ (U+2206, what many keyboards and fonts give) is Δ."""
    return " ".join(text.replace("\u2206", "Δ").lower().split()).strip(" :.,;")


# -- reading: units in headers ---------------------------------------------------------

_LENGTH_UNITS = {"ft": FOOT, "feet": FOOT, "foot": FOOT, "'": FOOT, "m": 1.0, "meter": 1.0,
                 "meters": 1.0, "metre": 1.0, "metres": 1.0, "cm": 0.01, "mm": 0.001,
                 "in": 0.0254, "inch": 0.0254, "inches": 0.0254}
_ANGLE_UNITS = {"deg": math.pi / 180.0, "degree": math.pi / 180.0, "degrees": math.pi / 180.0,
                "°": math.pi / 180.0, "rad": 1.0, "radian": 1.0, "radians": 1.0}
_ROLL_UNITS = {"roll #": 2.0 * math.pi, "roll#": 2.0 * math.pi, "rolls": 2.0 * math.pi,
               "roll": 2.0 * math.pi, "roll number": 2.0 * math.pi,
               "roll numbers": 2.0 * math.pi, "rev": 2.0 * math.pi, "revs": 2.0 * math.pi,
               "revolutions": 2.0 * math.pi, "turns": 2.0 * math.pi, **_ANGLE_UNITS}
_SPEED_UNITS = {"ft/s": FOOT, "fps": FOOT, "m/s": 1.0}
_RATE_UNITS = {"deg/s": math.pi / 180.0, "°/s": math.pi / 180.0, "rad/s": 1.0}
_UNITS_OF: dict[str, dict[str, float]] = {
    "length": _LENGTH_UNITS, "roll": _ROLL_UNITS, "angle": _ANGLE_UNITS,
    "speed": _SPEED_UNITS, "rate": _RATE_UNITS, "none": {"-": 1.0, "–": 1.0, "g": 1.0}}
_ALL_UNITS = {u for table in _UNITS_OF.values() for u in table}
_UNIT_NAMES_SHOWN = {"length": "ft, m, cm, mm or in", "roll": "roll #, rolls, deg or rad",
                     "angle": "deg or rad", "speed": "ft/s or m/s", "rate": "deg/s or rad/s",
                     "none": "none (a drag factor is a number, or in g)"}


def _unit_factor(quantity: Quantity, unit: str) -> float | None:
    """SI per unit for a header's or a Case row's unit text, None if not one of ``quantity``."""
    return _UNITS_OF.get(quantity, {}).get(_norm(unit).replace("°s", "°/s"))


def _split_header(text: str) -> tuple[str, str | None]:
    """A header's name and unit: ``"Δs (ft)"`` -> (``"δs"``, ``"ft"``)."""
    raw = " ".join(text.split())
    found = re.fullmatch(r"(.*?)\s*[(\[]\s*([^)\]]*?)\s*[)\]]\s*", raw)
    if found and found.group(1):
        return _norm(found.group(1)), found.group(2)
    parts = raw.rsplit(None, 1)
    if len(parts) == 2 and _norm(parts[1]) in _ALL_UNITS:
        return _norm(parts[0]), parts[1]
    parts = raw.rsplit(",", 1)
    if len(parts) == 2 and _norm(parts[1]) in _ALL_UNITS:
        return _norm(parts[0]), parts[1].strip()
    return _norm(raw), None


# -- reading: the template table -------------------------------------------------------

Field = Literal["ds", "x", "y", "roll", "yaw", "drag_factor"]
_FIELD_QUANTITY: dict[str, Quantity] = {"ds": "length", "x": "length", "y": "length",
                                        "roll": "roll", "yaw": "angle", "drag_factor": "none"}
_FIELD_NAMES = {"ds": "Δs", "x": "x", "y": "y", "roll": "roll", "yaw": "yaw",
                "drag_factor": "μ"}
_OPTIONAL: Final = ("drag_factor",)
"""Template columns a sheet may leave out, and whose cells may be blank (the
interval's drag factor: blank is the case's)."""
_WEAK_WORDS = {"distance", "arc", "segment"}
"""Names that may mean Δs, or a cumulative distance: a column named Δs wins over them."""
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


def _is_weak(name: str) -> bool:
    """Whether a Δs header only says "distance" (or arc, segment): maybe cumulative."""
    tokens = set(re.split(r"[\s_,;/]+", name)) | {name}
    return not tokens & {"δs", "ds", "delta s", "deltas", "δ s"}


def _unit_text(cell: _Cell) -> str | None:
    """The unit a cell of a units row gives ("(ft)", "[m]", "deg"), or None."""
    if not isinstance(cell.value, str) or not cell.value.strip():
        return None
    found = re.fullmatch(r"\s*[(\[]?\s*([^()\[\]]*?)\s*[)\]]?\s*", cell.value)
    return found.group(1) if found and found.group(1) else None


def _units_row(row: Sequence[_Cell], columns: dict[str, int]) -> bool:
    """Whether ``row`` gives the units of the header row above it (the paper's
    two-row header): a unit in some template column, and no number in any."""
    cells = [row[j] if j < len(row) else _EMPTY for j in columns.values()]
    if any(isinstance(c.value, (int, float)) and not isinstance(c.value, bool)
           for c in cells):
        return False
    return any(_unit_text(c) is not None and _norm(_unit_text(c) or "") in _ALL_UNITS
               for c in cells)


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


# -- reading: the Case sheet -----------------------------------------------------------


@dataclass
class _Params:
    """The Case sheet as the parsed JSON of a .otm file, and where each key came from."""

    found: bool = False
    data: dict[str, Any] = field(default_factory=dict)
    cells: dict[str, str] = field(default_factory=dict)
    problems: list[Problem] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    covered: set[str] = field(default_factory=set)


def _read_params(sheet: str, rows: Sequence[Sequence[_Cell]]) -> _Params:
    params = _Params()
    header = None
    for i, row in enumerate(rows[:HEADER_SCAN_ROWS]):
        names = [_norm(c.value) if isinstance(c.value, str) else "" for c in row]
        if "key" in names and "value" in names:
            header = i
            key_col, value_col = names.index("key"), names.index("value")
            unit_col = names.index("unit") if "unit" in names else None
            break
    if header is None:
        params.problems.append(Problem(f"{sheet}!A1", "no header row with Key and Value "
                                       f"columns in the first {HEADER_SCAN_ROWS} rows"))
        return params
    params.found = True
    raw: dict[str, tuple[_Cell, str, str]] = {}
    typo: dict[str, str] = {}
    for i in range(header + 1, len(rows)):
        row = rows[i]
        key_cell = row[key_col] if key_col < len(row) else _EMPTY
        if not isinstance(key_cell.value, str) or not key_cell.value.strip():
            continue
        key = key_cell.value.strip().lower()
        where = f"{sheet}!{get_column_letter(value_col + 1)}{i + 1}"
        if key in raw:
            params.problems.append(Problem(where, f"{key}: given twice (also in "
                                           f"{params.cells[key]})"))
            continue
        unit_cell = row[unit_col] if unit_col is not None and unit_col < len(row) else _EMPTY
        unit = unit_cell.value.strip() if isinstance(unit_cell.value, str) else ""
        if not _known_key(key):
            key_where = f"{sheet}!{get_column_letter(key_col + 1)}{i + 1}"
            typo[key] = key_where
        raw[key] = (row[value_col] if value_col < len(row) else _EMPTY, where, unit)
        params.cells[key] = where
    for key, key_where in typo.items():
        close = difflib.get_close_matches(key, _KNOWN_KEYS, n=1, cutoff=0.75)
        if not close:
            continue  # reported by the case reader: unknown field, ignored
        if close[0] in raw:
            params.notes.append(f"{key_where}: {_quote(key)} is not a key OTM knows (the "
                                f"closest, {close[0]}, is in {params.cells[close[0]]}); "
                                "its row is ignored")
        else:
            params.problems.append(Problem(key_where, f"{_quote(key)} is not a key OTM knows; "
                                           f"is it {close[0]}? Correct the key (else "
                                           f"{close[0]} is missing or takes its default)"))
            params.covered.add(close[0])
        del raw[key]
    units = raw["units"][0].value if "units" in raw else None
    units = units.strip().lower() if isinstance(units, str) else units
    system = unit_system(units if units in UNIT_NAMES else "us")
    values: dict[str, object] = {"format": FORMAT, "version": VERSION}
    for key, (cell, where, unit) in raw.items():
        got = _param_value(key, cell, where, unit, system, params)
        if got is not _OMIT:
            values[key] = got
    data = params.data
    for key, value in values.items():
        index, inner = occupant_key(key)
        if index is not None:
            _occupant_value(data, index, inner, value, params.cells[key], params)
            continue
        section, _, rest = key.partition(".")
        if key == "uncertainty":
            data["uncertainty"] = {**(value if isinstance(value, dict) else {}),
                                   **data.get("uncertainty", {})}
            if not isinstance(value, dict):
                params.problems.append(Problem(params.cells[key], "uncertainty: must be a "
                                               "JSON object {...}"))
        elif section == "uncertainty" and rest:
            data.setdefault("uncertainty", {})[rest] = value
        elif key == "templates":
            params.notes.append(f"{params.cells[key]}: templates: ignored; the templates are "
                                f"on the {SHEET_TEMPLATES} sheet")
        elif section in _SECTIONS and rest:
            data.setdefault(section, {})[rest] = value
        else:
            data[key] = value
    return params


def _occupant_value(data: dict[str, Any], index: int, key: str, value: object, where: str,
                    params: _Params) -> None:
    """Put the Case sheet's value of ``occupants[index].key`` into the file's data."""
    if index >= MAX_OCCUPANTS:
        params.problems.append(Problem(where, f"occupants[{index}]: a case may hold at most "
                                       f"{MAX_OCCUPANTS} occupants (numbered from 0)"))
        return
    entries = data.setdefault("occupants", [])
    while len(entries) <= index:
        entries.append({})
    section, _, rest = key.partition(".")
    if section == "uncertainty":
        entries[index].setdefault("uncertainty", {})[rest] = value
    elif rest:
        entries[index].setdefault(section, {})[rest] = value
    else:
        entries[index][key] = value


class _Omit:
    """No value: the row is blank or could not be read (a problem says which)."""


_OMIT = _Omit()


def _param_value(key: str, cell: _Cell, where: str, unit: str, system: UnitSystem,
                 params: _Params) -> object:
    """A Case row's value as a .otm file would hold it, in the case's units."""
    if cell.formula is not None and cell.value is None:
        params.problems.append(Problem(where, f"{key}: {_no_saved_value(cell)}"))
        params.covered.add(key)
        return _OMIT
    if cell.blank:
        return _OMIT
    value = cell.value
    if cell.error:
        params.problems.append(Problem(where, f"{key}: {_quote(value)} is an Excel error"))
        params.covered.add(key)
        return _OMIT
    if isinstance(value, (dt.date, dt.time, dt.timedelta)):
        value = value.isoformat() if not isinstance(value, dt.timedelta) else str(value)
    spec = _param(key)
    if spec is None:
        return value
    if spec.kind == "number":
        if isinstance(value, str) and _NUMBER_TEXT.fullmatch(value.strip().replace("−", "-")):
            value = float(value.strip().replace("−", "-"))
        if unit and spec.quantity != "none" and _norm(unit) != _norm(
                system.label(spec.quantity)):
            factor = _unit_factor(spec.quantity, unit)
            if factor is None:
                params.problems.append(Problem(
                    where, f"{key}: the unit {_quote(unit)} is not one of "
                    f"{_UNIT_NAMES_SHOWN[spec.quantity]}; write the value in "
                    f"{system.label(spec.quantity)}, the case's units"))
                params.covered.add(key)
                return _OMIT
            if isinstance(value, (int, float)) and not isinstance(value, bool) and \
                    factor != system.factor(spec.quantity):
                value = value * factor / system.factor(spec.quantity)
        return value
    if spec.kind == "flag":
        if isinstance(value, str) and _norm(value) in ("true", "yes", "false", "no"):
            return _norm(value) in ("true", "yes")
        return value
    if spec.kind == "choice":
        return _norm(value) if isinstance(value, str) else value
    if spec.kind == "json":
        try:
            return json.loads(value) if isinstance(value, str) else value
        except json.JSONDecodeError as exc:
            params.problems.append(Problem(where, f"{key}: not valid JSON ({exc.msg}, "
                                           f"character {exc.pos + 1})"))
            params.covered.add(key)
            return _OMIT
    if isinstance(value, float) and value.is_integer():
        return str(int(value))
    return value if isinstance(value, str) else str(value)


# -- reading: public -------------------------------------------------------------------


def read_workbook(path: str | os.PathLike[str]) -> tuple[Case, list[str]]:
    """A case and notes about it from a workbook OTM wrote (or one laid out like it);
    :func:`read_workbook_document` also gives the Monte Carlo run it keeps."""
    document, notes = read_workbook_document(path)
    return document.case, notes


def read_workbook_document(path: str | os.PathLike[str]) -> tuple[CaseDocument, list[str]]:
    """The document (case and kept run) and notes about it from a workbook OTM
    wrote (or one laid out like it).

    The case parameters come from the Case sheet's Key and Value columns (in
    the case's units, or the unit its Unit column gives), the templates from
    the Templates sheet (read like :func:`read_templates`). Raises CaseError
    with every problem, each naming its sheet and cell; a workbook without a
    Case sheet is refused (its templates can be imported into an open case).
    """
    document, notes, _ = _read_workbook(path, editing=False)
    return document, notes


def read_workbook_for_editing(path: str | os.PathLike[str]
                              ) -> tuple[CaseDocument, list[str], list[Problem]]:
    """As :func:`read_workbook_document`, for a workbook to be fixed in the
    application: one whose cells can be read as a case but hold problems (a
    cell that is not a number or is empty, a value no rollover has) gives the
    case as far as the workbook gives it (NaN where a number is unusable) and
    its problems, each naming its sheet and cell, instead of raising.

    Raises CaseError only for a workbook that cannot be read as a case at all:
    missing, unreadable, with no Case sheet, no Key and Value header on it, or
    no Templates sheet with a header row.
    """
    return _read_workbook(path, editing=True)


def _read_workbook(path: str | os.PathLike[str], editing: bool
                   ) -> tuple[CaseDocument, list[str], list[Problem]]:
    source = str(path)
    book = _open(path)
    try:
        return _read_case_book(book, source, editing)
    finally:
        book.close()


def _read_case_book(book: _Book, source: str, editing: bool
                    ) -> tuple[CaseDocument, list[str], list[Problem]]:
    case_sheet = book.find(SHEET_CASE)
    if case_sheet is None:
        raise CaseError([_no_case_sheet(book)], source)
    params = _read_params(case_sheet, book.rows(case_sheet))
    data = params.data
    units = data.get("units")
    system = unit_system(units if units in UNIT_NAMES else "us")
    path_input = data.get("path_input")
    prefer = path_input if path_input in PATH_INPUTS else None
    table: _Table | None = None
    problems = list(params.problems)
    sheet = book.find(SHEET_TEMPLATES)
    if sheet is None:
        problems.append(Problem(SHEET_TEMPLATES, f"the sheet is missing; an OTM workbook has "
                                f"the sheets {SHEET_CASE} and {SHEET_TEMPLATES}"))
    else:
        rows = book.rows(sheet)
        header = _find_header(rows)
        if header is None:
            problems.append(Problem(f"{sheet}!A1", _no_header_message()))
        else:
            table = _read_table(sheet, rows, header, system, required=prefer,
                                hidden=frozenset(book.hidden_rows(sheet)))
            problems += table.problems
    data["templates"] = _file_templates(table, system) if table is not None else []
    if "path_input" not in data and table is not None:
        data["path_input"] = "xy" if table.lead == "x" else "ds_y"
    case: Case | None = None
    warns: list[str] = []
    if not params.found:
        raise CaseError(sorted(problems, key=_reading_order), source)
    try:
        case, warns = case_from_dict(data, source)
    except CaseError as exc:
        problems += [_at_cell(p, params, table) for p in exc.problems
                     if not _covered(p, params, table)]
        if editing and table is not None and isinstance(exc, UnsolvableCaseError):
            case, warns = exc.case, list(exc.notes)
    if case is None or (problems and not editing):
        raise CaseError(sorted(problems, key=_reading_order), source)
    notes = [_note_at_cell(w, params) for w in warns] + params.notes
    if table is not None:
        notes += table.notes
    run = None
    run_sheet = book.find(SHEET_RUN)
    if run_sheet is not None:
        solutions = book.find(SHEET_RUN_SOLUTIONS)
        try:
            run = read_run_sheets(book.rows(run_sheet), book.rows(
                solutions, MAX_SOLUTION_ROWS + HEADER_ROW, columns=3, formulas=False)
                if solutions else None,
                HEADER_ROW, system, case.units)
        except (RecordError, CaseError) as exc:
            detail = exc.describe() if isinstance(exc, CaseError) else str(exc)
            notes.append(f"{detail}; the saved Monte Carlo run is left out")
    return CaseDocument(case, run), notes, sorted(problems, key=_reading_order)


def _reading_order(p: Problem) -> tuple[int, int, int]:
    """Sort key: the Case sheet first, then Templates; row by row, column by column."""
    sheet, _, cell = p.where.partition("!")
    found = re.fullmatch(r"([A-Z]+)([0-9]+)", cell)
    if found is None:
        return (0 if sheet == SHEET_CASE else 1), 0, 0
    return ((0 if sheet == SHEET_CASE else 1), int(found.group(2)),
            column_index_from_string(found.group(1)))


def _file_templates(table: _Table, system: UnitSystem) -> list[dict[str, float]]:
    """The table's rows as a .otm file's templates: numbers in the case's units.

    A number passes unchanged where the header's unit is the case's, so the
    case read back is exactly the case written.
    """
    out = []
    for _, values in table.rows:
        row = {}
        for name, value in values.items():
            quantity = _FIELD_QUANTITY[name]
            factor = table.units[name][1]
            case_factor = system.factor(quantity)
            row[name] = value if factor == case_factor else value * factor / case_factor
        out.append(row)
    return out


def _covered(p: Problem, params: _Params, table: _Table | None) -> bool:
    """Whether a problem of the case reader repeats one this module reported."""
    if p.where in params.covered:
        return True
    if table is None:
        return p.where == "templates" or p.where.startswith("template ")
    return p.row is not None and p.field is not None and (p.row, p.field) in table.covered


def _at_cell(p: Problem, params: _Params, table: _Table | None) -> Problem:
    """A problem of the case reader, placed at its sheet and cell."""
    if table is not None and p.row is not None and 0 <= p.row < len(table.rows):
        return Problem(table.cell(p.row, p.field or table.lead), str(p), p.row, p.field)
    if p.where in params.cells:
        return Problem(params.cells[p.where], str(p), p.row,
                       p.where if p.row is None else p.field)
    if p.where == "templates" and table is not None:
        return Problem(f"{table.sheet}!A{table.header_row}", str(p))
    section = p.where.split(".")[0]
    for key, where in params.cells.items():
        if key.split(".")[0] == section and (section in _SECTIONS or
                                             section.startswith("occupants[")):
            return Problem(where, str(p), p.row, p.field)
    return Problem(SHEET_CASE, str(p), p.row, p.field)


def _note_at_cell(note: str, params: _Params) -> str:
    key = note.split(": ", 1)[0]
    return f"{params.cells[key]}: {note}" if key in params.cells else f"{SHEET_CASE}: {note}"


def _no_header_message() -> str:
    return (f"no header row with Δs (or x), y, roll and yaw columns in the first "
            f"{HEADER_SCAN_ROWS} rows")


def _no_case_sheet(book: _Book) -> Problem:
    for name in book.names:
        if _find_header(book.rows(name, HEADER_SCAN_ROWS, strict=False)) is not None:
            return Problem(SHEET_CASE, "the case parameters are missing: this workbook has "
                           f"no {SHEET_CASE} sheet, only templates (sheet {name}). Open a "
                           "case and use File › Import Excel, which takes the templates "
                           "only, or otm convert SHEET.xlsx --case BASE.otm -o NEW.otm")
    return Problem(SHEET_CASE, "the case parameters are missing: this workbook has no "
                   f"{SHEET_CASE} sheet and no sheet with templates (a header row naming Δs "
                   f"or x, y, roll and yaw); its sheets: {', '.join(book.names) or 'none'}")


def read_templates(path: str | os.PathLike[str], units: str = "us",
                   drag_factor: float = 0.5) -> tuple[tuple[Template, ...], str, list[str]]:
    """The templates of a sheet laid out like Table 1, for an open case.

    Returns the templates (SI and radians), the path input they give
    (``"ds_y"`` for Δs and y, ``"xy"`` for x and y) and notes saying what
    was read: which sheet and rows, the units used (``units``, the open
    case's, where a header gives none; then the trip speed, at the open
    case's ``drag_factor``, of reading them in feet and in metres) and
    anything that looks wrong. The
    sheet named Templates is read if there is one, else the first sheet
    with a Table-1 header row. Cells that cannot be read raise CaseError
    naming every one; a template that breaks the model (|Δy| > Δs) is only a
    note, since the case it goes into shows that beside the cell.
    """
    source = str(path)
    system = unit_system(units if units in UNIT_NAMES else "us")
    book = _open(path)
    try:
        prefer = None
        case_sheet = book.find(SHEET_CASE)
        if case_sheet is not None:
            hints = _read_params(case_sheet, book.rows(case_sheet, strict=False)).data
            if hints.get("units") in UNIT_NAMES:
                system = unit_system(hints["units"])
            if hints.get("path_input") in PATH_INPUTS:
                prefer = hints["path_input"]
        named = book.find(SHEET_TEMPLATES)
        order = ([named] if named else []) + [n for n in book.names if n != named]
        for name in order:
            if _find_header(book.rows(name, HEADER_SCAN_ROWS, strict=False)) is not None:
                rows = book.rows(name)
                header = _find_header(rows)
                assert header is not None
                table = _read_table(name, rows, header, system, prefer=prefer,
                                    hidden=frozenset(book.hidden_rows(name)))
                break
        else:
            raise CaseError([Problem(order[0] if order else "file", _no_header_message() +
                                     f" of any sheet ({', '.join(book.names)})")], source)
    finally:
        book.close()
    if table.problems:
        raise CaseError(table.problems, source)
    templates = tuple(_template(table, values) for _, values in table.rows)
    path_input = "xy" if table.lead == "x" else "ds_y"
    first, last = table.rows[0][0], table.rows[-1][0]
    notes = [f"{table.sheet}: {len(templates)} templates from rows {first}–{last}: "
             f"{table.described()}", *table.notes]
    notes += _unit_reading_notes(templates, path_input, system, table, drag_factor)
    notes += _model_notes(templates, path_input, system, table)
    return templates, path_input, notes


def _unit_reading_notes(templates: tuple[Template, ...], path_input: str, system: UnitSystem,
                        table: _Table, drag_factor: float) -> list[str]:
    """Where no length column gives a unit: the trip speed (Eq 2) of the templates
    read in the case's units and in the other system's, so that metres read as
    feet (a 38 mph trip instead of 68) cannot pass unnoticed."""
    lengths = [n for n in (table.lead, "y") if n in table.units]
    if not lengths or not all(table.units[n][2] for n in lengths):
        return []
    if not (math.isfinite(drag_factor) and drag_factor > 0):
        return []
    other = unit_system("si" if system.name == "us" else "us")
    ratio = other.factor("length") / system.factor("length")
    if path_input == "xy":
        distance = math.fsum(math.hypot((b.x or 0.0) - (a.x or 0.0), b.y - a.y)
                             for a, b in itertools.pairwise(templates))
    else:
        distance = math.fsum(tp.ds or 0.0 for tp in templates[1:])
    if not (math.isfinite(distance) and distance > 0):
        return []
    road = system.label("road_speed")

    def speed(scale: float) -> str:
        value = system.from_si(trip_speed(drag_factor, distance * scale), "road_speed")
        return f"{value:.1f} {road}"

    here, there = system.label("length"), other.label("length")
    return [f"{table.sheet}: the length columns have no unit and are read in {here}, the "
            f"case's units: a trip speed of {speed(1.0)} at drag factor {drag_factor:g}; read "
            f"in {there} they would give {speed(ratio)}. If the sheet is in {there}, write "
            f"\"({there})\" in the headers"]


def import_templates(path: str | os.PathLike[str], base: Case) -> tuple[Case, list[str]]:
    """``base`` with the templates of the sheet at ``path``: File › Import Excel and
    ``otm convert SHEET --case BASE`` for a sheet laid out like Table 1.

    The sheet is read by :func:`read_templates` in ``base``'s units and at its
    drag factor; the case keeps everything else of ``base``. Returns the case
    and the notes about the sheet.
    """
    templates, path_input, notes = read_templates(path, units=base.units,
                                                  drag_factor=base.vehicle.drag_factor)
    case = dataclasses.replace(with_path_input(base, path_input), templates=templates)
    return case, notes


WORKBOOK_SUFFIXES = (".xlsx", ".xlsm", ".xls", ".ods")
"""Suffixes of the files read as workbooks: an .xls or .ods one is refused with a
message that says to save it as .xlsx."""


def _template(table: _Table, values: dict[str, float]) -> Template:
    def si(name: str) -> float:
        return values[name] * table.units[name][1]

    lead = si(table.lead)
    return Template(y=si("y"), roll=si("roll"), yaw=si("yaw"),
                    ds=lead if table.lead == "ds" else None,
                    x=lead if table.lead == "x" else None,
                    drag_factor=si("drag_factor") if "drag_factor" in values else None)


def _stand_in(templates: tuple[Template, ...], path_input: str, system: UnitSystem) -> Case:
    """A case around the templates alone, for the model's checks of them."""
    return Case(vehicle=Vehicle(drag_factor=1.0, cg_height=1.0), templates=templates,
                occupant=Occupant(chi=0.0, rho=0.0, phi=0.0), slide=Slide(1.0, 1.0),
                rest=Rest(0.0, 0.0), units=system.name, path_input=path_input)


def _model_notes(templates: tuple[Template, ...], path_input: str, system: UnitSystem,
                 table: _Table) -> list[str]:
    """The model's objections to the templates alone, as notes at their cells."""
    notes = []
    for p in validate(_stand_in(templates, path_input, system)):
        if p.row is not None and 0 <= p.row < len(table.rows):
            notes.append(f"{table.cell(p.row, p.field or table.lead)}: {p}")
        elif p.where.startswith("template"):
            notes.append(f"{table.sheet}: {p}")
    return notes


