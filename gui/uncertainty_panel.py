"""The Monte Carlo panel: the case's uncertainty block, a run, its clusters.

Three parts, each in its own module: the distribution editor
(:mod:`otm.gui.uncertainty_editor`, the block's table, every change one
undoable edit), the run (:mod:`otm.gui.uncertainty_run`, draws, seed,
Run/Cancel and progress, on a worker thread) and the results views
(:mod:`otm.gui.uncertainty_results`, summary, histogram and clusters). The
panel lays them out, inputs above the result in a tall dock and beside it
in a wide one, and passes the document's changes on to them.
"""

from __future__ import annotations

from PySide6.QtCore import QSize, Qt, Signal
from PySide6.QtGui import QResizeEvent
from PySide6.QtWidgets import QFrame, QGroupBox, QScrollArea, QSplitter, QVBoxLayout, QWidget

from otm.core import Case, Result
from otm.core.analysis.run_result import UncertaintyResult
from otm.core.model.units import UnitSystem

from .document import Document
from .selection import Selection
from .uncertainty_editor import DistributionEditor
from .uncertainty_results import ResultsView
from .uncertainty_run import RunControls


class UncertaintyPanel(QWidget):
    """The case's uncertainty block, a Monte Carlo run over it, and its result.

    Its parts are ``editor`` (:class:`DistributionEditor`), ``run_controls``
    (:class:`RunControls`) and ``results_view`` (:class:`ResultsView`).
    Signals: ``result_ready(UncertaintyResult)`` when a run has finished;
    ``running_changed(bool)`` when a run starts or ends (finished, cancelled
    or failed). The parts' widgets the main window and tests use are the
    panel's attributes too: ``table`` (the block), ``draws_box``,
    ``seed_box``, ``run_button``, ``cancel_button``, ``progress``,
    ``histogram`` (its bars are ``histogram_curve``), ``clusters_table``
    and the rest; ``last_result`` is the run the case keeps (None before).
    """

    result_ready = Signal(object)
    running_changed = Signal(bool)

    def __init__(self, document: Document, selection: Selection | None = None,
                 parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.document = document
        self.selection = selection
        self.editor = DistributionEditor(document)
        self.run_controls = RunControls(document, self.editor.block_reason)
        self.results_view = ResultsView(document, selection)
        self._shown_run = document.kept_run
        self._forward_parts()
        self._build()

        self.run_controls.result_ready.connect(self.result_ready)
        self.run_controls.running_changed.connect(self.running_changed)
        self.run_controls.failed.connect(self.editor.show_message)
        document.case_changed.connect(self._on_case_changed)
        document.result_changed.connect(self._on_result_changed)
        document.problems_changed.connect(self._on_problems_changed)

    def _forward_parts(self) -> None:
        """The parts' widgets and methods under the panel's own names."""
        editor, run, results = self.editor, self.run_controls, self.results_view
        self.table = editor.table
        self.add_button = editor.add_button
        self.remove_button = editor.remove_button
        self.example_button = editor.example_button
        self.problems_label = editor.problems_label
        self.block = editor.block
        self.add_row = editor.add_row
        self.remove_selected_row = editor.remove_selected_row
        self.use_example_block = editor.use_example_block
        self.set_input = editor.set_input
        self.set_distribution = editor.set_distribution
        self.set_parameter = editor.set_parameter
        self.row_of = editor.row_of
        self.row_is_invalid = editor.row_is_invalid
        self.draws_box = run.draws_box
        self.seed_box = run.seed_box
        self.run_button = run.run_button
        self.cancel_button = run.cancel_button
        self.progress = run.progress
        self.run = run.run
        self.cancel = run.cancel
        self.wait = run.wait
        self.run_blocker = run.run_blocker
        self.summary_label = results.summary_label
        self.out_of_date_mark = results.out_of_date_mark
        self.baseline_label = results.baseline_label
        self.histogram = results.histogram
        self.histogram_curve = results.histogram_curve
        self.clusters_caption = results.clusters_caption
        self.clusters_table = results.clusters_table
        self.results_splitter = results.splitter

    def _build(self) -> None:
        inputs = QGroupBox("Uncertain inputs (in the case's units)")
        top = QVBoxLayout(inputs)
        top.setContentsMargins(6, 6, 6, 6)
        top.setSpacing(4)
        top.addWidget(self.editor, 1)
        top.addWidget(self.run_controls)

        results = QGroupBox("Monte Carlo result")
        bottom = QVBoxLayout(results)
        bottom.setContentsMargins(6, 6, 6, 6)
        bottom.addWidget(self.results_view)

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

    def sizeHint(self) -> QSize:  # noqa: N802 (Qt's name)
        hint = super().sizeHint()
        hint.setWidth(max(hint.width(), 620))
        return hint

    # What the parts say --------------------------------------------------------------
    @property
    def system(self) -> UnitSystem:
        """The unit system the block and the clusters are in (the case's)."""
        return self.editor.system

    @property
    def state(self) -> str:
        """The run's: "idle", "running", "cancelling", "cancelled", "done" or "failed"."""
        return self.run_controls.state

    @property
    def running(self) -> bool:
        """True while a run's thread is working (also while it is being cancelled)."""
        return self.run_controls.running

    @property
    def last_result(self) -> UncertaintyResult | None:
        """The Monte Carlo run the document keeps (None before the first run)."""
        return self.document.kept_run

    @property
    def out_of_date(self) -> bool:
        """True when the case keeps a run made on other inputs than it has now."""
        return self.results_view.out_of_date

    # The document's changes ----------------------------------------------------------
    def _on_case_changed(self, case: Case) -> None:
        self.editor.show_case(case)
        self.run_controls.update_buttons()
        run = self.document.kept_run
        if run is not self._shown_run:
            self._shown_run = run
            self.results_view.show_run(run)
            self.run_controls.show_kept_run(run)
        else:
            self.results_view.update_out_of_date()

    def _on_result_changed(self, result: Result | None) -> None:
        self.results_view.show_nominal(result)

    def _on_problems_changed(self, problems: list) -> None:
        self.run_controls.update_buttons()
