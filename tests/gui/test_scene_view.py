"""The Scene view: an underlay image calibrated by clicks, templates placed,
moved and turned on it, the point of rest clicked, survey points imported and
snapped to; every edit one undoable step; the table and the scene linked."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from PySide6.QtCore import QPoint, QPointF, QSettings, Qt
from PySide6.QtGui import QColor, QImage, QPainter, QPen
from PySide6.QtWidgets import QApplication

from otm.core.model.edit import new_case
from otm.core.model.scene import apply
from otm.core.model.units import FOOT
from otm.gui.main_window import MainWindow
from otm.gui.scene_tools import view_point
from otm.gui.scene_view import ScenePanel

SCALE = 10.0  # image pixels per foot
ROAD = math.radians(12.0)  # the road's direction on the image, counter-clockwise
ORIGIN = (150.0, 420.0)  # the trip point's pixel
SCALE_MARKS = ((100.0, 560.0), (500.0, 560.0))  # 40 ft apart
MARKS_FT = [(0.0, 0.0), (20.0, 0.0), (38.0, -4.5), (55.0, -9.0)]  # templates in the frame
POR_FT = (70.0, -20.0)


def pixel_of(x_ft: float, y_ft: float) -> tuple[float, float]:
    """The image pixel of a point of the case frame [ft]."""
    c, s = math.cos(ROAD), math.sin(ROAD)
    px = (x_ft * c - y_ft * s) * SCALE
    py = (x_ft * s + y_ft * c) * SCALE
    return ORIGIN[0] + px, ORIGIN[1] - py  # image rows go down


def draw_diagram(path: Path) -> None:
    """A 900 × 640 diagram at 10 px/ft: the scale bar's ends, the road's axis and
    the template marks as crosses."""
    image = QImage(900, 640, QImage.Format.Format_RGB32)
    image.fill(QColor("white"))
    painter = QPainter(image)
    painter.setPen(QPen(QColor("black"), 1))
    along = pixel_of(80.0, 0.0)
    painter.drawLine(QPointF(*ORIGIN), QPointF(*along))
    for u, v in (*SCALE_MARKS, *(pixel_of(*m) for m in MARKS_FT), pixel_of(*POR_FT)):
        painter.drawLine(QPointF(u - 6, v), QPointF(u + 6, v))
        painter.drawLine(QPointF(u, v - 6), QPointF(u, v + 6))
    painter.end()
    assert image.save(str(path))


@pytest.fixture(autouse=True)
def _fresh_settings(tmp_path, monkeypatch):
    QSettings.setDefaultFormat(QSettings.Format.IniFormat)
    QSettings.setPath(QSettings.Format.IniFormat, QSettings.Scope.UserScope, str(tmp_path))


@pytest.fixture
def window(qtbot, tmp_path) -> MainWindow:
    window = MainWindow(autosave_folder=tmp_path / "autosave")
    qtbot.addWidget(window)
    window.fit_to(1366, 768)
    window.show()
    window.show_scene_view()
    assert window.scene.isVisible()
    QApplication.processEvents()
    return window


def click_pixel(qtbot, panel: ScenePanel, u: float, v: float) -> None:
    """A left click on the image's pixel (u, v) where the image is drawn now, zoomed
    in on it first as one clicks a mark (about 10 screen pixels an image pixel)."""
    m = panel.tools.provisional_placement() if panel.tools.calibration else \
        panel.document.scene.underlay.placement
    x, y = apply(m, u, v)
    corners = [apply(m, u + du, v + dv) for du, dv in ((-30, -30), (30, 30))]
    k = panel.per_metre
    panel.view.setRange(xRange=sorted(k * c[0] for c in corners),
                        yRange=sorted(k * c[1] for c in corners), padding=0)
    QApplication.processEvents()
    click_case(qtbot, panel, x, y)


_last_click: list[QPoint] = []


def click_case(qtbot, panel: ScenePanel, x: float, y: float) -> None:
    """A left click at the case-frame point (x, y) [m] (a click where the last one
    was waits for the double-click time to pass, as a person's would)."""
    pos = view_point(panel, x, y)
    if _last_click and (pos - _last_click[0]).manhattanLength() < 8:
        qtbot.wait(QApplication.styleHints().mouseDoubleClickInterval() + 50)
    _last_click[:] = [pos]
    qtbot.mouseClick(panel.plot.viewport(), Qt.MouseButton.LeftButton, pos=pos)


def calibrate(qtbot, window: MainWindow, image: Path) -> None:
    panel = window.scene
    assert window.scene_menu.load_underlay(image)
    panel.tools.ask_distance = lambda unit: 40.0 if unit == "ft" else None
    assert "first of two points" in panel.prompt.text()
    for u, v in SCALE_MARKS:
        click_pixel(qtbot, panel, u, v)
    assert "origin" in panel.prompt.text()
    click_pixel(qtbot, panel, *ORIGIN)
    click_pixel(qtbot, panel, *pixel_of(80.0, 0.0))
    assert panel.tools.calibration is None


def test_a_diagram_calibrated_by_clicks_places_templates(qtbot, window, tmp_path):
    image = tmp_path / "diagram.png"
    draw_diagram(image)
    window.load(new_case("us"), None)
    calibrate(qtbot, window, image)
    doc, panel = window.document, window.scene
    underlay = doc.scene.underlay
    assert underlay is not None
    assert underlay.scale_distance == pytest.approx(40 * FOOT)
    pixel = FOOT / SCALE  # one pixel's worth [m]
    for x_ft, y_ft in (*MARKS_FT, POR_FT):  # the image's marks where they belong
        x, y = apply(underlay.placement, *pixel_of(x_ft, y_ft))
        assert math.hypot(x - x_ft * FOOT, y - y_ft * FOOT) < pixel
    assert doc.undo_stack.undoText() == "Place the underlay image"

    # Templates placed by clicks on the marks: the case switches to x/y input.
    panel.tool_buttons["add"].click()
    before = len(doc.case.templates)
    for mark in MARKS_FT:
        click_pixel(qtbot, panel, *pixel_of(*mark))
    assert doc.case.path_input == "xy"
    added = doc.case.templates[before:]
    assert len(added) == len(MARKS_FT)
    for tp, (x_ft, y_ft) in zip(added, MARKS_FT, strict=True):
        assert math.hypot(tp.x - x_ft * FOOT, tp.y - y_ft * FOOT) < pixel
    assert window.templates.view.selected_rows() == [before + len(MARKS_FT) - 1]

    panel.tool_buttons["rest"].click()
    click_pixel(qtbot, panel, *pixel_of(*POR_FT))
    assert math.hypot(doc.case.rest.x - POR_FT[0] * FOOT,
                      doc.case.rest.y - POR_FT[1] * FOOT) < pixel
    doc.undo_stack.undo()  # each click one step
    assert doc.case.rest.x == pytest.approx(new_case("us").rest.x)
    window.grab().save(str(tmp_path / "scene_calibrated.png"))


@pytest.mark.parametrize(("name", "world"), [("aerial.png", "aerial.pgw"),
                                             ("aerial.jpg", "aerial.jgw"),
                                             ("aerial.tif", "aerial.tfw")])
def test_world_file_gives_the_scale(qtbot, window, tmp_path, name, world):
    image = tmp_path / name
    draw_diagram(image)
    # 0.1 ft a pixel; the upper-left pixel's centre at (1000.05, 2000.0 - 0.05) ft
    (tmp_path / world).write_text("0.1\n0\n0\n-0.1\n1000.05\n1999.95\n")
    assert window.scene_menu.load_underlay(image, world_unit="ft")
    panel = window.scene
    assert "origin" in panel.prompt.text()
    click_pixel(qtbot, panel, *ORIGIN)
    click_pixel(qtbot, panel, *pixel_of(80.0, 0.0))
    underlay = window.document.scene.underlay
    assert underlay.world_file.endswith(world)
    assert window.scene.underlay_item.pixmap().width() == 900
    x, y = apply(underlay.placement, *pixel_of(*MARKS_FT[3]))
    assert math.hypot(x - MARKS_FT[3][0] * FOOT, y - MARKS_FT[3][1] * FOOT) < FOOT / SCALE


def drag(qtbot, panel: ScenePanel, start: QPoint, end: QPoint) -> None:
    viewport = panel.plot.viewport()
    qtbot.mousePress(viewport, Qt.MouseButton.LeftButton, pos=start)
    for i in range(1, 6):
        qtbot.mouseMove(viewport, start + (end - start) * (i / 5))
    qtbot.mouseRelease(viewport, Qt.MouseButton.LeftButton, pos=end)


def test_drag_moves_and_turns_a_template_in_one_step(qtbot, window):
    doc, panel = window.document, window.scene
    panel.view.setRange(xRange=(100, 200), yRange=(-40, 20), padding=0)
    QApplication.processEvents()
    (x, y), yaw = panel.poses()[8][:2], panel.poses()[8][2]
    steps = doc.undo_stack.count()
    drag(qtbot, panel, view_point(panel, x, y), view_point(panel, x + 3 * FOOT, y + 2 * FOOT))
    assert doc.undo_stack.count() == steps + 1
    assert doc.case.path_input == "xy"
    moved = doc.case.templates[8]
    assert moved.x == pytest.approx(x + 3 * FOOT, abs=0.2 * FOOT)
    assert moved.y == pytest.approx(y + 2 * FOOT, abs=0.2 * FOOT)
    assert window.templates.view.selected_rows() == [8]
    half = doc.case.vehicle.length / 2
    head = (moved.x + half * math.cos(yaw), moved.y + half * math.sin(yaw))
    target = (moved.x + half * math.cos(yaw + 0.5), moved.y + half * math.sin(yaw + 0.5))
    drag(qtbot, panel, view_point(panel, *head), view_point(panel, *target))
    assert doc.case.templates[8].yaw == pytest.approx(yaw + 0.5, abs=0.02)
    doc.undo_stack.undo()
    assert doc.case.templates[8].yaw == pytest.approx(yaw)
    doc.undo_stack.undo()
    assert doc.case.path_input == "ds_y"


def test_table_selection_highlights_outlines(qtbot, window):
    window.templates.view.select_rows([3])
    assert window.scene.selected_rows == [3]
    xs, _ = window.scene.selected_item.getData()
    assert len(xs) > 4


def test_points_imported_snap_and_make_templates(qtbot, window, tmp_path):
    from tests.io.test_scene_points import survey_lines, typed_case

    typed = typed_case()
    path = tmp_path / "survey.csv"
    path.write_text("\n".join(survey_lines(typed, FOOT, "PNEZD")))
    doc, panel = window.document, window.scene
    steps = doc.undo_stack.count()
    assert window.scene_menu.import_points(path, "PNEZD", "ft", True)
    assert doc.undo_stack.count() == steps + 1
    assert doc.case.path_input == "xy"
    assert len(doc.scene.layers) == 1
    assert doc.case.templates[5].x == pytest.approx(typed.templates[5].x, abs=1e-6)
    assert any("skipped line 36: gouge" in n for n in panel.last_notes)
    # A click near the "gouge" point snaps to it.
    panel.tool_buttons["rest"].click()
    panel.view.setRange(xRange=(20, 60), yRange=(-20, 10), padding=0)
    QApplication.processEvents()
    click_case(qtbot, panel, 40.2 * FOOT, -2.8 * FOOT)  # 5 px away
    assert (doc.case.rest.x, doc.case.rest.y) == pytest.approx((40 * FOOT, -3 * FOOT),
                                                                abs=1e-6)
    doc.undo_stack.undo()
    doc.undo_stack.undo()
    assert doc.case.path_input == "ds_y"
    assert not doc.scene.layers


def test_opacity_and_visibility_are_undoable(qtbot, window, tmp_path):
    image = tmp_path / "diagram.png"
    draw_diagram(image)
    calibrate(qtbot, window, image)
    panel, doc = window.scene, window.document
    panel.opacity_slider.setValue(30)
    assert doc.scene.underlay.opacity == pytest.approx(0.3)
    assert panel.underlay_item.opacity() == pytest.approx(0.3)
    panel.underlay_check.setChecked(False)
    assert not doc.scene.underlay.visible
    assert not panel.underlay_item.isVisible()
    doc.undo_stack.undo()
    assert panel.underlay_item.isVisible()
    assert doc.modified


def test_the_scene_is_saved_with_the_case_and_reopened(qtbot, window, tmp_path):
    image = tmp_path / "diagram.png"
    draw_diagram(image)
    calibrate(qtbot, window, image)
    doc = window.document
    assert doc.modified
    placement = doc.scene.underlay.placement
    path = tmp_path / "case.otm"
    assert window._write(path)
    assert not doc.modified
    window.load(new_case("us"), None)
    assert doc.scene.underlay is None
    assert window.open_path(path)
    assert doc.scene.underlay.placement == pytest.approx(placement)
    assert window.scene.underlay_item.pixmap().width() == 900
    assert not doc.modified
    # A missing image: the case opens, with a note.
    image.unlink()
    assert window.open_path(path)
    assert "diagram.png is missing" in window.last_info.text()
    assert doc.scene.underlay is not None


def test_points_dialog_asks_the_unit_and_previews(qtbot, tmp_path):
    from PySide6.QtWidgets import QDialogButtonBox

    from otm.gui.scene_dialogs import PointsDialog

    path = tmp_path / "survey.txt"
    path.write_text("1 5000.0 2000.0 10 T0\n2 5010 2001 10 T1 front left\n")
    dialog = PointsDialog(path)
    qtbot.addWidget(dialog)
    ok = dialog.buttons.button(QDialogButtonBox.StandardButton.Ok)
    assert not ok.isEnabled()  # no unit chosen: no default
    assert dialog.table.item(1, 4).text() == "T1 front left"
    assert dialog.table.horizontalHeaderItem(1).text() == "N (northing)"
    dialog.order.setCurrentIndex(dialog.order.findData("PENZD"))
    assert dialog.table.horizontalHeaderItem(1).text() == "E (easting)"
    dialog.units.setCurrentIndex(dialog.units.findData("m"))
    assert ok.isEnabled()
    assert dialog.chosen() == ("PENZD", "m")


@pytest.mark.parametrize("insunits", [0, 6])
def test_points_dialog_previews_a_drawing_and_asks_its_unit_only_when_unset(qtbot, tmp_path,
                                                                           insunits):
    from PySide6.QtWidgets import QDialogButtonBox

    from otm.gui.scene_dialogs import PointsDialog
    from tests.io.test_scene_points import write_dxf

    path = tmp_path / "scene.dxf"
    write_dxf(path, insunits, 1.0)
    dialog = PointsDialog(path)
    qtbot.addWidget(dialog)
    ok = dialog.buttons.button(QDialogButtonBox.StandardButton.Ok)
    rows = {dialog.table.item(r, 1).text(): r for r in range(dialog.table.rowCount())}
    assert {"T0", "T1", "T2", "POR"} <= set(rows)
    assert dialog.table.item(rows["T1"], 2).text() == "100.000"
    assert dialog.table.item(rows["T1"], 4).text() == "100.0"  # the INSERT's rotation
    assert not dialog.order.isEnabled()
    if insunits == 0:
        assert not ok.isEnabled()
        assert "$INSUNITS is not set" in dialog.note.text()
        dialog.units.setCurrentIndex(dialog.units.findData("ft"))
        assert ok.isEnabled()
        assert dialog.chosen() == (None, "ft")
    else:
        assert ok.isEnabled()  # the drawing says its unit
        assert "the drawing's: m" in dialog.units.itemText(0)
        assert dialog.chosen() == (None, None)


def test_points_dialog_names_a_damaged_drawing_and_refuses_it(qtbot, tmp_path):
    from PySide6.QtWidgets import QDialogButtonBox

    from otm.gui.scene_dialogs import PointsDialog

    path = tmp_path / "broken.dxf"
    path.write_text("0\nSECTION\n2\nHEADER\nthis is not a drawing\n")
    dialog = PointsDialog(path)
    qtbot.addWidget(dialog)
    dialog.units.setCurrentIndex(dialog.units.findData("m"))
    assert not dialog.buttons.button(QDialogButtonBox.StandardButton.Ok).isEnabled()
    assert "DXF" in dialog.note.text()


def test_the_scene_follows_the_case_units(qtbot, window):
    from otm.core.model.edit import set_field

    doc, panel = window.document, window.scene
    x_ft = panel.cg_item.getData()[0][3]
    doc.edit(set_field(doc.case, "units", "si"), "Units")
    assert "(m)" in panel.plot.getAxis("bottom").labelText
    assert panel.cg_item.getData()[0][3] == pytest.approx(x_ft * FOOT)


def test_a_hidden_scene_catches_up_with_the_edits_when_shown(qtbot, window):
    """Behind the Plots tab the scene is not drawn on every edit; shown again, it
    has every edit made meanwhile."""
    from otm.core.model.edit import set_template_values

    doc, panel = window.document, window.scene
    window.centre.setCurrentIndex(0)  # the Plots tab
    assert not panel.isVisible()
    before = panel.cg_item.getData()[0][5]
    doc.edit(set_template_values(doc.case, [(5, "ds", doc.case.templates[5].ds + 3.0)]), "ds")
    assert panel.cg_item.getData()[0][5] == before  # not drawn while hidden
    window.show_scene_view()
    assert panel.cg_item.getData()[0][5] == pytest.approx(before + 3.0 * panel.per_metre,
                                                           rel=1e-3, abs=1e-6)


def test_the_scene_has_the_project_menu_not_pyqtgraphs(qtbot, window, tmp_path):
    from tests.gui.test_plots import _context_event

    panel = window.scene
    assert panel.view.menu is None  # pyqtgraph's generic menu is never built
    assert not panel.plot.getPlotItem().menuEnabled()
    texts = [a.text() for a in panel.menu.menu.actions() if not a.isSeparator()]
    assert texts == ["&Copy Image", "Export &PNG…", "Export &SVG…", "&Reset View"]
    with qtbot.waitSignal(panel.plot.customContextMenuRequested):
        QApplication.sendEvent(panel.plot.viewport(), _context_event())
    panel.menu.menu.hide()
    panel.menu.export(tmp_path / "scene.png")
    assert (tmp_path / "scene.png").read_bytes()[:4] == b"\x89PNG"
    before = panel.view.viewRange()
    panel.view.setRange(xRange=(0.0, 1.0), yRange=(0.0, 1.0), padding=0.0)
    panel.menu.actions["reset"].trigger()
    QApplication.processEvents()
    assert panel.view.viewRange()[0][1] - panel.view.viewRange()[0][0] > 10.0
    assert before[0][1] - before[0][0] > 10.0
