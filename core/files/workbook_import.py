"""Importing the templates of a colleague's sheet laid out like Table 1 into an
open case (File › Import Excel, ``otm convert SHEET --case BASE``): the sheet
read by :mod:`otm.core.files.workbook_table`, the templates in SI and radians,
and notes on what was read: the rows, the units, the trip speed (Eq 2) the
templates give in feet and in metres where no length header gives a unit, and
the model's objections to the templates alone.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
import os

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
from ..model.edit import with_path_input
from ..model.units import UNIT_NAMES, UnitSystem, unit_system
from ..model.vehicle import trip_speed
from .workbook_case_sheet import _read_params
from .workbook_layout import HEADER_SCAN_ROWS, SHEET_CASE, SHEET_TEMPLATES
from .workbook_open import _open
from .workbook_table import _find_header, _no_header_message, _read_table, _Table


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


def _template(table: _Table, values: dict[str, float]) -> Template:
    """A row of the table as a template: SI and radians."""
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

