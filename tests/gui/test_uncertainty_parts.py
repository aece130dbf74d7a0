"""The Monte Carlo panel's parts, each driven on its own over the paper case:
the distribution editor (otm.gui.uncertainty_editor), the run
(otm.gui.uncertainty_run) and the results views (otm.gui.uncertainty_results)."""

from __future__ import annotations

import pytest
from PySide6.QtCore import Qt

from otm.core.analysis.uncertainty import run_uncertainty
from otm.core.analysis.uncertainty_specs import EXAMPLE_UNCERTAINTY
from otm.core.files.casefile import read_example
from otm.core.model import edit
from otm.gui.uncertainty_editor import DistributionEditor
from otm.gui.uncertainty_inputs import COLUMNS
from otm.gui.uncertainty_results import ResultsView
from otm.gui.uncertainty_run import RunControls


@pytest.fixture(scope="module")
def mc_result():
    """A Monte Carlo run of the paper case, straight from core (200 draws)."""
    return run_uncertainty(read_example()[0], 200, seed=1)


def test_the_editor_commits_an_edit_as_one_undo_step(qtbot, document):
    editor = DistributionEditor(document)
    qtbot.addWidget(editor)
    document.case_changed.connect(editor.show_case)
    assert editor.table.rowCount() == len(EXAMPLE_UNCERTAINTY)
    steps = document.undo_stack.count()
    row = editor.row_of("vehicle.cg_height")
    editor.set_parameter(row, "sd", 0.5)
    assert document.case.uncertainty["vehicle.cg_height"] == {"dist": "normal", "sd": 0.5}
    assert document.undo_stack.count() == steps + 1
    assert document.undo_stack.undoText() == "Uncertainty: vehicle.cg_height sd"
    assert editor.table.item(row, COLUMNS.index("sd")).text() == "0.5"

    row = editor.row_of("occupant.chi")  # triangular -4.5, -4, -3.5 ft
    editor.set_parameter(row, "min", -3.0)  # above its mode and max: red, and Run waits
    assert editor.row_is_invalid(row)
    assert not editor.problems_label.isHidden()
    assert "occupant.chi" in editor.problems_label.text()
    assert editor.block_reason() == "Fix the red rows of the uncertainty block first"
    document.undo_stack.undo()
    assert not editor.row_is_invalid(row)
    assert editor.problems_label.isHidden()
    assert editor.block_reason() is None
    document.undo_stack.undo()
    assert document.case.uncertainty == EXAMPLE_UNCERTAINTY
    assert editor.table.item(editor.row_of("vehicle.cg_height"),
                             COLUMNS.index("sd")).text() == "0.25"


def test_the_run_part_finishes_a_small_run_and_keeps_it(qtbot, document):
    run = RunControls(document)
    qtbot.addWidget(run)
    changes: list[bool] = []
    run.running_changed.connect(changes.append)
    run.draws_box.setValue(100)
    run.seed_box.setValue(3)
    with qtbot.waitSignal(run.result_ready, timeout=60_000) as blocker:
        qtbot.mouseClick(run.run_button, Qt.MouseButton.LeftButton)
    result = blocker.args[0]
    assert (result.draws, result.seed) == (100, 3)
    assert document.kept_run is result
    assert run.state == "done"
    assert not run.running
    assert changes == [True, False]
    assert run.progress.value() == run.progress.maximum() == 100
    assert run.run_button.isEnabled()
    assert not run.cancel_button.isEnabled()
    assert run.wait(30.0)


def test_the_run_part_waits_for_what_blocks_it(qtbot, document):
    run = RunControls(document, block_reason=lambda: "Add an uncertain input first")
    qtbot.addWidget(run)
    assert not run.run_button.isEnabled()
    assert run.run_button.toolTip() == "Add an uncertain input first"
    run.run()
    assert run.state == "idle"
    assert document.kept_run is None


def test_the_results_view_shows_a_given_result(qtbot, document, selection, mc_result):
    view = ResultsView(document, selection)
    qtbot.addWidget(view)
    assert view.summary_label.text().startswith("No run yet")
    assert view.clusters_table.rowCount() == 0
    view.show_run(mc_result)
    assert view.summary_label.text().startswith("200 draws (seed 1) · ")
    assert view.clusters_table.rowCount() == len(mc_result.clusters) >= 2
    assert view.clusters_table.item(0, 0).text() == "1"
    _, shares = view.histogram_curve.getData()
    assert shares is not None
    assert shares.max() > 0
    assert not view.out_of_date  # the document keeps no run

    # A chosen cluster is shown in the other views: the nominal solution in
    # its roll range, else a cursor at its median ejection time.
    def row_around(roll):
        for row, cluster in enumerate(mc_result.clusters):
            p = cluster.percentiles["roll_number"]
            if min(abs(p.p05), abs(p.p95)) <= roll <= max(abs(p.p05), abs(p.p95)):
                return row
        return None

    nominal = document.result.solutions[0]
    view.clusters_table.selectRow(row_around(abs(nominal.roll_number)))
    assert selection.solution is None  # the view reads the document's kept run
    document.keep_run(mc_result)
    view.clusters_table.clearSelection()
    view.clusters_table.selectRow(row_around(abs(nominal.roll_number)))
    assert (selection.solution, selection.time) == (0, nominal.t)
    lone = next(row for row, c in enumerate(mc_result.clusters)
                if not any(row_around(abs(s.roll_number)) == row
                           for s in document.result.solutions))
    view.clusters_table.selectRow(lone)
    assert selection.solution is None
    assert selection.time == mc_result.clusters[lone].percentiles["eject_time_s"].median

    assert not view.out_of_date
    case = document.case
    document.edit(edit.set_field(case, "rest.y", case.rest.y + 1.0), "rest y")
    assert view.out_of_date
    assert view.out_of_date_mark.isHidden()  # until it is told
    view.update_out_of_date()
    assert not view.out_of_date_mark.isHidden()


def test_the_editor_offers_the_drag_factor_of_each_segment(qtbot, document):
    """A template with its own μ can be made uncertain from the input column."""
    editor = DistributionEditor(document)
    qtbot.addWidget(editor)
    document.case_changed.connect(editor.show_case)
    key = "templates.8.drag_factor"
    combo = editor.table.cellWidget(0, 0)
    assert combo.findData(key) < 0  # no template has its own μ yet
    document.edit(edit.set_template_values(document.case, [(8, "drag_factor", 0.7)]), "μ")
    combo = editor.table.cellWidget(0, 0)
    index = combo.findData(key)
    assert index >= 0
    assert combo.itemText(index) == "Template 8 drag factor μ"
    combo.setCurrentIndex(index)  # row 0's input becomes the segment's μ
    assert key in document.case.uncertainty
    assert editor.table.item(0, COLUMNS.index("Case value")).text() == "0.7"


def test_the_histogram_has_the_project_menu_and_reset_shows_it_whole(qtbot, document,
                                                                      mc_result):
    from PySide6.QtWidgets import QApplication

    from tests.gui.test_plots import _context_event

    view = ResultsView(document)
    qtbot.addWidget(view)
    view.show_run(mc_result)
    plot = view.histogram.getPlotItem()
    assert plot.getViewBox().menu is None
    texts = [a.text() for a in view.histogram_menu.menu.actions() if not a.isSeparator()]
    assert texts == ["&Copy Image", "Export &PNG…", "Export &SVG…", "&Reset View"]
    with qtbot.waitSignal(view.histogram.customContextMenuRequested):
        QApplication.sendEvent(view.histogram.viewport(), _context_event())
    view.histogram_menu.menu.hide()
    whole = plot.getViewBox().viewRange()
    plot.setXRange(1.9, 2.0, padding=0.0)
    view.histogram_menu.actions["reset"].trigger()
    (x0, x1), (y0, y1) = plot.getViewBox().viewRange()
    assert [x0, x1, y0, y1] == pytest.approx([*whole[0], *whole[1]])
