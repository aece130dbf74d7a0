"""Where and when edits are solved: every solve on a worker thread, the edit
waiting for it only as long as the solver's ``wait``; a newer edit stops an
older solve, whose result is never shown. No test here depends on the
machine's speed: solves that must be slow are held by an event, and the
solver's timing is given a fake clock."""

from __future__ import annotations

import math
import threading

import pytest

import otm.gui.solver as solver_module
from otm.core.model import edit
from otm.gui.document import Document
from otm.gui.plots import PlotsPanel
from otm.gui.selection import Selection
from otm.gui.solver import Solver, Superseded
from otm.gui.template_editor import TemplateEditor

real_solve = solver_module._solve


def _edit(document: Document, step: float) -> None:
    t = document.case.templates[5]
    document.edit(edit.set_template_values(document.case, [(5, "ds", t.ds + step)]), "ds")


class HeldSolves:
    """A fake solve that holds the cases it is told to until ``release``;
    ``interruptible`` holds in Python code (a newer edit can stop it there),
    otherwise in one call into C (it cannot)."""

    def __init__(self, interruptible: bool = True) -> None:
        self.interruptible = interruptible
        self.gate = threading.Event()
        self.held: set[int] = set()
        self.started: list[object] = []
        self.stopped: list[object] = []
        self.returned: list[object] = []

    def hold(self, case) -> None:
        self.held.add(id(case))

    def release(self) -> None:
        self.gate.set()

    def __call__(self, case):
        self.started.append(case)
        try:
            if id(case) in self.held:
                if self.interruptible:
                    while not self.gate.wait(0.005):
                        pass
                else:
                    self.gate.wait()
            outcome = real_solve(case)
        except Superseded:
            self.stopped.append(case)
            raise
        self.returned.append(case)
        return outcome


@pytest.fixture
def held(monkeypatch):
    solves = HeldSolves()
    monkeypatch.setattr(solver_module, "_solve", solves)
    yield solves
    solves.release()


def test_an_edit_that_waits_for_its_solve_has_its_result_when_it_returns(qtbot, example_case):
    document = Document(example_case)
    document.solver.wait = math.inf
    for step in (0.03, -0.03):
        _edit(document, step)
        # No turn of the event loop: the result is there when the edit returns.
        assert document.result is not None
        assert document.result.case is document.case
        assert not document.busy


def test_a_solve_the_edit_does_not_wait_for_comes_later(qtbot, example_case, held):
    document = Document(example_case)
    document.solver.wait = 0.0
    before = document.result
    _edit(document, 0.03)
    assert document.busy
    assert document.result is before  # the window went on; the plots keep the last result
    with qtbot.waitSignal(document.result_changed, timeout=10_000):
        pass
    assert document.result.case is document.case
    assert not document.busy


@pytest.mark.parametrize("interruptible", [True, False])
def test_a_superseded_solve_is_never_shown_and_only_the_latest_edit_is_solved_next(
        qtbot, example_case, monkeypatch, interruptible):
    held = HeldSolves(interruptible)
    monkeypatch.setattr(solver_module, "_solve", held)
    document = Document(example_case)
    document.solver.wait = 0.0
    shown = []
    document.result_changed.connect(lambda result: shown.append(result.case))

    first = edit.set_template_values(document.case,
                                     [(5, "ds", document.case.templates[5].ds + 0.05)])
    held.hold(first)
    document.edit(first, "a slow one")
    qtbot.waitUntil(lambda: first in held.started, timeout=10_000)
    _edit(document, 0.03)   # supersedes the slow solve ...
    skipped = document.case
    _edit(document, -0.03)  # ... and is superseded before its turn
    latest = document.case
    assert document.busy
    if not interruptible:
        held.release()  # it runs on to its end; its result must not show
    with qtbot.waitSignal(document.result_changed, timeout=10_000):
        pass
    assert shown == [latest]
    assert document.result.case is latest
    assert skipped not in held.started  # a superseded edit waiting for its turn is never solved
    if interruptible:
        assert held.stopped == [first]  # stopped at once, not run to its end
    else:
        assert first in held.returned
    qtbot.waitUntil(lambda: not document.busy, timeout=10_000)
    assert shown == [latest]
    held.release()


def test_the_thread_choice_follows_the_solves_timed_by_its_clock(qtbot, example_case):
    """Solves that take longer than ``wait`` by the solver's clock make the next
    edits go on without waiting; quick ones bring the wait back."""
    durations = iter([0.0] + [1.0] * 4 + [0.0] * 20)  # seconds per solve, by the fake clock
    lock = threading.Lock()
    elapsed = 0.0
    starting = True

    def clock() -> float:  # called at each solve's start and end
        nonlocal elapsed, starting
        with lock:
            if not starting:
                elapsed += next(durations)
            starting = not starting
            return elapsed

    solver = Solver(wait=0.5, clock=clock)
    results = []
    solver.finished.connect(lambda case, result: results.append(case))
    cases = [edit.set_field(example_case, "rest.y", example_case.rest.y + 0.01 * i)
             for i in range(12)]

    def solve(case) -> None:
        solver.request(case)
        qtbot.waitUntil(lambda: bool(results) and results[-1] is case, timeout=10_000)

    assert not solver.waits()  # the first solve is not waited for ...
    solve(cases[0])  # ... nor counted (first-call costs)
    assert solver.typical == 0.0
    assert solver.waits()
    solve(cases[1])
    assert solver.typical == pytest.approx(1.0)
    assert not solver.waits()
    solver.request(cases[2])
    assert solver.busy  # it did not wait
    assert not results or results[-1] is not cases[2]
    qtbot.waitUntil(lambda: results[-1] is cases[2], timeout=10_000)
    for case in cases[3:9]:
        solve(case)
    assert solver.typical < 0.5
    assert solver.waits()


def test_a_long_solve_makes_the_plots_and_the_problem_list_say_so(qtbot, example_case, held):
    document = Document(example_case)
    plots = PlotsPanel(document, Selection())
    editor = TemplateEditor(document)
    for widget in (plots, editor):
        qtbot.addWidget(widget)
        widget.show()
    plots.stale_mark.busy_delay = 0
    assert editor.status_label.text() == "No problems."
    assert plots.stale_mark.isHidden()

    document.solver.wait = 0.0
    slow = edit.set_template_values(document.case,
                                    [(5, "ds", document.case.templates[5].ds + 0.05)])
    held.hold(slow)
    document.edit(slow, "a slow one")
    # Validation found nothing, but the solve is not done: nothing says "No problems." yet.
    assert editor.status_label.text() == "Checking…"
    qtbot.waitUntil(lambda: not plots.stale_mark.isHidden(), timeout=10_000)
    assert "solving" in plots.stale_mark.text()
    held.release()
    qtbot.waitUntil(lambda: document.result.case is slow, timeout=10_000)
    assert plots.stale_mark.isHidden()
    assert editor.status_label.text() == "No problems."


def test_the_busy_banner_waits_a_moment(qtbot, example_case, held):
    document = Document(example_case)
    plots = PlotsPanel(document, Selection())
    qtbot.addWidget(plots)
    plots.show()
    document.solver.wait = 0.0
    _edit(document, 0.03)
    assert document.busy
    assert plots.stale_mark.isHidden()  # not for a solve that may be done in a moment
    with qtbot.waitSignal(document.result_changed, timeout=10_000):
        pass
    assert plots.stale_mark.isHidden()


def test_an_edit_that_gives_the_case_problems_stops_the_running_solve(qtbot, example_case,
                                                                      held):
    document = Document(example_case)
    before = document.result
    document.solver.wait = 0.0
    slow = edit.set_template_values(document.case,
                                    [(5, "ds", document.case.templates[5].ds + 0.05)])
    held.hold(slow)
    document.edit(slow, "a slow one")
    qtbot.waitUntil(lambda: slow in held.started, timeout=10_000)
    document.set_draft(3, "y", "abc")  # nothing can be solved now
    qtbot.waitUntil(lambda: not document.busy, timeout=10_000)
    assert held.stopped == [slow]
    assert document.result is before
    assert document.stale


def test_settle_reports_a_running_solve_at_once_or_gives_up_after_its_timeout(
        qtbot, example_case, monkeypatch, held):
    # As at start-up: the window's first solve is not waited for; the window,
    # once shown, settles it so that its first paint shows the solved case.
    monkeypatch.setattr(solver_module, "DEFAULT_WAIT", 0.0)
    held.hold(example_case)
    document = Document(example_case)
    assert document.result is None
    assert document.busy
    assert not document.solver.settle(0.05)  # still held: given up, nothing reported
    assert document.result is None
    held.release()
    shown = []
    document.result_changed.connect(shown.append)
    assert document.solver.settle(10.0)
    # Reported within the call, before any turn of the event loop.
    assert len(shown) == 1
    assert document.result is shown[0]
    assert document.result.case is document.case
    assert not document.busy
    qtbot.wait(50)  # the worker's own report comes later and is dropped
    assert len(shown) == 1
    assert document.solver.settle(0.0)  # nothing running
