"""The template table editor: Table 1 shown, typed, pasted, copied and undone."""

from __future__ import annotations

import dataclasses
import math

import pytest
from PySide6.QtCore import Qt
from PySide6.QtGui import QFont
from PySide6.QtWidgets import QApplication, QLineEdit

from otm.core import solve
from otm.core.files.tables import template_columns
from otm.core.model.edit import set_field
from otm.core.model.units import FOOT
from otm.gui.template_editor import TemplateEditor
from otm.gui.template_marks import PROBLEM_BACKGROUND, PROBLEM_TEXT
from otm.gui.typed_value import parse_value
from tests.core.paper import TABLE1

DISPLAY = Qt.ItemDataRole.DisplayRole
HORIZONTAL = Qt.Orientation.Horizontal


@pytest.fixture
def editor(qtbot, document):
    widget = TemplateEditor(document)
    qtbot.addWidget(widget)
    widget.resize(720, 560)
    widget.show()
    qtbot.waitExposed(widget)
    widget.view.setFocus()
    settle(qtbot, document)
    return widget


def col(editor, key):
    column = editor.model.column_of(key)
    assert column is not None, key
    return column


def text(editor, row, key):
    model = editor.model
    return model.data(model.index(row, col(editor, key)), DISPLAY)


def table_texts(editor, keys):
    return [[text(editor, r, k) for k in keys] for r in range(editor.model.template_count)]


def settle(qtbot, document):
    """Wait for the solve of the latest edit (a slow one runs on the worker thread)."""
    qtbot.waitUntil(lambda: not document.solver.busy and (
        bool(document.problems) or document.result.case is document.case), timeout=5000)


def open_editor(view):
    """The line edit the view is editing with (closed ones linger until deleted)."""
    lines = [w for w in view.findChildren(QLineEdit) if w.isVisible()]
    assert len(lines) == 1, "no editor is open"
    return lines[0]


def type_into(qtbot, editor, row, key, typed, finish=Qt.Key.Key_Return):
    """Select a cell, type over it as a user does, and finish with Enter (or Tab)."""
    view = editor.view
    view.move_to(row, col(editor, key))
    qtbot.keyClick(view, typed[0])
    line = open_editor(view)
    qtbot.keyClicks(line, typed[1:])
    qtbot.keyClick(line, finish)
    QApplication.processEvents()  # the delegate commits on Enter through a queued call
    settle(qtbot, editor.document)


TABLE1_INPUTS = "\n".join(
    "\t".join(f"{v:g}" for v in (ds, y, roll, yaw))
    for _i, _dt, ds, y, _sp, _al, roll, _rr, yaw, _yr in TABLE1) + "\n"
"""Table 1's input columns Δs, y, θ, ψ as a spreadsheet copies them."""


def test_table1_headers_display_and_read_only_derived_columns(editor):
    model = editor.model
    headers = [model.headerData(c, HORIZONTAL).replace("\n", " ")
               for c in range(model.columnCount())]
    assert headers == ["#", "Δt (s)", "Δs (ft)", "y (ft)", "ṡ (mph)", "α (deg)",
                       "θ (roll #)", "dθ/dt (deg/s)", "ψ (deg)", "dψ/dt (deg/s)"]
    assert "arc length" in model.headerData(col(editor, "ds"), HORIZONTAL,
                                            Qt.ItemDataRole.ToolTipRole)
    # Table 1, row 1 as `otm solve --example` prints it.
    assert [model.data(model.index(1, c)) for c in range(10)] == [
        "1", "0.309", "30.1", "0.00", "64.6", "0.00", "-0.25", "-290.9", "-59.0", "-45.3"]
    sigma = model.sum_row
    assert (text(editor, sigma, "point"), text(editor, sigma, "dt"),
            text(editor, sigma, "ds")) == ("Σ", "6.203", "309.5")
    editable = Qt.ItemFlag.ItemIsEditable
    for key in ("ds", "y", "roll", "yaw"):
        assert model.flags(model.index(3, col(editor, key))) & editable
        assert model.data(model.index(3, col(editor, key)), Qt.ItemDataRole.BackgroundRole) \
            is None
    for key in ("point", "dt", "speed", "path_angle", "roll_rate", "yaw_rate"):
        index = model.index(3, col(editor, key))
        assert not model.flags(index) & editable
        assert model.data(index, Qt.ItemDataRole.BackgroundRole) is not None
    assert not model.flags(model.index(sigma, col(editor, "ds"))) & editable
    # The editor gets the full-precision number, in feet.
    assert model.data(model.index(2, col(editor, "y")), Qt.ItemDataRole.EditRole) == "-1.86"
    # All ten columns fit the dock's width, the point column narrow.
    header = editor.view.horizontalHeader()
    assert sum(header.sectionSize(c) for c in range(10)) <= 700
    assert header.sectionSize(0) < header.sectionSize(col(editor, "ds"))


def test_typing_a_ds_changes_dt_and_the_solutions(qtbot, editor, document):
    before = document.result
    old_dt = text(editor, 1, "dt")
    type_into(qtbot, editor, 1, "ds", "40")
    assert document.case.templates[1].ds == pytest.approx(40 * FOOT, rel=1e-15)
    assert document.result is not before
    assert not document.stale
    assert text(editor, 1, "ds") == "40.0"
    assert text(editor, 1, "dt") != old_dt
    assert [s.t for s in document.result.solutions] != [s.t for s in before.solutions]
    assert editor.view.currentIndex().row() == 2  # Enter moved down
    assert document.undo_stack.undoText() == "Edit Δs of template 1"


def test_typing_overwrites_and_f2_edits_the_full_value(qtbot, editor, document):
    view, model = editor.view, editor.model
    view.move_to(1, col(editor, "ds"))
    qtbot.keyClick(view, Qt.Key.Key_F2)
    line = open_editor(view)
    assert line.text() == "30.1"
    qtbot.keyClick(line, Qt.Key.Key_Escape)
    assert document.undo_stack.count() == 0
    type_into(qtbot, editor, 1, "ds", "9.2 m")  # a unit suffix converts
    assert document.case.templates[1].ds == pytest.approx(9.2, rel=1e-15)
    type_into(qtbot, editor, 2, "y", "-1,9")  # a decimal comma
    assert document.case.templates[2].y == pytest.approx(-1.9 * FOOT)
    assert model.data(model.index(2, col(editor, "y")), Qt.ItemDataRole.EditRole) == "-1.9"
    assert parse_value("abc", "length", model.system) is None
    assert math.isnan(parse_value("  ", "length", model.system) or 0.0)


def test_enter_moves_down_and_tab_moves_right(qtbot, editor, document):
    view = editor.view
    ds, y, roll = col(editor, "ds"), col(editor, "y"), col(editor, "roll")
    view.move_to(4, ds)
    qtbot.keyClick(view, Qt.Key.Key_Return)
    assert (view.currentIndex().row(), view.currentIndex().column()) == (5, ds)
    qtbot.keyClick(view, Qt.Key.Key_Tab)
    assert (view.currentIndex().row(), view.currentIndex().column()) == (5, y)
    # Tab after typing commits and goes to the next input column (θ, past ṡ and α).
    type_into(qtbot, editor, 5, "y", "-5.5", finish=Qt.Key.Key_Tab)
    assert document.case.templates[5].y == pytest.approx(-5.5 * FOOT)
    assert (view.currentIndex().row(), view.currentIndex().column()) == (5, roll)
    # Enter after a run of Tabs goes back to where the run began, one row down.
    view.move_to(7, ds)
    qtbot.keyClick(view, Qt.Key.Key_Tab)
    qtbot.keyClick(view, Qt.Key.Key_Tab)
    qtbot.keyClick(view, Qt.Key.Key_Return)
    assert (view.currentIndex().row(), view.currentIndex().column()) == (8, ds)


def test_paste_of_table1_into_two_templates_reproduces_table1(qtbot, editor, document,
                                                              example_case):
    short = dataclasses.replace(example_case, templates=example_case.templates[:2])
    document.edit(short, "Start over")
    assert editor.model.template_count == 2
    steps = document.undo_stack.count()
    QApplication.clipboard().setText(TABLE1_INPUTS)
    editor.view.move_to(0, col(editor, "ds"))
    qtbot.keyClick(editor.view, Qt.Key.Key_V, Qt.KeyboardModifier.ControlModifier)
    settle(qtbot, document)
    assert document.undo_stack.count() == steps + 1  # one undo step
    assert document.case == example_case
    assert not document.problems
    assert not document.stale
    assert editor.model.template_count == 17
    # Table 1 of the paper, every derived column to the paper's rounding.
    for i, dt, _ds, _y, speed, alpha, _roll, roll_rate, _yaw, yaw_rate in TABLE1:
        assert float(text(editor, i, "dt")) == pytest.approx(dt, abs=0.004)
        assert float(text(editor, i, "speed")) == pytest.approx(speed, abs=0.15)
        assert float(text(editor, i, "path_angle")) == pytest.approx(alpha, abs=0.25)
        assert float(text(editor, i, "roll_rate")) == pytest.approx(roll_rate, abs=2.0)
        assert float(text(editor, i, "yaw_rate")) == pytest.approx(yaw_rate, abs=0.5)
    # ... and the same numbers as solving the example itself.
    expected = solve(example_case)
    cols = template_columns("ds_y")
    assert table_texts(editor, [c.key for c in cols]) == [
        [c.text(row, editor.model.system) if c.key != "point" else str(row.point)
         for c in cols] for row in expected.templates]
    assert [s.t for s in document.result.solutions] == [s.t for s in expected.solutions]


def test_undo_and_redo_restore_exact_cases(qtbot, editor, document, example_case):
    type_into(qtbot, editor, 3, "ds", "21.7")
    edited = document.case
    editor.view.move_to(5, col(editor, "roll"))
    editor.view.paste_text("-1.3\t-100\n-1.6\t-115\n")
    pasted = document.case
    assert pasted.templates[6].yaw == pytest.approx(math.radians(-115))
    document.undo_stack.undo()
    assert document.case == edited
    document.undo_stack.undo()
    assert document.case == example_case
    assert text(editor, 3, "ds") == "18.6"
    document.undo_stack.redo()
    document.undo_stack.redo()
    assert document.case == pasted
    assert text(editor, 6, "yaw") == "-115.0"


def test_invalid_entry_is_flagged_keeps_the_result_and_recovers(qtbot, editor, document):
    model, before = editor.model, document.result
    ds = col(editor, "ds")
    type_into(qtbot, editor, 3, "ds", "abc")
    index = model.index(3, ds)
    assert model.data(index) == "abc"  # nothing typed is lost
    assert model.data(index, Qt.ItemDataRole.ForegroundRole) == PROBLEM_TEXT
    assert model.data(index, Qt.ItemDataRole.BackgroundRole) == PROBLEM_BACKGROUND
    assert "'abc' is not a number" in model.data(index, Qt.ItemDataRole.ToolTipRole)
    items = [editor.problems_list.item(i).text() for i in range(editor.problems_list.count())]
    assert items == ["template 3, Δs: 'abc' is not a number"]
    assert document.result is before
    assert document.stale
    # The derived numbers are the last result's, shown faded and italic.
    dt = model.index(3, col(editor, "dt"))
    assert model.data(dt) == "0.208"
    assert model.data(dt, Qt.ItemDataRole.FontRole).italic()
    assert "problem" in editor.status_label.text()
    # Clicking the problem goes to its cell.
    editor.view.move_to(10, 0)
    item = editor.problems_list.item(0)
    rect = editor.problems_list.visualItemRect(item)
    qtbot.mouseClick(editor.problems_list.viewport(), Qt.MouseButton.LeftButton,
                     pos=rect.center())
    assert (editor.view.currentIndex().row(), editor.view.currentIndex().column()) == (3, ds)
    # A number typed over it recovers a fresh result.
    type_into(qtbot, editor, 3, "ds", "18.6")
    assert not document.problems
    assert not document.stale
    assert document.result is not before
    assert editor.problems_list.count() == 0
    assert editor.problems_list.isHidden()
    assert model.data(index, Qt.ItemDataRole.ForegroundRole) is None
    assert not isinstance(model.data(dt, Qt.ItemDataRole.FontRole), QFont)


def test_stale_result_with_other_rows_shows_dashes(editor, document):
    document.set_draft(2, "yaw", "?")  # the case cannot be solved now
    before = document.result
    editor.view.move_to(5, 0)
    editor.insert_above_action.trigger()
    assert document.result is before
    assert editor.model.template_count == 18
    assert text(editor, 5, "dt") == "—"
    assert text(editor, 9, "speed") == "—"
    assert text(editor, 6, "yaw") == "-102.0"  # the inputs are the case's, row 5 moved down
    assert text(editor, 2, "yaw") == "?"


def test_validation_problem_turns_its_cell_red(qtbot, editor, document):
    type_into(qtbot, editor, 4, "ds", "0.5")  # |Δy| = 0.74 ft > Δs
    model = editor.model
    y = model.index(4, col(editor, "y"))
    assert model.data(y, Qt.ItemDataRole.BackgroundRole) == PROBLEM_BACKGROUND
    assert "must not exceed" in model.data(y, Qt.ItemDataRole.ToolTipRole)
    assert editor.problems_list.item(0).text().startswith("template 4, y: moves 0.74 ft")
    type_into(qtbot, editor, 4, "ds", "-2")
    assert editor.problems_list.item(0).text() == \
        "template 4, Δs: must be greater than 0 (is -2 ft)"


def test_delete_clears_the_selected_inputs_as_one_undo_step(qtbot, editor, document,
                                                            example_case):
    view = editor.view
    view.select_block(2, col(editor, "dt"), 3, col(editor, "y"))  # Δt, Δs, y of rows 2–3
    qtbot.keyClick(view, Qt.Key.Key_Delete)
    assert document.undo_stack.count() == 1
    for row in (2, 3):
        assert math.isnan(document.case.templates[row].ds)
        assert math.isnan(document.case.templates[row].y)
        assert text(editor, row, "ds") == ""
    assert document.case.templates[2].roll == example_case.templates[2].roll
    items = {editor.problems_list.item(i).text() for i in range(editor.problems_list.count())}
    assert "template 2, Δs: is empty" in items
    assert "template 3, y: is empty" in items
    document.undo_stack.undo()
    assert document.case == example_case
    assert not document.problems


def test_insert_delete_and_move_rows(qtbot, editor, document, example_case):
    view = editor.view
    view.move_to(5, col(editor, "roll"))
    editor.insert_above_action.trigger()
    case = document.case
    assert len(case.templates) == 18
    assert case.templates[5].roll == pytest.approx(
        0.5 * (example_case.templates[4].roll + example_case.templates[5].roll))
    assert editor.model.template_count == 18
    assert view.selected_rows() == [5]
    editor.delete_rows_action.trigger()
    assert document.case == example_case
    view.move_to(16, col(editor, "yaw"))
    editor.insert_below_action.trigger()
    assert len(document.case.templates) == 18
    assert view.selected_rows() == [17]
    document.undo_stack.undo()
    view.move_to(2, col(editor, "yaw"))
    assert editor.move_up_action.isEnabled()
    assert editor.move_down_action.isEnabled()
    editor.move_down_action.trigger()
    assert document.case.templates[3].yaw == example_case.templates[2].yaw
    assert document.case.templates[2].yaw == example_case.templates[3].yaw
    assert view.selected_rows() == [3]
    editor.move_up_action.trigger()
    assert document.case == example_case
    view.move_to(0, 0)
    assert not editor.move_up_action.isEnabled()
    steps = document.undo_stack.count()
    editor.move_up_action.trigger()
    assert document.undo_stack.count() == steps


def test_unit_switch_shows_table1_in_si_and_back_without_drift(editor, document):
    model = editor.model
    document.edit(set_field(document.case, "units", "si"), "SI")
    assert model.headerData(col(editor, "ds"), HORIZONTAL).replace("\n", " ") == "Δs (m)"
    assert model.headerData(col(editor, "speed"), HORIZONTAL).replace("\n", " ") == "ṡ (km/h)"
    assert text(editor, 1, "ds") == "9.2"
    assert model.data(model.index(1, col(editor, "ds")), Qt.ItemDataRole.EditRole) == "9.17448"
    document.edit(set_field(document.case, "units", "us"), "US")
    assert model.headerData(col(editor, "ds"), HORIZONTAL).replace("\n", " ") == "Δs (ft)"
    assert text(editor, 1, "ds") == "30.1"
    assert model.data(model.index(1, col(editor, "ds")), Qt.ItemDataRole.EditRole) == "30.1"


def test_xy_entry_switch_keeps_the_positions(qtbot, editor, document):
    before = document.result.templates
    combo = editor.path_input_combo
    combo.setCurrentIndex(combo.findData("xy"))
    settle(qtbot, document)
    assert document.case.path_input == "xy"
    model = editor.model
    assert [model.headerData(c, HORIZONTAL).replace("\n", " ") for c in range(4)] == \
        ["#", "Δt (s)", "x (ft)", "y (ft)"]
    assert model.is_input_column(col(editor, "x"))
    assert not model.is_input_column(col(editor, "ds"))
    after = document.result.templates
    assert [r.x for r in after] == pytest.approx([r.x for r in before], abs=1e-9)
    assert [r.y for r in after] == pytest.approx([r.y for r in before], abs=1e-12)
    assert text(editor, 16, "ds") == "35.7"  # Δs now derived
    assert text(editor, 16, "x") == f"{before[16].x / FOOT:.1f}"
    document.undo_stack.undo()
    assert combo.currentData() == "ds_y"
    assert model.is_input_column(col(editor, "ds"))


def test_copied_block_is_tab_separated_and_pastes_back_identically(editor, document,
                                                                   example_case):
    document.edit(set_field(document.case, "units", "si"), "SI")
    case = document.case
    view = editor.view
    view.select_block(1, col(editor, "ds"), 3, col(editor, "roll"))
    editor.copy_action.trigger()
    copied = QApplication.clipboard().text()
    lines = copied.splitlines()
    assert len(lines) == 3
    assert all(len(line.split("\t")) == 5 for line in lines)
    assert lines[0].split("\t")[0] == "9.17448"  # full precision, metres
    view.move_to(1, col(editor, "ds"))
    editor.paste_action.trigger()
    assert document.case == case
    view.move_to(7, col(editor, "ds"))
    editor.paste_action.trigger()
    assert [tp.ds for tp in document.case.templates[7:10]] == pytest.approx(
        [tp.ds for tp in example_case.templates[1:4]], rel=1e-12)


def test_painted_cells_match_the_cell_by_cell_answers(document, qtbot):
    """The whole-table pass gives what each cell would say on its own, for a
    case with a draft, a flagged cell and a stale result."""
    from PySide6.QtCore import Qt

    from otm.core.model.edit import set_template_values
    from otm.gui.template_grid import PAINT_ROLES
    from otm.gui.template_model import TemplateTableModel

    model = TemplateTableModel(document)
    document.edit(set_template_values(document.case, [(4, "ds", -1.0)]), "bad ds")
    document.set_draft(2, "y", "abc")
    grid = model._build_grid()
    for role in PAINT_ROLES:
        for r in range(model.rowCount()):
            for c in range(model.columnCount()):
                expected = model._data(model.index(r, c), Qt.ItemDataRole(role))
                assert grid[role][r][c] == expected, (role, r, c)


def test_an_edit_tells_the_view_only_the_cells_that_changed(qtbot, editor, document):
    """One Δs edit: every cell whose text changed is reported, and no cell that
    kept its text (the other rows' inputs among them), so only those repaint."""
    model = editor.model
    rows, columns = model.rowCount(), model.columnCount()
    before = [[model.data(model.index(r, c)) for c in range(columns)] for r in range(rows)]
    told: set[tuple[int, int]] = set()

    def note(top_left, bottom_right, *_):
        told.update((r, c) for r in range(top_left.row(), bottom_right.row() + 1)
                    for c in range(top_left.column(), bottom_right.column() + 1))

    model.dataChanged.connect(note)
    type_into(qtbot, editor, 5, "ds", "30")
    assert document.case.templates[5].ds == pytest.approx(30 * FOOT)
    after = [[model.data(model.index(r, c)) for c in range(columns)] for r in range(rows)]
    changed = {(r, c) for r in range(rows) for c in range(columns)
               if before[r][c] != after[r][c]}
    assert (5, col(editor, "ds")) in changed
    assert changed <= told
    assert told == changed  # nothing else here changes colour or font
    assert len(told) < rows * columns // 2


def test_text_that_is_no_number_moves_with_its_template_and_undoes(qtbot, editor, document):
    """An invalid entry belongs to its template: deleting, inserting or moving
    rows takes it along, and undo and redo take it back like any edit."""
    yaw_8 = text(editor, 8, "yaw")
    type_into(qtbot, editor, 8, "yaw", "abc")
    assert document.drafts == {(8, "yaw"): "abc"}
    editor.view.move_to(3, col(editor, "ds"))
    editor.delete_rows_action.trigger()
    assert document.drafts == {(7, "yaw"): "abc"}
    assert text(editor, 7, "yaw") == "abc"
    assert editor.problems_list.item(0).text().startswith("template 7, ψ:")
    assert editor.model.data(editor.model.index(7, col(editor, "yaw")),
                             Qt.ItemDataRole.BackgroundRole) == PROBLEM_BACKGROUND

    editor.view.move_to(2, col(editor, "ds"))
    editor.insert_above_action.trigger()
    assert document.drafts == {(8, "yaw"): "abc"}
    editor.view.move_to(8, col(editor, "ds"))
    editor.move_up_action.trigger()
    assert document.drafts == {(7, "yaw"): "abc"}
    assert text(editor, 7, "yaw") == "abc"

    stack = document.undo_stack
    stack.undo()  # the move
    stack.undo()  # the insertion
    assert document.drafts == {(7, "yaw"): "abc"}
    stack.undo()  # the deletion: the text goes back to its template's row
    assert document.drafts == {(8, "yaw"): "abc"}
    assert editor.model.template_count == 17
    stack.undo()  # the typing itself
    assert document.drafts == {}
    assert text(editor, 8, "yaw") == yaw_8
    settle(qtbot, document)
    assert not document.problems
    stack.redo()
    assert document.drafts == {(8, "yaw"): "abc"}
    assert text(editor, 8, "yaw") == "abc"


def test_undo_after_typing_text_undoes_the_typing_not_the_delete_before(qtbot, editor,
                                                                       document):
    editor.view.move_to(3, col(editor, "ds"))
    editor.delete_rows_action.trigger()
    assert editor.model.template_count == 16
    type_into(qtbot, editor, 5, "y", "abc")
    assert document.undo_stack.undoText().startswith("Edit y of template 5")
    document.undo_stack.undo()
    assert editor.model.template_count == 16  # the deletion stays
    assert document.drafts == {}
    settle(qtbot, document)
    assert not document.problems
    assert editor.problems_list.count() == 0


def test_undoing_a_paste_takes_its_invalid_cells_back_too(qtbot, editor, document):
    before = document.case
    rows_before = table_texts(editor, ["ds", "y", "roll", "yaw"])
    editor.view.move_to(4, col(editor, "ds"))
    editor.view.paste_text("20\tabc\t-0.9\t-80\n21\t0.5\t?\t-85\n")
    assert document.drafts == {(4, "y"): "abc", (5, "roll"): "?"}
    assert text(editor, 4, "ds") == "20.0"
    assert len(document.problems) == 2
    document.undo_stack.undo()  # one step: the numbers and the texts
    assert document.drafts == {}
    assert document.case == before
    assert table_texts(editor, ["ds", "y", "roll", "yaw"]) == rows_before
    settle(qtbot, document)
    assert not document.problems
    assert not editor.model._marks.problems
    document.undo_stack.redo()
    assert document.drafts == {(4, "y"): "abc", (5, "roll"): "?"}
    assert text(editor, 4, "ds") == "20.0"


# The table's context menu and row selection ------------------------------------------
def test_the_context_menu_offers_the_row_and_cell_commands(qtbot, editor):
    texts = [a.text() for a in editor.context_menu.actions() if not a.isSeparator()]
    assert texts == ["Insert Above", "Insert Below", "Delete Rows", "Copy Cells",
                     "Paste Cells", "Clear Cells"]


@pytest.mark.parametrize(("key", "modifier"), [
    (Qt.Key.Key_Menu, Qt.KeyboardModifier.NoModifier),
    (Qt.Key.Key_F10, Qt.KeyboardModifier.ShiftModifier)])
def test_the_menu_key_and_shift_f10_open_the_menu_at_the_current_cell(qtbot, editor, key,
                                                                     modifier):
    editor.view.move_to(3, 2)
    with qtbot.waitSignal(editor.view.customContextMenuRequested) as signal:
        qtbot.keyClick(editor.view, key, modifier)
    assert editor.view.visualRect(editor.model.index(3, 2)).contains(signal.args[0])
    editor.context_menu.hide()


def test_right_click_opens_the_menu_and_its_delete_removes_the_row(qtbot, editor,
                                                                   document):
    editor.view.move_to(4, 2)
    pos = editor.view.visualRect(editor.model.index(4, 2)).center()
    with qtbot.waitSignal(editor.view.customContextMenuRequested):
        from PySide6.QtGui import QContextMenuEvent

        QApplication.sendEvent(editor.view.viewport(), QContextMenuEvent(
            QContextMenuEvent.Reason.Mouse, pos, editor.view.viewport().mapToGlobal(pos),
            Qt.KeyboardModifier.NoModifier))
    assert editor.context_menu.isVisible()
    editor.context_menu.hide()
    count = len(document.case.templates)
    removed = document.case.templates[4]
    with qtbot.waitSignal(document.case_changed):
        editor.delete_rows_action.trigger()
    assert len(document.case.templates) == count - 1
    assert removed not in document.case.templates


def test_a_click_on_the_row_number_selects_the_row(qtbot, editor):
    view = editor.view
    columns = editor.model.columnCount()
    qtbot.mouseClick(view.viewport(), Qt.MouseButton.LeftButton,
                     pos=view.visualRect(editor.model.index(2, 0)).center())
    assert view.selected_rows() == [2]
    assert len(view.selectedIndexes()) == columns
    qtbot.mouseClick(view.viewport(), Qt.MouseButton.LeftButton,
                     Qt.KeyboardModifier.ShiftModifier,
                     pos=view.visualRect(editor.model.index(5, 0)).center())
    assert view.selected_rows() == [2, 3, 4, 5]
    qtbot.mouseClick(view.viewport(), Qt.MouseButton.LeftButton,
                     Qt.KeyboardModifier.ControlModifier,
                     pos=view.visualRect(editor.model.index(8, 0)).center())
    assert view.selected_rows() == [2, 3, 4, 5, 8]
    assert editor.delete_rows_action.isEnabled()
