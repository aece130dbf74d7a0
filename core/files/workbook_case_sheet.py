"""Reading the Case sheet of OTM's workbook: the header row with Key and Value
(and Unit) columns, each row's value as a ``.otm`` file would hold it (in the
case's units, converted from the unit its Unit cell gives), keys OTM does not
know matched to the closest it does, and where each key's value stands
(``Case!B12``), so that the case reader's problems can be placed at their cells.
"""

from __future__ import annotations

import datetime as dt
import difflib
import json
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

from openpyxl.utils import get_column_letter

from ..model.case import Problem
from ..model.case_dict import FORMAT, VERSION
from ..model.units import UNIT_NAMES, UnitSystem, unit_system
from .occupant_json import MAX_OCCUPANTS
from .workbook_cells import (
    _NUMBER_TEXT,
    _UNIT_NAMES_SHOWN,
    _no_saved_value,
    _norm,
    _quote,
    _unit_factor,
)
from .workbook_layout import (
    _KNOWN_KEYS,
    _SECTIONS,
    HEADER_SCAN_ROWS,
    SHEET_TEMPLATES,
    _known_key,
    _param,
    occupant_key,
)
from .workbook_open import _EMPTY, _Cell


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
    """The Case sheet called ``sheet``, from its ``rows``: the keys under its Key and
    Value header (found in the first :data:`HEADER_SCAN_ROWS` rows) with their values."""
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

