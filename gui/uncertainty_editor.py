"""The Monte Carlo panel's distribution editor: the case's uncertainty block
as a table, one row per uncertain input.

Each row says which input varies, its distribution and the distribution's
parameters, in the case's units (feet or metres, degrees, roll numbers;
docs/case-file.md). Every change is one undoable :meth:`Document.edit` of
the whole block; an entry :func:`otm.core.analysis.uncertainty_specs.specs_of`
rejects is shown red with its message under the table.

The inputs the block may name, their entries and conversions are in
:mod:`otm.gui.uncertainty_inputs`.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from typing import Any

from PySide6.QtCore import QSignalBlocker, Qt
from PySide6.QtGui import QBrush, QColor, QStandardItemModel
from PySide6.QtWidgets import (
    QAbstractItemView,
    QComboBox,
    QHBoxLayout,
    QHeaderView,
    QLabel,
    QPushButton,
    QTableWidgetItem,
    QVBoxLayout,
    QWidget,
)

from otm.core import Case, Problem
from otm.core.analysis.uncertainty_specs import DISTRIBUTIONS, EXAMPLE_UNCERTAINTY
from otm.core.model.units import Quantity, UnitSystem

from .case_field_widgets import INVALID_COLOR
from .document import Document
from .solutions_table import display_units
from .uncertainty_inputs import (
    COLUMNS,
    DIST_COLUMN,
    GROUP_INPUTS,
    INPUT_COLUMN,
    INPUTS,
    NOMINAL_COLUMN,
    PARAMETERS,
    UNIT_COLUMN,
    BlockTable,
    TableComboBox,
    as_number,
    block_problems,
    convert_entry,
    input_spec,
    is_example_scene,
    new_entry,
    nominal_value,
    offered_inputs,
    rounded,
)

INVALID_BRUSH = QBrush(QColor("#ffebee"))
UNUSED_BRUSH = QBrush(QColor("#f0f0f0"))
CASE_VALUE_COLOR = QColor("#909090")
"""The "Case value" column's text: shown, not edited here."""


class DistributionEditor(QWidget):
    """The case's uncertainty block: its table, Add input / Remove / the
    suggested example block, and the block's problems under them.

    It shows the document's case when told (:meth:`show_case`, on every
    ``case_changed``) and edits it only through ``document.edit``, one undo
    step per change. Widgets: ``table``, ``add_button``, ``remove_button``,
    ``example_button``, ``problems_label``.
    """

    def __init__(self, document: Document, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.document = document
        self._problems: list[Problem] = []
        self._shown_key: tuple[Any, ...] | None = None
        self._keys: list[str] = []
        self._build()
        self.show_case(document.case)

    # Building ------------------------------------------------------------
    def _column_widths(self) -> list[int]:
        """Widths [px] of the block's columns that show their longest texts whole:
        every input's name and distribution in its combo box, "each x, y"."""
        metrics = self.fontMetrics()

        def widest(texts: object, pad: int) -> int:
            return max(metrics.horizontalAdvance(str(t)) for t in texts) + pad  # type: ignore[attr-defined]

        combo = 36  # the combo box's frame and arrow
        return [widest([s.label for s in INPUTS], combo),
                widest(DISTRIBUTIONS, combo),
                *[widest([p, "-0.00"], 12) for p in PARAMETERS],
                widest(["Unit", "deg/s", "km/h", "rolls"], 12),
                widest(["Case value", *[s.nominal_text for s in GROUP_INPUTS]], 14)]

    def _build(self) -> None:
        self.table = BlockTable(0, len(COLUMNS))
        self.table.setHorizontalHeaderLabels(list(COLUMNS))
        self.table.setSelectionBehavior(QAbstractItemView.SelectionBehavior.SelectRows)
        self.table.setSelectionMode(QAbstractItemView.SelectionMode.SingleSelection)
        self.table.verticalHeader().setVisible(False)
        self.table.verticalHeader().setDefaultSectionSize(
            self.table.fontMetrics().height() + 12)
        header = self.table.horizontalHeader()
        header.setSectionResizeMode(QHeaderView.ResizeMode.Interactive)
        header.setStretchLastSection(True)
        for column, width in enumerate(self._column_widths()):
            self.table.setColumnWidth(column, width)
        tips = {"Case value": "The case's own value of the input (a normal distribution is "
                              "centred on it)",
                "sd": "sd: standard deviation around the case's value (normal)",
                **{name: f"{name}: an absolute value (uniform, triangular)"
                   for name in ("min", "mode", "max")}}
        for name, tip in tips.items():
            header_item = self.table.horizontalHeaderItem(COLUMNS.index(name))
            if header_item is not None:
                header_item.setToolTip(tip)
        self.table.setMinimumHeight(self.table.height_for(3))
        self.table.itemChanged.connect(self._on_item_changed)
        self.table.itemSelectionChanged.connect(self.update_buttons)

        self.add_button = QPushButton("Add input")
        self.add_button.setToolTip("Add a row for an input not yet in the block")
        self.add_button.clicked.connect(self.add_row)
        self.remove_button = QPushButton("Remove")
        self.remove_button.setToolTip("Remove the selected row from the block")
        self.remove_button.clicked.connect(self.remove_selected_row)
        self.example_button = QPushButton("Use suggested example block")
        self.example_button.setToolTip(
            "The paper case's uncertainty block (drag factor, CG height, seat, γ, templates "
            "and point of rest), as docs/case-file.md shows it")
        self.example_button.clicked.connect(self.use_example_block)
        buttons = QHBoxLayout()
        buttons.setContentsMargins(0, 0, 0, 0)
        buttons.addWidget(self.add_button)
        buttons.addWidget(self.remove_button)
        buttons.addStretch(1)
        buttons.addWidget(self.example_button)

        self.problems_label = QLabel()
        self.problems_label.setWordWrap(True)
        self.problems_label.setTextFormat(Qt.TextFormat.PlainText)
        self.problems_label.setStyleSheet(f"QLabel {{ color: {INVALID_COLOR}; }}")
        self.problems_label.hide()

        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.setSpacing(4)
        layout.addWidget(self.table, 1)
        layout.addLayout(buttons)
        layout.addWidget(self.problems_label)

    # The block -----------------------------------------------------------
    @property
    def system(self) -> UnitSystem:
        """The unit system the block is written in (the case's)."""
        return display_units(self.document)

    def block(self) -> dict[str, Any]:
        """A copy of the case's block (entries copied too; the case's is never changed)."""
        block = self.document.case.uncertainty or {}
        return {k: dict(v) if isinstance(v, Mapping) else v for k, v in block.items()}

    def block_reason(self) -> str | None:
        """Why the block cannot be run as it is (None: it can)."""
        if self._problems:
            return "Fix the red rows of the uncertainty block first"
        if not self.document.case.uncertainty:
            return "Add an uncertain input first"
        return None

    def _commit(self, block: dict[str, Any], text: str) -> None:
        """Make ``block`` the case's block as one undo step (None when empty)."""
        case = self.document.case
        self.document.edit(dataclasses.replace(case, uncertainty=block or None),
                           f"Uncertainty: {text}")

    def add_row(self) -> None:
        """Add the first offered input not yet in the block (normal, a default sd)."""
        block = self.block()
        free = [s.key for s in offered_inputs(self.document.case) if s.key not in block]
        if not free:
            return
        key = free[0]
        block[key] = new_entry(self.document.case, key, self.system)
        self._commit(block, f"add {key}")
        self.table.selectRow(list(block).index(key))

    def remove_selected_row(self) -> None:
        """Remove the selected row's input from the block."""
        row = self.table.currentRow()
        if not 0 <= row < len(self._keys):
            return
        key = self._keys[row]
        block = self.block()
        block.pop(key, None)
        self._commit(block, f"remove {key}")

    def use_example_block(self) -> None:
        """Replace the block by :data:`otm.core.analysis.uncertainty_specs.EXAMPLE_UNCERTAINTY`."""
        block = {k: dict(v) for k, v in EXAMPLE_UNCERTAINTY.items()}
        self._commit(block, "use the example block")

    def set_input(self, row: int, key: str) -> None:
        """Vary ``key`` in row ``row`` instead (a fresh entry of the same
        distribution where the new input allows it)."""
        old_key = self._keys[row]
        if key == old_key or key in self._keys:
            return
        case, system = self.document.case, self.system
        block = self.block()
        old = block.get(old_key)
        dist = old.get("dist") if isinstance(old, Mapping) else "normal"
        spec = input_spec(case, key)
        if dist not in DISTRIBUTIONS or (spec is not None and spec.group):
            dist = "normal"
        entry = convert_entry(case, key, new_entry(case, key, system), str(dist), system)
        block = {key if k == old_key else k: entry if k == old_key else v
                 for k, v in block.items()}
        self._commit(block, f"{old_key} → {key}")

    def set_distribution(self, row: int, dist: str) -> None:
        """Give row ``row`` a ``dist`` distribution of about the same spread."""
        key = self._keys[row]
        block = self.block()
        old = block.get(key)
        if isinstance(old, Mapping) and old.get("dist") == dist:
            return
        block[key] = convert_entry(self.document.case, key, old, dist, self.system)
        self._commit(block, f"{key} → {dist}")

    def set_parameter(self, row: int, name: str, value: float) -> None:
        """Set parameter ``name`` (min, mode, max or sd) of row ``row`` [case units]."""
        key = self._keys[row]
        block = self.block()
        entry = block.get(key)
        if not isinstance(entry, dict):
            entry = {"dist": "normal"}
        if entry.get(name) == value:
            return
        entry[name] = value
        block[key] = entry
        self._commit(block, f"{key} {name}")

    # Showing the block ---------------------------------------------------------
    def show_case(self, case: Case) -> None:
        """Show ``case``'s block and its problems (the table is filled anew
        only when what it shows changed)."""
        self._problems = block_problems(case)
        system = self.system
        segments = tuple(i for i, t in enumerate(case.templates) if t.drag_factor is not None)
        key = (repr(case.uncertainty), system.name, repr(self._problems), segments,
               tuple(nominal_value(case, k, system) for k in (case.uncertainty or {})))
        if key != self._shown_key:
            self._shown_key = key
            self._fill_table()
        self._show_problems()
        self.update_buttons()

    def _fill_table(self) -> None:
        case, system = self.document.case, self.system
        block = case.uncertainty or {}
        self._keys = [str(k) for k in block]
        by_key: dict[str, list[str]] = {}
        for p in self._problems:
            by_key.setdefault(str(p.field), []).append(p.message)
        current = self.table.currentRow()
        with QSignalBlocker(self.table):
            self.table.clearContents()
            self.table.setRowCount(len(self._keys))
            for row, key in enumerate(self._keys):
                self._fill_row(row, key, block[key], by_key.get(key, []), case, system)
            if 0 <= current < len(self._keys):
                self.table.setCurrentCell(current, max(self.table.currentColumn(), 0))
        self.table.updateGeometry()  # its size hint follows the number of rows

    def _fill_row(self, row: int, key: str, entry: object, messages: list[str], case: Case,
                  system: UnitSystem) -> None:
        spec = input_spec(case, key)
        tip = "\n".join(messages)
        invalid = bool(messages)

        inputs = TableComboBox()
        inputs.setToolTip(tip or key)
        model = inputs.model()
        offered = offered_inputs(case)
        for s in offered:
            inputs.addItem(s.label, s.key)
            inputs.setItemData(inputs.count() - 1, s.key, Qt.ItemDataRole.ToolTipRole)
            if s.key in self._keys and s.key != key and isinstance(model, QStandardItemModel):
                model.item(inputs.count() - 1).setEnabled(False)  # already a row
        if all(s.key != key for s in offered):
            inputs.addItem(spec.label if spec is not None else key, key)
        inputs.setCurrentIndex(inputs.findData(key))
        inputs.currentIndexChanged.connect(
            lambda _i, box=inputs, r=row: self.set_input(r, str(box.currentData())))
        self.table.setCellWidget(row, INPUT_COLUMN, self._tinted(inputs, invalid))

        dist = entry.get("dist") if isinstance(entry, Mapping) else None
        dists = TableComboBox()
        dists.setToolTip(tip or "uniform: min to max; normal: sd around the case's value; "
                         "triangular: min, mode, max")
        model = dists.model()
        for name in DISTRIBUTIONS:
            dists.addItem(name, name)
            if spec is not None and spec.group and name != "normal" \
                    and isinstance(model, QStandardItemModel):
                model.item(dists.count() - 1).setEnabled(False)
        if dist not in DISTRIBUTIONS:
            dists.addItem(str(dist) if dist is not None else "?", None)
        dists.setCurrentIndex(dists.findData(dist) if dist in DISTRIBUTIONS
                              else dists.count() - 1)
        dists.currentIndexChanged.connect(
            lambda _i, box=dists, r=row: self._on_dist_chosen(r, box.currentData()))
        self.table.setCellWidget(row, DIST_COLUMN, self._tinted(dists, invalid))

        used = DISTRIBUTIONS.get(str(dist), ())
        values = entry if isinstance(entry, Mapping) else {}
        for name in PARAMETERS:
            column = COLUMNS.index(name)
            item = QTableWidgetItem()
            item.setTextAlignment(Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter)
            if name in used or name in values:
                value = values.get(name)
                number = as_number(value)
                item.setText(f"{number:g}" if number is not None else
                             "" if value is None else repr(value))
                if name in used:
                    item.setToolTip(tip or f"{name} of the {dist} distribution")
                else:
                    item.setFlags(item.flags() & ~Qt.ItemFlag.ItemIsEditable)
                    item.setToolTip(tip or f"not a parameter of a {dist} distribution")
                if invalid:
                    item.setBackground(INVALID_BRUSH)
            else:
                item.setFlags(Qt.ItemFlag.ItemIsEnabled | Qt.ItemFlag.ItemIsSelectable)
                item.setBackground(UNUSED_BRUSH)
                item.setToolTip(f"a {dist} distribution has no {name}")
            self.table.setItem(row, column, item)

        quantity: Quantity = spec.quantity if spec is not None else "none"
        unit = QTableWidgetItem(system.label(quantity))
        unit.setFlags(Qt.ItemFlag.ItemIsEnabled | Qt.ItemFlag.ItemIsSelectable)
        self.table.setItem(row, UNIT_COLUMN, unit)
        nominal = nominal_value(case, key, system)
        text = (spec.nominal_text if spec is not None and spec.group else
                "—" if nominal is None else f"{rounded(nominal, 5):g}")
        shown = QTableWidgetItem(text)
        shown.setFlags(Qt.ItemFlag.ItemIsEnabled | Qt.ItemFlag.ItemIsSelectable)
        shown.setForeground(CASE_VALUE_COLOR)
        shown.setTextAlignment(Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter)
        self.table.setItem(row, NOMINAL_COLUMN, shown)
        if invalid:
            for fixed in (unit, shown):
                fixed.setBackground(INVALID_BRUSH)
                fixed.setToolTip(tip)

    @staticmethod
    def _tinted(box: QComboBox, invalid: bool) -> QComboBox:
        box.setProperty("invalid", invalid)
        if invalid:
            box.setStyleSheet(f"QComboBox {{ background: #ffebee; color: {INVALID_COLOR}; }}")
        return box

    def row_of(self, key: str) -> int:
        """The table row of input ``key`` (-1 if it is not in the block)."""
        return self._keys.index(key) if key in self._keys else -1

    def row_is_invalid(self, row: int) -> bool:
        """Whether row ``row`` is marked as a problem (red)."""
        box = self.table.cellWidget(row, INPUT_COLUMN)
        return bool(box is not None and box.property("invalid"))

    def _on_dist_chosen(self, row: int, dist: object) -> None:
        if isinstance(dist, str):
            self.set_distribution(row, dist)

    def _on_item_changed(self, item: QTableWidgetItem) -> None:
        column = item.column()
        if COLUMNS[column] not in PARAMETERS or not 0 <= item.row() < len(self._keys):
            return
        typed, row, name = item.text(), item.row(), COLUMNS[column]
        try:
            value = float(typed.strip().replace(",", "."))
        except ValueError:
            value = math.nan
        if not math.isfinite(value):
            self._shown_key = None
            self._fill_table()  # puts the block's number back (``item`` is gone now)
            self.show_message(f"{typed!r} is not a number; the {name} of "
                              f"{self._keys[row]} was not changed.")
            return
        self.set_parameter(row, name, value)

    def show_message(self, text: str) -> None:
        """Say ``text`` where the block's problems are (until the next change)."""
        self.problems_label.setText(text)
        self.problems_label.show()

    def _show_problems(self) -> None:
        messages = [f"{p.where}: {p.message}" for p in self._problems]
        self.problems_label.setText("\n".join(messages))
        self.problems_label.setVisible(bool(messages))

    def update_buttons(self) -> None:
        """Remove for a selected row, Add while an input is free, the example
        block for the paper case's scene when it has another block."""
        case = self.document.case
        block = case.uncertainty or {}
        self.remove_button.setEnabled(0 <= self.table.currentRow() < len(self._keys))
        self.add_button.setEnabled(any(s.key not in block for s in offered_inputs(case)))
        example = is_example_scene(case)
        self.example_button.setVisible(example)
        self.example_button.setEnabled(example and block != EXAMPLE_UNCERTAINTY)
