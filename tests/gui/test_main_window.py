"""The main window: the example on start, title and unsaved marker, menus,
saving and opening, undo, help."""

from __future__ import annotations

import json
import math

import pytest
from PySide6.QtCore import QSettings, Qt, QTimer
from PySide6.QtWidgets import QApplication, QMessageBox, QProgressDialog

from otm.core import load_case
from otm.core.model import edit
from otm.core.model.edit import set_field
from otm.gui.main_window import MainWindow


@pytest.fixture(autouse=True)
def _fresh_settings(tmp_path, monkeypatch):
    """Each test starts with its own, empty settings."""
    QSettings.setDefaultFormat(QSettings.Format.IniFormat)
    QSettings.setPath(QSettings.Format.IniFormat, QSettings.Scope.UserScope, str(tmp_path))


@pytest.fixture
def window(qtbot, tmp_path):
    w = MainWindow(autosave_folder=tmp_path / "autosave")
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
    from otm.core.files.casefile import read_example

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


@pytest.mark.parametrize(("content", "named"), [
    ('{"format": "otm-case", "version": 1, "units": "us", ', "not valid JSON"),
    (json.dumps({"format": "otm-case", "version": 7, "units": "us"}), "version"),
    (json.dumps({"format": "something else", "version": 1, "units": "us"}), "format"),
    (json.dumps({"format": "otm-case", "version": 1, "units": "miles"}), "units"),
])
def test_an_unreadable_file_is_refused_and_the_case_kept(window, tmp_path, content, named):
    bad = tmp_path / "bad.otm"
    bad.write_text(content)
    before = window.document.case
    assert not window.open_path(bad)
    assert window.document.case is before
    assert window.last_error is not None
    assert named in window.last_error.informativeText()


def _broken_example(tmp_path):
    """The example's file with a drag factor that is text, a template's y that is
    text, another's roll missing, and a path model that is none of the choices."""
    from otm.core.files.casefile import case_to_dict, read_example

    data = case_to_dict(read_example()[0])
    data["vehicle"]["drag_factor"] = "abc"
    data["vehicle"]["path_model"] = "spline"
    data["templates"][4]["y"] = "abc"
    del data["templates"][6]["roll"]
    path = tmp_path / "broken.otm"
    path.write_text(json.dumps(data))
    return path, data


def test_a_case_file_with_problems_opens_with_them_marked_and_can_be_fixed(window, qtbot,
                                                                          tmp_path):
    from otm.gui.template_marks import PROBLEM_BACKGROUND

    path, data = _broken_example(tmp_path)
    assert window.open_path(path)
    doc = window.document
    assert doc.path == path
    assert doc.case.templates[4].yaw == pytest.approx(math.radians(data["templates"][4]["yaw"]))
    listed = [str(p) for p in doc.problems]
    assert listed == ['vehicle.drag_factor: "abc" is not a number',
                      'template 4, y: "abc" is not a number',
                      "template 6, roll: is missing"]
    editor = window.templates
    assert [editor.problems_list.item(i).text() for i in range(3)] == [
        'vehicle.drag_factor: "abc" is not a number', 'template 4, y: "abc" is not a number',
        "template 6, θ: is missing"]
    model = editor.model
    for row, key in ((4, "y"), (6, "roll")):
        index = model.index(row, model.column_of(key))
        assert model.data(index, Qt.ItemDataRole.BackgroundRole) == PROBLEM_BACKGROUND
    assert window.parameters.invalid_fields() == ["vehicle.drag_factor"]
    assert "spline" in window.last_info.text()  # read as the default, and said so
    assert not window.plots.stale_mark.isHidden()

    # Fixed where they are shown: the drag factor in the case panel, the cells in the table.
    spin = window.parameters.fields["vehicle.drag_factor"]
    assert spin.text() == "—"  # not the number the box showed for the case before
    spin.setValue(0.5)  # that very number is an edit
    assert doc.case.vehicle.drag_factor == pytest.approx(0.5)
    assert spin.text() == "0.500"
    assert next(str(p) for p in doc.problems) == "template 4, y: nan is not a finite number"
    assert window.parameters.invalid_fields() == []
    model.set_texts([(4, model.column_of("y"), "0"), (6, model.column_of("roll"), "-1.5")],
                    "Fix the templates")
    assert not doc.problems
    assert doc.result is not None
    assert doc.result.case is doc.case
    assert window.plots.stale_mark.isHidden()
    assert editor.status_label.text() == "No problems."
    assert window.save()
    assert load_case(path) == doc.case


def test_a_field_the_file_got_wrong_keeps_the_files_message_until_it_is_changed(
        window, tmp_path):
    path, _ = _broken_example(tmp_path)
    assert window.open_path(path)
    doc = window.document
    model = window.templates.model
    model.set_texts([(4, model.column_of("y"), "0")], "Fix y")
    assert [str(p) for p in doc.problems] == ['vehicle.drag_factor: "abc" is not a number',
                                              "template 6, roll: nan is not a finite number"]
    assert window.templates.problems_list.item(1).text() == "template 6, θ: is empty"
    doc.undo_stack.undo()  # back to the case as read: the file's own problems
    assert len(doc.problems) == 3


def test_otm_case_opens_a_file_with_problems_in_the_window(window, qtbot, tmp_path):
    """``otm CASE`` opens CASE once the window shows, as File › Open does."""
    from otm.gui.main_window import show_soon

    path, _ = _broken_example(tmp_path)
    show_soon(window, path)
    qtbot.waitUntil(lambda: window.document.path == path, timeout=10_000)
    assert len(window.document.problems) == 3
    assert window.templates.problems_list.count() == 3


def test_work_autosaved_with_problems_is_recovered_with_them(qtbot, tmp_path, monkeypatch):
    folder = tmp_path / "auto"
    folder.mkdir()
    first = MainWindow(autosave_folder=folder)
    qtbot.addWidget(first)
    doc = first.document
    doc.edit(set_field(doc.case, "vehicle.drag_factor", -1.0), "Drag factor")
    first.autosaver.timer.timeout.emit()
    second = MainWindow(autosave_folder=folder)
    qtbot.addWidget(second)
    monkeypatch.setattr(QMessageBox, "question",
                        lambda *a, **k: QMessageBox.StandardButton.Yes)
    assert second.offer_recovery()
    assert second.document.case.vehicle.drag_factor == -1.0
    assert [p.where for p in second.document.problems] == ["vehicle.drag_factor"]
    for w in (first, second):
        w.document.undo_stack.setClean()


def test_a_superseded_solve_never_reaches_the_views(window, qtbot, monkeypatch):
    import threading

    import otm.gui.solver

    gate = threading.Event()
    real = otm.gui.solver._solve
    doc = window.document
    slow = edit.set_template_values(doc.case, [(5, "ds", doc.case.templates[5].ds + 0.05)])

    def held(case):
        if case is slow:
            gate.wait()  # in C: this solve cannot be stopped, it runs to its end
        return real(case)

    monkeypatch.setattr(otm.gui.solver, "_solve", held)
    doc.solver.wait = 0.0
    drawn = []
    doc.result_changed.connect(drawn.append)  # what every view is given to draw
    doc.edit(slow, "slow")
    latest = edit.set_template_values(doc.case, [(5, "ds", doc.case.templates[5].ds + 0.1)])
    doc.edit(latest, "quick")
    gate.set()
    qtbot.waitUntil(lambda: not doc.busy, timeout=10_000)
    assert doc.result.case is latest
    assert window.plots._result is doc.result
    assert [r.case for r in drawn] == [latest]
    assert window.solutions.model().rowCount() == len(doc.result.solutions)
    doc.undo_stack.setClean()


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


def test_layout_is_remembered(qtbot, tmp_path):
    first = MainWindow(autosave_folder=tmp_path)
    qtbot.addWidget(first)
    first.show()
    first.trajectory_dock.hide()
    first.close()
    second = MainWindow(autosave_folder=tmp_path)
    qtbot.addWidget(second)
    second.show()
    assert not second.trajectory_dock.isVisible()


def test_autosave_and_recovery_after_a_crash(qtbot, tmp_path, monkeypatch):
    folder = tmp_path / "auto"
    folder.mkdir()
    first = MainWindow(autosave_folder=folder)
    qtbot.addWidget(first)
    doc = first.document
    assert not first.autosaver.save_now()  # nothing unsaved: nothing written
    doc.edit(set_field(doc.case, "rest.x", doc.case.rest.x + 2.0), "Move POR")
    assert first.autosaver.timer.interval() == 60_000
    first.autosaver.timer.timeout.emit()  # the minute passes
    assert (folder / "autosave.otm").is_file()
    edited = doc.case
    # The program dies here: no close, the autosave stays behind.
    second = MainWindow(autosave_folder=folder)
    qtbot.addWidget(second)
    monkeypatch.setattr(QMessageBox, "question",
                        lambda *a, **k: QMessageBox.StandardButton.Yes)
    assert second.offer_recovery()
    assert second.document.case == edited
    assert second.isWindowModified()  # recovered work still has to be saved
    # Declining discards the copy.
    third = MainWindow(autosave_folder=folder)
    qtbot.addWidget(third)
    monkeypatch.setattr(QMessageBox, "question",
                        lambda *a, **k: QMessageBox.StandardButton.No)
    assert not third.offer_recovery()
    assert not (folder / "autosave.otm").exists()
    for w in (first, second):  # closing them at the end must not ask
        w.document.undo_stack.setClean()


def test_a_clean_close_leaves_no_autosave(window, tmp_path, monkeypatch):
    doc = window.document
    doc.edit(set_field(doc.case, "rest.x", doc.case.rest.x + 2.0), "Move POR")
    assert window.autosaver.save_now()
    monkeypatch.setattr(QMessageBox, "question",
                        lambda *a, **k: QMessageBox.StandardButton.Discard)
    assert window.close()
    assert not (tmp_path / "autosave" / "autosave.otm").exists()


def test_recent_files_list_the_last_opened(window, tmp_path):
    from otm.core import save_case

    paths = []
    for i in range(3):
        path = tmp_path / f"case{i}.otm"
        save_case(window.document.case, path)
        assert window.open_path(path)
        paths.append(path.resolve())
    assert window.recent_files()[:3] == paths[::-1]
    window._fill_recent_menu()
    names = [a.text() for a in window.recent_menu.actions()]
    assert names[0] == "&1 case2.otm"
    window.recent_menu.actions()[2].trigger()
    assert window.document.path.resolve() == paths[0]


def test_dropping_a_case_file_opens_it(window, tmp_path, qtbot):
    from PySide6.QtCore import QMimeData, QPoint, Qt, QUrl
    from PySide6.QtGui import QDropEvent

    from otm.core import save_case

    path = tmp_path / "dropped.otm"
    save_case(set_field(window.document.case, "title", "Dropped"), path)
    mime = QMimeData()
    mime.setUrls([QUrl.fromLocalFile(str(path))])
    event = QDropEvent(QPoint(10, 10), Qt.DropAction.CopyAction, mime,
                       Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier)
    window.dropEvent(event)
    assert window.document.case.title == "Dropped"
    text = QMimeData()
    text.setUrls([QUrl.fromLocalFile(str(tmp_path / "notes.txt"))])
    assert window._dropped_path(text) is None


def test_export_pdf_from_the_window_matches_the_headless_report(window, tmp_path):
    """File › Export PDF… and `otm report` give the same text (dates aside)."""
    import re
    import subprocess
    import sys
    import unicodedata

    from otm.core.files.casefile import read_example

    gui_pdf = tmp_path / "gui.pdf"
    window.set_paper("a4")
    assert window.export_pdf_to(gui_pdf)
    cli_pdf = tmp_path / "cli.pdf"
    subprocess.run([sys.executable, "-m", "otm.gui.cli", "report", "--example", "-o", str(cli_pdf),
                    "--paper", "a4"], check=True, capture_output=True, timeout=120)

    def text(path):
        out = subprocess.run(["pdftotext", "-layout", str(path), "-"], check=True,
                             capture_output=True, text=True).stdout
        out = unicodedata.normalize("NFKC", out)
        return re.sub(r"\d{4}-\d{2}-\d{2}[ T]?[\d:]*( ?[+-]\d{2}:?\d{2}| UTC)?", "DATE", out)

    assert window.document.case == read_example()[0]
    assert text(gui_pdf) == text(cli_pdf)
    assert "1.95" in text(gui_pdf)


def test_export_excel_needs_a_solved_case(window, tmp_path):
    doc = window.document
    doc.edit(set_field(doc.case, "vehicle.drag_factor", 0.0), "bad")
    assert not window._can_report("export")
    assert window.last_error is not None
    assert "drag_factor" in window.last_error.informativeText()


def test_import_excel_fills_the_templates_of_the_open_case(window, tmp_path):
    """A colleague's sheet laid out like Table 1: the templates replace the
    current ones in one undoable step; the rest of the case stays."""
    from openpyxl import Workbook

    from otm.core.files.casefile import read_example

    example = read_example()[0]
    book = Workbook()
    sheet = book.active
    sheet.append(["Scene data, templates"])
    sheet.append(["Yaw [deg]", "Roll (rolls)", "Δs (ft)", "y (ft)", "notes"])
    from otm.core.model.units import FOOT
    for tp in example.templates:
        sheet.append([tp.yaw * 57.29577951308232, tp.roll / 6.283185307179586,
                      round(tp.ds / FOOT, 6), round(tp.y / FOOT, 6), ""])
    path = tmp_path / "colleague.xlsx"
    book.save(path)
    doc = window.document
    doc.edit(set_field(doc.case, "rest.x", doc.case.rest.x + 1.0), "Move POR")
    moved = doc.case
    from otm.core.model.edit import delete_templates
    doc.edit(delete_templates(doc.case, range(3, 17)), "Delete rows")
    assert len(doc.case.templates) == 3
    assert window.import_path(path)
    assert len(doc.case.templates) == 17
    assert doc.case.rest == moved.rest
    for got, want in zip(doc.case.templates, example.templates, strict=True):
        assert got.ds == pytest.approx(want.ds, abs=1e-9)
        assert got.yaw == pytest.approx(want.yaw, abs=1e-9)
    assert "17 templates" in window.last_info.text()
    window.undo_action.trigger()
    assert len(doc.case.templates) == 3


def test_export_excel_then_open_gives_the_case_back(window, tmp_path):
    path = tmp_path / "out.xlsx"
    assert window.export_path(path)
    before = window.document.case
    window.new_file()
    assert window.open_path(path)
    assert window.document.case == before
    assert window.document.path is None  # a workbook opens unsaved; Save writes .otm


def test_a_monte_carlo_run_draws_bands_on_the_plots(window, qtbot):
    panel = window.uncertainty
    panel.draws_box.setValue(300)
    with qtbot.waitSignal(panel.result_ready, timeout=60_000):
        panel.run_button.click()
    assert panel.last_result is not None
    assert window.plots.overlays.uncertainty_result is panel.last_result
    shown = [b for b in window.plots.overlays.uncertainty_bands["longitudinal"] if b.isVisible()]
    assert len(shown) == len(panel.last_result.clusters)
    view = window.menuBar().actions()[2].menu()
    assert window.plots.overlays.baseline_action in view.actions()
    assert window.uncertainty_dock.toggleViewAction() in view.actions()


def test_a_saved_run_comes_back_with_the_case(window, qtbot, tmp_path):
    """Run, save, open again: the same run in the panel and on the plots, current."""
    panel = window.uncertainty
    panel.draws_box.setValue(200)
    panel.seed_box.setValue(11)
    with qtbot.waitSignal(panel.result_ready, timeout=60_000):
        panel.run_button.click()
    assert window.document.modified
    path = tmp_path / "with_run.otm"
    assert window._write(path)
    assert not window.document.modified
    clusters = len(panel.last_result.clusters)
    window.new_file()
    assert panel.last_result is None
    assert window.plots.overlays.uncertainty_result is None
    assert window.open_path(path)
    run = panel.last_result
    assert run is not None
    assert (run.draws, run.seed) == (200, 11)
    assert not panel.out_of_date
    assert window.plots.overlays.uncertainty_result is run
    shown = [b for b in window.plots.overlays.uncertainty_bands["lateral"] if b.isVisible()]
    assert len(shown) == clusters
    case = window.document.case
    window.document.edit(edit.set_field(case, "rest.y", case.rest.y + 1.0), "rest y")
    legend = window.plots.legends["longitudinal"]
    assert "out of date" in legend.getLabel(window.plots.overlays.uncertainty_legend_samples[
        "longitudinal"]).text


def test_a_slow_export_keeps_the_window_painting(window, tmp_path, monkeypatch):
    """The workbook is written on a worker thread: timers and paints go on
    meanwhile (the window input is held back until it is written), a note
    appears after a moment, and the busy cursor goes when it is done. The
    writing waits until the window was seen showing its note, however slow
    the machine."""
    import threading

    import otm.core.files.workbook

    real = otm.core.files.workbook.write_workbook
    seen: dict[str, object] = {}
    noted = threading.Event()

    def slow(case, result, path):
        noted.wait(30)
        return real(case, result, path)

    def look() -> None:
        notes = [w for w in QApplication.topLevelWidgets() if isinstance(w, QProgressDialog)]
        shown = [n.labelText() for n in notes if n.isVisible()]
        seen["ticks"] = int(seen.get("ticks", 0)) + 1
        if shown:
            seen["note"] = shown
            noted.set()
            timer.stop()

    monkeypatch.setattr(otm.core.files.workbook, "write_workbook", slow)
    timer = QTimer()
    timer.timeout.connect(look)
    timer.start(20)
    before = window.document.case
    path = tmp_path / "slow.xlsx"
    assert window.export_path(path)
    timer.stop()
    assert path.exists()
    assert int(seen.get("ticks", 0)) > 1  # the event loop ran timers during the export
    assert seen["note"] == ["Writing “slow.xlsx”…"]
    assert window.document.case is before
    assert QApplication.overrideCursor() is None


def test_an_export_that_fails_on_the_worker_says_so(window, tmp_path, monkeypatch):
    import otm.core.files.workbook

    def full(case, result, path):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(otm.core.files.workbook, "write_workbook", full)
    assert not window.export_path(tmp_path / "full.xlsx")
    assert "could not be written" in window.last_error.text()
    assert "No space left" in window.last_error.informativeText()


def test_at_start_the_first_solution_is_selected_with_its_cursor(window):
    assert window.selection.solution == 0
    rows = window.solutions.selectionModel().selectedRows()
    assert [r.row() for r in rows] == [0]
    assert window.plots.selection_view.roll_number() == pytest.approx(
        abs(window.document.result.solutions[0].roll_number), abs=1e-3)


def test_switching_units_does_not_mark_the_case_modified(window, qtbot):
    doc = window.document
    doc.edit(set_field(doc.case, "units", "si"), "Units")
    assert doc.case.units == "si"
    assert not window.isWindowModified()
    assert not doc.modified
    doc.edit(set_field(doc.case, "rest.x", doc.case.rest.x + 1.0), "Move POR")
    assert window.isWindowModified()
    doc.undo_stack.undo()
    assert not window.isWindowModified()


def test_the_status_bar_names_a_template_cell_as_the_problem_list_does(window, qtbot):
    model = window.templates.model
    column = model.column_of("ds") if hasattr(model, "column_of") else 2
    model.setData(model.index(3, column), "abc")
    assert "template 3, Δs" in window.status.text()
    assert ", ds" not in window.status.text()


def test_the_report_paper_follows_the_case_units_unless_chosen(window):
    doc = window.document
    assert window.paper() == "letter"  # the example is in US units
    doc.edit(set_field(doc.case, "units", "si"), "Units")
    assert window.paper() == "a4"
    window.set_paper("letter")
    assert window.paper() == "letter"
    checked = [a.data() for a in window.paper_actions.actions() if a.isChecked()]
    assert checked == ["letter"]
    window.set_paper("units")
    assert window.paper() == "a4"


def test_print_preview_opens_at_a_useful_size_with_a_busy_cursor(window, qtbot, monkeypatch):
    from PySide6.QtWidgets import QApplication

    window.fit_to(1366, 768)
    cursors = []
    real = QApplication.setOverrideCursor
    monkeypatch.setattr(QApplication, "setOverrideCursor",
                        lambda c: (cursors.append(c), real(c))[1])
    window.print_preview()
    qtbot.waitUntil(lambda: getattr(window, "_preview", None) is not None, timeout=30_000)
    dialog = window._preview
    assert cursors
    assert QApplication.overrideCursor() is None
    assert dialog.height() >= 600
    assert dialog.width() >= 760
    dialog.close()


def test_help_explains_every_column_of_table_2(window):
    from PySide6.QtWidgets import QTextBrowser

    from otm.core.files.tables import SOLUTION_COLUMNS

    window.show_model_help()
    text = window._help.findChild(QTextBrowser).toPlainText()
    section = text[text.index("Reading the solutions table (Table 2)"):
                   text.index("Choices this program makes")]
    for column in SOLUTION_COLUMNS:
        assert column.symbol in section, column.symbol
    for symbol in ("θ (roll #)", "θ (deg)", "μ*", "miss", "β", "‖v‖", "v_z,land", "window"):
        assert symbol in section, symbol
    assert "shaded orange on Figs 5–6" in section


def test_text_typed_into_a_cell_marks_the_window_modified(window):
    """Text that is no number is never saved with the case, but closing would
    lose it: it counts as a change, and undoing it as none."""
    doc = window.document
    model = window.templates.model
    model.set_texts([(3, model.column_of("y"), "abc")], "Edit y of template 3")
    assert doc.modified
    assert window.isWindowModified()
    doc.undo_stack.undo()
    assert not doc.modified


def test_the_hidden_panels_are_built_when_first_shown(window, tmp_path):
    """The Case and Uncertainty docks and the Scene tab, out of sight at start,
    are built when first shown; meanwhile the plots still mark a kept run out of
    date after an edit."""
    from otm.core.analysis.uncertainty import run_uncertainty
    from otm.gui.uncertainty_panel import UncertaintyPanel

    hidden = {"Case": window._parameters, "Uncertainty": window._uncertainty,
              "Scene": window._scene}
    assert [name for name, slot in hidden.items() if slot.is_built] == []
    case = window.document.case
    run = run_uncertainty(case, draws=40, seed=3)
    window.document.keep_run(run)
    window.document.edit(edit.set_field(case, "rest.y", case.rest.y + 1.0), "rest y")
    assert not window._uncertainty.is_built
    label = window.plots.legends["longitudinal"].getLabel(
        window.plots.overlays.uncertainty_legend_samples["longitudinal"])
    assert label is not None
    assert "out of date" in label.text

    window.uncertainty_dock.raise_()
    QApplication.processEvents()
    assert window._uncertainty.is_built
    panel = window._uncertainty.built()
    assert isinstance(panel, UncertaintyPanel)
    assert panel.isVisible()
    assert panel.out_of_date
    window.parameters_dock.raise_()
    QApplication.processEvents()
    assert window._parameters.is_built
    assert window.parameters.isVisible()
    window.templates.view.select_rows([3])
    window.show_scene_view()
    assert window.scene.isVisible()
    assert window.scene.selected_rows == [3]  # the table's selection, shown once built


def _broken_workbook(tmp_path):
    """The example as a workbook a colleague mistyped: a word in a Δs cell,
    a negative CG height."""
    import openpyxl

    from otm.core.files.casefile import read_example
    from otm.core.files.workbook import save_workbook

    path = tmp_path / "mistyped.xlsx"
    save_workbook(read_example()[0], path)
    book = openpyxl.load_workbook(path)
    templates = book["Templates"]
    header = next(r for r in templates.iter_rows() if r[0].value == "#")
    ds_column = next(c.column_letter for c in header if str(c.value).startswith("Δs"))
    templates[f"{ds_column}{header[0].row + 5}"] = "twenty"  # template 4
    case_sheet = book["Case"]
    cg = next(r for r in case_sheet.iter_rows() if r[3].value == "vehicle.cg_height")
    cg[1].value = -3.5
    book.save(path)
    return path, f"{ds_column}{header[0].row + 5}", f"B{cg[1].row}"


def test_a_workbook_with_problems_opens_with_them_marked_and_can_be_fixed(window, tmp_path):
    """Nothing in a colleague's workbook is lost for a mistyped cell: it opens
    with each problem named by its sheet and cell, the table's cell marked, and
    solves once the cells are fixed."""
    from otm.core.model.units import FOOT
    from otm.gui.template_marks import PROBLEM_BACKGROUND

    path, ds_cell, cg_cell = _broken_workbook(tmp_path)
    assert window.open_path(path)
    doc = window.document
    assert doc.path is None  # a workbook opens as a new, unsaved case
    listed = [str(p) for p in doc.problems]
    assert any(f"Case!{cg_cell}" in p and "greater than 0" in p for p in listed), listed
    assert any(f"Templates!{ds_cell}" in p and "twenty" in p for p in listed), listed
    assert doc.case.templates[5].ds == pytest.approx(16.4 * FOOT)  # the rest is read
    model = window.templates.model
    index = model.index(4, model.column_of("ds"))
    assert model.data(index, Qt.ItemDataRole.BackgroundRole) == PROBLEM_BACKGROUND
    assert window.templates.problems_list.count() == len(listed)
    assert window.parameters.invalid_fields() == ["vehicle.cg_height"]

    window.parameters.fields["vehicle.cg_height"].setValue(3.5)
    model.set_texts([(4, model.column_of("ds"), "19.3")], "Fix Δs")
    assert not doc.problems
    assert doc.result is not None
    assert doc.result.case is doc.case
    assert len(doc.result.solutions) == 2


def test_a_workbook_that_is_no_case_is_still_refused(window, tmp_path):
    import openpyxl

    path = tmp_path / "notes.xlsx"
    book = openpyxl.Workbook()
    book.active["A1"] = "just some notes"
    book.save(path)
    title = window.windowTitle()
    assert not window.open_path(path)
    assert "cannot be opened" in window.last_error.text()
    assert window.windowTitle() == title


def test_the_first_solution_is_selected_when_the_start_solve_comes_later(qtbot, tmp_path,
                                                                         monkeypatch):
    """On a machine where the example's first solve comes after the window is
    built (the first solve is never waited for), Solution 1 is still selected:
    its row, its star and the trajectory."""
    import otm.gui.solver

    monkeypatch.setattr(otm.gui.solver, "DEFAULT_WAIT", otm.gui.solver.FRAME)
    window = MainWindow(autosave_folder=tmp_path / "autosave")
    qtbot.addWidget(window)
    window.show()
    assert window.document.result is None  # being solved on the worker thread
    qtbot.waitUntil(lambda: window.selection.solution == 0, timeout=10_000)
    rows = window.solutions.selectionModel().selectedRows()
    assert [r.row() for r in rows] == [0]
    assert window.trajectory.title.text().startswith("Solution 1 at 1.95 rolls")
