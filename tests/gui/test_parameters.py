"""The case parameter panel: live edits in the case's units, undo, units, validation.

The case is the paper's example (resources/examples/paper_case.otm): US
units, drag factor 0.5, CG height 3.5 ft, seat 3.25 ft left and 2.5 ft up,
slide μ 0.6–0.9, leading portal.
"""

from __future__ import annotations

import math

import pytest
from PySide6.QtCore import QPoint, QPointF, Qt
from PySide6.QtGui import QWheelEvent
from PySide6.QtWidgets import QApplication

from otm.core.model.edit import set_field
from otm.core.model.units import FOOT
from otm.gui.parameters import ParametersPanel


@pytest.fixture
def panel(qtbot, document):
    widget = ParametersPanel(document)
    qtbot.addWidget(widget)
    widget.resize(340, 900)
    return widget


def solved(qtbot, document):
    """Wait until the document's result is that of its current case."""
    qtbot.waitUntil(lambda: document.result is not None
                    and document.result.case is document.case, timeout=5000)
    return document.result


def retype(qtbot, spin, text):
    """Select the number in ``spin`` (not its suffix) and type ``text`` as a user would."""
    spin.setFocus()
    spin.selectAll()
    qtbot.keyClicks(spin, text)


def test_drag_factor_edit_changes_case_and_result(qtbot, panel, document):
    before = solved(qtbot, document).vehicle.trip_speed
    panel.fields["vehicle.drag_factor"].setValue(0.6)
    assert document.case.vehicle.drag_factor == pytest.approx(0.6)
    after = solved(qtbot, document).vehicle.trip_speed
    # Eq 1: ṡ0 = sqrt(2 μ g Δs / …) grows with √μ.
    assert after == pytest.approx(before * math.sqrt(0.6 / 0.5), rel=1e-6)


def test_typing_cg_height_in_feet_stores_metres(qtbot, panel, document):
    document.edit(set_field(document.case, "vehicle.cg_height", 1.0), "CG height")
    spin = panel.fields["vehicle.cg_height"]
    assert spin.text() == "3.28 ft"
    steps = document.undo_stack.count()
    retype(qtbot, spin, "3.5")
    assert document.case.vehicle.cg_height == pytest.approx(1.0668, abs=1e-12)
    assert spin.text() == "3.5 ft"  # the text being typed is left alone
    # "3", "3." and "3.5" were live edits of one field: one undo step.
    assert document.undo_stack.count() == steps + 1


def test_successive_edits_of_one_field_are_one_undo_step(qtbot, panel, document):
    spin = panel.fields["vehicle.drag_factor"]
    old = document.case.vehicle.drag_factor
    steps = document.undo_stack.count()
    spin.setValue(0.6)
    spin.setValue(0.7)
    assert document.undo_stack.count() == steps + 1
    assert document.case.vehicle.drag_factor == pytest.approx(0.7)
    document.undo_stack.undo()
    assert document.case.vehicle.drag_factor == old
    assert spin.value() == 0.5
    assert spin.text() == "0.500"


def test_an_edit_of_the_field_after_the_merge_window_is_a_new_step(panel, document,
                                                                   monkeypatch):
    from otm.gui.document import CaseChange

    now = [100.0]
    monkeypatch.setattr(CaseChange, "clock", staticmethod(lambda: now[0]))
    spin = panel.fields["vehicle.drag_factor"]
    steps = document.undo_stack.count()
    spin.setValue(0.6)
    now[0] += CaseChange.MERGE_WINDOW * 0.9
    spin.setValue(0.7)
    assert document.undo_stack.count() == steps + 1
    now[0] += CaseChange.MERGE_WINDOW * 1.1
    spin.setValue(0.8)
    assert document.undo_stack.count() == steps + 2
    document.undo_stack.undo()
    assert document.case.vehicle.drag_factor == pytest.approx(0.7)


def test_edits_of_different_fields_are_separate_steps(qtbot, panel, document):
    steps = document.undo_stack.count()
    panel.fields["vehicle.drag_factor"].setValue(0.6)
    panel.fields["rest.x"].setValue(330.0)
    assert document.undo_stack.count() == steps + 2
    assert document.case.rest.x == pytest.approx(330.0 * FOOT)
    document.undo_stack.undo()
    assert document.case.rest.x == pytest.approx(325.0 * FOOT)
    assert document.case.vehicle.drag_factor == pytest.approx(0.6)


def test_unit_switch_converts_the_display_not_the_values(qtbot, panel, document):
    cg = panel.fields["vehicle.cg_height"]
    units = panel.fields["units"]
    stored = document.case.vehicle.cg_height
    assert cg.text() == "3.50 ft"
    units.setCurrentIndex(units.findData("si"))
    assert document.case.units == "si"
    assert document.case.vehicle.cg_height == stored  # exactly: only the display changed
    assert cg.text() == "1.07 m"
    assert panel.fields["occupant.chi_dot"].suffix() == " m/s"
    assert document.undo_stack.undoText() == "Units"
    units.setCurrentIndex(units.findData("us"))
    assert document.case.vehicle.cg_height == stored
    assert cg.text() == "3.50 ft"


def test_unit_switch_by_undo_refreshes_suffixes(qtbot, panel, document):
    units = panel.fields["units"]
    units.setCurrentIndex(units.findData("si"))
    document.undo_stack.undo()
    assert units.currentData() == "us"
    assert panel.fields["rest.x"].text() == "325.00 ft"


def test_seat_form_switch_shows_consistent_numbers(qtbot, panel, document):
    fields = panel.fields
    assert panel.seat_form == "offsets"
    assert fields["occupant.lateral"].text() == "3.25 ft"
    assert fields["occupant.height"].text() == "2.50 ft"
    panel.seat_polar_button.click()
    assert panel.seat_form == "polar"
    assert fields["occupant.rho"].text() == "4.10 ft"
    assert fields["occupant.phi"].text() == "37.57 deg"
    assert not fields["occupant.lateral"].isVisibleTo(panel)
    assert fields["occupant.rho"].isVisibleTo(panel)
    steps = document.undo_stack.count()
    panel.seat_offsets_button.click()
    assert document.undo_stack.count() == steps  # a way of showing, not an edit

    fields["occupant.lateral"].setValue(4.0)
    occupant = document.case.occupant
    assert occupant.rho == pytest.approx(math.hypot(4.0, 2.5) * FOOT)
    assert occupant.phi == pytest.approx(math.atan2(2.5, 4.0))
    assert occupant.height == pytest.approx(2.5 * FOOT)
    assert fields["occupant.rho"].text() == "4.72 ft"
    assert fields["occupant.phi"].text() == "32.01 deg"


def test_editing_phi_moves_the_seat_offsets(qtbot, panel, document):
    panel.set_seat_form("polar")
    panel.fields["occupant.phi"].setValue(90.0)
    assert document.case.occupant.phi == pytest.approx(math.pi / 2)
    assert panel.fields["occupant.lateral"].text() == "0.00 ft"
    assert panel.fields["occupant.height"].text() == "4.10 ft"


def test_mu_min_above_mu_max_is_marked_and_recovers(qtbot, panel, document):
    good = solved(qtbot, document)
    mu_min = panel.fields["slide.mu_min"]
    mu_min.setValue(0.95)
    assert document.stale
    assert mu_min.property("invalid") is True
    assert "must not exceed slide.mu_max" in mu_min.toolTip()
    assert panel.invalid_fields() == ["slide.mu_min"]
    assert document.result is good  # the views keep the last good result
    assert not panel.kappa_label.isEnabled()  # κ shown is that old result's

    panel.fields["slide.mu_max"].setValue(1.0)
    assert not mu_min.property("invalid")
    assert "must not exceed" not in mu_min.toolTip()
    assert solved(qtbot, document).case.slide.mu_max == pytest.approx(1.0)
    assert not document.stale
    assert panel.kappa_label.isEnabled()


def test_kappa_checkbox_toggles_scale_roll_rate(qtbot, panel, document):
    box = panel.fields["vehicle.scale_roll_rate"]
    kappa = solved(qtbot, document).vehicle.roll_rate_scale_eq10
    assert panel.kappa_label.text() == f"κ = {kappa:.5f}"
    assert box.isChecked()
    box.click()
    assert document.case.vehicle.scale_roll_rate is False
    result = solved(qtbot, document)
    assert result.vehicle.roll_rate_scale == 1.0
    assert panel.kappa_label.text() == f"κ = {kappa:.5f}"  # Eq 10's value, applied or not
    document.undo_stack.undo()
    assert box.isChecked()


def test_portal_combo_changes_the_portal_and_the_solutions(qtbot, panel, document):
    before = [s.t for s in solved(qtbot, document).solutions]
    portal = panel.fields["occupant.portal"]
    portal.setCurrentIndex(portal.findData("trailing"))
    assert document.case.occupant.portal == "trailing"
    after = [s.t for s in solved(qtbot, document).solutions]
    assert after != before


def test_path_model_combo(qtbot, panel, document):
    combo = panel.fields["vehicle.path_model"]
    combo.setCurrentIndex(combo.findData("polyline"))
    assert document.case.vehicle.path_model == "polyline"
    assert document.undo_stack.undoText() == "Path model"


def test_undo_refreshes_widgets_without_a_new_step(qtbot, panel, document):
    gamma = panel.fields["occupant.gamma"]
    gamma.setValue(3.0)
    steps = document.undo_stack.count()
    document.undo_stack.undo()
    assert document.undo_stack.count() == steps
    assert document.undo_stack.index() == steps - 1
    assert gamma.value() == 2.0
    document.undo_stack.redo()
    assert document.undo_stack.count() == steps
    assert gamma.value() == 3.0
    assert document.case.occupant.gamma == pytest.approx(3.0 * FOOT)


def test_title_applies_when_editing_finishes(qtbot, panel, document):
    title = panel.fields["title"]
    title.setFocus()
    title.selectAll()
    qtbot.keyClicks(title, "Case 7")
    assert document.case.title.startswith("Four-roll")  # not yet: no step per keystroke
    qtbot.keyClick(title, Qt.Key.Key_Return)
    assert document.case.title == "Case 7"
    document.undo_stack.undo()
    assert title.text().startswith("Four-roll")


def test_opening_another_case_refreshes_everything(qtbot, panel, document, example_case):
    other = set_field(set_field(example_case, "rest.tolerance", 1.0), "units", "si")
    document.replace_case(other, None)
    assert panel.fields["rest.tolerance"].text() == "1.00 m"
    assert panel.fields["units"].currentData() == "si"
    assert document.undo_stack.count() == 0


def test_wheel_over_an_unfocused_spin_box_scrolls_instead(qtbot, panel, document):
    panel.show()
    spin = panel.fields["vehicle.drag_factor"]
    panel.fields["title"].setFocus()
    centre = QPointF(spin.rect().center())
    event = QWheelEvent(centre, QPointF(spin.mapToGlobal(centre.toPoint())), QPoint(0, 0),
                        QPoint(0, 120), Qt.MouseButton.NoButton,
                        Qt.KeyboardModifier.NoModifier, Qt.ScrollPhase.NoScrollPhase, False)
    QApplication.sendEvent(spin, event)
    assert document.case.vehicle.drag_factor == 0.5


def test_panel_fits_a_narrow_dock_and_scrolls(qtbot, panel, tmp_path):
    panel.show()
    qtbot.waitExposed(panel)
    bar = panel.scroll_area.verticalScrollBar()
    qtbot.waitUntil(lambda: not bar.isVisible())  # 340 × 900: everything shows
    assert panel.grab().save(str(tmp_path / "parameters_340x900.png"))  # for review
    panel.resize(300, 500)
    qtbot.waitUntil(bar.isVisible)  # taller than the dock: it scrolls
    content = panel.scroll_area.widget()
    assert content.minimumSizeHint().width() + bar.width() <= 300  # and is never clipped


def test_a_field_without_a_number_shows_a_dash_and_any_number_is_an_edit(panel, document):
    spin = panel.fields["vehicle.drag_factor"]
    old = spin.value()
    document.edit(set_field(document.case, "vehicle.drag_factor", math.nan), "no number")
    assert spin.text() == "—"
    assert "vehicle.drag_factor" in panel.invalid_fields()
    spin.setValue(old)  # the number the box showed before is a change now
    assert document.case.vehicle.drag_factor == pytest.approx(old)
    assert spin.text() == f"{old:.3f}"
    assert "vehicle.drag_factor" not in panel.invalid_fields()
    document.undo_stack.undo()
    assert spin.text() == "—"
    spin.stepUp()  # stepping from "—" reaches the field's smallest value, and stays in range
    assert document.case.vehicle.drag_factor == pytest.approx(spin.minimum())
    assert spin.specialValueText() == ""
    spin.stepDown()
    assert document.case.vehicle.drag_factor == pytest.approx(spin.minimum())
