"""Every template cell's text, alignment, colours and font, worked out in one pass.

A repaint asks for every visible cell in several roles; the answers change
only when the case, the result or the problems do, so the template model
keeps them as a :data:`Grid` (role → rows → cells) made by :func:`build_grid`,
the same answers as the model gives one cell at a time without a Python call
per cell and role. :func:`changed_runs` compares two grids so that after an
edit only the cells that changed are repainted.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from PySide6.QtCore import Qt
from PySide6.QtGui import QFont, QGuiApplication, QPalette

from otm.core import Case
from otm.core.files.tables import Column, format_number
from otm.core.model.units import UnitSystem

from .plausibility import WARNING_TEXT
from .template_columns import DERIVED, POINT, TYPED, column_kind
from .template_marks import PROBLEM_BACKGROUND, PROBLEM_TEXT, WARNING_BACKGROUND, CellMarks

Grid = dict[int, list[list[Any]]]
"""The answers of every cell by role, row and column."""

TypedTexts = dict[tuple[object, ...], dict[str, str]]
"""Each row's typed cells' texts, by (row, template, units, entry form, μ column, drafts)."""

PAINT_ROLES = frozenset(int(r) for r in (
    Qt.ItemDataRole.DisplayRole, Qt.ItemDataRole.TextAlignmentRole,
    Qt.ItemDataRole.BackgroundRole, Qt.ItemDataRole.ForegroundRole, Qt.ItemDataRole.FontRole))
"""The roles a repaint asks for, all of them in the grid."""

DISPLAY = int(Qt.ItemDataRole.DisplayRole)
ALIGNMENT = int(Qt.ItemDataRole.TextAlignmentRole)


def build_grid(case: Case, columns: Sequence[Column], system: UnitSystem, *,
               inputs: set[str], mu_wanted: bool, drafts: dict[tuple[int, str], str],
               derived: Sequence[object] | None, faded: bool, marks: CellMarks,
               typed_cache: TypedTexts, sum_cells: dict[int, list[Any]],
               ) -> tuple[Grid, TypedTexts]:
    """The grid of ``case``'s template rows and the Σ row's ``sum_cells`` after them.

    ``derived`` are the result's rows (None: no result of this many rows),
    ``faded`` whether that result is older than the case. The typed texts of
    rows found in ``typed_cache`` are reused (an edit changes one template);
    the cache of this grid's rows is returned with it.
    """
    count = len(case.templates)
    palette = QGuiApplication.palette()
    window = palette.color(QPalette.ColorRole.Window)
    disabled = palette.color(QPalette.ColorGroup.Disabled, QPalette.ColorRole.Text)
    right = Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter
    italic = QFont(QGuiApplication.font())
    italic.setItalic(True)
    grid: Grid = {role: [] for role in PAINT_ROLES}
    display, align, back, fore, font = (grid[int(r)] for r in (
        Qt.ItemDataRole.DisplayRole, Qt.ItemDataRole.TextAlignmentRole,
        Qt.ItemDataRole.BackgroundRole, Qt.ItemDataRole.ForegroundRole,
        Qt.ItemDataRole.FontRole))
    problems, warned = marks.problems, marks.warnings
    row_drafts: dict[int, dict[str, str]] = {}
    for (r, k), text in drafts.items():
        row_drafts.setdefault(r, {})[k] = text
    typed_now: TypedTexts = {}
    kinds = [(col, column_kind(col, inputs)) for col in columns]
    # A computed number from an older result is shaded (grey, italic).
    plain_backs = [None if kind == TYPED else window for _, kind in kinds]
    plain_fores = [disabled if faded and kind == DERIVED else None for _, kind in kinds]
    plain_fonts = [italic if faded and kind == DERIVED else None for _, kind in kinds]
    for row in range(count):
        template = case.templates[row]
        here = row_drafts.get(row, {})
        typed_key = (row, template, system.name, case.path_input, mu_wanted,
                     tuple(sorted(here.items())))
        typed_texts = typed_cache.get(typed_key)
        if typed_texts is None:
            typed_texts = {}
            for col in columns:
                if col.key in inputs:
                    draft = here.get(col.key)
                    value = getattr(template, col.key)
                    typed_texts[col.key] = draft if draft is not None else "" \
                        if value is None or not math.isfinite(value) else \
                        format_number(system.from_si(value, col.quantity), col.decimals)
        typed_now[typed_key] = typed_texts
        shown = derived[row] if derived is not None else None
        display.append([
            str(row) if kind == POINT else typed_texts[col.key] if kind == TYPED
            else "—" if shown is None else format_number(col.value(shown, system),
                                                         col.decimals)
            for col, kind in kinds])
        if not any(problems.get((row, col.key)) or warned.get((row, col.key))
                   for col in columns):
            back.append(plain_backs)  # rows without problems share their looks
            fore.append(plain_fores)
            font.append(plain_fonts)
            continue
        bad = [bool(problems.get((row, col.key))) for col in columns]
        odd = [bool(warned.get((row, col.key))) for col in columns]
        back.append([PROBLEM_BACKGROUND if b else WARNING_BACKGROUND if w else v
                     for b, w, v in zip(bad, odd, plain_backs, strict=True)])
        fore.append([PROBLEM_TEXT if b else WARNING_TEXT if w else v
                     for b, w, v in zip(bad, odd, plain_fores, strict=True)])
        font.append(list(plain_fonts))
    for role, cells in sum_cells.items():
        grid[role].append(cells)
    align.extend([[Qt.AlignmentFlag.AlignCenter if c.key == "point" else right
                   for c in columns]] * (count + 1))
    return grid, typed_now


def changed_runs(new: Grid, old: Grid | None, rows: int, columns: int,
                 ) -> list[tuple[int, int, int]] | None:
    """The runs ``(column, first row, last row)`` of cells whose answers differ
    between ``old`` and ``new`` in some role, column by column; None when
    ``old`` is unknown or of another shape (every cell changed)."""
    if old is None or len(old[DISPLAY]) != rows or len(old[DISPLAY][0]) != columns:
        return None
    changed = [[False] * columns for _ in range(rows)]
    for role, cells in new.items():
        before = old[role]
        for row in range(rows):
            if cells[row] != before[row]:  # one C-level comparison per unchanged row
                flags = changed[row]
                for column, (a, b) in enumerate(zip(cells[row], before[row], strict=True)):
                    if a != b:
                        flags[column] = True
    runs = []
    for column in range(columns):
        start = None  # first row of a run of changed cells in this column
        for row in range(rows + 1):
            hit = row < rows and changed[row][column]
            if hit and start is None:
                start = row
            elif not hit and start is not None:
                runs.append((column, start, row - 1))
                start = None
    return runs
