"""The Monte Carlo panel's result views: what a run found.

A summary (draws, seed, the share of draws with a solution, the clusters),
a mark when the case kept the run for other inputs than it has now, the
nominal case against a longitudinal-only model, a histogram of the
ejection roll number of every solution of every draw with the nominal
case's solutions as dashed lines, and the clusters (probability, median and
5–95 % range of roll number, time, speeds and distances). Choosing a
cluster selects it in the other views. The views read results; they
compute no physics.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Final

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QSignalBlocker, QSize, Qt
from PySide6.QtGui import QColor, QResizeEvent
from PySide6.QtWidgets import (
    QAbstractItemView,
    QLabel,
    QSplitter,
    QTableWidget,
    QTableWidgetItem,
    QVBoxLayout,
    QWidget,
)

from otm.core import Result
from otm.core.analysis.longitudinal_baseline import baseline_candidates
from otm.core.analysis.run_result import Cluster, UncertaintyResult
from otm.core.files.saved_run import run_occupant
from otm.core.files.tables import SOLUTION_COLUMNS, Column, format_number
from otm.core.model.occupants import occupant_label
from otm.core.model.units import UnitSystem

from .document import Document
from .plot_menu import PlotMenu
from .selection import Selection
from .solutions_table import display_units

HISTOGRAM_BIN: Final = 0.02
"""Width [rolls] of a histogram bin (7.2°, the clusters' kernel width)."""


LABEL_MIN_PROBABILITY: Final = 0.05
"""Clusters at least this probable get their number and probability over the histogram."""


SOLUTION_COLUMN_BY_KEY: Final = {c.key: c for c in SOLUTION_COLUMNS}


CLUSTER_STATISTICS: Final[tuple[tuple[str, Column], ...]] = (
    ("roll_number", SOLUTION_COLUMN_BY_KEY["roll"]),
    ("eject_time_s", dataclasses.replace(SOLUTION_COLUMN_BY_KEY["t"], decimals=3)),
    ("ejection_speed_mps", SOLUTION_COLUMN_BY_KEY["ejection_speed"]),
    ("vertical_landing_speed_mps", SOLUTION_COLUMN_BY_KEY["vertical_landing_speed"]),
    ("air_distance_m", SOLUTION_COLUMN_BY_KEY["air_distance"]),
    ("slide_distance_m", SOLUTION_COLUMN_BY_KEY["slide_distance"]),
)
"""The clusters table's quantities (otm.core.analysis.run_result STATISTICS names) and the
Table 2 column that says how each is shown (symbol, unit, decimals)."""


def cluster_range(cluster: Cluster, name: str, column: Column,
                  system: UnitSystem) -> tuple[float, float, float]:
    """(median, 5 %, 95 %) of ``name`` in ``system``'s units; roll numbers as
    magnitudes, low to high."""
    p = cluster.percentiles[name]
    values = [p.median, p.p05, p.p95]
    if name == "roll_number":
        values = [abs(v) for v in values]
    else:
        values = [system.from_si(v, column.quantity) for v in values]
    median, low, high = values
    return median, min(low, high), max(low, high)


def signed_text(text: str) -> str:
    """A number's text with a typographic minus (a hyphen next to the range's dash misreads)."""
    return text.replace("-", "\u2212")


def column_header(column: Column, system: UnitSystem) -> str:
    unit = "roll #" if column.quantity == "roll" else column.unit(system)
    return f"{column.symbol}\n({unit})" if unit else column.symbol


def _count(n: int, word: str) -> str:
    return f"{n:,} {word}" if n == 1 else f"{n:,} {word}s"


UNLIKELY_CLUSTER_COLOR = QColor("#909090")
"""The text of a cluster under 1 % probable."""

OUT_OF_DATE_STYLE = ("QLabel { background: #FFF3CD; color: #7A4B00; border: 1px solid #E0B252;"
                     " padding: 1px 6px; font-weight: bold; }")


OUT_OF_DATE_TEXT = "out of date (the case changed) — Run again for the case as it is now"
"""The mark over a kept run made on other inputs than the case has now."""


class FittedTable(QTableWidget):
    """A read-only table whose columns are as wide as their contents, and share
    what room is left over (no text is ever cut short; a narrow table scrolls)."""

    def fit_columns(self) -> None:
        """Size the columns to their contents, then spread the spare width."""
        self.resizeColumnsToContents()
        widths = [self.columnWidth(c) for c in range(self.columnCount())]
        spare = self.viewport().width() - sum(widths)
        if spare > 0 and widths:
            extra = spare // len(widths)
            for c, w in enumerate(widths):
                self.setColumnWidth(c, w + extra)

    def resizeEvent(self, event: QResizeEvent) -> None:  # noqa: N802 (Qt's name)
        super().resizeEvent(event)
        self.fit_columns()

    def sizeHint(self) -> QSize:  # noqa: N802 (Qt's name)
        hint = super().sizeHint()
        rows = min(max(self.rowCount(), 3), 6)
        hint.setHeight(self.horizontalHeader().sizeHint().height()
                       + rows * self.verticalHeader().defaultSectionSize()
                       + self.horizontalScrollBar().sizeHint().height() + 2 * self.frameWidth())
        return hint


class ResultsView(QWidget):
    """The case's kept Monte Carlo run: summary, out-of-date mark, baseline,
    histogram and clusters.

    It shows what it is told (:meth:`show_run`, :meth:`update_out_of_date`,
    :meth:`show_nominal`); a chosen cluster goes to ``selection``. Widgets:
    ``summary_label``, ``out_of_date_mark``, ``baseline_label``,
    ``histogram`` (a :class:`pyqtgraph.PlotWidget`; its bars are
    ``histogram_curve``), ``clusters_caption``, ``clusters_table``, and
    ``splitter`` between the histogram and the clusters.
    """

    def __init__(self, document: Document, selection: Selection | None = None,
                 parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.document = document
        self.selection = selection
        self._histogram_labels: list[pg.TextItem] = []
        self._histogram_ranges: tuple[tuple[float, float], tuple[float, float]] | None = None
        self._nominal_lines: list[pg.InfiniteLine] = []
        self._build()
        self.show_nominal(document.result)
        self.show_run(document.kept_run)

    def _build(self) -> None:
        self.summary_label = QLabel()
        self.summary_label.setWordWrap(True)
        self.summary_label.setTextFormat(Qt.TextFormat.PlainText)
        self.out_of_date_mark = QLabel(OUT_OF_DATE_TEXT)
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

        self.histogram = pg.PlotWidget(enableMenu=False)
        self.histogram.setBackground("w")
        # The project's menu (copy, export, reset), not pyqtgraph's generic one.
        self.histogram_menu = PlotMenu(self.histogram, "ejection_roll_numbers", None,
                                       self._reset_histogram_view)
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

        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.setSpacing(4)
        layout.addWidget(self.out_of_date_mark)
        layout.addWidget(self.summary_label)
        layout.addWidget(self.baseline_label)
        self.splitter = QSplitter(Qt.Orientation.Vertical)
        self.splitter.setChildrenCollapsible(False)
        self.splitter.addWidget(self.histogram)
        clusters = QWidget()
        cl = QVBoxLayout(clusters)
        cl.setContentsMargins(0, 0, 0, 0)
        cl.setSpacing(2)
        cl.addWidget(self.clusters_caption)
        cl.addWidget(self.clusters_table, 1)
        self.splitter.addWidget(clusters)
        self.splitter.setStretchFactor(0, 1)
        self.splitter.setStretchFactor(1, 1)
        layout.addWidget(self.splitter, 1)

    @property
    def system(self) -> UnitSystem:
        """The unit system the clusters are shown in (the case's)."""
        return display_units(self.document)

    # The run's currency --------------------------------------------------------------
    @property
    def out_of_date(self) -> bool:
        """True when the case keeps a run made on other inputs than it has now."""
        return self.document.run_out_of_date

    def update_out_of_date(self) -> None:
        """Show the out-of-date mark when the kept run is out of date (or is
        another occupant's, in a case of several)."""
        stale = self.out_of_date
        whole = self.document.whole_case
        other = run_occupant(self.document.kept_run, whole) if stale and whole.others else None
        self.out_of_date_mark.setText(
            OUT_OF_DATE_TEXT if other is None else
            f"this run is of occupant {occupant_label(whole, other)}: choose them above the "
            "plots to see it, or Run for this occupant")
        self.out_of_date_mark.setVisible(stale)

    # Showing a run -------------------------------------------------------------------
    def show_run(self, result: UncertaintyResult | None) -> None:
        """Show ``result`` (None: no run yet) and whether it is out of date."""
        self.update_out_of_date()
        if result is None:
            self.summary_label.setText("No run yet: set the uncertain inputs, then Run.")
            self._clear_histogram_labels()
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

    def _clear_histogram_labels(self) -> None:
        plot = self.histogram.getPlotItem()
        for label in self._histogram_labels:
            plot.removeItem(label)
        self._histogram_labels = []

    def _draw_histogram(self, result: UncertaintyResult) -> None:
        plot = self.histogram.getPlotItem()
        self._clear_histogram_labels()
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
        self._histogram_ranges = ((float(edges[0]) - 0.1, float(edges[-1]) + 0.15),
                                  (0.0, float(share.max()) * 1.3))  # room for the labels
        self._reset_histogram_view()

    def _reset_histogram_view(self) -> None:
        """The whole histogram and its labels in view (after a zoom: Reset View)."""
        plot = self.histogram.getPlotItem()
        if self._histogram_ranges is None:
            plot.enableAutoRange()
            return
        (x0, x1), (y0, y1) = self._histogram_ranges
        plot.setXRange(x0, x1, padding=0.0)
        plot.setYRange(y0, y1, padding=0.0)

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
                        item.setForeground(UNLIKELY_CLUSTER_COLOR)
                    table.setItem(row, index, item)
        table.fit_columns()
        table.updateGeometry()

    def _on_cluster_selected(self) -> None:
        """Show the chosen cluster in the other views: select the nominal
        solution inside its roll range, or put the cursor at its median time."""
        row = self.clusters_table.currentRow()
        result, nominal = self.document.kept_run, self.document.result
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

    # The nominal case ----------------------------------------------------------------
    def show_nominal(self, result: Result | None) -> None:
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
