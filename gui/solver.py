"""Solving the case as it is edited, without the window ever waiting on a solve.

Every solve runs on a worker thread. The edit that asked for it waits for it
up to ``wait`` seconds (two frames by default): a typical case solves in a few
milliseconds, so its result is there when the edit returns and the plots
follow the edit in one paint. A slower solve goes on alone and its result
comes later (``busy`` is true meanwhile); once solves are typically slower
than ``wait``, edits no longer wait for them at all, and the window paints
the edit, then its result.

A newer request supersedes the running solve: that solve is stopped (an
exception raised in its thread the next time it runs Python code) and its
result, should it still come, is dropped. Only one solve runs at a time and
only the latest request waits for it, so no stale work piles up.
"""

from __future__ import annotations

import contextlib
import ctypes
import math
import threading
import time
from collections.abc import Callable

from PySide6.QtCore import QObject, Signal

from otm.core import Case, CaseError, Problem, solve

from .relay import relay

FRAME = 0.016
"""One frame [s] of a 60 Hz screen."""

DEFAULT_WAIT = 2 * FRAME
"""How long an edit waits for its solve in the application, the ``wait`` of a
Solver made without one: two frames, so that on a slow or busy machine, where
the paper case takes more than a frame to solve, an edit still waits for its
result and paints once, not twice (the tests make it ``math.inf``, so that a
result never depends on the machine's speed)."""


class Superseded(BaseException):  # like KeyboardInterrupt: not an error
    """Raised in a worker thread whose solve a newer edit superseded.

    A BaseException, so that no ``except Exception`` on the way swallows it.
    """


class _Job:
    """One solve on its own worker thread."""

    def __init__(self, case: Case) -> None:
        self.case = case
        self.outcome: object = None
        self.duration = 0.0
        self.done = threading.Event()
        self.stopped = False
        self.solving = False
        self.lock = threading.Lock()
        self.thread: threading.Thread | None = None

    def stop(self) -> None:
        """Stop the solve (at its next Python instruction); its outcome is dropped."""
        with self.lock:
            if self.stopped:
                return
            self.stopped = True
            if self.solving and self.thread is not None and self.thread.ident is not None:
                _raise_in(self.thread.ident, Superseded)


def _raise_in(thread_id: int, exception: type[BaseException] | None) -> None:
    """Raise ``exception`` in the thread ``thread_id`` (None: withdraw one not yet raised)."""
    set_async = ctypes.pythonapi.PyThreadState_SetAsyncExc
    set_async.argtypes = (ctypes.c_ulong, ctypes.py_object)
    set_async(thread_id, ctypes.py_object() if exception is None else exception)


class Solver(QObject):
    """Solves cases on request; ``finished(case, result)`` or ``failed(case, problems)``
    for the latest request only; ``busy_changed(bool)`` when a solve starts to run
    past the request that asked for it, and when no such solve runs any more.

    ``wait`` [s]: how long a request waits for its solve (``math.inf``: until it
    is done, as if it were solved on the calling thread; 0: never).
    ``clock``: the clock a solve is timed by, the worker thread's processor time
    by default (its wall time would also count its waits for the interpreter
    while the GUI thread paints).
    """

    finished = Signal(object, object)
    failed = Signal(object, list)
    busy_changed = Signal(bool)

    def __init__(self, parent: QObject | None = None, *, wait: float | None = None,
                 clock: Callable[[], float] = time.thread_time) -> None:
        super().__init__(parent)
        self.wait = DEFAULT_WAIT if wait is None else wait
        self.clock = clock
        self._typical = 0.0
        self._solved = 0
        self._job: _Job | None = None
        self._pending: Case | None = None
        self._busy = False
        self._relay = relay("solve")  # a finished job, back on the GUI thread
        self._relay.done.connect(self._on_done)

    @property
    def busy(self) -> bool:
        """True while a solve runs that its request did not wait for."""
        return self._busy

    @property
    def typical(self) -> float:
        """The typical time of a solve [s] (a moving average; 0 until two are done)."""
        return self._typical

    def waits(self) -> bool:
        """Whether the next request waits for its solve: its solve is expected
        within ``wait``. The first solve is not waited for (unless ``wait`` is
        infinite): it pays the session's first-call costs, so it takes longer
        than a frame, and the window it opens builds its views meanwhile."""
        if math.isinf(self.wait):
            return True
        return self.wait > 0 and self._solved > 0 and self._typical <= self.wait

    def request(self, case: Case) -> None:
        """Solve ``case``; any earlier request still running is superseded."""
        if self._job is not None:
            self._pending = case
            self._job.stop()
            self._set_busy(True)
            return
        self._start(case)

    def settle(self, timeout: float) -> bool:
        """Wait up to ``timeout`` [s] for the running solve and report its result
        now, not when the event loop next runs; True if it came (or none ran).

        A window just shown waits so for its first solve, which the window's
        building left nearly done: its first paint then shows the solved case,
        not the empty views and then, a paint later, the case."""
        job = self._job
        if job is None:
            return True
        if not job.done.wait(timeout):
            return False
        # Its report to this thread waits for the event loop, which this call holds.
        self._finish(job)
        return True

    def cancel(self) -> None:
        """Stop the running solve and forget the waiting request (the case
        has problems now, or the window closes); nothing more is reported."""
        self._pending = None
        if self._job is not None:
            self._job.stop()

    def _start(self, case: Case) -> None:
        job = _Job(case)
        self._job = job
        thread = threading.Thread(target=self._work, args=(job,), name="otm-solve",
                                  daemon=True)
        job.thread = thread
        thread.start()
        if self.waits() and job.done.wait(None if math.isinf(self.wait) else self.wait):
            self._finish(job)
        else:
            self._set_busy(True)

    def _work(self, job: _Job) -> None:
        try:
            with job.lock:
                if job.stopped:
                    raise Superseded
                job.solving = True
            start = self.clock()
            outcome = _solve(job.case)
            job.duration = self.clock() - start
            with job.lock:
                job.solving = False
                if job.stopped and job.thread is not None and job.thread.ident is not None:
                    _raise_in(job.thread.ident, None)  # too late to stop: the outcome is dropped
            job.outcome = outcome
        except Superseded:
            job.stopped = True
        except Exception as exc:  # a fault of the model's code: said, never a hang
            job.outcome = CaseError([Problem("case", f"cannot be solved ({exc})")])
        with contextlib.suppress(RuntimeError):  # the application is closing
            self._relay.done.emit(job)
        job.done.set()

    def _on_done(self, job: _Job) -> None:
        if job is self._job:  # this solver's, and not finished by the request that waited
            self._finish(job)

    def _finish(self, job: _Job) -> None:
        self._job = None
        if not job.stopped:
            self._measure(job.duration)
            self._emit(job.case, job.outcome)
        pending, self._pending = self._pending, None
        if pending is not None:
            self._start(pending)
        self._set_busy(self._job is not None)

    def _set_busy(self, busy: bool) -> None:
        if busy != self._busy:
            self._busy = busy
            self.busy_changed.emit(busy)

    def _measure(self, duration: float) -> None:
        # A moving average: one slow solve (a garbage collection, a busy
        # machine) does not stop the next edits from waiting for theirs. The
        # first solve pays the session's first-call costs and is not counted.
        self._solved += 1
        if self._solved == 1:
            return
        self._typical = duration if self._typical == 0.0 else \
            0.7 * self._typical + 0.3 * duration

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
