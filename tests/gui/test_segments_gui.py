"""Drag-factor segments and the known trip speed in the window: the template
table's μ column (typed, blank = the case's, a mistake red and named, undone
like any edit; the speed column follows) and the Case tab's known trip speed."""

from __future__ import annotations

import dataclasses

import pytest
from PySide6.QtCore import QSettings, Qt
from PySide6.QtWidgets import QApplication

from otm.core.model.units import MPH
from otm.gui.document import Document
from otm.gui.main_window import MainWindow
from otm.gui.parameters import ParametersPanel
from otm.gui.template_editor import TemplateEditor
from otm.gui.template_marks import PROBLEM_BACKGROUND
from tests.gui.test_template_editor import col, settle, text, type_into

BACKGROUND = Qt.ItemDataRole.BackgroundRole


@pytest.fixture
def editor(qtbot, document):
    widget = TemplateEditor(document)
    qtbot.addWidget(widget)
    widget.resize(760, 560)
    widget.show()
    qtbot.waitExposed(widget)
    widget.view.setFocus()
    settle(qtbot, document)
    return widget


def test_the_mu_column_is_shown_on_request_and_typed_like_any_cell(qtbot, editor, document):
    assert editor.model.column_of("drag_factor") is None
    editor.drag_factor_action.trigger()
    assert editor.model.drag_factor_column
    assert text(editor, 8, "drag_factor") == ""  # blank: the case's drag factor
    speed = text(editor, 0, "speed")
    type_into(qtbot, editor, 8, "drag_factor", "0.7")
    assert document.case.templates[8].drag_factor == 0.7
    assert text(editor, 8, "drag_factor") == "0.70"
    assert text(editor, 0, "speed") != speed  # the speed column follows
    assert float(text(editor, 0, "speed")) > float(speed)
    assert document.undo_stack.undoText() == "Edit μ of template 8"
    document.undo_stack.undo()
    settle(qtbot, document)
    assert document.case.templates[8].drag_factor is None
    assert text(editor, 0, "speed") == speed
    document.undo_stack.redo()
    settle(qtbot, document)
    assert document.case.templates[8].drag_factor == 0.7
    # Clearing the cell gives the interval the case's drag factor back.
    editor.view.move_to(8, col(editor, "drag_factor"))
    editor.view.clear_selection()
    settle(qtbot, document)
    assert document.case.templates[8].drag_factor is None
    assert editor.model.drag_factor_column  # the column stays


def test_a_mistyped_mu_is_red_named_and_kept(qtbot, editor, document):
    editor.drag_factor_action.trigger()
    type_into(qtbot, editor, 5, "drag_factor", "0.7x")
    index = editor.model.index(5, col(editor, "drag_factor"))
    assert editor.model.data(index, BACKGROUND) == PROBLEM_BACKGROUND
    assert text(editor, 5, "drag_factor") == "0.7x"
    items = [editor.problems_list.item(i).text() for i in range(editor.problems_list.count())]
    assert any("template 5, μ: '0.7x' is not a number" in item for item in items), items
    type_into(qtbot, editor, 5, "drag_factor", "9")
    items = [editor.problems_list.item(i).text() for i in range(editor.problems_list.count())]
    assert any(item.startswith("template 5, μ: must be at most 5") for item in items), items
    assert document.case.templates[5].drag_factor == 9.0
    type_into(qtbot, editor, 5, "drag_factor", "0.65")
    assert not document.problems
    assert editor.model.data(index, BACKGROUND) is None


def test_a_case_with_segments_opens_with_the_column(qtbot, example_case):
    temps = tuple(dataclasses.replace(tp, drag_factor=0.8 if i == 3 else None)
                  for i, tp in enumerate(example_case.templates))
    document = Document(dataclasses.replace(example_case, templates=temps))
    widget = TemplateEditor(document)
    qtbot.addWidget(widget)
    assert widget.drag_factor_action.isChecked()
    assert text(widget, 3, "drag_factor") == "0.80"
    widget.drag_factor_action.trigger()  # it stays while a template has a μ
    assert widget.model.drag_factor_column
    assert widget.drag_factor_action.isChecked()


def test_the_known_trip_speed_field(qtbot, document):
    panel = ParametersPanel(document)
    qtbot.addWidget(panel)
    field = panel.fields["vehicle.known_trip_speed"]
    assert field.text() == ""
    type_text(field, "72")
    assert document.case.vehicle.known_trip_speed == pytest.approx(72 * MPH)
    assert document.undo_stack.undoText() == "Known trip speed"
    type_text(field, "fast")
    assert document.case.vehicle.known_trip_speed == pytest.approx(72 * MPH)
    assert "vehicle.known_trip_speed" in panel.invalid_fields()
    assert "'fast' is not a speed" in field.toolTip()
    assert field.text() == "fast"  # kept to be fixed
    type_text(field, "")
    assert document.case.vehicle.known_trip_speed is None
    assert "vehicle.known_trip_speed" not in panel.invalid_fields()
    document.undo_stack.undo()
    assert field.text() == "72.0 mph"
    # Leaving the field without typing keeps the exact value (no rounding to 72.0).
    exact = dataclasses.replace(document.case, vehicle=dataclasses.replace(
        document.case.vehicle, known_trip_speed=72.04 * MPH))
    document.edit(exact, "exact")
    assert field.text() == "72.0 mph"
    field.editingFinished.emit()
    assert document.case.vehicle.known_trip_speed == 72.04 * MPH


def type_text(field, text):
    """Replace the field's text as typing does (it marks the text modified), then leave it."""
    field.setText(text)
    field.setModified(True)
    field.editingFinished.emit()


def test_the_status_line_shows_the_known_speed_beside_the_model(qtbot, tmp_path):
    QSettings.setDefaultFormat(QSettings.Format.IniFormat)
    QSettings.setPath(QSettings.Format.IniFormat, QSettings.Scope.UserScope, str(tmp_path))
    window = MainWindow(autosave_folder=tmp_path / "autosave")
    qtbot.addWidget(window)
    window.show()
    doc = window.document
    case = doc.case
    with qtbot.waitSignal(doc.result_changed, timeout=10_000):
        doc.edit(dataclasses.replace(case, vehicle=dataclasses.replace(
            case.vehicle, known_trip_speed=70 * MPH)), "Known trip speed")
    QApplication.processEvents()
    assert "Trip speed 68.0 mph (known 70.0 mph, -2.0) · " in window.status.text()


def test_the_uncertainty_inputs_know_a_segments_mu(example_case):
    from otm.core.model.units import US
    from otm.gui.uncertainty_inputs import input_spec, nominal_value

    spec = input_spec(example_case, "templates.3.drag_factor")
    assert spec is not None
    assert spec.label == "Template 3 drag factor μ"
    # Without a μ of its own the interval's nominal is the case's drag factor.
    assert nominal_value(example_case, "templates.3.drag_factor", US) == 0.5
    temps = tuple(dataclasses.replace(tp, drag_factor=0.8 if i == 3 else None)
                  for i, tp in enumerate(example_case.templates))
    own = dataclasses.replace(example_case, templates=temps)
    assert nominal_value(own, "templates.3.drag_factor", US) == 0.8
