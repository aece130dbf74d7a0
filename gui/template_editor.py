"""The template table editor: Table 1 with spreadsheet habits, a toolbar and
the list of problems.

:class:`TemplateTableView` is the table: Enter commits and moves down, Tab
moves to the next input column (Enter after a run of Tabs goes back to the
column the run started in, as in a spreadsheet), typing starts editing and
overwrites, F2 edits, Delete or Backspace empties the selected input cells,
Ctrl+C copies the selected rectangle as tab-separated text and Ctrl+V pastes
such a block (from Excel, LibreOffice or this table) as one undo step.

Emptying a cell writes NaN into the case as one undoable edit (the same
empty value :func:`otm.core.model.edit.set_template_values` gives new rows): the cell
shows empty and red, "is empty" is listed as a problem, and Ctrl+Z brings the
numbers back. Text that is no number is kept as a draft of its cell; it
too is undone and redone, and moves with its template when rows are
inserted, deleted or moved.

:class:`TemplateEditor` puts a toolbar (insert, delete and move rows; Δs, y
or x, y entry) above the view and the problems list under it: the problems
in red, then the solved case's plausibility warnings in amber with a warning
icon (values outside their usual range; the case still solves). Its actions
(``insert_above_action`` … ``paste_action``; :meth:`TemplateEditor.edit_actions`)
are meant for the main window's Edit menu too.
"""

from __future__ import annotations

import math

from PySide6.QtCore import (
    QItemSelection,
    QItemSelectionModel,
    QModelIndex,
    QPoint,
    QSignalBlocker,
    Qt,
)
from PySide6.QtGui import (
    QAction,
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
    QComboBox,
    QHBoxLayout,
    QHeaderView,
    QLabel,
    QListWidget,
    QListWidgetItem,
    QMenu,
    QSizePolicy,
    QStyle,
    QTableView,
    QToolBar,
    QVBoxLayout,
    QWidget,
)

from otm.core import Case, Problem
from otm.core.analysis.plausibility import PlausibilityWarning
from otm.core.model.edit import delete_templates, insert_templates, move_template, with_path_input
from otm.core.model.units import US, Quantity

from .document import Document, moved_drafts
from .plausibility import WARNING_TEXT, WARNING_TIP, summary, warnings_of
from .template_model import PROBLEM_TEXT, TemplateTableModel, parse_value

PATH_INPUTS = (("Δs, y", "ds_y"), ("x, y", "xy"))
"""The entry modes of the switch: label and ``Case.path_input``."""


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
        before = list(self._content_widths)
        self.fit_columns()
        if len(before) == len(self._content_widths):
            self._content_widths = [max(a, b) for a, b in zip(before, self._content_widths,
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


class TemplateEditor(QWidget):
    """Table 1 of the open document, editable, with its toolbar and problems.

    ``document`` : the :class:`~otm.gui.document.Document` to show and edit. The
    actions ``insert_above_action``, ``insert_below_action``,
    ``delete_rows_action``, ``move_up_action``, ``move_down_action``,
    ``copy_action``, ``paste_action`` and ``clear_action`` work on the
    table's selection; :meth:`edit_actions` lists them for an Edit menu.
    """

    def __init__(self, document: Document, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.document = document
        self.model = TemplateTableModel(document, self)
        self.view = TemplateTableView(self)
        self.view.setModel(self.model)

        self.insert_above_action = self._action(
            "Insert Above", "Insert a template above the selected rows", "Ctrl+I",
            self.insert_above)
        self.insert_below_action = self._action(
            "Insert Below", "Insert a template below the selected rows", "Ctrl+Shift+I",
            self.insert_below)
        self.delete_rows_action = self._action(
            "Delete Rows", "Delete the selected templates", "Ctrl+-", self.delete_rows)
        self.move_up_action = self._action(
            "Move Up", "Move the selected templates up one row", "Alt+Up", self.move_up,
            "Up")
        self.move_down_action = self._action(
            "Move Down", "Move the selected templates down one row", "Alt+Down",
            self.move_down, "Down")
        self.copy_action = self._action(
            "Copy Cells", "Copy the selected cells as tab-separated text",
            QKeySequence.StandardKey.Copy, self.view.copy_selection)
        self.paste_action = self._action(
            "Paste Cells", "Paste tab-separated cells at the current cell",
            QKeySequence.StandardKey.Paste, self.view.paste_clipboard)
        self.clear_action = self._action(
            "Clear Cells", "Empty the selected input cells", None, self.view.clear_selection)

        self.context_menu = QMenu(self)
        for action in (self.insert_above_action, self.insert_below_action,
                       self.delete_rows_action, None, self.copy_action, self.paste_action,
                       self.clear_action):
            if action is None:
                self.context_menu.addSeparator()
            else:
                self.context_menu.addAction(action)
        self.view.setContextMenuPolicy(Qt.ContextMenuPolicy.CustomContextMenu)
        self.view.customContextMenuRequested.connect(self.show_context_menu)

        self._separators = [QAction(self), QAction(self)]
        for separator in self._separators:
            separator.setSeparator(True)

        self.path_input_combo = QComboBox(self)
        for label, key in PATH_INPUTS:
            self.path_input_combo.addItem(f"{label} entry", key)
        self.path_input_combo.setToolTip(
            "Type each template's arc length Δs from the previous one and its y, "
            "or its position x, y on the scene diagram")
        self.path_input_combo.currentIndexChanged.connect(self._on_path_input_chosen)

        self.toolbar = QToolBar("Templates", self)
        self.toolbar.setToolButtonStyle(Qt.ToolButtonStyle.ToolButtonTextOnly)
        for action in (self.insert_above_action, self.insert_below_action,
                       self.delete_rows_action, None, self.move_up_action,
                       self.move_down_action):
            if action is None:
                self.toolbar.addSeparator()
            else:
                self.toolbar.addAction(action)
        spacer = QWidget(self.toolbar)
        spacer.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Preferred)
        self.toolbar.addWidget(spacer)
        self.drag_factor_action = QAction("μ", self)
        self.drag_factor_action.setCheckable(True)
        self.drag_factor_action.setToolTip(
            "Show the μ column: each interval's own drag factor (blank: the case's); "
            "it stays while a template has one")
        self.drag_factor_action.toggled.connect(self._on_drag_factor_toggled)
        self.toolbar.addAction(self.drag_factor_action)
        self.toolbar.addWidget(self.path_input_combo)
        self.model.modelReset.connect(self._show_drag_factor_state)
        self._show_drag_factor_state()

        self.status_label = QLabel(self)
        self.problems_list = QListWidget(self)
        self.problems_list.setToolTip("Click a problem or warning to go to its cell")
        self._listed: list[tuple[str, bool]] | None = None  # the entries last listed
        self.problems_list.setSizePolicy(QSizePolicy.Policy.Preferred,
                                         QSizePolicy.Policy.Fixed)
        self.problems_list.setWordWrap(True)
        self.problems_list.setHorizontalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAlwaysOff)
        self.problems_list.setResizeMode(QListWidget.ResizeMode.Adjust)
        self.problems_list.itemClicked.connect(self._on_problem_clicked)
        self.problems_list.itemActivated.connect(self._on_problem_clicked)

        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.setSpacing(2)
        layout.addWidget(self.toolbar)
        layout.addWidget(self.view, 1)
        status = QHBoxLayout()
        status.setContentsMargins(4, 0, 4, 0)
        status.addWidget(self.status_label, 1)
        layout.addLayout(status)
        layout.addWidget(self.problems_list)

        document.case_changed.connect(self._on_case_changed)
        document.problems_changed.connect(self._on_problems_changed)
        document.result_changed.connect(self._on_result_changed)
        document.busy_changed.connect(self._update_status)
        self.view.selectionModel().selectionChanged.connect(self._on_selection_changed)
        self.view.selectionModel().currentChanged.connect(self._on_selection_changed)
        self.model.modelReset.connect(self._on_model_reset)
        self._on_case_changed(document.case)
        self._on_problems_changed(document.problems)
        inputs = self.model.input_columns()
        self.view.move_to(0, inputs[0] if inputs else 0)

    def show_context_menu(self, pos: QPoint) -> None:
        """The table's menu (insert above or below, delete rows, copy, paste,
        clear) at ``pos`` in the table's viewport."""
        self._update_actions()
        self.context_menu.popup(self.view.viewport().mapToGlobal(pos))

    def _on_drag_factor_toggled(self, checked: bool) -> None:
        self.model.show_drag_factor_column(checked)
        self._show_drag_factor_state()

    def _show_drag_factor_state(self) -> None:
        shown = self.model.drag_factor_column
        if self.drag_factor_action.isChecked() != shown:
            blocker = QSignalBlocker(self.drag_factor_action)
            self.drag_factor_action.setChecked(shown)
            del blocker

    def content_width(self) -> int:
        """The width [px] that shows every column of the table without scrolling."""
        view = self.view
        columns = sum(view.horizontalHeader().sectionSize(c)
                      for c in range(self.model.columnCount()))
        return (columns + view.verticalHeader().sizeHint().width() + 2 * view.frameWidth()
                + view.verticalScrollBar().sizeHint().width() + 8)

    def content_height(self) -> int:
        """The height [px] that shows the toolbar, every row and Σ of the table
        and the status line without scrolling."""
        view = self.view
        rows = view.verticalHeader().defaultSectionSize() * self.model.rowCount()
        table = (view.horizontalHeader().sizeHint().height() + rows + 2 * view.frameWidth()
                 + view.horizontalScrollBar().sizeHint().height())
        problems = self.problems_list.height() if self.problems_list.isVisibleTo(self) else 0
        return (self.toolbar.sizeHint().height() + table
                + self.status_label.sizeHint().height() + problems + 8)

    def _action(self, text: str, tip: str, shortcut: str | QKeySequence.StandardKey | None,
                slot: object, short: str | None = None) -> QAction:
        """An action of the editor; ``short`` is its toolbar text."""
        action = QAction(text, self)
        action.setIconText(short or text)
        action.setToolTip(tip)
        action.setStatusTip(tip)
        if shortcut is not None:
            action.setShortcut(QKeySequence(shortcut))
            action.setShortcutContext(Qt.ShortcutContext.WidgetWithChildrenShortcut)
            keys = action.shortcut().toString(QKeySequence.SequenceFormat.NativeText)
            action.setToolTip(f"{tip} ({keys})")
        action.triggered.connect(slot)
        self.addAction(action)
        return action

    def edit_actions(self) -> list[QAction]:
        """The table's actions for an Edit menu, in order, with separator actions between
        the groups (``menu.addAction`` each one)."""
        return [self.copy_action, self.paste_action, self.clear_action, self._separators[0],
                self.insert_above_action, self.insert_below_action, self.delete_rows_action,
                self._separators[1], self.move_up_action, self.move_down_action]

    # Row edits (each one undo step) ------------------------------------
    @property
    def case(self) -> Case:
        """The document's case."""
        return self.document.case

    def insert_above(self) -> None:
        """Insert as many templates as rows are selected, above them."""
        rows = self.view.selected_rows()
        at = rows[0] if rows else self.model.template_count
        count = max(1, len(rows))
        self._insert(at, count)

    def insert_below(self) -> None:
        """Insert as many templates as rows are selected, below them."""
        rows = self.view.selected_rows()
        at = rows[-1] + 1 if rows else self.model.template_count
        self._insert(at, max(1, len(rows)))

    def _insert(self, at: int, count: int) -> None:
        what = "a template" if count == 1 else f"{count} templates"
        drafts = moved_drafts(self.document.drafts, lambda r: r + count if r >= at else r)
        self.document.edit(insert_templates(self.case, at, count), f"Insert {what}",
                           drafts=drafts)
        self.view.select_rows(list(range(at, at + count)))

    def delete_rows(self) -> None:
        """Delete the selected templates."""
        rows = self.view.selected_rows()
        if not rows:
            return
        what = f"template {rows[0]}" if len(rows) == 1 else f"{len(rows)} templates"
        gone = set(rows)
        drafts = moved_drafts(self.document.drafts, lambda r: None if r in gone
                              else r - sum(1 for g in gone if g < r))
        self.document.edit(delete_templates(self.case, rows), f"Delete {what}", drafts=drafts)
        self.view.move_to(min(rows[0], self.model.template_count - 1),
                          max(self.view.currentIndex().column(), 0))

    def move_up(self) -> None:
        """Move the selected templates up one row."""
        self._move(-1)

    def move_down(self) -> None:
        """Move the selected templates down one row."""
        self._move(1)

    def _move(self, offset: int) -> None:
        rows = self.view.selected_rows()
        if not rows or rows[0] + offset < 0 or rows[-1] + offset >= self.model.template_count:
            return
        case = self.case
        order = list(range(self.model.template_count))  # order[new row] = old row
        for row in (rows if offset < 0 else reversed(rows)):
            case = move_template(case, row, offset)
            order.insert(row + offset, order.pop(row))
        way = "up" if offset < 0 else "down"
        what = f"template {rows[0]}" if len(rows) == 1 else f"{len(rows)} templates"
        drafts = moved_drafts(self.document.drafts, order.index)
        self.document.edit(case, f"Move {what} {way}", drafts=drafts)
        self.view.select_rows([r + offset for r in rows])

    # Reacting to the document ------------------------------------------
    def _on_path_input_chosen(self, index: int) -> None:
        key = self.path_input_combo.itemData(index)
        if key and key != self.case.path_input:
            label = {k: lbl for lbl, k in PATH_INPUTS}[key]
            self.document.edit(with_path_input(self.case, key), f"Enter templates as {label}")

    def _on_case_changed(self, case: Case) -> None:
        with QSignalBlocker(self.path_input_combo):
            index = self.path_input_combo.findData(case.path_input)
            self.path_input_combo.setCurrentIndex(max(index, 0))
        self._update_actions()

    def _on_result_changed(self, _result: object) -> None:
        self._on_problems_changed(self.document.problems)

    def _on_problems_changed(self, problems: list[Problem]) -> None:
        warnings = warnings_of(self.document)
        entries = ([(self.model.problem_text(p), False) for p in problems]
                   + [(self.model.problem_text(w), True) for w in warnings])
        if entries != self._listed:  # an edit that changes neither lays nothing out again
            self._listed = entries
            self._list(problems, warnings, entries)
        self._update_status()

    def _list(self, problems: list[Problem], warnings: list[PlausibilityWarning],
              entries: list[tuple[str, bool]]) -> None:
        self.problems_list.clear()
        icon = self.style().standardIcon(QStyle.StandardPixmap.SP_MessageBoxWarning)
        places: list[Problem | PlausibilityWarning] = [*problems, *warnings]
        for (text, warning), where in zip(entries, places, strict=True):
            item = QListWidgetItem(text)
            item.setData(Qt.ItemDataRole.UserRole, (where.row, where.field))
            if warning:
                item.setIcon(icon)
                item.setForeground(WARNING_TEXT)
                item.setToolTip(f"{text}\n{WARNING_TIP}")
            else:
                item.setForeground(PROBLEM_TEXT)
                item.setToolTip(text)
            self.problems_list.addItem(item)
        self.problems_list.setVisible(bool(entries))
        if entries:  # as tall as its first five entries (wrapped); it scrolls past that
            line = self.fontMetrics().height()
            width = max(self.problems_list.viewport().width(), 200)
            lines = sum(max(1, -(-self.fontMetrics().horizontalAdvance(
                self.problems_list.item(i).text()) // (width - 8)))
                for i in range(min(len(entries), 5)))
            frame = 2 * self.problems_list.frameWidth()
            self.problems_list.setFixedHeight(min(lines, 7) * (line + 2) + frame + 4)

    def is_warning(self, index: int) -> bool:
        """Whether the list's entry ``index`` is a plausibility warning (not a problem)."""
        return bool(self._listed and self._listed[index][1])

    def _update_status(self, *_: object) -> None:
        count = len(self.document.problems)
        if not count:
            if not self.document.checked:
                # "No problems." only once the case solved: its solve can still find some.
                text = "Checking…"
            else:
                warnings = warnings_of(self.document)
                text = (f"No problems; {summary(warnings)}: values outside their usual range "
                        "(the case is solved as it is)." if warnings else "No problems.")
        else:
            what = "1 problem" if count == 1 else f"{count} problems"
            shown = ("the results shown are from the last case that solved"
                     if self.document.result is not None else "nothing can be solved yet")
            text = f"{what}: {shown}."
        if self.status_label.text() != text:
            self.status_label.setText(text)

    def _on_problem_clicked(self, item: QListWidgetItem) -> None:
        row, field = item.data(Qt.ItemDataRole.UserRole)
        if row is None:
            return
        column = self.model.column_of(field) if field else None
        self.view.move_to(row, column if column is not None else 0)
        self.view.setFocus()

    def _on_model_reset(self) -> None:
        self._update_actions()

    def _on_selection_changed(self, *_args: object) -> None:
        self._update_actions()

    def _update_actions(self) -> None:
        rows = self.view.selected_rows()
        count = self.model.template_count
        self.delete_rows_action.setEnabled(bool(rows))
        self.move_up_action.setEnabled(bool(rows) and rows[0] > 0)
        self.move_down_action.setEnabled(bool(rows) and rows[-1] < count - 1)
