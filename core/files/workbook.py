"""Excel workbooks (``.xlsx``): a case and its results as reconstructionists
keep them, and templates from their own sheets.

A workbook written here (:func:`write_workbook`) has four sheets, each under
a title block naming the program, its version and the date:

- **Case**: every input of the case, one row each: label, value, unit, the
  machine key of the ``.otm`` file (``vehicle.drag_factor``) and a note.
  Values are in the case's units, exactly as a ``.otm`` file holds them.
- **Templates**: Table 1, the template inputs (shaded) and the derived
  columns, with units in the header, the paper's decimals and a Σ row.
- **Solutions**: Table 2, from :data:`otm.core.files.tables.SOLUTION_COLUMNS`.
- **POR curves**: the data behind Figs 5–6 over the roll (blank where no
  ejection is admissible) and two native scatter charts.
- **Monte Carlo** and **Monte Carlo solutions**, when the case keeps a
  Monte Carlo run (:mod:`otm.core.files.workbook_run`).

:func:`read_workbook` reads such a workbook back into an equal case.
:func:`read_templates` reads the templates of any sheet laid out like
Table 1: the header row is found by its column names (Δs or ds or distance,
x, y or lateral, roll or θ, yaw or ψ), in any order, with the units its
header gives; derived columns are ignored, blank rows skipped, and reading
stops at a Σ / total / sum row.

Reading never trusts the file. Its size, its zip structure and its XML (no
DTD, no entity declarations) are checked before openpyxl parses it, and
openpyxl itself parses through defusedxml. Sheets are read in read-only
mode, at most :data:`SHEET_ROWS` rows each, after the archive's parts were
scanned for sizes and counts that would make parsing slow. Formulas are read
from the values a spreadsheet program saved with them. Every problem names
the sheet and the cell (``Templates!C7``), and all of them come in one
:class:`~otm.core.model.case.CaseError`.

This module gathers the public names of five: :mod:`otm.core.files.workbook_layout`
(the sheets' names, the limits and the Case sheet's keys),
:mod:`otm.core.files.workbook_write` (writing), :mod:`otm.core.files.workbook_open` (opening an
untrusted file), :mod:`otm.core.files.workbook_document` (reading OTM's workbook as a
case and its kept run) and :mod:`otm.core.files.workbook_import` (a colleague's Table 1
into an open case). Those readers share :mod:`otm.core.files.workbook_cells` (a cell's
number, text and unit), :mod:`otm.core.files.workbook_table` (a sheet laid out like
Table 1) and :mod:`otm.core.files.workbook_case_sheet` (the Case sheet's rows);
:mod:`otm.core.files.workbook_run` holds the kept run's sheets.
"""

from __future__ import annotations

from .version import program_version
from .workbook_document import read_workbook, read_workbook_document, read_workbook_for_editing
from .workbook_import import import_templates, read_templates
from .workbook_layout import (
    HEADER_ROW,
    HEADER_SCAN_ROWS,
    MAX_ROWS,
    PROGRAM,
    SHEET_CASE,
    SHEET_CURVES,
    SHEET_ROWS,
    SHEET_SOLUTIONS,
    SHEET_TEMPLATES,
    case_items,
    input_format,
    number_format,
)
from .workbook_open import (
    MAX_CELL_STYLES,
    MAX_COLUMNS,
    MAX_MEMBER_BYTES,
    MAX_MEMBERS,
    MAX_RUN_BYTES,
    MAX_SHARED_STRINGS,
    MAX_SHEET_ROWS,
    MAX_UNPACKED_BYTES,
    WORKBOOK_SUFFIXES,
)
from .workbook_write import (
    MAX_CURVE_ROWS,
    curve_samples,
    save_workbook,
    workbook_bytes,
    write_workbook,
)

__all__ = ["HEADER_ROW", "HEADER_SCAN_ROWS", "MAX_CELL_STYLES", "MAX_COLUMNS",
           "MAX_CURVE_ROWS", "MAX_MEMBERS", "MAX_MEMBER_BYTES", "MAX_ROWS", "MAX_RUN_BYTES",
           "MAX_SHARED_STRINGS", "MAX_SHEET_ROWS", "MAX_UNPACKED_BYTES", "PROGRAM",
           "SHEET_CASE", "SHEET_CURVES", "SHEET_ROWS", "SHEET_SOLUTIONS", "SHEET_TEMPLATES",
           "WORKBOOK_SUFFIXES", "case_items", "curve_samples", "import_templates",
           "input_format", "number_format", "program_version", "read_templates",
           "read_workbook", "read_workbook_document", "read_workbook_for_editing",
           "save_workbook", "workbook_bytes",
           "write_workbook"]
