"""The Monte Carlo panel's run: draws and seed, Run and Cancel, the progress
bar, and :func:`otm.core.analysis.uncertainty.run_uncertainty` on a worker
thread (the window never freezes).

A finished run is kept with the case (:meth:`Document.keep_run`, one undo
step); a cancelled or failed one changes nothing. Every run has an id, so
that a late signal of an older run is never taken for the current one's.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import Final

from PySide6.QtCore import Signal
from PySide6.QtWidgets import (
    QApplication,
    QHBoxLayout,
    QLabel,
    QProgressBar,
    QPushButton,
    QSpinBox,
    QWidget,
)

from otm.core import CaseError
from otm.core.analysis.chunked_solve import Cancelled
from otm.core.analysis.run_result import UncertaintyResult
from otm.core.analysis.uncertainty import run_uncertainty

from .document import Document

PROGRESS_FORMAT: Final = "%v / %m"
"""The progress bar's text: draws solved of draws (short enough for a narrow bar)."""

DRAWS_RANGE: Final = (100, 100_000)
DEFAULT_DRAWS: Final = 2_000
DEFAULT_SEED: Final = 1


class RunControls(QWidget):
    """One row: Draws, Seed, Run, Cancel and the progress of the run.

    ``state`` is "idle", "running", "cancelling", "cancelled", "done" or
    "failed". Signals: ``result_ready(UncertaintyResult)`` when a run has
    finished (and is kept with the case); ``running_changed(bool)`` when a
    run starts or ends (finished, cancelled or failed); ``failed(str)``, a
    sentence saying why a run failed. ``block_reason`` says why the case's
    block cannot run now (None: it can); Run waits until it has none.
    """

    result_ready = Signal(object)
    running_changed = Signal(bool)
    failed = Signal(str)
    _run_progress = Signal(int, int, int)  # run id, done draws, total draws
    _run_finished = Signal(int, object)
    _run_cancelled = Signal(int)
    _run_failed = Signal(int, str)

    def __init__(self, document: Document,
                 block_reason: Callable[[], str | None] = lambda: None,
                 parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.document = document
        self.block_reason = block_reason
        self.state = "idle"
        """"idle", "running", "cancelling", "cancelled", "done" or "failed"."""
        self._run_id = 0
        self._cancel_event: threading.Event | None = None
        self._thread: threading.Thread | None = None
        self._build()
        self._run_progress.connect(self._on_run_progress)
        self._run_finished.connect(self._on_run_finished)
        self._run_cancelled.connect(self._on_run_cancelled)
        self._run_failed.connect(self._on_run_failed)
        app = QApplication.instance()
        if app is not None:
            app.aboutToQuit.connect(self.cancel)
        self.update_buttons()
        self.show_kept_run(document.kept_run)

    def _build(self) -> None:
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
        row = QHBoxLayout(self)
        row.setContentsMargins(0, 0, 0, 0)
        row.setSpacing(4)  # as the editor's rows above it
        row.addWidget(QLabel("Draws"))
        row.addWidget(self.draws_box)
        row.addWidget(QLabel("Seed"))
        row.addWidget(self.seed_box)
        row.addWidget(self.run_button)
        row.addWidget(self.cancel_button)
        row.addWidget(self.progress, 1)

    def run_blocker(self) -> str | None:
        """Why Run cannot start now (None: it can)."""
        reason = self.block_reason()
        if reason is not None:
            return reason
        if self.document.problems:
            return "The case has problems; fix them first"
        return None

    def update_buttons(self) -> None:
        """Run when nothing blocks it and no run is going on; Cancel while one is."""
        running = self.running
        reason = self.run_blocker()
        self.run_button.setEnabled(reason is None and not running)
        self.run_button.setToolTip(reason or "Draw the cases and solve each, on a worker "
                                   "thread; the window stays usable")
        self.cancel_button.setEnabled(self.state == "running")
        for box in (self.draws_box, self.seed_box):
            box.setEnabled(not running)

    def show_kept_run(self, result: UncertaintyResult | None) -> None:
        """Show the case's kept run as a finished one: its own draws and seed,
        so that Run makes it again exactly (a seed a spin box cannot hold,
        from the command line, is left out), and a full progress bar."""
        if self.running:
            return
        if result is None:
            if self.state != "cancelled":
                self.progress.setValue(0)
            return
        for box, value in ((self.draws_box, result.draws), (self.seed_box, result.seed)):
            if box.minimum() <= value <= box.maximum():
                box.setValue(value)
        if self.state != "cancelled":
            self.progress.setRange(0, result.draws)
            self.progress.setValue(result.draws)
            self.progress.setFormat(PROGRESS_FORMAT)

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
        self.update_buttons()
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
        self.document.keep_run(result)  # the views show it, through case_changed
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
        self.failed.emit(f"The run failed: {message}")
