"""The template table editor: Table 1 with spreadsheet habits, a toolbar and
the list of problems.

:class:`~otm.gui.template_view.TemplateTableView` is the table, with a
spreadsheet's keys (Enter, Tab, F2, Delete, Ctrl+C, Ctrl+V; its module says
how each behaves).

Emptying a cell writes NaN into the case as one undoable edit (the same
empty value :func:`otm.core.model.edit.set_template_values` gives new rows): the cell
shows empty and red, "is empty" is listed as a problem, and Ctrl+Z brings the
numbers back. Text that is no number is kept as a draft of its cell; it
too is undone and redone, and moves with its template when rows are
inserted, deleted or moved.

:class:`TemplateEditor` puts a toolbar (insert, delete and move rows; the μ
column of each interval's drag factor; Δs, y or x, y entry) above the view
and the problems list under it: the problems in red, then the solved case's
plausibility warnings in amber with a warning icon (values outside their
usual range; the case still solves). Its actions
(``insert_above_action`` … ``paste_action``; :meth:`TemplateEditor.edit_actions`)
are meant for the main window's Edit menu too.
"""

from __future__ import annotations

from PySide6.QtCore import (
    QPoint,
    QSignalBlocker,
    Qt,
)
from PySide6.QtGui import (
    QAction,
    QKeySequence,
)
from PySide6.QtWidgets import (
    QComboBox,
    QHBoxLayout,
    QLabel,
    QListWidget,
    QListWidgetItem,
    QMenu,
    QSizePolicy,
    QStyle,
    QToolBar,
    QVBoxLayout,
    QWidget,
)

from otm.core import Case, Problem
from otm.core.analysis.plausibility import PlausibilityWarning
from otm.core.model.edit import delete_templates, insert_templates, move_template, with_path_input

from .document import Document, moved_drafts
from .plausibility import WARNING_TEXT, WARNING_TIP, summary, warnings_of
from .template_marks import PROBLEM_TEXT
from .template_model import TemplateTableModel
from .template_view import TemplateTableView, parse_block

PATH_INPUTS = (("Δs, y", "ds_y"), ("x, y", "xy"))
"""The entry modes of the switch: label and ``Case.path_input``."""

__all__ = ["PATH_INPUTS", "TemplateEditor", "TemplateTableView", "parse_block"]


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
