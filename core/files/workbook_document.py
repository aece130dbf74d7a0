"""Reading OTM's workbook (or one laid out like it) as a case document: the
parameters of its Case sheet (:mod:`otm.core.files.workbook_case_sheet`) and the
templates of its Templates sheet (:mod:`otm.core.files.workbook_table`) put
together as a ``.otm`` file's data and read by the case reader, whose problems
are placed at the cells they come from and sorted sheet by sheet, row by row;
and the kept Monte Carlo run from its two sheets (:mod:`otm.core.files.workbook_run`).
"""

from __future__ import annotations

import os
import re

from openpyxl.utils import column_index_from_string

from ..model.case import PATH_INPUTS, Case, CaseError, Problem
from ..model.units import UNIT_NAMES, UnitSystem, unit_system
from .case_json import UnsolvableCaseError, case_from_dict
from .document import CaseDocument
from .saved_run import RecordError
from .workbook_case_sheet import _Params, _read_params
from .workbook_layout import (
    _SECTIONS,
    HEADER_ROW,
    HEADER_SCAN_ROWS,
    SHEET_CASE,
    SHEET_TEMPLATES,
)
from .workbook_open import _Book, _open
from .workbook_run import (
    MAX_SOLUTION_ROWS,
    SHEET_RUN,
    SHEET_RUN_SOLUTIONS,
    read_run_sheets,
)
from .workbook_table import _FIELD_QUANTITY, _find_header, _no_header_message, _read_table, _Table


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
    the Templates sheet (read like
    :func:`~otm.core.files.workbook_import.read_templates`). Raises CaseError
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
    """Whether a problem of the case reader repeats one the sheets' readers reported."""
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
