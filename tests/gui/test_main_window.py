"""The main window: the example on start, title and unsaved marker, menus,
saving and opening, undo, help."""

from __future__ import annotations

import json

import pytest
from PySide6.QtCore import QSettings
from PySide6.QtWidgets import QMessageBox

from core import load_case
from core.edit import set_field
from gui.main_window import MainWindow


@pytest.fixture(autouse=True)
def _fresh_settings(tmp_path, monkeypatch):
    """Each test starts with its own, empty settings."""
    QSettings.setDefaultFormat(QSettings.Format.IniFormat)
    QSettings.setPath(QSettings.Format.IniFormat, QSettings.Scope.UserScope, str(tmp_path))


@pytest.fixture
def window(qtbot):
    w = MainWindow()
    qtbot.addWidget(w)
    w.show()
    return w


def test_opens_with_the_example_and_two_solutions(window):
    assert "Four-roll SUV" in window.windowTitle()
    assert window.document.result is not None
    assert len(window.document.result.solutions) == 2
    assert window.solutions.model().rowCount() == 2
    assert not window.isWindowModified()


def test_an_edit_marks_the_window_modified_and_undo_clears_it(window, qtbot):
    doc = window.document
    doc.edit(set_field(doc.case, "rest.x", doc.case.rest.x + 1.0), "Move POR")
    assert window.isWindowModified()
    assert window.undo_action.isEnabled()
    window.undo_action.trigger()
    assert not window.isWindowModified()
    assert doc.case == load_case_from_example()


def load_case_from_example():
    from core.casefile import read_example

    return read_example()[0]


def test_save_and_open_round_trip(window, tmp_path):
    doc = window.document
    doc.edit(set_field(doc.case, "title", "Saved case"), "Title")
    path = tmp_path / "saved.otm"
    assert window._write(path)
    assert not window.isWindowModified()
    assert "saved.otm" in window.windowTitle()
    assert load_case(path) == doc.case
    window.new_file()
    assert window.document.case.title == "New case"
    assert window.open_path(path)
    assert window.document.case.title == "Saved case"
    assert window.document.path == path


def test_a_broken_file_is_refused_and_the_case_kept(window, tmp_path):
    bad = tmp_path / "bad.otm"
    bad.write_text(json.dumps({"format": "otm-case", "version": 1, "units": "us"}))
    before = window.document.case
    assert not window.open_path(bad)
    assert window.document.case is before
    assert window.last_error is not None
    assert "vehicle" in window.last_error.informativeText()


def test_closing_with_unsaved_changes_asks(window, monkeypatch):
    doc = window.document
    doc.edit(set_field(doc.case, "rest.y", doc.case.rest.y + 1.0), "Move POR")
    asked = []

    def cancel(*args, **kwargs):
        asked.append(args)
        return QMessageBox.StandardButton.Cancel

    monkeypatch.setattr(QMessageBox, "question", cancel)
    assert not window.close()
    assert asked
    assert window.isVisible()
    monkeypatch.setattr(QMessageBox, "question",
                        lambda *a, **k: QMessageBox.StandardButton.Discard)
    assert window.close()


def test_invalid_case_shows_the_problem_in_the_status_bar(window):
    doc = window.document
    doc.edit(set_field(doc.case, "vehicle.drag_factor", 0.0), "Drag")
    assert "vehicle.drag_factor" in window.status.text()
    assert doc.result is not None
    assert len(doc.result.solutions) == 2
    window.undo_action.trigger()
    assert "vehicle.drag_factor" not in window.status.text()


def test_help_and_about(window, qtbot, monkeypatch):
    window.show_model_help()
    assert window._help.isVisible()
    shown = []
    monkeypatch.setattr(QMessageBox, "about", lambda *a: shown.append(a[2]))
    window.show_about()
    assert "Hovey" in shown[0]
    assert "Version" in shown[0]


def test_layout_is_remembered(qtbot):
    first = MainWindow()
    qtbot.addWidget(first)
    first.show()
    first.trajectory_dock.hide()
    first.close()
    second = MainWindow()
    qtbot.addWidget(second)
    second.show()
    assert not second.trajectory_dock.isVisible()
