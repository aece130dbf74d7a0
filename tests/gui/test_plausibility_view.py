"""Plausibility warnings in the window: a value edited into an implausible range
is listed in amber with a warning icon under the templates, marks its field
amber (not red), shows in the status line, and the case still solves; errors
stay red and come without warnings; a workbook read in the window lists its
warnings with the import notes."""

from __future__ import annotations

import dataclasses

import pytest
from PySide6.QtCore import QSettings, Qt
from PySide6.QtWidgets import QApplication, QLineEdit

from otm.core import solve
from otm.core.files.casefile import read_example
from otm.core.files.workbook import write_workbook
from otm.gui.main_window import MainWindow
from otm.gui.parameters import ParametersPanel
from otm.gui.plausibility import WARNING_COLOR, WARNING_TEXT, warnings_of
from otm.gui.template_editor import TemplateEditor
from otm.gui.template_marks import PROBLEM_TEXT, WARNING_BACKGROUND


def settle(qtbot, document):
    """Wait for the solve of the latest edit (a slow one runs on the worker thread)."""
    qtbot.waitUntil(lambda: not document.solver.busy and (
        bool(document.problems) or document.result.case is document.case), timeout=5000)


@pytest.fixture
def editor(qtbot, document):
    widget = TemplateEditor(document)
    qtbot.addWidget(widget)
    widget.resize(720, 560)
    widget.show()
    qtbot.waitExposed(widget)
    settle(qtbot, document)
    return widget


@pytest.fixture
def panel(qtbot, document):
    widget = ParametersPanel(document)
    qtbot.addWidget(widget)
    widget.resize(340, 900)
    return widget


def listed(editor):
    """The problem list's entries: (text, is a warning, colour)."""
    box = editor.problems_list
    return [(box.item(i).text(), editor.is_warning(i), box.item(i).foreground().color())
            for i in range(box.count())]


def retype(qtbot, spin, text):
    """Select the number in ``spin`` and type ``text`` as a user would."""
    spin.setFocus()
    spin.selectAll()
    qtbot.keyClicks(spin, text)


def test_a_drag_factor_typed_out_of_range_is_a_warning_not_an_error(qtbot, document, editor,
                                                                    panel):
    assert listed(editor) == []
    assert editor.problems_list.isHidden()
    spin = panel.fields["vehicle.drag_factor"]
    retype(qtbot, spin, "0.2")
    settle(qtbot, document)
    assert document.case.vehicle.drag_factor == pytest.approx(0.2)
    assert document.problems == []  # not an error: the case solves
    assert not document.stale
    assert document.result.case is document.case
    entries = listed(editor)
    assert len(entries) == 1
    text, warning, colour = entries[0]
    assert text.startswith("vehicle.drag_factor: 0.2 is outside the usual 0.25–0.9")
    assert warning
    assert colour == WARNING_TEXT
    assert colour != PROBLEM_TEXT
    assert not editor.problems_list.item(0).icon().isNull()
    assert editor.problems_list.isVisibleTo(editor)
    assert "1 warning" in editor.status_label.text()
    assert "No problems" in editor.status_label.text()
    # The field is marked amber (warned), not red (invalid), with the warning as its tip.
    assert panel.warned_fields() == ["vehicle.drag_factor"]
    assert panel.invalid_fields() == []
    assert "Warning: 0.2 is outside" in spin.toolTip()

    retype(qtbot, spin, "0.5")
    settle(qtbot, document)
    assert listed(editor) == []
    assert editor.problems_list.isHidden()
    assert panel.warned_fields() == []
    assert "Warning" not in spin.toolTip()


def test_a_template_warning_names_its_cell_and_goes_there(qtbot, document, editor):
    view = editor.view
    roll = editor.model.column_of("roll")
    view.move_to(5, roll)
    qtbot.keyClick(view, "-")
    line = next(w for w in view.findChildren(QLineEdit) if w.isVisible())
    qtbot.keyClicks(line, "2")
    qtbot.keyClick(line, Qt.Key.Key_Return)
    QApplication.processEvents()
    settle(qtbot, document)
    assert document.problems == []
    texts = [t for t, warning, _ in listed(editor) if warning]
    assert "template 5, θ: rolls 1.00 roll from template 4, more than the usual half a roll " \
        "between templates" in texts
    # The cell itself is amber, with the warning as its tooltip; its neighbours are not.
    model = editor.model
    cell = model.index(5, roll)
    assert model.data(cell, Qt.ItemDataRole.BackgroundRole) == WARNING_BACKGROUND
    assert model.data(cell, Qt.ItemDataRole.ForegroundRole) == WARNING_TEXT
    assert "Warning: rolls 1.00 roll" in model.data(cell, Qt.ItemDataRole.ToolTipRole)
    assert model.data(model.index(4, roll), Qt.ItemDataRole.BackgroundRole) is None
    index = next(i for i, (t, _, _) in enumerate(listed(editor)) if t.startswith("template 5"))
    view.move_to(0, 0)
    item = editor.problems_list.item(index)
    qtbot.mouseClick(editor.problems_list.viewport(), Qt.MouseButton.LeftButton,
                     pos=editor.problems_list.visualItemRect(item).center())
    assert (view.currentIndex().row(), view.currentIndex().column()) == (5, roll)


def test_errors_stay_red_and_hide_the_warnings(qtbot, document, editor, panel):
    retype(qtbot, panel.fields["vehicle.drag_factor"], "0.2")
    settle(qtbot, document)
    assert [w for _, w, _ in listed(editor)] == [True]
    panel.fields["slide.mu_min"].setValue(0.95)  # above μ_max: an error
    assert document.problems
    entries = listed(editor)
    assert [w for _, w, _ in entries] == [False]
    assert entries[0][2] == PROBLEM_TEXT
    assert "problem" in editor.status_label.text()
    assert panel.invalid_fields() == ["slide.mu_min"]
    assert panel.warned_fields() == []
    panel.fields["slide.mu_min"].setValue(0.6)
    settle(qtbot, document)
    assert [w for _, w, _ in listed(editor)] == [True]


def test_warnings_follow_the_case_units(qtbot, document, editor):
    case = document.case
    document.edit(dataclasses.replace(case, units="si", vehicle=dataclasses.replace(
        case.vehicle, drag_factor=0.08)), "Low drag, SI")
    settle(qtbot, document)
    texts = [t for t, _, _ in listed(editor)]
    assert any(t.startswith("roll time: 15.5 s") for t in texts)
    assert not any(" ft" in t or "mph" in t for t in texts)
    assert warnings_of(document)[0].where == "vehicle.drag_factor"


@pytest.fixture
def window(qtbot, tmp_path):
    QSettings.setDefaultFormat(QSettings.Format.IniFormat)
    QSettings.setPath(QSettings.Format.IniFormat, QSettings.Scope.UserScope, str(tmp_path))
    w = MainWindow(autosave_folder=tmp_path / "autosave")
    qtbot.addWidget(w)
    w.show()
    return w


def test_the_status_line_shows_a_warning_in_amber(qtbot, window):
    doc = window.document
    assert "Trip speed 68.0 mph" in window.status.text()
    panel = window.parameters
    retype(qtbot, panel.fields["vehicle.drag_factor"], "0.2")
    settle(qtbot, doc)
    assert window.status.text().startswith("⚠ vehicle.drag_factor: 0.2 is outside")
    assert "the case is solved" in window.status.text()
    assert WARNING_COLOR in window.status.styleSheet()
    assert "#a00000" not in window.status.styleSheet()
    window.undo_action.trigger()
    settle(qtbot, doc)
    assert "Trip speed 68.0 mph" in window.status.text()
    assert WARNING_COLOR not in window.status.styleSheet()


def implausible_workbook(tmp_path):
    case = read_example()[0]
    odd = dataclasses.replace(case, vehicle=dataclasses.replace(case.vehicle, drag_factor=0.2))
    path = tmp_path / "odd.xlsx"
    write_workbook(odd, solve(odd), path)
    return path


def test_opening_a_workbook_lists_its_warnings_with_the_notes(qtbot, window, tmp_path):
    path = implausible_workbook(tmp_path)
    assert window.open_path(path)
    assert window.document.case.vehicle.drag_factor == pytest.approx(0.2)
    assert "Warning: vehicle.drag_factor: 0.2 is outside the usual 0.25–0.9" in \
        window.last_info.text()


def test_importing_a_workbook_lists_its_warnings_with_the_notes(qtbot, window, tmp_path):
    path = implausible_workbook(tmp_path)
    assert window.import_path(path)
    assert "Warning: vehicle.drag_factor: 0.2" in window.last_info.text()


def test_a_plausible_workbook_opens_without_a_warning(qtbot, window, tmp_path):
    path = tmp_path / "fine.xlsx"
    case = read_example()[0]
    write_workbook(case, solve(case), path)
    window.last_info = None
    assert window.open_path(path)
    assert window.last_info is None or "Warning" not in window.last_info.text()


def test_importing_a_colleagues_templates_lists_their_warnings(qtbot, window, tmp_path):
    from openpyxl import Workbook

    from otm.core.model.units import FOOT

    book = Workbook()
    sheet = book.active
    sheet.append(["Δs (ft)", "y (ft)", "Roll (rolls)", "Yaw [deg]"])
    for i, tp in enumerate(read_example()[0].templates):
        yaw = 100.0 if i == 5 else tp.yaw * 57.29577951308232  # 100° typed for −260°
        sheet.append([round(tp.ds / FOOT, 6), round(tp.y / FOOT, 6),
                      tp.roll / 6.283185307179586, yaw])
    path = tmp_path / "colleague.xlsx"
    book.save(path)
    assert window.import_path(path)
    text = window.last_info.text()
    assert "17 templates" in text
    assert "Warning: template 5, yaw: yaws 198 deg from template 4" in text
    assert "Warning: template 6, yaw" in text
