"""Where edits are solved: on the GUI thread while solves are quick, else on a worker."""

from __future__ import annotations

import time

import gui.solver as solver_module
from core import edit
from gui.document import Document

real_solve = solver_module._solve


def _edit(document: Document, step: float) -> None:
    t = document.case.templates[5]
    document.edit(edit.set_template_values(document.case, [(5, "ds", t.ds + step)]), "ds")


def _busy(seconds: float) -> None:
    """Spend ``seconds`` of this thread's processor time."""
    end = time.thread_time() + seconds
    while time.thread_time() < end:
        pass


def test_a_quick_case_is_solved_within_the_edit_from_the_first_edit_on(qtbot, example_case):
    document = Document(example_case)  # its first solve, slow with first-call costs
    for step in (0.03, -0.03):
        _edit(document, step)
        # No turn of the event loop: the result is there when the edit returns.
        assert document.result is not None
        assert document.result.case is document.case
    assert not document.solver.busy


def test_slow_solves_move_to_the_worker_and_the_latest_edit_wins(qtbot, example_case,
                                                                 monkeypatch):
    solved = []

    def slow(case):
        _busy(0.04)
        solved.append(case)
        return real_solve(case)

    monkeypatch.setattr(solver_module, "_solve", slow)
    document = Document(example_case)  # the first solve is not counted
    _edit(document, 0.03)  # solved at once, and measured: too slow for a frame
    assert document.result.case is document.case
    _edit(document, -0.03)
    assert document.solver.busy
    assert document.result.case is not document.case
    _edit(document, 0.03)
    _edit(document, -0.03)  # two more while one runs: only the last waits
    latest = document.case
    qtbot.waitUntil(lambda: not document.solver.busy, timeout=5000)
    assert document.result.case is latest
    assert len(solved) == 4  # the first, the measured one, the worker's two


def test_waiting_for_the_gui_thread_does_not_count_as_solving(qtbot, example_case,
                                                              monkeypatch):
    """A worker's solve is timed by its own processor time: a solve that spent
    its wall time waiting (as it does while the GUI thread paints) does not
    keep the next ones off the GUI thread."""
    def waiting(case):
        time.sleep(0.05)
        return real_solve(case)

    document = Document(example_case)
    _edit(document, 0.03)
    monkeypatch.setattr(solver_module, "_solve", waiting)
    document.solver.background = True
    _edit(document, -0.03)
    qtbot.waitUntil(lambda: not document.solver.busy, timeout=5000)
    document.solver.background = False
    monkeypatch.setattr(solver_module, "_solve", real_solve)
    _edit(document, 0.03)
    assert document.result.case is document.case  # back on the GUI thread at once
