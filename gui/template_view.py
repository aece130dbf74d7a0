"""The template table's view: Table 1 with spreadsheet habits.

:class:`TemplateTableView`: Enter commits and moves down, Tab moves to the
next input column (Enter after a run of Tabs goes back to the column the run
started in, as in a spreadsheet), typing starts editing and overwrites, F2
edits, Delete or Backspace empties the selected input cells, Ctrl+C copies the
selected rectangle as tab-separated text and Ctrl+V pastes such a block (from
Excel, LibreOffice or this table) as one undo step. Its columns fit their
header and numbers, and widen when a result needs them wider.
"""

from __future__ import annotations

import math

from PySide6.QtCore import (
    QItemSelection,
    QItemSelectionModel,
    QModelIndex,
    Qt,
)
from PySide6.QtGui import (
    QFont,
    QFontMetrics,
    QGuiApplication,
    QKeyEvent,
    QKeySequence,
    QMouseEvent,
    QResizeEvent,
)
from PySide6.QtWidgets import (
    QAbstractItemDelegate,
    QAbstractItemView,
    QHeaderView,
    QTableView,
    QWidget,
)

from otm.core.model.units import US, Quantity

from .template_model import TemplateTableModel
from .typed_value import parse_value


def parse_block(text: str) -> list[list[str]]:
    """Cells of a pasted block: lines, then tab-separated cells.

    Text without tabs whose lines are numbers separated by spaces (copied
    from a PDF or from ``otm solve``) is split at the spaces.
    """
    lines = text.replace("\r\n", "\n").replace("\r", "\n").split("\n")
    while lines and (not lines[-1].strip() or lines[-1].split()[0] == "Σ"):
        lines.pop()  # trailing blank lines, and Table 1's Σ line
    if not lines:
        return []
    if "\t" not in text:
        split = [line.split() for line in lines]
        if all(len(cells) > 1 for cells in split) and all(
                _is_number(cell) for cells in split for cell in cells):
            return split
    return [line.split("\t") for line in lines]


def _is_number(text: str, quantity: Quantity = "none") -> bool:
    value = parse_value(text, quantity, US)
    return value is not None and not math.isnan(value)


class TemplateTableView(QTableView):
    """A QTableView over a :class:`TemplateTableModel` that behaves like a spreadsheet."""

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self._tab_origin: int | None = None
        self._tabbing = False
        self._content_widths: list[int] = []
        self._fitted_lengths: list[int] = []  # characters per column at the last fit
        self._kept_current: tuple[int, int] | None = None
        self.setEditTriggers(QAbstractItemView.EditTrigger.DoubleClicked
                             | QAbstractItemView.EditTrigger.EditKeyPressed
                             | QAbstractItemView.EditTrigger.AnyKeyPressed)
        self.setSelectionMode(QAbstractItemView.SelectionMode.ExtendedSelection)
        self.setSelectionBehavior(QAbstractItemView.SelectionBehavior.SelectItems)
        self.setWordWrap(False)
        self.setCornerButtonEnabled(False)
        self.setTabKeyNavigation(True)
        self.verticalHeader().setVisible(False)
        self.verticalHeader().setDefaultSectionSize(self.fontMetrics().height() + 6)
        self.verticalHeader().setSectionResizeMode(QHeaderView.ResizeMode.Fixed)
        header = self.horizontalHeader()
        header.setSectionResizeMode(QHeaderView.ResizeMode.Interactive)
        header.setStretchLastSection(False)
        header.setDefaultAlignment(Qt.AlignmentFlag.AlignCenter)
        header.setHighlightSections(True)

    def table_model(self) -> TemplateTableModel:
        """The model (a :class:`TemplateTableModel`)."""
        model = self.model()
        assert isinstance(model, TemplateTableModel)
        return model

    def setModel(self, model: object) -> None:  # noqa: N802
        """Show ``model``; the columns size themselves to it after every reset."""
        assert isinstance(model, TemplateTableModel)
        super().setModel(model)
        model.modelAboutToBeReset.connect(self._remember_current)
        model.modelReset.connect(self._after_reset)
        model.headerDataChanged.connect(self.fit_columns)
        model.document.result_changed.connect(self._widen_columns)
        self.fit_columns()

    def _widen_columns(self, _result: object = None) -> None:
        """Refit when a result's numbers need wider columns than the last fit gave
        (the first result after "—", a speed of three digits); never narrower, so
        that the table does not jump as edits come and go."""
        lengths = self.table_model().column_text_lengths()
        fitted = self._fitted_lengths
        if len(lengths) == len(fitted) and all(n <= f for n, f in zip(lengths, fitted,
                                                                      strict=True)):
            return  # no text longer than at the last fit: the widths still fit
        before = list(self._content_widths)
        self.fit_columns()
        if len(before) == len(self._content_widths):
            self._content_widths = [max(a, b) for a, b in zip(before, self._content_widths,
                                                               strict=True)]
            if len(fitted) == len(self._fitted_lengths):
                self._fitted_lengths = [max(a, b) for a, b in zip(fitted, self._fitted_lengths,
                                                                   strict=True)]
            self._spread_columns()

    def _remember_current(self) -> None:
        current = self.currentIndex()
        self._kept_current = (current.row(), current.column()) if current.isValid() else None

    def _after_reset(self) -> None:
        """New rows or columns: refit, and keep a current cell where it was."""
        self.fit_columns()
        if self._kept_current is not None:
            self.move_to(*self._kept_current)

    def fit_columns(self) -> None:
        """Size every column to its header and numbers; the point # column narrow.

        Spare width of the view is shared out (a little per column), so the
        table neither crowds nor leaves a gap at its right.
        """
        model = self.table_model()
        metrics = self.fontMetrics()
        bold_font = QFont(self.font())
        bold_font.setBold(True)
        bold = QFontMetrics(bold_font)
        pad = 2 * self.style().pixelMetric(self.style().PixelMetric.PM_HeaderMargin) + 4
        widths = []
        for column in range(model.columnCount()):
            widest = metrics.horizontalAdvance(
                str(model.headerData(column, Qt.Orientation.Horizontal)))
            for row in range(model.rowCount()):
                text = str(model.data(model.index(row, column)) or "")
                shown = bold if row == model.sum_row else metrics  # the Σ row is bold
                widest = max(widest, shown.horizontalAdvance(text) + 4)
            if model.columns[column].key == "drag_factor":  # room for a μ typed later
                widest = max(widest, metrics.horizontalAdvance("0.00") + 4)
            widths.append(widest + pad)
        self._content_widths = widths
        self._fitted_lengths = model.column_text_lengths()
        self._spread_columns()

    def _spread_columns(self) -> None:
        widths = self._content_widths
        if not widths:
            return
        spare = self.viewport().width() - sum(widths)
        extra = max(0, min(spare // len(widths), self.fontMetrics().averageCharWidth() * 2))
        header = self.horizontalHeader()
        for column, width in enumerate(widths):
            header.resizeSection(column, width + (extra if column else extra // 3))

    def resizeEvent(self, event: QResizeEvent) -> None:  # noqa: N802
        super().resizeEvent(event)
        self._spread_columns()

    # Moving the current cell ---------------------------------------------
    def move_to(self, row: int, column: int) -> None:
        """Make (row, column) the current and only selected cell (clamped to the table)."""
        model = self.table_model()
        row = max(0, min(row, model.rowCount() - 1))
        column = max(0, min(column, model.columnCount() - 1))
        index = model.index(row, column)
        self.setCurrentIndex(index)
        self.scrollTo(index)

    def _step_down(self, rows: int) -> None:
        current = self.currentIndex()
        if not current.isValid():
            return
        column = self._tab_origin if self._tab_origin is not None else current.column()
        self._tab_origin = None
        self.move_to(current.row() + rows, column)

    def _next_input(self, row: int, column: int, step: int) -> tuple[int, int]:
        """The input cell after (or with ``step`` −1 before) (row, column), wrapping rows."""
        inputs = self.table_model().input_columns()
        if not inputs:
            return row, column
        if step > 0:
            later = [c for c in inputs if c > column]
            return (row, later[0]) if later else (row + 1, inputs[0])
        earlier = [c for c in inputs if c < column]
        return (row, earlier[-1]) if earlier else (max(0, row - 1), inputs[-1])

    def _step_tab(self, step: int) -> None:
        current = self.currentIndex()
        if not current.isValid():
            return
        if self._tab_origin is None:
            self._tab_origin = current.column()
        row, column = self._next_input(current.row(), current.column(), step)
        if row >= self.table_model().template_count:
            return  # the last input cell: Tab stays
        origin = self._tab_origin
        self._tabbing = True
        try:
            self.move_to(row, column)
        finally:
            self._tabbing = False
        self._tab_origin = origin

    def keyboardSearch(self, search: str) -> None:  # noqa: N802
        """No jumping to a cell that starts with a typed letter: typing edits."""

    def currentChanged(self, current: QModelIndex, previous: QModelIndex) -> None:  # type: ignore[override]  # noqa: N802
        if not self._tabbing:
            self._tab_origin = None
        super().currentChanged(current, previous)

    def closeEditor(self, editor: QWidget,  # noqa: N802
                    hint: QAbstractItemDelegate.EndEditHint) -> None:
        """Enter moves down after committing, Tab and Shift+Tab to the next input cell."""
        hints = QAbstractItemDelegate.EndEditHint
        if hint == hints.SubmitModelCache:
            super().closeEditor(editor, hints.NoHint)
            self._step_down(1)
        elif hint in (hints.EditNextItem, hints.EditPreviousItem):
            super().closeEditor(editor, hints.NoHint)
            self._step_tab(1 if hint == hints.EditNextItem else -1)
        else:
            super().closeEditor(editor, hint)

    def keyPressEvent(self, event: QKeyEvent) -> None:  # noqa: N802
        if self.state() != QAbstractItemView.State.EditingState:
            key = event.key()
            shift = bool(event.modifiers() & Qt.KeyboardModifier.ShiftModifier)
            if key == Qt.Key.Key_Menu or (key == Qt.Key.Key_F10 and shift):
                self.open_context_menu()
                return
            if key in (Qt.Key.Key_Return, Qt.Key.Key_Enter):
                self._step_down(-1 if shift else 1)
                return
            if key in (Qt.Key.Key_Tab, Qt.Key.Key_Backtab):
                self._step_tab(-1 if key == Qt.Key.Key_Backtab or shift else 1)
                return
            if key in (Qt.Key.Key_Delete, Qt.Key.Key_Backspace) and \
                    not event.modifiers() & ~Qt.KeyboardModifier.KeypadModifier:
                self.clear_selection()
                return
            if event.matches(QKeySequence.StandardKey.Copy):
                self.copy_selection()
                return
            if event.matches(QKeySequence.StandardKey.Paste):
                self.paste_clipboard()
                return
        super().keyPressEvent(event)

    def open_context_menu(self) -> None:
        """Ask for the context menu at the current cell (the Menu key, Shift+F10)."""
        current = self.currentIndex()
        rect = self.visualRect(current) if current.isValid() else self.viewport().rect()
        self.customContextMenuRequested.emit(rect.center())

    def mousePressEvent(self, event: QMouseEvent) -> None:  # noqa: N802 (Qt's name)
        """A click on a row's number (the "#" column) selects the whole row;
        with Shift, the rows from the current one; with Ctrl, it adds or
        removes the row."""
        index = self.indexAt(event.position().toPoint())
        if index.isValid() and index.column() == 0 \
                and event.button() == Qt.MouseButton.LeftButton:
            model = self.table_model()
            flags = QItemSelectionModel.SelectionFlag.Rows
            modifiers = event.modifiers()
            rows = self.selectionModel()
            last = model.columnCount() - 1
            if modifiers & Qt.KeyboardModifier.ShiftModifier and self.currentIndex().isValid():
                top, bottom = sorted((self.currentIndex().row(), index.row()))
                rows.select(QItemSelection(model.index(top, 0), model.index(bottom, last)),
                            QItemSelectionModel.SelectionFlag.ClearAndSelect | flags)
                return
            flag = (QItemSelectionModel.SelectionFlag.Toggle
                    if modifiers & Qt.KeyboardModifier.ControlModifier
                    else QItemSelectionModel.SelectionFlag.ClearAndSelect)
            rows.setCurrentIndex(model.index(index.row(), 0),
                                 QItemSelectionModel.SelectionFlag.NoUpdate)
            rows.select(model.index(index.row(), 0), flag | flags)
            return
        super().mousePressEvent(event)

    # Cells ---------------------------------------------------------------
    def selected_cells(self) -> list[tuple[int, int]]:
        """(row, column) of the selected cells, or of the current cell if none is."""
        cells = sorted({(i.row(), i.column()) for i in self.selectedIndexes()})
        if not cells and self.currentIndex().isValid():
            cells = [(self.currentIndex().row(), self.currentIndex().column())]
        return cells

    def selected_rows(self) -> list[int]:
        """The template rows with a selected cell (the Σ row excluded), in order."""
        count = self.table_model().template_count
        return sorted({r for r, _ in self.selected_cells() if r < count})

    def select_block(self, top: int, left: int, bottom: int, right: int) -> None:
        """Select the rectangle of cells; its top-left cell becomes current."""
        model = self.table_model()
        bottom = min(bottom, model.rowCount() - 1)
        right = min(right, model.columnCount() - 1)
        if bottom < top or right < left:
            return
        self.setCurrentIndex(model.index(top, left))
        selection = QItemSelection(model.index(top, left), model.index(bottom, right))
        self.selectionModel().select(selection,
                                     QItemSelectionModel.SelectionFlag.ClearAndSelect)

    def select_rows(self, rows: list[int]) -> None:
        """Select whole template rows (after inserting or moving them)."""
        model = self.table_model()
        if not rows:
            return
        current = self.currentIndex().column() if self.currentIndex().isValid() else 0
        self.setCurrentIndex(model.index(rows[0], max(current, 0)))
        selection = QItemSelection()
        for row in rows:
            selection.select(model.index(row, 0), model.index(row, model.columnCount() - 1))
        self.selectionModel().select(selection,
                                     QItemSelectionModel.SelectionFlag.ClearAndSelect)

    def selection_text(self) -> str:
        """The selected rectangle as tab-separated lines, full precision, display units.

        Cells of the rectangle that are not selected are empty; a number
        pasted back from this text leaves the stored value exactly as it was.
        """
        cells = self.selected_cells()
        if not cells:
            return ""
        model = self.table_model()
        chosen = set(cells)
        rows = range(min(r for r, _ in cells), max(r for r, _ in cells) + 1)
        columns = range(min(c for _, c in cells), max(c for _, c in cells) + 1)
        lines = ["\t".join(model.cell_text(r, c) if (r, c) in chosen else "" for c in columns)
                 for r in rows]
        return "\n".join(lines) + "\n"

    def copy_selection(self) -> None:
        """Put the selected rectangle on the clipboard (see :meth:`selection_text`)."""
        text = self.selection_text()
        if text:
            QGuiApplication.clipboard().setText(text)

    def paste_clipboard(self) -> bool:
        """Paste the clipboard's text at the current cell (see :meth:`paste_text`)."""
        return self.paste_text(QGuiApplication.clipboard().text())

    def paste_text(self, text: str) -> bool:
        """Write a tab-separated block at the current cell, as one undo step.

        A block no wider than the input columns from the current one on
        fills those input columns (Δs, y, θ, ψ typed side by side); a wider
        one (a copy of whole Table 1 rows) lands column by column and its
        computed columns are ignored. A first line without any number is a
        header and is skipped. One value pasted over several selected cells
        fills them all. Rows past the end become new templates.
        """
        model = self.table_model()
        block = parse_block(text)
        if len(block) > 1 and not any(_is_number(cell) for cell in block[0]):
            block = block[1:]
        if not block:
            return False
        cells = self.selected_cells()
        if not cells:
            return False
        if len(block) == 1 and len(block[0]) == 1 and len(cells) > 1:
            targets = [(r, c, block[0][0]) for r, c in cells]
            return model.set_texts(targets, f"Paste into {len(cells)} cells")
        top = min(r for r, _ in cells)
        left = min(c for _, c in cells)
        width = max(len(line) for line in block)
        inputs = [c for c in model.input_columns() if c >= left]
        columns = inputs[:width] if width <= len(inputs) else list(range(left, left + width))
        writes = [(top + i, columns[j], cell)
                  for i, line in enumerate(block) for j, cell in enumerate(line)]
        changed = model.set_texts(writes, f"Paste {len(block)} × {width} cells")
        self.select_block(top, columns[0], top + len(block) - 1, columns[-1])
        return changed

    def clear_selection(self) -> bool:
        """Empty the selected input cells (NaN in the case), as one undo step."""
        model = self.table_model()
        cells = [(r, c, "") for r, c in self.selected_cells()
                 if model.is_input(model.index(r, c))]
        if not cells:
            return False
        what = "cell" if len(cells) == 1 else "cells"
        return model.set_texts(cells, f"Clear {len(cells)} {what}")
