"""The window with a case of several occupants: the occupant bar's selector
(the plots, Table 2, the trajectory, the Case tab and the uncertainty panel
follow it), an edit of one occupant leaving the others alone, undo, Add,
Rename and Remove, the summary of every occupant, and save and reopen."""

from __future__ import annotations

from dataclasses import replace

import pytest
from PySide6.QtCore import QSettings, Qt

from otm.core import read_case
from otm.core.files.casefile import read_example
from otm.core.model.units import FOOT
from otm.gui.main_window import MainWindow

from .helpers import solved


@pytest.fixture(autouse=True)
def _fresh_settings(tmp_path, monkeypatch):
    QSettings.setDefaultFormat(QSettings.Format.IniFormat)
    QSettings.setPath(QSettings.Format.IniFormat, QSettings.Scope.UserScope, str(tmp_path))


@pytest.fixture
def window(qtbot, tmp_path):
    w = MainWindow(autosave_folder=tmp_path / "autosave")
    qtbot.addWidget(w)
    w.show()
    solved(qtbot, w.document, lambda: w.example_two_action.trigger())
    return w


def table_texts(window) -> list[str]:
    model = window.solutions.model()
    return [model.index(r, c).data() for r in range(model.rowCount())
            for c in range(model.columnCount())]


def choose(qtbot, window, index: int) -> None:
    """Pick occupant ``index`` in the selector with the keyboard, as a user would."""
    combo = window.occupants.combo
    combo.setFocus()
    key = Qt.Key.Key_Down if index > combo.currentIndex() else Qt.Key.Key_Up
    with qtbot.waitSignal(window.document.result_changed, timeout=10_000):
        while combo.currentIndex() != index:
            qtbot.keyClick(combo, key)


def test_the_example_opens_with_its_two_occupants(window, qtbot):
    bar = window.occupants
    assert [bar.combo.itemText(i) for i in range(bar.combo.count())] == ["3L", "2L"]
    assert bar.name_edit.text() == "3L"
    qtbot.waitUntil(lambda: "2L" in bar.summary.full_text())
    assert bar.summary.full_text() == "Solutions (roll #): 3L 1.95, 3.65 · 2L 1.00, 2.60"
    assert "3L: 2 solutions at 1.95, 3.65 rolls (1.668, 3.919 s)" in bar.summary.toolTip()
    assert "2L: 2 solutions at 1.00, 2.60 rolls" in bar.summary.toolTip()
    assert bar.summary.isVisible()
    assert not window.isWindowModified()


def test_switching_occupant_changes_the_plots_table_and_case_tab(window, qtbot):
    first_table = table_texts(window)
    first_curve = window.document.result.curves.por_min_x.copy()
    choose(qtbot, window, 1)
    doc = window.document
    assert doc.occupant == 1
    assert doc.case.occupant_name == "2L"
    assert doc.result.case is doc.case
    assert table_texts(window) != first_table
    assert not (doc.result.curves.por_min_x[:50] == first_curve[:50]).all()
    assert window.parameters.fields["occupant.chi"].si_value() == pytest.approx(0.5 * FOOT)
    assert window.parameters.fields["rest.x"].si_value() == pytest.approx(292.0 * FOOT)
    assert window.uncertainty.editor.block()["occupant.chi"]["mode"] == 0.5
    assert "occupant.gamma" not in window.uncertainty.editor.block()
    assert window.selection.solution == 0  # the new occupant's first solution shown
    assert window.occupants.name_edit.text() == "2L"
    assert not window.isWindowModified()  # choosing is no edit


def test_an_edit_of_occupant_2_leaves_occupant_1_and_undo_takes_it_back(window, qtbot):
    whole_before = window.document.whole_case
    choose(qtbot, window, 1)
    portal = window.parameters.fields["occupant.portal"]
    solved(qtbot, window.document, lambda: portal.setCurrentIndex(portal.findData("trailing")))
    whole = window.document.whole_case
    assert whole.others[0].occupant.portal == "trailing"
    assert whole.occupant == whole_before.occupant
    assert whole.rest == whole_before.rest
    assert window.isWindowModified()
    assert window.document.undo_stack.undoText() == "Portal (2L)"
    choose(qtbot, window, 0)
    assert window.parameters.fields["occupant.portal"].currentData() == "leading"
    # Undo of occupant 2's edit shows occupant 2 again, as it was.
    solved(qtbot, window.document, window.document.undo_stack.undo)
    assert window.document.occupant == 1
    assert window.document.whole_case == whole_before
    assert not window.isWindowModified()


def test_add_rename_remove_with_clicks(window, qtbot):
    bar = window.occupants
    solved(qtbot, window.document, lambda: qtbot.mouseClick(bar.add_button,
                                                            Qt.MouseButton.LeftButton))
    assert bar.combo.count() == 3
    assert window.document.occupant == 2
    assert bar.combo.currentText() == "Occupant 3"
    bar.name_edit.selectAll()
    qtbot.keyClicks(bar.name_edit, "1R")
    qtbot.keyClick(bar.name_edit, Qt.Key.Key_Return)
    assert bar.combo.itemText(2) == "1R"
    assert window.document.whole_case.others[1].name == "1R"
    qtbot.waitUntil(lambda: "1R " in bar.summary.full_text())
    solved(qtbot, window.document, lambda: qtbot.mouseClick(bar.remove_button,
                                                            Qt.MouseButton.LeftButton))
    assert bar.combo.count() == 2
    assert window.document.occupant == 1
    window.document.undo_stack.undo()
    assert bar.combo.count() == 3
    assert bar.combo.itemText(2) == "1R"


def test_a_problem_in_another_occupant_is_in_the_summary(window, qtbot):
    choose(qtbot, window, 1)
    gamma = window.parameters.fields["occupant.gamma"]
    case = window.document.case
    window.document.edit(replace(case, occupant=replace(case.occupant, gamma=-1.0)), "γ")
    assert "occupant.gamma" in " ".join(p.where for p in window.document.problems)
    choose(qtbot, window, 0)
    summary = window.occupants.summary
    qtbot.waitUntil(lambda: "2L has a problem" in summary.full_text())
    assert "must be greater than 0" in summary.toolTip()
    assert window.document.problems == []
    assert gamma is window.parameters.fields["occupant.gamma"]


def test_save_and_reopen_keeps_every_occupant(window, qtbot, tmp_path):
    choose(qtbot, window, 1)
    rest_x = window.parameters.fields["rest.x"]
    case = window.document.case
    solved(qtbot, window.document, lambda: window.document.edit(
        replace(case, rest=replace(case.rest, x=90.0)), "Rest x"))
    path = tmp_path / "two.otm"
    assert window._write(path)
    assert not window.isWindowModified()
    saved = read_case(path)[0]
    assert saved == window.document.whole_case
    assert saved.others[0].rest.x == 90.0
    solved(qtbot, window.document, lambda: window.open_path(path))
    assert window.document.whole_case == saved
    assert window.occupants.combo.count() == 2
    assert window.document.occupant == 0
    assert rest_x.si_value() == pytest.approx(saved.rest.x)


def test_the_paper_case_has_one_occupant_and_no_summary(qtbot, tmp_path):
    w = MainWindow(read_example()[0], autosave_folder=tmp_path / "autosave")
    qtbot.addWidget(w)
    assert w.occupants.combo.count() == 1
    assert w.occupants.combo.itemText(0) == "occupant 1"
    assert not w.occupants.remove_button.isEnabled()
    assert w.occupants.summary.full_text() == ""
    assert not w.occupants.summary.isVisible()


def test_the_report_and_workbook_hold_both_occupants(window, qtbot, tmp_path):
    import openpyxl

    book = tmp_path / "two.xlsx"
    assert window.export_path(book)
    assert "Solutions 2 2L" in openpyxl.load_workbook(book).sheetnames
    assert read_case(book)[0] == window.document.whole_case


def test_an_uncertainty_key_of_occupant_2_stays_with_occupant_2(window, qtbot):
    choose(qtbot, window, 1)
    case = window.document.case
    block = {**case.uncertainty, "slide.mu_max": {"dist": "uniform", "min": 0.8, "max": 1.0},
             "vehicle.width": {"dist": "normal", "sd": 0.1}}
    window.document.edit(replace(case, uncertainty=block), "Uncertainty")
    whole = window.document.whole_case
    assert "slide.mu_max" in whole.others[0].uncertainty
    assert "slide.mu_max" not in whole.uncertainty
    assert "vehicle.width" in whole.uncertainty  # shared with every occupant
    choose(qtbot, window, 0)
    assert "vehicle.width" in window.uncertainty.editor.block()
    assert "slide.mu_max" not in window.uncertainty.editor.block()


def test_a_kept_run_is_current_for_the_occupant_it_was_made_on(window, qtbot, tmp_path):
    from otm.core.analysis.uncertainty import run_uncertainty

    choose(qtbot, window, 1)
    run = run_uncertainty(window.document.case, 30, seed=2)
    window.document.keep_run(run)
    panel = window.uncertainty
    assert not panel.out_of_date
    choose(qtbot, window, 0)
    assert panel.out_of_date
    assert panel.out_of_date_mark.text().startswith("this run is of occupant 2L")
    path = tmp_path / "kept.otm"
    assert window._write(path)
    solved(qtbot, window.document, lambda: window.open_path(path))
    assert window.document.kept_run is not None
    choose(qtbot, window, 1)
    assert not panel.out_of_date


def test_choosing_another_occupant_solves_nothing_more_for_the_summary(qtbot, window,
                                                                       monkeypatch):
    """Every occupant's line is the same whichever is shown: only an edit of the
    case solves the others again."""
    import otm.gui.occupant_bar as occupant_bar

    bar = window.occupants
    bar.update_summary()
    qtbot.waitUntil(lambda: "2L" in bar.summary.full_text())
    line = bar.summary.full_text()
    calls: list[object] = []
    real = occupant_bar.solve
    monkeypatch.setattr(occupant_bar, "solve", lambda case: calls.append(case) or real(case))
    choose(qtbot, window, 1)
    bar.update_summary()
    qtbot.wait(50)  # a worker, had one been started, would have solved by now
    assert calls == []
    assert bar.summary.full_text() == line


def test_the_other_occupants_are_solved_off_the_windows_thread(qtbot, window, monkeypatch):
    """The summary's solves of the occupants not shown run on a worker thread,
    and the line of the latest case is the one shown."""
    import threading

    import otm.gui.occupant_bar as occupant_bar
    from otm.core.model.edit import set_field

    bar = window.occupants
    qtbot.waitUntil(lambda: "2L" in bar.summary.full_text())
    threads: list[str] = []
    real = occupant_bar.solve
    monkeypatch.setattr(occupant_bar, "solve",
                        lambda case: threads.append(threading.current_thread().name)
                        or real(case))
    doc = window.document
    doc.edit(set_field(doc.case, "rest.x", doc.case.rest.x - 1.0), "rest x")
    bar.update_summary()
    qtbot.waitUntil(lambda: bool(threads), timeout=10_000)
    assert threading.main_thread().name not in threads
    assert set(threads) == {"otm-occupants"}
    qtbot.waitUntil(lambda: "2L" in bar.summary.full_text(), timeout=10_000)
