"""The Monte Carlo panel: the case's uncertainty block, a run, its clusters.

The top half edits the case's ``uncertainty`` block (docs/case-file.md), one
row per uncertain input: which input, its distribution and the
distribution's parameters, in the case's units (feet or metres, degrees,
roll numbers). Every change is one undoable :meth:`Document.edit` of the
whole block; an entry :func:`otm.core.analysis.uncertainty.specs_of` rejects is shown red
with its message, and Run waits until it is fixed.

The bottom half runs :func:`otm.core.analysis.uncertainty.run_uncertainty` on a worker
thread (the window never freezes), shows its progress and can cancel it,
and shows the result: a histogram of the ejection roll number of every
solution of every draw, the clusters (probability, median and 5–95 % range
of roll number, time, speeds and distances) and the share of draws without
a solution. A result whose case is no longer the document's case is marked
out of date. The panel reads results; it computes no physics.

The inputs the block may name, their entries and the block's table are in
:mod:`otm.gui.uncertainty_inputs`; the clusters table's statistics in
:mod:`otm.gui.uncertainty_views`.
"""

from __future__ import annotations

import dataclasses
import math
import threading
from collections.abc import Mapping
from typing import Any, Final

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QSignalBlocker, QSize, Qt, Signal
from PySide6.QtGui import QBrush, QColor, QResizeEvent, QStandardItemModel
from PySide6.QtWidgets import (
    QAbstractItemView,
    QApplication,
    QComboBox,
    QFrame,
    QGroupBox,
    QHBoxLayout,
    QHeaderView,
    QLabel,
    QProgressBar,
    QPushButton,
    QScrollArea,
    QSpinBox,
    QSplitter,
    QTableWidgetItem,
    QVBoxLayout,
    QWidget,
)

from otm.core import Case, CaseError, Problem, Result
from otm.core.analysis.uncertainty import (
    DISTRIBUTIONS,
    EXAMPLE_UNCERTAINTY,
    Cancelled,
    UncertaintyResult,
    baseline_candidates,
    run_uncertainty,
)
from otm.core.files.saved_run import is_current
from otm.core.files.tables import format_number
from otm.core.model.units import Quantity, UnitSystem

from .document import Document
from .parameters import INVALID_COLOR
from .selection import Selection
from .solutions_table import display_units
from .uncertainty_inputs import (
    COLUMNS,
    DIST_COLUMN,
    GROUP_INPUTS,
    INPUT_BY_KEY,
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
    rounded,
)
from .uncertainty_views import (
    CLUSTER_STATISTICS,
    HISTOGRAM_BIN,
    LABEL_MIN_PROBABILITY,
    SOLUTION_COLUMN_BY_KEY,
    FittedTable,
    cluster_range,
    column_header,
    signed_text,
)

PROGRESS_FORMAT: Final = "%v / %m"
"""The progress bar's text: draws solved of draws (short enough for a narrow bar)."""


INVALID_BRUSH = QBrush(QColor("#ffebee"))
UNUSED_BRUSH = QBrush(QColor("#f0f0f0"))
FADED = QColor("#909090")
OUT_OF_DATE_STYLE = ("QLabel { background: #FFF3CD; color: #7A4B00; border: 1px solid #E0B252;"
                     " padding: 1px 6px; font-weight: bold; }")

DRAWS_RANGE: Final = (100, 100_000)
DEFAULT_DRAWS: Final = 2_000
DEFAULT_SEED: Final = 1


def _count(n: int, word: str) -> str:
    return f"{n:,} {word}" if n == 1 else f"{n:,} {word}s"


# The panel ----------------------------------------------------------------------


class UncertaintyPanel(QWidget):
    """The case's uncertainty block, a Monte Carlo run over it, and its result.

    Signals: ``result_ready(UncertaintyResult)`` when a run has finished;
    ``running_changed(bool)`` when a run starts or ends (finished, cancelled
    or failed). Widgets the main window and tests use: ``table`` (the block),
    ``draws_box``, ``seed_box``, ``run_button``, ``cancel_button``,
    ``progress``, ``histogram`` (a :class:`pyqtgraph.PlotWidget`; its bars
    are ``histogram_curve``), ``clusters_table``; ``last_result`` is the
    last finished run's result (None before) and ``result_case`` the case
    it was run on.
    """

    result_ready = Signal(object)
    running_changed = Signal(bool)
    _run_progress = Signal(int, int, int)  # run id, done draws, total draws
    _run_finished = Signal(int, object)
    _run_cancelled = Signal(int)
    _run_failed = Signal(int, str)

    def __init__(self, document: Document, selection: Selection | None = None,
                 parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.document = document
        self.selection = selection
        self._shown_run: UncertaintyResult | None = None
        self._currency: tuple[Case | None, UncertaintyResult | None, bool] = (None, None, True)
        self.state = "idle"
        """"idle", "running", "cancelling", "cancelled", "done" or "failed"."""
        self._run_id = 0
        self._cancel_event: threading.Event | None = None
        self._thread: threading.Thread | None = None
        self._problems: list[Problem] = []
        self._shown_key: tuple[Any, ...] | None = None
        self._keys: list[str] = []
        self._histogram_labels: list[pg.TextItem] = []
        self._nominal_lines: list[pg.InfiniteLine] = []
        self._build()

        self._run_progress.connect(self._on_run_progress)
        self._run_finished.connect(self._on_run_finished)
        self._run_cancelled.connect(self._on_run_cancelled)
        self._run_failed.connect(self._on_run_failed)
        document.case_changed.connect(self._on_case_changed)
        document.result_changed.connect(self._on_result_changed)
        document.problems_changed.connect(self._on_problems_changed)
        app = QApplication.instance()
        if app is not None:
            app.aboutToQuit.connect(self.cancel)
        self._on_case_changed(document.case)
        self._on_result_changed(document.result)
        self._show_result()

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
        inputs = QGroupBox("Uncertain inputs (in the case's units)")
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
        self.table.itemSelectionChanged.connect(self._update_buttons)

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

        self.draws_box = QSpinBox()
        self.draws_box.setRange(*DRAWS_RANGE)
        self.draws_box.setValue(DEFAULT_DRAWS)
        self.draws_box.setSingleStep(500)
        self.draws_box.setGroupSeparatorShown(True)
        self.draws_box.setToolTip("How many cases to draw and solve (100 to 100,000)")
        self.seed_box = QSpinBox()
        self.seed_box.setRange(0, 2**31 - 1)
        self.seed_box.setValue(DEFAULT_SEED)
        self.seed_box.setToolTip("The random seed: the same block, draws and seed give the "
                                 "same result")
        self.run_button = QPushButton("Run")
        self.run_button.setDefault(True)
        self.run_button.clicked.connect(self.run)
        self.cancel_button = QPushButton("Cancel")
        self.cancel_button.setEnabled(False)
        self.cancel_button.clicked.connect(self.cancel)
        self.progress = QProgressBar()
        self.progress.setRange(0, DEFAULT_DRAWS)
        self.progress.setValue(0)
        self.progress.setFormat(PROGRESS_FORMAT)
        self.progress.setTextVisible(True)
        self.progress.setToolTip("Draws solved, of the draws of the run")
        self.progress.setMinimumWidth(80)  # the row fits a 1366-px screen's dock
        run_row = QHBoxLayout()
        run_row.setContentsMargins(0, 0, 0, 0)
        run_row.addWidget(QLabel("Draws"))
        run_row.addWidget(self.draws_box)
        run_row.addWidget(QLabel("Seed"))
        run_row.addWidget(self.seed_box)
        run_row.addWidget(self.run_button)
        run_row.addWidget(self.cancel_button)
        run_row.addWidget(self.progress, 1)

        top = QVBoxLayout(inputs)
        top.setContentsMargins(6, 6, 6, 6)
        top.setSpacing(4)
        top.addWidget(self.table, 1)
        top.addLayout(buttons)
        top.addWidget(self.problems_label)
        top.addLayout(run_row)

        results = QGroupBox("Monte Carlo result")
        self.summary_label = QLabel()
        self.summary_label.setWordWrap(True)
        self.summary_label.setTextFormat(Qt.TextFormat.PlainText)
        self.out_of_date_mark = QLabel("out of date (the case changed) — Run again for the "
                                       "case as it is now")
        self.out_of_date_mark.setWordWrap(True)
        self.out_of_date_mark.setStyleSheet(OUT_OF_DATE_STYLE)
        self.out_of_date_mark.setToolTip("The case was edited after this run; run again to "
                                         "see the edited case's clusters")
        self.out_of_date_mark.hide()
        self.baseline_label = QLabel()
        self.baseline_label.setWordWrap(True)
        self.baseline_label.setTextFormat(Qt.TextFormat.PlainText)
        self.baseline_label.setToolTip(
            "What a longitudinal-only model (no yaw, no lateral match; Funk and Luepke's "
            "kind) reports for the nominal case, against this model's solutions")
        self.baseline_label.setStyleSheet("QLabel { color: #505050; }")

        self.histogram = pg.PlotWidget()
        self.histogram.setBackground("w")
        self.histogram.setMinimumHeight(140)
        plot = self.histogram.getPlotItem()
        # Short enough for a narrow dock; the tooltip says what the lines are.
        plot.setTitle("Ejection roll number, all draws", color="#202020", size="9pt")
        self.histogram.setToolTip("Bars: every solution of every draw, as a share of the "
                                  "draws. Dashed lines: the nominal case's solutions.")
        for name in ("left", "bottom"):
            axis = plot.getAxis(name)
            axis.setPen(pg.mkPen("#202020"))
            axis.setTextPen(pg.mkPen("#202020"))
            axis.enableAutoSIPrefix(False)
        plot.setLabel("bottom", f"|roll number| at ejection (rolls; bins of {HISTOGRAM_BIN:g})",
                      color="#202020")
        plot.setLabel("left", "% of draws", color="#202020")
        plot.showGrid(x=True, y=True, alpha=0.15)
        plot.setMouseEnabled(x=True, y=False)
        self.histogram_curve = pg.PlotDataItem(
            [0.0, 1.0], [0.0], stepMode="center", fillLevel=0.0, pen=pg.mkPen("#0072B2"),
            brush=pg.mkBrush(0, 114, 178, 110), name="solutions of all draws")
        self.histogram_curve.setData([], [], stepMode="center")
        plot.addItem(self.histogram_curve)

        self.clusters_caption = QLabel("Clusters, in time order: median, and under it the "
                                       "5–95 % range")
        self.clusters_caption.setStyleSheet("QLabel { color: #505050; }")
        self.clusters_table = FittedTable(0, 2 + len(CLUSTER_STATISTICS))
        self.clusters_table.verticalHeader().setVisible(False)
        self.clusters_table.setEditTriggers(QAbstractItemView.EditTrigger.NoEditTriggers)
        self.clusters_table.setSelectionBehavior(QAbstractItemView.SelectionBehavior.SelectRows)
        self.clusters_table.setSelectionMode(QAbstractItemView.SelectionMode.SingleSelection)
        self.clusters_table.setWordWrap(True)
        self.clusters_table.verticalHeader().setDefaultSectionSize(
            2 * self.clusters_table.fontMetrics().lineSpacing() + 8)
        self.clusters_table.horizontalHeader().setMinimumSectionSize(28)
        self.clusters_table.itemSelectionChanged.connect(self._on_cluster_selected)

        bottom = QVBoxLayout(results)
        bottom.setContentsMargins(6, 6, 6, 6)
        bottom.setSpacing(4)
        bottom.addWidget(self.out_of_date_mark)
        bottom.addWidget(self.summary_label)
        bottom.addWidget(self.baseline_label)
        splitter_bottom = QSplitter(Qt.Orientation.Vertical)
        splitter_bottom.setChildrenCollapsible(False)
        splitter_bottom.addWidget(self.histogram)
        self.results_splitter = splitter_bottom
        clusters = QWidget()
        cl = QVBoxLayout(clusters)
        cl.setContentsMargins(0, 0, 0, 0)
        cl.setSpacing(2)
        cl.addWidget(self.clusters_caption)
        cl.addWidget(self.clusters_table, 1)
        splitter_bottom.addWidget(clusters)
        splitter_bottom.setStretchFactor(0, 1)
        splitter_bottom.setStretchFactor(1, 1)
        bottom.addWidget(splitter_bottom, 1)

        splitter = QSplitter(Qt.Orientation.Vertical)
        splitter.setChildrenCollapsible(False)
        splitter.addWidget(inputs)
        self.inputs_box = inputs
        splitter.addWidget(results)
        splitter.setStretchFactor(0, 0)
        splitter.setStretchFactor(1, 1)
        # In a dock too small for it the panel scrolls rather than squeezes.
        self.scroll_area = QScrollArea()
        self.scroll_area.setWidgetResizable(True)
        self.scroll_area.setFrameShape(QFrame.Shape.NoFrame)
        self.scroll_area.setWidget(splitter)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(2, 2, 2, 2)
        layout.addWidget(self.scroll_area)
        self.splitter = splitter
        self._wide: bool | None = None

    def _arrange(self) -> None:
        """Inputs above the result in a tall dock, beside it in a wide one
        (and the histogram beside the clusters)."""
        wide = self.width() >= 1450 and self.width() >= 1.8 * self.height()
        if wide == self._wide:
            return
        self._wide = wide
        horizontal, vertical = Qt.Orientation.Horizontal, Qt.Orientation.Vertical
        self.splitter.setOrientation(horizontal if wide else vertical)
        self.results_splitter.setOrientation(horizontal if wide else vertical)
        if wide:
            # The clusters table as wide as its columns, the histogram the rest.
            rest = max(self.width() - 580, 300)
            self.splitter.setSizes([580, rest])
            table = min(660, rest - 240)
            self.results_splitter.setSizes([rest - table, table])
        else:
            top = min(self.inputs_box.sizeHint().height(), int(0.42 * self.height()))
            rest = max(self.height() - top, 200)
            self.splitter.setSizes([top, rest])
            self.results_splitter.setSizes([int(0.55 * (rest - 70)), int(0.45 * (rest - 70))])

    def resizeEvent(self, event: QResizeEvent) -> None:  # noqa: N802 (Qt's name)
        super().resizeEvent(event)
        self._arrange()

    # The block -----------------------------------------------------------
    @property
    def system(self) -> UnitSystem:
        """The unit system the block is written in (the case's)."""
        return display_units(self.document)

    def block(self) -> dict[str, Any]:
        """A copy of the case's block (entries copied too; the case's is never changed)."""
        block = self.document.case.uncertainty or {}
        return {k: dict(v) if isinstance(v, Mapping) else v for k, v in block.items()}

    def _commit(self, block: dict[str, Any], text: str) -> None:
        """Make ``block`` the case's block as one undo step (None when empty)."""
        case = self.document.case
        self.document.edit(dataclasses.replace(case, uncertainty=block or None),
                           f"Uncertainty: {text}")

    def add_row(self) -> None:
        """Add the first offered input not yet in the block (normal, a default sd)."""
        block = self.block()
        free = [s.key for s in INPUTS if s.key not in block]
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
        """Replace the block by :data:`otm.core.analysis.uncertainty.EXAMPLE_UNCERTAINTY`."""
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
    def _on_case_changed(self, case: Case) -> None:
        self._problems = block_problems(case)
        system = self.system
        key = (repr(case.uncertainty), system.name, repr(self._problems),
               tuple(nominal_value(case, k, system) for k in (case.uncertainty or {})))
        if key != self._shown_key:
            self._shown_key = key
            self._fill_table()
        self._show_problems()
        self._update_buttons()
        if self.document.kept_run is not self._shown_run:
            self._show_result()
        else:
            self._update_out_of_date()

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
        for s in INPUTS:
            inputs.addItem(s.label, s.key)
            inputs.setItemData(inputs.count() - 1, s.key, Qt.ItemDataRole.ToolTipRole)
            if s.key in self._keys and s.key != key and isinstance(model, QStandardItemModel):
                model.item(inputs.count() - 1).setEnabled(False)  # already a row
        if key not in INPUT_BY_KEY:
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
        shown.setForeground(FADED)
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
            self.problems_label.setText(f"{typed!r} is not a number; the {name} of "
                                        f"{self._keys[row]} was not changed.")
            self.problems_label.show()
            return
        self.set_parameter(row, name, value)

    def _show_problems(self) -> None:
        messages = [f"{p.where}: {p.message}" for p in self._problems]
        self.problems_label.setText("\n".join(messages))
        self.problems_label.setVisible(bool(messages))

    def _update_buttons(self) -> None:
        case = self.document.case
        block = case.uncertainty or {}
        running = self.state in ("running", "cancelling")
        self.remove_button.setEnabled(0 <= self.table.currentRow() < len(self._keys))
        self.add_button.setEnabled(any(s.key not in block for s in INPUTS))
        example = is_example_scene(case)
        self.example_button.setVisible(example)
        self.example_button.setEnabled(example and block != EXAMPLE_UNCERTAINTY)
        reason = self.run_blocker()
        self.run_button.setEnabled(reason is None and not running)
        self.run_button.setToolTip(reason or "Draw the cases and solve each, on a worker "
                                   "thread; the window stays usable")
        self.cancel_button.setEnabled(self.state == "running")
        for box in (self.draws_box, self.seed_box):
            box.setEnabled(not running)

    def run_blocker(self) -> str | None:
        """Why Run cannot start now (None: it can)."""
        if self._problems:
            return "Fix the red rows of the uncertainty block first"
        if not self.document.case.uncertainty:
            return "Add an uncertain input first"
        if self.document.problems:
            return "The case has problems; fix them first"
        return None

    # Running -----------------------------------------------------------------------
    @property
    def running(self) -> bool:
        """True while a run's thread is working (also while it is being cancelled)."""
        return self.state in ("running", "cancelling")

    def run(self) -> None:
        """Start a run of the case as it is now on a worker thread (Run does this)."""
        if self.running or self.run_blocker() is not None:
            return
        case, draws, seed = self.document.case, self.draws_box.value(), self.seed_box.value()
        self._run_id += 1
        run_id = self._run_id
        cancel = threading.Event()
        self._cancel_event = cancel
        self.progress.setRange(0, draws)
        self.progress.setValue(0)
        self.progress.setFormat(PROGRESS_FORMAT)
        self._set_state("running")

        def work() -> None:
            try:
                try:
                    result = run_uncertainty(
                        case, draws, seed,
                        progress=lambda done, total: self._run_progress.emit(run_id, done,
                                                                             total),
                        cancel=cancel)
                except Cancelled:
                    self._run_cancelled.emit(run_id)
                except (CaseError, ValueError) as error:
                    self._run_failed.emit(run_id, str(error))
                except Exception as error:  # a bug; say so rather than hang in "running"
                    self._run_failed.emit(run_id, f"{type(error).__name__}: {error}")
                    raise
                else:
                    self._run_finished.emit(run_id, result)
            except RuntimeError:
                pass  # the panel was deleted while the run went on

        self._thread = threading.Thread(target=work, name="otm-monte-carlo", daemon=True)
        self._thread.start()

    def cancel(self) -> None:
        """Stop the running run (Cancel does this); the case is not touched."""
        if self.state != "running" or self._cancel_event is None:
            return
        self._cancel_event.set()
        self._set_state("cancelling")
        self.progress.setFormat("cancelling…")

    def wait(self, timeout: float | None = None) -> bool:
        """Wait for the run's thread to end (tests, closing); True if it has."""
        if self._thread is None:
            return True
        self._thread.join(timeout)
        return not self._thread.is_alive()

    def _set_state(self, state: str) -> None:
        was = self.running
        self.state = state
        self._update_buttons()
        if self.running != was:
            self.running_changed.emit(self.running)

    def _on_run_progress(self, run_id: int, done: int, total: int) -> None:
        if run_id != self._run_id or not self.running:
            return
        self.progress.setRange(0, total)
        self.progress.setValue(done)

    def _on_run_finished(self, run_id: int, result: UncertaintyResult) -> None:
        if run_id != self._run_id:
            return
        self.progress.setValue(self.progress.maximum())
        self._set_state("done")
        self.document.keep_run(result)  # shows it, through case_changed
        self.result_ready.emit(result)

    def _on_run_cancelled(self, run_id: int) -> None:
        if run_id != self._run_id:
            return
        self.progress.setFormat("cancelled at %v")
        self._set_state("cancelled")

    def _on_run_failed(self, run_id: int, message: str) -> None:
        if run_id != self._run_id:
            return
        self.progress.setFormat("failed")
        self._set_state("failed")
        self.problems_label.setText(f"The run failed: {message}")
        self.problems_label.show()

    # Showing the result -------------------------------------------------------------
    @property
    def last_result(self) -> UncertaintyResult | None:
        """The Monte Carlo run the case keeps (None before the first run)."""
        return self.document.kept_run

    def _update_out_of_date(self) -> None:
        self.out_of_date_mark.setVisible(self.out_of_date)

    @property
    def out_of_date(self) -> bool:
        """True when the case keeps a run made on other inputs than it has now."""
        case, run = self.document.case, self.document.kept_run
        if run is None:
            return False
        if self._currency[0] is not case or self._currency[1] is not run:
            # one digest per case and run, not one per asker
            self._currency = (case, run, is_current(run, case))
        return not self._currency[2]

    def _show_result(self) -> None:
        result = self._shown_run = self.last_result
        self._update_out_of_date()
        if result is not None and not self.running:
            # The run's own draws and seed, so that Run makes it again exactly
            # (a seed a spin box cannot hold, from the command line, is left out).
            for box, value in ((self.draws_box, result.draws), (self.seed_box, result.seed)):
                if box.minimum() <= value <= box.maximum():
                    box.setValue(value)
            if self.state != "cancelled":  # a kept run shows as a finished one
                self.progress.setRange(0, result.draws)
                self.progress.setValue(result.draws)
                self.progress.setFormat(PROGRESS_FORMAT)
        if result is None:
            self.summary_label.setText("No run yet: set the uncertain inputs, then Run.")
            if not self.running and self.state != "cancelled":
                self.progress.setValue(0)
            self.histogram_curve.setData([], [], stepMode="center")
            self.clusters_table.setRowCount(0)
            self._fill_cluster_headers()
            return
        none = round(100.0 * result.no_solution_share, 1)
        replaced = f" · {result.replaced:,} impossible draws drawn again" \
            if result.replaced else ""
        self.summary_label.setText(
            f"{result.draws:,} draws (seed {result.seed}) · {100 - none:.1f} % have a solution, "
            f"{none:.1f} % none · "
            f"{_count(len(result.clusters), 'cluster')}{replaced}")
        self._draw_histogram(result)
        self._fill_clusters(result)

    def _draw_histogram(self, result: UncertaintyResult) -> None:
        plot = self.histogram.getPlotItem()
        for label in self._histogram_labels:
            plot.removeItem(label)
        self._histogram_labels = []
        rolls = np.abs(np.asarray(result.roll_numbers, dtype=float))
        if rolls.size == 0:
            self.histogram_curve.setData([], [], stepMode="center")
            return
        first = math.floor(rolls.min() / HISTOGRAM_BIN) - 1
        last = math.ceil(rolls.max() / HISTOGRAM_BIN) + 1
        edges = np.arange(first, last + 1) * HISTOGRAM_BIN
        counts, _ = np.histogram(rolls, bins=edges)
        share = 100.0 * counts / result.draws
        self.histogram_curve.setData(edges, share, stepMode="center", fillLevel=0.0)
        for number, cluster in enumerate(result.clusters, start=1):
            if cluster.probability < LABEL_MIN_PROBABILITY:
                continue
            median, low, high = cluster_range(cluster, "roll_number",
                                              CLUSTER_STATISTICS[0][1], self.system)
            inside = (edges[:-1] >= low - HISTOGRAM_BIN) & (edges[1:] <= high + HISTOGRAM_BIN)
            top = float(share[inside].max()) if inside.any() else float(share.max())
            label = pg.TextItem(f"#{number} {100 * cluster.probability:.0f} %",
                                color="#202020", anchor=(0.5, 1.0))
            label.setPos(median, top)
            plot.addItem(label, ignoreBounds=True)
            self._histogram_labels.append(label)
        plot.setYRange(0.0, float(share.max()) * 1.3, padding=0.0)  # room for the labels
        plot.setXRange(float(edges[0]) - 0.1, float(edges[-1]) + 0.15, padding=0.0)

    def _fill_cluster_headers(self) -> None:
        system = self.system
        labels = ["#", "P\n(%)"] + [column_header(c, system) for _, c in CLUSTER_STATISTICS]
        self.clusters_table.setHorizontalHeaderLabels(labels)
        tips = ["the cluster's place in time order",
                "probability: the share of draws with a solution in the cluster"]
        tips += [f"{c.name}: median, and under it the 5th–95th percentile"
                 for _, c in CLUSTER_STATISTICS]
        for index, tip in enumerate(tips):
            header_item = self.clusters_table.horizontalHeaderItem(index)
            if header_item is not None:
                header_item.setToolTip(tip)

    def _fill_clusters(self, result: UncertaintyResult) -> None:
        system = self.system
        self._fill_cluster_headers()
        table = self.clusters_table
        speed = SOLUTION_COLUMN_BY_KEY["vehicle_speed"]
        with QSignalBlocker(table):
            table.setRowCount(len(result.clusters))
            for row, cluster in enumerate(result.clusters):
                vehicle = cluster_range(cluster, "vehicle_speed_mps", speed, system)
                tip = (f"{cluster.draws:,} of {result.draws:,} draws; vehicle speed "
                       f"{format_number(vehicle[0], 1)} ({format_number(vehicle[1], 1)}–"
                       f"{format_number(vehicle[2], 1)}) {speed.unit(system)}")
                cells = [str(row + 1), f"{100 * cluster.probability:.1f}"]
                for name, column in CLUSTER_STATISTICS:
                    median, low, high = cluster_range(cluster, name, column, system)
                    d = column.decimals
                    r = min(d, 2)  # a range to hundredths is precise enough
                    low_text, high_text = (signed_text(format_number(v, r)) for v in (low, high))
                    dash = "\u2009–\u2009" if "\u2212" in high_text else "–"
                    cells.append(f"{signed_text(format_number(median, d))}\n"
                                 f"{low_text}{dash}{high_text}")
                for index, text in enumerate(cells):
                    item = QTableWidgetItem(text)
                    item.setTextAlignment(Qt.AlignmentFlag.AlignCenter)
                    item.setToolTip(tip)
                    if cluster.probability < 0.01:
                        item.setForeground(FADED)
                    table.setItem(row, index, item)
        table.fit_columns()
        table.updateGeometry()

    def _on_cluster_selected(self) -> None:
        """Show the chosen cluster in the other views: select the nominal
        solution inside its roll range, or put the cursor at its median time."""
        row = self.clusters_table.currentRow()
        result, nominal = self.last_result, self.document.result
        if self.selection is None or result is None or not 0 <= row < len(result.clusters):
            return
        cluster = result.clusters[row]
        _, low, high = cluster_range(cluster, "roll_number", CLUSTER_STATISTICS[0][1],
                                     self.system)
        if nominal is not None:
            for i, s in enumerate(nominal.solutions):
                if low <= abs(s.roll_number) <= high:
                    self.selection.select_solution(i, s.t)
                    return
        self.selection.set_cursor(cluster.percentiles["eject_time_s"].median)

    def _on_result_changed(self, result: Result | None) -> None:
        """The nominal case's solutions as dashed lines on the histogram, and
        its baseline line (lines are moved, not made anew, on every edit)."""
        plot = self.histogram.getPlotItem()
        rolls = [abs(s.roll_number) for s in result.solutions] if result is not None else []
        while len(self._nominal_lines) > len(rolls):
            plot.removeItem(self._nominal_lines.pop())
        while len(self._nominal_lines) < len(rolls):
            line = pg.InfiniteLine(0.0, angle=90, pen=pg.mkPen(
                "#D55E00", width=1.5, style=Qt.PenStyle.DashLine))
            plot.addItem(line, ignoreBounds=True)
            self._nominal_lines.append(line)
        for line, roll in zip(self._nominal_lines, rolls, strict=True):
            line.setValue(roll)
            line.setToolTip(f"the nominal case's solution at {roll:.3f} rolls")
        text = "" if result is None else \
            "Nominal case: " + baseline_candidates(result).summary
        if self.baseline_label.text() != text:
            self.baseline_label.setText(text)

    def _on_problems_changed(self, problems: list) -> None:
        self._update_buttons()

    def sizeHint(self) -> QSize:  # noqa: N802 (Qt's name)
        hint = super().sizeHint()
        hint.setWidth(max(hint.width(), 620))
        return hint

