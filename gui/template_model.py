"""The template table (the paper's Table 1) as a Qt model over the document.

:class:`TemplateTableModel` shows one row per template and a last Σ row
(roll time and roll distance). Its columns are :func:`otm.core.files.tables.template_columns`
of the case: the inputs (Δs or x, y, θ, ψ) come from the case and are
editable; the derived columns (Δt, ṡ, α, θ̇, ψ̇, and Δs when positions are
typed) come from the document's last :class:`~otm.core.model.result.Result`, on a grey
background, faded and italic while that result is older than the case.

The μ column is the drag factor of the interval arriving at each template
(:mod:`otm.core.model.segments`): blank is the case's drag factor, and
clearing a cell gives the interval the case's drag factor back.

Everything is shown in the case's unit system (:mod:`otm.core.model.units`) and stored
in SI: typed text is parsed (:mod:`otm.gui.typed_value`) in display units and
written as one undoable edit (:mod:`otm.gui.template_edits`); the cells' colours
and tooltips come from :mod:`otm.gui.template_marks`, a repaint's answers from
:mod:`otm.gui.template_grid`.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from typing import Any

from PySide6.QtCore import (
    QAbstractTableModel,
    QModelIndex,
    QObject,
    QPersistentModelIndex,
    Qt,
)

from otm.core import Case, Problem
from otm.core.analysis.plausibility import PlausibilityWarning
from otm.core.files.tables import Column, format_number, table1_sums, template_columns
from otm.core.model.edit import OPTIONAL_TEMPLATE_FIELDS, TEMPLATE_FIELDS
from otm.core.model.units import US, UnitSystem, unit_system

from . import template_marks as looks
from .document import Document
from .template_columns import has_segments, header_text, header_tip, input_keys
from .template_edits import write_typed
from .template_grid import ALIGNMENT, PAINT_ROLES, Grid, TypedTexts, build_grid, changed_runs
from .template_marks import CellMarks, problem_message
from .typed_value import full_text, parse_value, same_number

AnyIndex = QModelIndex | QPersistentModelIndex

_READ_ONLY = Qt.ItemFlag.ItemIsEnabled | Qt.ItemFlag.ItemIsSelectable
_EDITABLE = _READ_ONLY | Qt.ItemFlag.ItemIsEditable
_OTHER_ROLES = frozenset(int(r) for r in (Qt.ItemDataRole.EditRole, Qt.ItemDataRole.ToolTipRole))


class TemplateTableModel(QAbstractTableModel):
    """Table 1 over ``document``: templates as rows, the Σ row last.

    Rows ``0 … n−1`` are the templates (``n = len(document.case.templates)``),
    row ``n`` the Σ row. Columns follow ``otm.core.files.tables.template_columns`` of the
    case's ``path_input``. The model refreshes itself on the document's
    ``case_changed``, ``result_changed`` and ``problems_changed``.
    """

    def __init__(self, document: Document, parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.document = document
        self._case = document.case
        self._mu_wanted = False
        """Whether the user asked for the μ column (a case with segments always has it)."""
        self._columns = self._columns_of(self._case)
        self._system = self._system_of(self._case)
        self._marks = CellMarks()
        self._grid: Grid | None = None
        self._shown: Grid | None = None
        """The grid the views were last told about (None: unknown, all changed)."""
        self._typed_texts: TypedTexts = {}
        """The typed cells' texts of the grid's rows, reused by the next grid."""
        self._sums: tuple[object, tuple[object, ...], dict[int, list[Any]]] | None = None
        """The Σ row's cells: (the result, what else they depend on, the cells)."""
        self._collect_problems()
        self._shown = self._grid = self._build_grid()  # a new view reads them all
        document.case_changed.connect(self._on_case_changed)
        document.result_changed.connect(self._on_result_changed)
        document.problems_changed.connect(self._on_problems_changed)
        document.refreshed.connect(self._flush)

    # The column specification ------------------------------------------
    @property
    def columns(self) -> tuple[Column, ...]:
        """The shown columns, from ``otm.core.files.tables``."""
        return self._columns

    @property
    def system(self) -> UnitSystem:
        """The case's display units."""
        return self._system

    @property
    def template_count(self) -> int:
        """Number of template rows (the Σ row comes after them)."""
        return len(self._case.templates)

    @property
    def sum_row(self) -> int:
        """Index of the Σ row."""
        return self.template_count

    def column_of(self, key: str) -> int | None:
        """The column showing the template field or result key ``key``."""
        for i, col in enumerate(self._columns):
            if col.key == key:
                return i
        return None

    def is_input_column(self, column: int) -> bool:
        """True where the user types the column's numbers."""
        return (0 <= column < len(self._columns)
                and self._columns[column].key in input_keys(self._case.path_input))

    def input_columns(self) -> list[int]:
        """The editable columns, left to right."""
        return [i for i in range(len(self._columns)) if self.is_input_column(i)]

    def is_input(self, index: AnyIndex) -> bool:
        """True for a template cell that the user types."""
        return (index.isValid() and index.row() < self.template_count
                and self.is_input_column(index.column()))

    def symbol_of(self, field: str) -> str:
        """The header symbol of a template field ("ds" → "Δs")."""
        col = self.column_of(field)
        return self._columns[col].symbol if col is not None else field

    # Qt's model interface ------------------------------------------------
    def rowCount(self, parent: AnyIndex = QModelIndex()) -> int:  # noqa: B008, N802
        return 0 if parent.isValid() else self.template_count + 1

    def columnCount(self, parent: AnyIndex = QModelIndex()) -> int:  # noqa: B008, N802
        return 0 if parent.isValid() else len(self._columns)

    def headerData(self, section: int, orientation: Qt.Orientation,  # noqa: N802
                   role: int = Qt.ItemDataRole.DisplayRole) -> Any:
        if orientation == Qt.Orientation.Vertical:
            if role == Qt.ItemDataRole.DisplayRole:
                return "Σ" if section == self.template_count else str(section)
            return None
        if not 0 <= section < len(self._columns):
            return None
        col = self._columns[section]
        if role == Qt.ItemDataRole.DisplayRole:
            return header_text(col, self._system)
        if role == Qt.ItemDataRole.ToolTipRole:
            return header_tip(col, self._system, self.is_input_column(section))
        return None

    def flags(self, index: AnyIndex) -> Qt.ItemFlag:
        if not index.isValid():
            return Qt.ItemFlag.NoItemFlags
        if index.row() >= self.template_count:
            return _READ_ONLY
        return _EDITABLE if self.is_input_column(index.column()) else _READ_ONLY

    def data(self, index: AnyIndex, role: int = Qt.ItemDataRole.DisplayRole) -> Any:
        # A repaint asks for every visible cell in several roles; the answers
        # change only when the case, the result or the problems do, so the
        # roles a repaint needs are computed for the whole table at once.
        if not index.isValid():
            return None
        role = int(role)
        if role in PAINT_ROLES:
            if self._grid is None:
                self._grid = self._build_grid()
            return self._grid[role][index.row()][index.column()]
        if role in _OTHER_ROLES:
            return self._data(index, role)
        return None

    def column_text_lengths(self) -> list[int]:
        """The most characters any cell of each column shows (headers left out:
        they change only with a reset, which refits the columns anyway)."""
        if self._grid is None:
            self._grid = self._build_grid()
        lengths = [0] * self.columnCount()
        for row in self._grid[int(Qt.ItemDataRole.DisplayRole)]:
            for c, text in enumerate(row):
                if text is not None and len(str(text)) > lengths[c]:
                    lengths[c] = len(str(text))
        return lengths

    def _build_grid(self) -> Grid:
        """Text, alignment, colours and font of every cell, in one pass.

        The same answers as :meth:`_data` gives one cell at a time (the tests
        compare the two), without a Python call per cell and role.
        """
        count = self.template_count
        result = self.document.result
        derived = result.templates if result is not None and \
            len(result.templates) == count else None
        faded = result is not None and (self.document.stale or result.case is not self._case)
        grid, self._typed_texts = build_grid(
            self._case, self._columns, self._system,
            inputs=set(input_keys(self._case.path_input)), mu_wanted=self._mu_wanted,
            drafts=self.document.drafts, derived=derived, faded=faded, marks=self._marks,
            typed_cache=self._typed_texts, sum_cells=self._sum_row_cells(count))
        return grid

    def _sum_row_cells(self, count: int) -> dict[int, list[Any]]:
        """The Σ row's cells in the roles a repaint asks for (kept while the
        result, the units, the columns and the staleness stay the same)."""
        result = self.document.result
        key = (self._system.name, self._columns, self.document.stale,
               result is not None and result.case is self._case)
        if self._sums is None or self._sums[0] is not result or self._sums[1] != key:
            indexes = [self.index(count, c) for c in range(len(self._columns))]
            self._sums = (result, key, {role: [self._data(index, role) for index in indexes]
                                        for role in PAINT_ROLES if role != ALIGNMENT})
        return self._sums[2]

    def _data(self, index: AnyIndex, role: int) -> Any:
        row, column = index.row(), index.column()
        col = self._columns[column]
        if role == Qt.ItemDataRole.DisplayRole:
            return self._display(row, column)
        if role == Qt.ItemDataRole.EditRole:
            return self.cell_text(row, column)
        if role == Qt.ItemDataRole.TextAlignmentRole:
            if col.key == "point":
                return Qt.AlignmentFlag.AlignCenter
            return Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter
        if role == Qt.ItemDataRole.ToolTipRole:
            return self._tooltip(row, column)
        if role == Qt.ItemDataRole.BackgroundRole:
            return looks.background(bool(self._cell_problems(row, col)),
                                    bool(self._cell_warnings(row, col)), self.is_input(index))
        if role == Qt.ItemDataRole.ForegroundRole:
            return looks.foreground(bool(self._cell_problems(row, col)),
                                    bool(self._cell_warnings(row, col)), self._faded(row, col))
        if role == Qt.ItemDataRole.FontRole:
            return looks.font(row == self.sum_row, self._faded(row, col))
        return None

    def setData(self, index: AnyIndex, value: Any,  # noqa: N802
                role: int = Qt.ItemDataRole.EditRole) -> bool:
        if role != Qt.ItemDataRole.EditRole or not self.is_input(index):
            return False
        col = self._columns[index.column()]
        self.set_texts([(index.row(), index.column(), str(value))],
                       f"Edit {col.symbol} of template {index.row()}")
        return True

    # Reading cells -------------------------------------------------------
    def input_value(self, row: int, key: str) -> float | None:
        """The case's value of template ``row``'s field ``key`` [SI], None if absent."""
        if not 0 <= row < self.template_count:
            return None
        value = getattr(self._case.templates[row], key)
        return None if value is None else float(value)

    def shown_value(self, row: int, column: int) -> float | None:
        """The number in a cell, in display units (None where there is none)."""
        col = self._columns[column]
        if row == self.sum_row:
            summary = self._summary_si(col.key)
            return None if summary is None else self._system.from_si(summary, col.quantity)
        if col.key == "point":
            return float(row)
        if self.is_input_column(column):
            value = self.input_value(row, col.key)
            return None if value is None else self._system.from_si(value, col.quantity)
        derived = self._derived_row(row)
        return None if derived is None else col.value(derived, self._system)

    def cell_text(self, row: int, column: int) -> str:
        """The cell at full precision in display units, as an editor or a copy
        shows it; a draft's text as typed; "" for no number."""
        col = self._columns[column]
        if row < self.template_count and self.is_input_column(column):
            draft = self.document.drafts.get((row, col.key))
            if draft is not None:
                return draft
        if col.key == "point" and row < self.template_count:
            return str(row)
        return full_text(self.shown_value(row, column))

    def _display(self, row: int, column: int) -> str:
        col = self._columns[column]
        if col.key == "point":
            return "Σ" if row == self.sum_row else str(row)
        if row < self.template_count and self.is_input_column(column):
            draft = self.document.drafts.get((row, col.key))
            if draft is not None:
                return draft
            value = self.shown_value(row, column)
            return "" if value is None or not math.isfinite(value) else \
                format_number(value, col.decimals)
        if row == self.sum_row and self._summary_si(col.key) is None:
            return ""
        value = self.shown_value(row, column)
        return "—" if value is None else format_number(value, col.decimals)

    def _derived_row(self, row: int) -> object | None:
        result = self.document.result
        if result is None or len(result.templates) != self.template_count:
            return None
        return result.templates[row]

    def _summary_si(self, key: str) -> float | None:
        """The Σ row's number for column ``key`` [SI], None if it has none there."""
        result = self.document.result
        if result is None:
            return math.nan if key in ("dt", "ds") else None
        return table1_sums(result.vehicle).get(key)

    def _faded(self, row: int, col: Column) -> bool:
        """A derived number from a result older than the case."""
        if col.key == "point" or (row < self.template_count and col.key in
                                  input_keys(self._case.path_input)):
            return False
        result = self.document.result
        return result is not None and (self.document.stale or result.case is not self._case)

    def _tooltip(self, row: int, column: int) -> str:
        col = self._columns[column]
        return looks.tooltip(col, self._system, self.cell_text(row, column),
                             problems=self._cell_problems(row, col),
                             warnings=self._cell_warnings(row, col),
                             sums=row == self.sum_row, faded=self._faded(row, col))

    # Problems ------------------------------------------------------------
    def _cell_problems(self, row: int, col: Column) -> list[str]:
        return self._marks.problems.get((row, col.key), []) if row < self.template_count else []

    def _cell_warnings(self, row: int, col: Column) -> list[str]:
        return self._marks.warnings.get((row, col.key), []) if row < self.template_count else []

    def problem_text(self, problem: Problem | PlausibilityWarning) -> str:
        """How a problem (or a warning) reads in a list: ``template 3, Δs: must be
        greater than 0``."""
        if problem.row is not None and problem.field in TEMPLATE_FIELDS:
            return (f"template {problem.row}, {self.symbol_of(problem.field)}: "
                    f"{self.problem_message(problem)}")
        return str(problem)

    def problem_message(self, problem: Problem | PlausibilityWarning) -> str:
        """The problem's message; "is empty" for a template cell without a number."""
        if problem.row is not None and problem.field in TEMPLATE_FIELDS:
            return problem_message(problem, self.input_value(problem.row, problem.field),
                                   self.document.drafts.get((problem.row, problem.field)))
        return problem.message

    def _collect_problems(self) -> None:
        self._marks.collect(self.document, self.problem_message)

    # Writing cells -------------------------------------------------------
    def parse(self, text: str, column: int) -> float | None:
        """The SI value of ``text`` typed in ``column`` (NaN: empty; None: not a number)."""
        return parse_value(text, self._columns[column].quantity, self._system)

    def set_texts(self, cells: Iterable[tuple[int, int, str]], text: str) -> bool:
        """Write typed texts ``(row, column, text)`` as ONE undoable edit called ``text``.

        Cells outside the input columns are skipped; rows past the end are
        added. A text that is not a number is kept as a draft of its cell;
        a number equal to what the cell shows at full precision leaves the
        exact stored value alone, so copy and paste never drift. Returns
        True if anything changed.
        """
        typed = ((row, self._columns[column].key, self.parse(t, column), t)
                 for row, column, t in cells if row >= 0 and self.is_input_column(column))
        return write_typed(self.document, self._case, typed, self._same, text)

    def _same(self, row: int, key: str, value: float) -> bool:
        """Whether SI ``value`` is what the cell holds, to the digits it shows in full."""
        column = self.column_of(key)
        if row >= self.template_count or column is None:
            return False
        return same_number(self.input_value(row, key), value, self._columns[column].quantity,
                           self._system, key in OPTIONAL_TEMPLATE_FIELDS)

    # The μ column -----------------------------------------------------------
    def _columns_of(self, case: Case) -> tuple[Column, ...]:
        if has_segments(case):
            self._mu_wanted = True  # clearing the last μ keeps the column
        return template_columns(case.path_input, self._mu_wanted)

    @property
    def drag_factor_column(self) -> bool:
        """Whether the μ column (each interval's drag factor) is shown."""
        return self.column_of("drag_factor") is not None

    def show_drag_factor_column(self, wanted: bool) -> None:
        """Show the μ column, or hide it (it stays while a template has a μ)."""
        self._mu_wanted = wanted
        columns = self._columns_of(self._case)
        if columns == self._columns:
            return
        self.beginResetModel()
        self._columns = columns
        self._grid = None
        self.endResetModel()
        self._shown = None

    # Keeping up with the document ----------------------------------------
    @staticmethod
    def _system_of(case: Case) -> UnitSystem:
        try:
            return unit_system(case.units)
        except ValueError:
            return US

    def _on_case_changed(self, case: Case) -> None:
        self._grid = None
        old = self._case
        reshape = (len(case.templates) != len(old.templates)
                   or case.path_input != old.path_input
                   or self._columns != self._columns_of(case))
        if reshape:
            self.beginResetModel()
        self._case = case
        self._columns = self._columns_of(case)
        self._system = self._system_of(case)
        self._collect_problems()
        if reshape:
            self.endResetModel()
            self._shown = None
            return
        if case.units != old.units:
            self.headerDataChanged.emit(Qt.Orientation.Horizontal, 0, len(self._columns) - 1)

    def _on_result_changed(self, _result: object) -> None:
        self._grid = None
        self._collect_problems()  # the solved case's warnings
        self._flush()

    def _on_problems_changed(self, _problems: Sequence[Problem]) -> None:
        self._grid = None
        self._collect_problems()

    def _flush(self) -> None:
        """Tell the views which cells changed since they were last told.

        An edit brings a new case, its problems and (solved at once) its
        result one after the other; looking once, when the document is
        refreshed, at what differs repaints only those cells (a Δs edit
        changes a few dozen of the table's 180), not the table three times
        over. A slow case's result comes later and is looked at then.
        """
        rows, columns = self.rowCount(), self.columnCount()
        if not rows or not columns or (self._grid is not None and self._grid is self._shown):
            return  # nothing new since the views were last told
        if self._grid is None:
            self._grid = self._build_grid()
        new, old = self._grid, self._shown
        self._shown = new
        runs = changed_runs(new, old, rows, columns)
        if runs is None:
            self.dataChanged.emit(self.index(0, 0), self.index(rows - 1, columns - 1))
            return
        for column, first, last in runs:
            self.dataChanged.emit(self.index(first, column), self.index(last, column))
