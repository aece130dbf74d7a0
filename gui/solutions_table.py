"""The solutions table (the paper's Table 2): one row per ejection solution.

The columns are :data:`otm.core.files.tables.SOLUTION_COLUMNS`, shown in the case's
units, after a leading ``#``. Clicking a row selects that solution everywhere
(through :class:`~otm.gui.selection.Selection`); selecting a solution elsewhere
selects its row here. Below the rows a one-line summary counts the solutions,
candidates and bands; when no ejection time matches the point of rest, the
table says so instead of showing rows.
"""

from __future__ import annotations

from PySide6.QtCore import (
    QItemSelection,
    QItemSelectionModel,
    QModelIndex,
    QPersistentModelIndex,
    QRect,
    QSignalBlocker,
    Qt,
)
from PySide6.QtGui import QBrush, QColor, QResizeEvent, QStandardItem, QStandardItemModel
from PySide6.QtWidgets import QAbstractItemView, QHeaderView, QLabel, QTableView, QWidget

from otm.core import Result
from otm.core.files.tables import SOLUTION_COLUMNS, SolutionRow, format_number, solution_rows
from otm.core.model.result import Solution
from otm.core.model.units import US, UnitSystem, unit_system

from .document import Document
from .labels import ElidedLabel
from .selection import Selection

ModelIndex = QModelIndex | QPersistentModelIndex

FADED = QColor(150, 150, 150)
"""Text colour of the rows while the case has problems (the result is stale)."""

STALE_TIP = ("The case has problems: these are the solutions of the last case that "
             "solved, not of the case as edited.")

_FADED_BRUSH = QBrush(FADED)


def _tip(column: int) -> str:
    """A cell's tooltip: what its column holds."""
    return "solution number" if column == 0 else SOLUTION_COLUMNS[column - 1].name


def display_units(document: Document) -> UnitSystem:
    """The unit system the case is shown in (US while its ``units`` is invalid)."""
    try:
        return unit_system(document.case.units)
    except ValueError:
        return unit_system(document.result.case.units) if document.result else US


def _count(n: int, word: str) -> str:
    return f"{n} {word}" if n == 1 else f"{n} {word}s"


def summary_text(result: Result) -> str:
    """'2 solutions · longitudinal: 14 candidates in 7 bands · lateral: …'."""
    parts = [_count(len(result.solutions), "solution")]
    for axis, candidates, bands in (
            ("longitudinal", result.longitudinal_candidates, result.longitudinal_bands),
            ("lateral", result.lateral_candidates, result.lateral_bands)):
        parts.append(f"{axis}: {_count(len(candidates), 'candidate')} in "
                     f"{_count(len(bands), 'band')}")
    return " · ".join(parts)


def no_solution_text(result: Result, system: UnitSystem) -> str:
    """Why the table is empty, with the nearest miss when there is one."""
    tolerance = system.from_si(result.case.rest.tolerance, "length")
    unit = system.label("length")
    text = (f"No ejection time brings the occupant within {format_number(tolerance, 1)} "
            f"{unit} of the point of rest.")
    if result.near_misses:
        nearest = min(result.near_misses, key=lambda m: m.miss)
        miss = system.from_si(nearest.miss, "length")
        text += (f"\nThe nearest comes within {format_number(miss, 1)} {unit}, "
                 f"at {abs(nearest.roll_number):.3f} rolls (t = {nearest.t:.3f} s).")
    return text


class SolutionsModel(QStandardItemModel):
    """Read-only rows of :class:`~otm.core.model.result.Solution`, formatted by
    ``otm.core.files.tables``.

    Column 0 is the solution's number (1, 2, …); column ``c`` ≥ 1 is
    ``SOLUTION_COLUMNS[c - 1]``. While ``stale`` the text is faded.

    The cells are Qt's own items: a repaint asks every cell for seven roles,
    and answered from Python each answer costs a call into the interpreter
    (a repaint of the two rows took 2.5 ms; from the items, 0.4 ms).
    """

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(0, 1 + len(SOLUTION_COLUMNS), parent)
        self._solutions: tuple[SolutionRow, ...] = ()
        self._system: UnitSystem = US
        self._stale = False
        self._texts: list[list[str]] = []
        self.narrow_headers = False

    def set_contents(self, solutions: tuple[SolutionRow, ...], system: UnitSystem,
                     stale: bool) -> None:
        """Show ``solutions`` in ``system``'s units, faded when ``stale``."""
        if (solutions, system, stale) == (self._solutions, self._system, self._stale):
            return
        reshape = len(solutions) != len(self._solutions)
        units = system is not self._system
        faded = stale != self._stale or reshape
        self._solutions, self._system, self._stale = solutions, system, stale
        self._texts = [[str(row + 1)] + [c.text(s, system) for c in SOLUTION_COLUMNS]
                       for row, s in enumerate(solutions)]
        if reshape:
            self.beginResetModel()
        # One dataChanged for all the cells, not one per cell set.
        with QSignalBlocker(self):
            if reshape:
                self.setRowCount(len(solutions))
            for row, texts in enumerate(self._texts):
                for column, text in enumerate(texts):
                    item = self.item(row, column)
                    if item is None:
                        item = self._new_item(column)
                        self.setItem(row, column, item)
                    if item.text() != text:
                        item.setText(text)
                    if faded and stale:
                        item.setForeground(_FADED_BRUSH)
                        item.setToolTip(STALE_TIP)
                    elif faded:
                        item.setData(None, Qt.ItemDataRole.ForegroundRole)
                        item.setToolTip(_tip(column))
        if reshape:
            self.endResetModel()
        elif solutions:  # the same rows with new numbers: no reset, the selection stays
            self.dataChanged.emit(self.index(0, 0),
                                  self.index(len(solutions) - 1, self.columnCount() - 1))
        if units and not reshape:
            self.headerDataChanged.emit(Qt.Orientation.Horizontal, 0, self.columnCount() - 1)

    @staticmethod
    def _new_item(column: int) -> QStandardItem:
        item = QStandardItem()
        item.setFlags(Qt.ItemFlag.ItemIsEnabled | Qt.ItemFlag.ItemIsSelectable)
        item.setTextAlignment(Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter)
        item.setToolTip(_tip(column))
        return item

    def texts(self) -> list[list[str]]:
        """Every cell's text, row by row (what the view measures its columns by)."""
        return self._texts

    def solution(self, row: int) -> Solution:
        """The solution shown in ``row``."""
        return self._solutions[row].solution

    @property
    def stale(self) -> bool:
        """True while the rows are of an older case than the one edited."""
        return self._stale

    def headerData(self, section: int, orientation: Qt.Orientation,  # noqa: N802
                   role: int = Qt.ItemDataRole.DisplayRole) -> object:
        if orientation != Qt.Orientation.Horizontal or not 0 <= section < self.columnCount():
            return None
        column = SOLUTION_COLUMNS[section - 1] if section else None
        if role == Qt.ItemDataRole.DisplayRole:
            if column is None:
                return "#"
            # Column.header's "symbol (unit)" on two lines keeps the columns narrow;
            # where the table is too wide for its view, long symbols break too.
            text = column.header(self._system).replace(" (", "\n(", 1)
            if self.narrow_headers:
                for whole, broken in HEADER_BREAKS.items():
                    text = text.replace(whole + "\n", broken + "\n", 1)
            return text
        if role == Qt.ItemDataRole.ToolTipRole:
            unit = column.unit(self._system) if column is not None else ""
            return f"{_tip(section)} ({unit})" if unit else _tip(section)
        return None


HEADER_BREAKS = {"air+slide": "air+\nslide", "v_z,land": "v_z,\nland", "overrun": "over-\nrun"}
"""Where Table 2's longest symbols break when its columns are too wide for the
view (at 1366 px the overrun and window columns would be off its edge)."""


class SolutionsTable(QTableView):
    """Table 2 of the paper for the document's result, linked to the selection.

    Read-only, one whole row selected at a time. A summary line sits under
    the rows (``summary``); a message over the empty table (``placeholder``)
    says when there is no solution.
    """

    def __init__(self, document: Document, selection: Selection,
                 parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.document = document
        self.selection = selection
        self.summary = ElidedLabel(parent=self)
        self.summary.setObjectName("solutionsSummary")
        self.summary.setContentsMargins(6, 2, 6, 2)
        self.summary.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        self.placeholder = QLabel(self.viewport())
        self.placeholder.setObjectName("noSolution")
        self.placeholder.setAlignment(Qt.AlignmentFlag.AlignCenter)
        self.placeholder.setWordWrap(True)
        self.placeholder.setContentsMargins(12, 12, 12, 12)
        self.placeholder.setStyleSheet("color: #555;")
        self.placeholder.hide()

        self._shown: tuple[object, ...] | None = None
        self._measured: dict[int, tuple[object, ...]] = {}
        self._content_widths: dict[int, int] = {}
        self.solutions_model = SolutionsModel(self)
        self.setModel(self.solutions_model)
        self.setSelectionBehavior(QAbstractItemView.SelectionBehavior.SelectRows)
        self.setSelectionMode(QAbstractItemView.SelectionMode.SingleSelection)
        self.setEditTriggers(QAbstractItemView.EditTrigger.NoEditTriggers)
        self.setWordWrap(False)
        self.setAlternatingRowColors(True)
        self.verticalHeader().hide()
        header = self.horizontalHeader()
        # Sized by fit_columns, from the model's texts: ResizeToContents would
        # ask the model for every cell in every role on every edit.
        header.setSectionResizeMode(QHeaderView.ResizeMode.Fixed)
        header.setStretchLastSection(False)
        header.setHighlightSections(False)
        model = self.solutions_model
        model.modelReset.connect(self.fit_columns)
        model.dataChanged.connect(self.fit_columns)
        model.headerDataChanged.connect(self.fit_columns)

        self.selectionModel().selectionChanged.connect(self._on_rows_selected)
        selection.changed.connect(self._on_selection_changed)
        # Once per edit, when its case, problems and result are all known; a slow
        # case's result comes later, on its own.
        document.refreshed.connect(self._on_document_changed)
        document.result_changed.connect(self._on_document_changed)
        self._on_document_changed()

    def fit_columns(self, *_: object) -> None:
        """Size each column as ResizeToContents would, but only the columns whose
        header or text widths changed: an edit mostly changes digits, not widths,
        and measuring a column asks the model for each of its cells in every role."""
        model = self.solutions_model
        header = self.horizontalHeader()
        metrics = self.fontMetrics()
        texts = model.texts()
        changed = False
        for column in range(model.columnCount()):
            key = (model.headerData(column, Qt.Orientation.Horizontal),
                   tuple(metrics.horizontalAdvance(row[column]) for row in texts))
            if self._measured.get(column) == key:
                continue
            self._measured[column] = key
            changed = True
            self._content_widths[column] = self.sizeHintForColumn(column)
            header.resizeSection(column, max(self._content_widths[column],
                                             header.sectionSizeHint(column)))
        if changed:  # an edit that changes only digits measures nothing again
            self._fit_headers()

    def natural_width(self, narrow: bool) -> int:
        """Width [px] of all columns with the long symbols whole or broken."""
        model, header = self.solutions_model, self.horizontalHeader()
        was = model.narrow_headers
        model.narrow_headers = narrow  # measured only: no signal, nothing repainted
        try:
            return sum(max(self._content_widths.get(c, 0), header.sectionSizeHint(c))
                       for c in range(model.columnCount()))
        finally:
            model.narrow_headers = was

    def _fit_headers(self) -> None:
        """Break the long symbols only where that makes the columns fit the
        view: the header gains a line and the sideways scroll bar goes. Where
        even the broken symbols do not fit, the headers stay whole and the
        table scrolls sideways (its height was given for that header)."""
        room = self.viewport().width()
        narrow = self.natural_width(narrow=False) > room >= self.natural_width(narrow=True)
        model = self.solutions_model
        if narrow != model.narrow_headers:
            model.narrow_headers = narrow
            model.headerDataChanged.emit(Qt.Orientation.Horizontal, 0, model.columnCount() - 1)

    # Reactions -------------------------------------------------------------
    def _on_document_changed(self, *_: object) -> None:
        result = self.document.result
        system = display_units(self.document)
        stale = self.document.stale
        shown = (result, system, stale)
        if shown == self._shown:
            return  # a quick solve's result, then the refresh that follows it
        self._shown = shown
        self.solutions_model.set_contents(solution_rows(result) if result else (), system, stale)
        if result is None:
            message = "The case has problems; nothing solved yet." if stale else "Not solved yet."
            text = ""
        else:
            message = "" if result.solutions else no_solution_text(result, system)
            suffix = " — out of date: the case has problems" if stale else ""
            text = summary_text(result) + suffix
        self.summary.set_full_text(text)  # elided to the table's width; all of it as the tip
        if stale:
            self.summary.setToolTip(f"{text}\n{STALE_TIP}" if text else STALE_TIP)
        self.placeholder.setText(message)
        self.placeholder.setVisible(bool(message))
        self._place_overlays()
        self._on_selection_changed()

    def _on_selection_changed(self) -> None:
        """Select the row of the selected solution (none when there is none)."""
        rows = self.selectionModel()
        index = self.selection.solution
        with QSignalBlocker(rows):
            if index is None or not 0 <= index < self.solutions_model.rowCount():
                rows.clearSelection()
            else:
                rows.select(self.solutions_model.index(index, 0),
                            QItemSelectionModel.SelectionFlag.ClearAndSelect
                            | QItemSelectionModel.SelectionFlag.Rows)
                rows.setCurrentIndex(self.solutions_model.index(index, 0),
                                     QItemSelectionModel.SelectionFlag.NoUpdate)
                self.scrollTo(self.solutions_model.index(index, 0))
        self.viewport().update()  # the blocked signals would have repainted it

    def _on_rows_selected(self, _selected: QItemSelection, _deselected: QItemSelection) -> None:
        """A row clicked (or reached by the keys) selects its solution."""
        rows = self.selectionModel().selectedRows()
        if not rows:
            self.selection.select_solution(None)
            return
        row = rows[0].row()
        self.selection.select_solution(row, self.solutions_model.solution(row).t)

    # Layout: the summary line under the rows, the message over them ---------
    def updateGeometries(self) -> None:  # noqa: N802 (Qt's name)
        # QTableView sets the viewport margins for its headers here; keep room
        # below the rows for the summary line as well.
        super().updateGeometries()
        margins = self.viewportMargins()
        height = self.summary.sizeHint().height()
        if margins.bottom() != height:
            self.setViewportMargins(margins.left(), margins.top(), margins.right(), height)
        self._place_overlays()

    def resizeEvent(self, event: QResizeEvent) -> None:  # noqa: N802 (Qt's name)
        super().resizeEvent(event)
        self._place_overlays()
        if self._content_widths and event.size().width() != event.oldSize().width():
            self._fit_headers()

    def _place_overlays(self) -> None:
        area = self.viewport().geometry()
        self.summary.setGeometry(QRect(area.left(), area.bottom() + 1, area.width(),
                                       self.summary.sizeHint().height()))
        self.placeholder.setGeometry(self.viewport().rect())

    def content_height(self, rows: int | None = None) -> int:
        """The height [px] that shows the header, ``rows`` rows (the model's,
        at least two, when None) and the summary line without scrolling."""
        if rows is None:
            rows = max(2, self.solutions_model.rowCount())
        row = self.verticalHeader().defaultSectionSize()
        scroll = self.horizontalScrollBar().sizeHint().height()
        return (self.horizontalHeader().sizeHint().height() + rows * row
                + self.summary.sizeHint().height() + scroll + 2 * self.frameWidth())
