"""Solving the case as it is edited, without ever freezing the window.

A solve of a typical case takes a few milliseconds, less than a frame, so it
runs at once on the GUI thread and the plots follow the edit in the same
frame. If one ever takes longer than a frame, the next ones run on a worker
thread; while one runs, only the latest request waits, so the latest edit
wins and no stale work piles up.
"""

from __future__ import annotations

import contextlib
import threading
import time

from PySide6.QtCore import QObject, Signal

from core import Case, CaseError, solve

FRAME = 0.016
"""Solves slower than this [s] on average send the following ones to the worker thread."""


class Solver(QObject):
    """Solves cases on request; ``finished(case, result)`` or ``failed(case, problems)``."""

    finished = Signal(object, object)
    failed = Signal(object, list)
    _done = Signal(object, object, float)

    def __init__(self, parent: QObject | None = None) -> None:
        super().__init__(parent)
        self._typical = 0.0
        self._solved = 0
        self._busy = False
        self._waiting: Case | None = None
        self._lock = threading.Lock()
        self._done.connect(self._on_done)
        self.background = False
        """Always solve on the worker thread (tests and slow machines)."""
        self.frame_budget = FRAME
        """Typical solve time [s] above which solves move to the worker thread."""

    @property
    def busy(self) -> bool:
        """True while a solve runs on the worker thread."""
        return self._busy

    def request(self, case: Case) -> None:
        """Solve ``case`` now, or as soon as the running solve ends."""
        if not self.background and not self._busy and self._typical <= self.frame_budget:
            start = time.perf_counter()
            outcome = _solve(case)
            self._measure(time.perf_counter() - start)
            self._emit(case, outcome)
            return
        with self._lock:
            if self._busy:
                self._waiting = case
                return
            self._busy = True
        self._start(case)

    def _start(self, case: Case) -> None:
        def work() -> None:
            # The thread's own processor time: what the solve would take on the
            # GUI thread. Its wall time also counts the waits for the interpreter
            # while the GUI thread paints, and would keep every solve off the
            # GUI thread once one was slow.
            start = time.thread_time()
            outcome = _solve(case)
            with contextlib.suppress(RuntimeError):  # the window closed meanwhile
                self._done.emit(case, outcome, time.thread_time() - start)

        threading.Thread(target=work, name="otm-solve", daemon=True).start()

    def _measure(self, duration: float) -> None:
        # A moving average: one slow solve (a garbage collection, a busy
        # machine) does not send the next ones off the GUI thread. The first
        # solve pays the session's first-call costs and is not counted.
        self._solved += 1
        if self._solved == 1:
            return
        self._typical = duration if self._typical == 0.0 else \
            0.7 * self._typical + 0.3 * duration

    def _on_done(self, case: Case, outcome: object, duration: float) -> None:
        self._measure(duration)
        self._emit(case, outcome)
        with self._lock:
            waiting, self._waiting = self._waiting, None
            if waiting is None:
                self._busy = False
                return
        self._start(waiting)

    def _emit(self, case: Case, outcome: object) -> None:
        if isinstance(outcome, CaseError):
            self.failed.emit(case, outcome.problems)
        else:
            self.finished.emit(case, outcome)


def _solve(case: Case) -> object:
    try:
        return solve(case)
    except CaseError as exc:
        return exc
