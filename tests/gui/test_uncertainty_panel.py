"""The Monte Carlo panel (otm.gui.uncertainty_panel) and the plots' Monte Carlo
bands and longitudinal-only baseline (otm.gui.rest_overlays), against the paper case.

The paper case is in US units: its uncertainty block is in feet and degrees
(interfaces.md §3), and so is every number the panel shows and writes.
"""

from __future__ import annotations

import dataclasses
import threading

import numpy as np
import pytest
from PySide6.QtCore import Qt, QTimer
from PySide6.QtWidgets import QLineEdit

from otm.core.analysis.case_draws import draw_cases
from otm.core.analysis.chunked_solve import Cancelled
from otm.core.analysis.run_output import uncertainty_to_json
from otm.core.analysis.uncertainty import run_uncertainty
from otm.core.analysis.uncertainty_specs import EXAMPLE_UNCERTAINTY
from otm.core.files.casefile import read_example
from otm.core.model import edit
from otm.core.model.units import FOOT
from otm.gui.plot_items import Band
from otm.gui.plots import PlotsPanel
from otm.gui.uncertainty_inputs import COLUMNS, DIST_COLUMN
from otm.gui.uncertainty_panel import UncertaintyPanel

# model.md, "The paper's case": this project's solutions of Table 2 (roll #).
PAPER_ROLLS = (1.946, 3.653)


@pytest.fixture
def panel(qtbot, document, selection):
    """The panel over the paper case (with its example block), at a dock's size."""
    widget = UncertaintyPanel(document, selection)
    qtbot.addWidget(widget)
    widget.resize(620, 900)
    widget.show()
    qtbot.waitExposed(widget)
    yield widget
    widget.cancel()
    assert widget.wait(30.0)


@pytest.fixture(scope="module")
def mc_result():
    """A Monte Carlo run of the paper case, straight from core (300 draws)."""
    return run_uncertainty(read_example()[0], 300, seed=1)


@pytest.fixture
def plots(qtbot, document, selection):
    widget = PlotsPanel(document, selection)
    qtbot.addWidget(widget)
    widget.resize(900, 650)
    widget.show()
    qtbot.waitExposed(widget)
    return widget


def _cell(panel, key, name):
    return panel.table.item(panel.row_of(key), COLUMNS.index(name))


def _run(qtbot, panel, draws, seed=1):
    panel.draws_box.setValue(draws)
    panel.seed_box.setValue(seed)
    with qtbot.waitSignal(panel.result_ready, timeout=60000) as blocker:
        qtbot.mouseClick(panel.run_button, Qt.MouseButton.LeftButton)
    return blocker.args[0]


# Editing the block --------------------------------------------------------------
def test_the_table_shows_the_block_in_the_case_units(panel, document):
    block = document.case.uncertainty
    assert panel.table.rowCount() == len(block) == 7
    assert _cell(panel, "vehicle.cg_height", "sd").text() == "0.25"
    row = panel.row_of("occupant.chi")
    assert [panel.table.item(row, COLUMNS.index(n)).text() for n in ("min", "mode", "max")] \
        == ["-4.5", "-4", "-3.5"]
    assert panel.table.item(row, COLUMNS.index("Unit")).text() == "ft"
    assert panel.table.item(panel.row_of("templates.yaw"), COLUMNS.index("Unit")).text() == "deg"
    assert panel.table.item(row, COLUMNS.index("Case value")).text() == "-4"  # χ = −4 ft
    assert not any(panel.row_is_invalid(r) for r in range(panel.table.rowCount()))
    assert panel.run_button.isEnabled()


def test_typing_a_parameter_is_one_undo_step_and_undo_restores_it(qtbot, panel, document):
    before, steps = document.case, document.undo_stack.count()
    item = _cell(panel, "vehicle.cg_height", "sd")
    panel.table.setCurrentItem(item)
    panel.table.editItem(item)
    qtbot.waitUntil(lambda: panel.table.viewport().findChild(QLineEdit) is not None)
    editor = panel.table.viewport().findChild(QLineEdit)
    assert editor.text() == "0.25"
    editor.selectAll()
    qtbot.keyClicks(editor, "0.5")
    qtbot.keyClick(editor, Qt.Key.Key_Return)  # the delegate commits on the next event loop
    qtbot.waitUntil(lambda: document.case is not before)
    block = document.case.uncertainty
    assert block["vehicle.cg_height"] == {"dist": "normal", "sd": 0.5}  # feet, as typed
    assert {k: v for k, v in block.items() if k != "vehicle.cg_height"} == {
        k: v for k, v in EXAMPLE_UNCERTAINTY.items() if k != "vehicle.cg_height"}
    assert document.case.vehicle == before.vehicle  # the case's own value is untouched
    assert document.undo_stack.count() == steps + 1
    assert document.undo_stack.undoText().startswith("Uncertainty:")
    assert before.uncertainty["vehicle.cg_height"]["sd"] == 0.25  # never changed in place
    document.undo_stack.undo()
    assert document.case == before
    assert _cell(panel, "vehicle.cg_height", "sd").text() == "0.25"


def test_a_new_distribution_keeps_the_spread_in_the_case_units(qtbot, panel, document):
    steps = document.undo_stack.count()
    box = panel.table.cellWidget(panel.row_of("occupant.gamma"), DIST_COLUMN)
    box.setCurrentIndex(box.findData("normal"))  # uniform 1.5–2.5 ft → sd = 1/4 ft
    assert document.case.uncertainty["occupant.gamma"] == {"dist": "normal", "sd": 0.25}
    assert document.undo_stack.count() == steps + 1
    # core reads the block in the case's units: γ drawn with sd 0.25 ft around 2 ft.
    batch, _ = draw_cases(document.case, 4000, 3)
    assert np.std(batch.gamma) == pytest.approx(0.25 * FOOT, rel=0.05)
    assert np.mean(batch.gamma) == pytest.approx(2.0 * FOOT, abs=0.02 * FOOT)
    qtbot.waitUntil(lambda: panel.table.cellWidget(panel.row_of("occupant.gamma"),
                                                   DIST_COLUMN).currentData() == "normal")
    box = panel.table.cellWidget(panel.row_of("occupant.gamma"), DIST_COLUMN)
    box.setCurrentIndex(box.findData("triangular"))  # ± 2 sd around the case's 2 ft
    assert document.case.uncertainty["occupant.gamma"] == {
        "dist": "triangular", "min": 1.5, "mode": 2.0, "max": 2.5}
    document.undo_stack.undo()
    document.undo_stack.undo()
    assert document.case.uncertainty["occupant.gamma"] == EXAMPLE_UNCERTAINTY["occupant.gamma"]


def test_rows_are_added_and_removed_and_the_example_block_is_offered(qtbot, panel, document):
    document.edit(dataclasses.replace(document.case, uncertainty=None), "no block")
    assert panel.table.rowCount() == 0
    assert not panel.run_button.isEnabled()  # nothing varies yet
    assert panel.example_button.isEnabled()
    qtbot.mouseClick(panel.add_button, Qt.MouseButton.LeftButton)
    assert document.case.uncertainty == {"vehicle.drag_factor": {"dist": "normal",
                                                                 "sd": 0.05}}
    assert panel.run_button.isEnabled()
    qtbot.mouseClick(panel.add_button, Qt.MouseButton.LeftButton)
    assert list(document.case.uncertainty) == ["vehicle.drag_factor", "vehicle.cg_height"]
    assert document.case.uncertainty["vehicle.cg_height"]["sd"] == pytest.approx(0.35)  # 10 %
    panel.table.selectRow(0)
    qtbot.mouseClick(panel.remove_button, Qt.MouseButton.LeftButton)
    assert list(document.case.uncertainty) == ["vehicle.cg_height"]
    steps = document.undo_stack.count()
    qtbot.mouseClick(panel.example_button, Qt.MouseButton.LeftButton)
    assert document.case.uncertainty == EXAMPLE_UNCERTAINTY
    assert document.undo_stack.count() == steps + 1
    assert not panel.example_button.isEnabled()  # it is the example block already
    assert panel.table.rowCount() == 7


def test_an_invalid_row_is_red_with_its_message_and_run_waits(panel, document):
    row = panel.row_of("occupant.gamma")
    _cell(panel, "occupant.gamma", "min").setText("3")  # min 3 > max 2.5
    assert document.case.uncertainty["occupant.gamma"]["min"] == 3.0
    assert panel.row_is_invalid(row)
    assert not panel.row_is_invalid(panel.row_of("occupant.chi"))
    assert "min 3 is greater than max 2.5" in panel.problems_label.text()
    assert panel.problems_label.isVisible()
    assert "greater than max" in panel.table.item(row, COLUMNS.index("max")).toolTip()
    assert not panel.run_button.isEnabled()
    _cell(panel, "occupant.gamma", "min").setText("1")
    assert not panel.row_is_invalid(row)
    assert panel.problems_label.isHidden()
    assert panel.run_button.isEnabled()


def test_text_that_is_not_a_number_changes_nothing(panel, document):
    before, steps = document.case, document.undo_stack.count()
    _cell(panel, "vehicle.cg_height", "sd").setText("abc")
    assert document.case == before
    assert document.undo_stack.count() == steps
    assert _cell(panel, "vehicle.cg_height", "sd").text() == "0.25"
    assert "not a number" in panel.problems_label.text()


# Running -------------------------------------------------------------------------
def test_a_run_fills_the_histogram_and_the_clusters(qtbot, panel, document, selection):
    result = _run(qtbot, panel, 300)
    assert panel.last_result is result
    assert result.draws == 300
    assert panel.progress.value() == panel.progress.maximum() == 300
    assert panel.run_button.isEnabled()
    assert not panel.cancel_button.isEnabled()
    # The histogram: every solution of every draw, in % of draws per bin.
    edges, share = panel.histogram_curve.getOriginalDataset()
    assert len(edges) == len(share) + 1
    assert share.sum() * result.draws / 100 == pytest.approx(result.roll_numbers.size)
    centres = 0.5 * (edges[:-1] + edges[1:])
    assert centres[np.argmax(share)] == pytest.approx(1.95, abs=0.05)
    # The clusters table: the paper's two solutions are the two most probable clusters.
    table = panel.clusters_table
    assert table.rowCount() == len(result.clusters)
    rows = sorted(range(table.rowCount()), key=lambda r: -float(table.item(r, 1).text()))
    top = sorted(float(table.item(r, 2).text().split("\n")[0]) for r in rows[:2])
    assert top == pytest.approx(PAPER_ROLLS, abs=0.03)
    late = rows[0] if top[0] != float(table.item(rows[0], 2).text().split("\n")[0]) \
        else rows[1]
    speed = result.clusters[late].percentiles["ejection_speed_mps"]
    assert table.item(late, 4).text().split("\n")[0] == f"{speed.median / 0.44704:.1f}"
    assert "(mph)" in table.horizontalHeaderItem(4).text()
    assert "(ft)" in table.horizontalHeaderItem(6).text()
    none = round(100 * result.no_solution_share, 1)
    assert f"{none:.1f} % none" in panel.summary_label.text()
    assert panel.out_of_date_mark.isHidden()
    # Choosing the 1.95-roll cluster selects the nominal solution inside it.
    first = min(rows[:2], key=lambda r: float(table.item(r, 2).text().split("\n")[0]))
    table.selectRow(first)
    assert selection.solution == 0


def test_cancel_stops_the_run_and_leaves_the_case_alone(qtbot, panel, document):
    before, steps = document.case, document.undo_stack.count()
    ready = []
    panel.result_ready.connect(ready.append)
    panel.draws_box.setValue(20_000)
    qtbot.mouseClick(panel.run_button, Qt.MouseButton.LeftButton)
    assert panel.running
    assert not panel.run_button.isEnabled()
    qtbot.mouseClick(panel.cancel_button, Qt.MouseButton.LeftButton)
    qtbot.waitUntil(lambda: panel.run_button.isEnabled(), timeout=10000)
    assert panel.state == "cancelled"
    assert panel.wait(10.0)
    stopped_at = panel.progress.value()
    assert stopped_at < 20_000
    qtbot.wait(200)
    assert panel.progress.value() == stopped_at  # the bar no longer moves
    assert ready == []
    assert panel.last_result is None
    assert "cancelled" in panel.progress.format()
    assert document.case == before
    assert document.undo_stack.count() == steps


def test_the_window_stays_responsive_while_it_runs(qtbot, panel):
    ticks = []
    timer = QTimer()
    timer.setInterval(10)
    timer.timeout.connect(lambda: ticks.append(panel.running))
    timer.start()
    try:
        _run(qtbot, panel, 2_000)
    finally:
        timer.stop()
    # A run on the GUI thread would block the timer until it is over.
    assert sum(ticks) >= 5


def test_a_result_is_marked_out_of_date_after_an_edit(qtbot, panel, document):
    _run(qtbot, panel, 100)
    assert panel.out_of_date_mark.isHidden()
    case = document.case
    document.edit(edit.set_field(case, "rest.x", case.rest.x + 3 * FOOT), "rest x")
    assert panel.out_of_date
    assert panel.out_of_date_mark.isVisible()
    assert "out of date" in panel.out_of_date_mark.text()
    document.undo_stack.undo()
    assert panel.out_of_date_mark.isHidden()
    _cell(panel, "vehicle.cg_height", "sd").setText("0.3")  # the block is part of the case
    assert panel.out_of_date_mark.isVisible()


def test_progress_and_cancel_do_not_change_the_result(example_case):
    calls = []
    plain = run_uncertainty(example_case, 600, seed=3)
    watched = run_uncertainty(example_case, 600, seed=3, cancel=threading.Event(),
                              progress=lambda done, total: calls.append((done, total)))
    assert uncertainty_to_json(watched) == uncertainty_to_json(plain)
    np.testing.assert_array_equal(watched.roll_numbers, plain.roll_numbers)
    assert calls[0] == (0, 600)
    assert calls[-1] == (600, 600)
    assert [d for d, _ in calls] == sorted(d for d, _ in calls)
    stop = threading.Event()
    stop.set()
    with pytest.raises(Cancelled):
        run_uncertainty(example_case, 600, seed=3, cancel=stop)


# The plots: Monte Carlo bands and the longitudinal-only baseline --------------------
def test_one_band_per_cluster_on_both_por_plots_and_none_removes_them(plots, mc_result):
    plots.overlays.show_uncertainty(mc_result)
    for name in ("longitudinal", "lateral"):
        bands = plots.overlays.uncertainty_bands[name]
        assert len(bands) == len(mc_result.clusters) >= 2
        items = plots.plots[name].getPlotItem().items
        assert all(b in items for b in bands)
        for band, cluster in zip(bands, mc_result.clusters, strict=True):
            p = cluster.percentiles["roll_number"]
            assert band.getRegion() == pytest.approx(sorted((abs(p.p05), abs(p.p95))))
            assert not hasattr(band, "mouseDragEvent")  # pyqtgraph drags no item without one
        labels = [lab.toPlainText() for lab in plots.overlays.uncertainty_labels[name]]
        best = max(mc_result.clusters, key=lambda c: c.probability)
        assert f"{100 * best.probability:.0f}%" in labels
        sample = plots.overlays.uncertainty_legend_samples[name]
        assert plots.legends[name].getLabel(sample) is not None
    assert plots.overlays.uncertainty_bands["longitudinal"][0].getRegion()[0] < PAPER_ROLLS[0]
    plots.overlays.show_uncertainty(None)
    for name in ("longitudinal", "lateral"):
        assert plots.overlays.uncertainty_bands[name] == []
        items = plots.plots[name].getPlotItem().items
        # The solutions' own windows stay; no Monte Carlo band does.
        assert not any(isinstance(i, Band)
                       and i not in plots.overlays.window_bands[name] for i in items)
        sample = plots.overlays.uncertainty_legend_samples[name]
        assert plots.legends[name].getLabel(sample) is None


def test_the_baseline_toggle_shows_the_longitudinal_candidates_and_bands(qtbot, plots,
                                                                         document):
    result = document.result
    assert not plots.overlays.baseline_markers.isVisible()
    qtbot.mouseClick(plots.overlays.baseline_toggle, Qt.MouseButton.LeftButton)
    assert plots.overlays.baseline_visible
    assert plots.overlays.baseline_action.isChecked()
    x, y = plots.overlays.baseline_markers.getData()
    assert len(x) == 14
    np.testing.assert_allclose(sorted(x), sorted(abs(c.roll_number)
                                                 for c in result.longitudinal_candidates))
    np.testing.assert_allclose(y, document.case.rest.x / FOOT)
    assert plots.overlays.baseline_markers.isVisible()
    bands = plots.overlays.baseline_bands
    assert len(bands) == 7
    assert all(b.isVisible() for b in bands)
    assert all(b in plots.plots["longitudinal"].getPlotItem().items for b in bands)
    assert not any(b in plots.plots["lateral"].getPlotItem().items for b in bands)
    assert plots.overlays.baseline_label.full_text() == (
        "longitudinal-only: 14 candidates in 7 bands; with lateral matching: 2 solutions")
    assert plots.overlays.baseline_label.isVisible()
    legend = plots.legends["longitudinal"]
    assert legend.getLabel(plots.overlays.baseline_markers).text == "longitudinal-only"
    plots.overlays.baseline_action.setChecked(False)  # a menu's action does the same
    assert not plots.overlays.baseline_toggle.isChecked()
    assert not plots.overlays.baseline_markers.isVisible()
    assert not any(b.isVisible() for b in bands)
    assert plots.overlays.baseline_label.isHidden()
    assert legend.getLabel(plots.overlays.baseline_markers) is None


# Keeping the run with the case ------------------------------------------------------
def test_a_finished_run_is_kept_with_the_case_as_one_undoable_step(qtbot, panel, document):
    before, steps = document.case, document.undo_stack.count()
    assert not document.modified
    result = _run(qtbot, panel, 150, seed=4)
    assert document.kept_run is result
    assert document.case is before  # not an input: the case is the same
    assert document.modified  # but it is saved with the case
    assert document.undo_stack.count() == steps + 1
    assert document.undo_stack.undoText() == "Monte Carlo run"
    document.undo_stack.undo()
    assert panel.last_result is None
    assert "No run yet" in panel.summary_label.text()
    assert panel.progress.value() == 0
    assert panel.clusters_table.rowCount() == 0
    assert not document.modified
    document.undo_stack.redo()
    assert panel.last_result is result
    assert panel.clusters_table.rowCount() == len(result.clusters)
    assert "150 draws (seed 4)" in panel.summary_label.text()


def test_a_case_opened_with_a_run_shows_it(qtbot, document, selection, mc_result):
    """A run read from a file shows without a new run; once the inputs change it
    is marked out of date, and it is kept until the next run replaces it."""
    document.replace_case(read_example()[0], None, kept_run=mc_result)
    panel = UncertaintyPanel(document, selection)
    qtbot.addWidget(panel)
    assert panel.last_result is mc_result
    assert "300 draws (seed 1)" in panel.summary_label.text()
    assert (panel.draws_box.value(), panel.seed_box.value()) == (300, 1)  # Run repeats it
    assert panel.progress.value() == panel.progress.maximum() == 300
    assert panel.clusters_table.rowCount() == len(mc_result.clusters)
    assert not panel.out_of_date
    moved = edit.set_field(document.case, "vehicle.cg_height", document.case.vehicle.cg_height
                           + 0.1)
    document.edit(moved, "cg height")
    assert panel.out_of_date
    assert panel.last_result is mc_result


def test_the_window_saves_and_reopens_the_kept_run_beside_the_case(qtbot, tmp_path, mc_result):
    """The run is kept in the document, not in the case: Save writes it, Open
    reads it back current, an edit keeps it out of date, and undoing the
    keeping step takes it away while the case stays the very same value."""
    from PySide6.QtCore import QSettings

    from otm.core.files.casefile import read_document
    from otm.gui.main_window import MainWindow

    QSettings.setDefaultFormat(QSettings.Format.IniFormat)
    QSettings.setPath(QSettings.Format.IniFormat, QSettings.Scope.UserScope, str(tmp_path))
    window = MainWindow(autosave_folder=tmp_path / "autosave")
    qtbot.addWidget(window)
    document = window.document
    case = document.case
    document.keep_run(mc_result)
    assert document.case is case
    assert document.modified
    for name in ("kept.otm", "kept.xlsx"):
        path = tmp_path / name
        assert window._write(path)
        record, _ = read_document(path)
        assert record.kept_run is not None
        assert record.run_is_current
        assert record.case == case
    assert window.open_path(tmp_path / "kept.otm")
    assert document.kept_run is not None
    assert document.kept_run is not mc_result
    assert window.uncertainty.last_result is document.kept_run
    assert not window.uncertainty.out_of_date
    assert not document.modified
    moved = edit.set_field(document.case, "rest.x", document.case.rest.x + 0.3)
    document.edit(moved, "rest x")
    assert window.uncertainty.out_of_date
    assert document.kept_run is not None
    document.undo_stack.undo()
    assert not window.uncertainty.out_of_date


def test_undoing_a_kept_run_changes_no_case_and_solves_nothing(qtbot, document, mc_result):
    case, result = document.case, document.result
    document.keep_run(mc_result)
    document.undo_stack.undo()
    assert document.kept_run is None
    assert document.case is case
    assert document.result is result
    document.undo_stack.redo()
    assert document.kept_run is mc_result
    assert document.result is result


def test_undoing_a_run_leaves_no_cluster_labels_over_the_empty_histogram(qtbot, panel,
                                                                           document):
    import pyqtgraph as pg

    def labels() -> list[str]:
        items = panel.histogram.getPlotItem().items
        return [item.textItem.toPlainText() for item in items if isinstance(item, pg.TextItem)]

    _run(qtbot, panel, 150, seed=4)
    shown = labels()
    assert shown
    assert all(text.startswith("#") and text.endswith(" %") for text in shown)
    document.undo_stack.undo()
    assert labels() == []
    document.undo_stack.redo()
    assert labels() == shown
