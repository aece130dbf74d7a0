"""The four linked plots (Figs 3–6) against the paper case's Result.

The paper case is in feet (units "us"); the Result is SI, so every length
the plots show is the Result's value divided by one foot.
"""

from __future__ import annotations

import numpy as np
import pyqtgraph as pg
import pytest
from PySide6.QtCore import QEvent, QPoint, QPointF, Qt
from PySide6.QtGui import QMouseEvent
from PySide6.QtWidgets import QApplication

from otm.core.model import edit
from otm.core.model.units import FOOT
from otm.gui.plot_items import Band
from otm.gui.plot_look import PLOT_NAMES
from otm.gui.plots import PlotsPanel


@pytest.fixture
def panel(qtbot, document, selection):
    """The plots of the paper case, shown at about the main window's size."""
    widget = PlotsPanel(document, selection)
    qtbot.addWidget(widget)
    widget.resize(900, 650)
    widget.show()
    qtbot.waitExposed(widget)
    widget.grab()  # lay out and auto-range every plot before mapping positions
    return widget


def _edit(qtbot, document, case, text="edit"):
    """Make ``case`` the document's case and wait for its result."""
    with qtbot.waitSignal(document.result_changed, timeout=10000):
        document.edit(case, text)


def _data(item):
    x, y = item.getData() if isinstance(item, pg.ScatterPlotItem) else item.getOriginalDataset()
    return np.asarray(x), np.asarray(y)


def _line(panel, name, key):
    """A line's full samples, as the plot was given them."""
    x, y = panel.line_data(name, key)
    return np.asarray(x), np.asarray(y)


def _widget_pos(panel, name, x, y, view=None):
    """Where data point (x, y) of plot ``name`` is in its viewport [px]."""
    widget = panel.plots[name]
    view = view or widget.getPlotItem().vb
    return widget.mapFromScene(view.mapViewToScene(QPointF(x, y)))


def _mouse(widget, kind, pos: QPoint, buttons):
    """Send one mouse event to a plot's viewport (QTest cannot hold a button while moving)."""
    button = Qt.MouseButton.NoButton if kind == QEvent.Type.MouseMove else Qt.MouseButton.LeftButton
    local = QPointF(pos)
    event = QMouseEvent(kind, local, widget.viewport().mapToGlobal(local), button, buttons,
                        Qt.KeyboardModifier.NoModifier)
    QApplication.sendEvent(widget.viewport(), event)


def test_rest_plots_carry_the_results_curves_in_feet(panel, document):
    result = document.result
    roll = np.abs(result.curves.roll_number)
    for name, axis in (("longitudinal", "x"), ("lateral", "y")):
        for key in (f"vehicle_{axis}", f"land_{axis}", f"por_min_{axis}", f"por_max_{axis}"):
            x, y = _line(panel, name, key)
            np.testing.assert_allclose(x, roll)
            np.testing.assert_allclose(y, getattr(result.curves, key) / FOOT, equal_nan=True)
        assert np.isnan(_line(panel, name, f"por_min_{axis}")[1]).any()  # gaps
    # Fig 3: template rates before κ as markers, the κ-scaled curve as the line.
    x, y = _data(panel.curves["roll_rate"]["templates"])
    np.testing.assert_allclose(x, [abs(r.roll_number) for r in result.templates])
    np.testing.assert_allclose(y, np.degrees([r.roll_rate for r in result.templates]))
    np.testing.assert_allclose(_line(panel, "roll_rate", "roll_rate")[1],
                               np.degrees(result.curves.roll_rate))
    assert panel.plots["longitudinal"].getPlotItem().getAxis("bottom").labelText == (
        "roll number (rolls, left-side leading)")
    assert "(ft)" in panel.plots["longitudinal"].getPlotItem().getAxis("left").labelText


def test_two_solution_markers_at_the_solutions_roll_numbers(panel, document):
    solutions = document.result.solutions
    assert len(solutions) == 2
    for name, attr in (("longitudinal", "rest_x"), ("lateral", "rest_y")):
        x, y = panel.selection_view.stars[name].getData()
        np.testing.assert_allclose(x, [1.946, 3.653], atol=5e-4)  # Table 2, θ (roll #)
        np.testing.assert_allclose(y, [getattr(s, attr) / FOOT for s in solutions])
    x, y = panel.candidate_markers["longitudinal"].getData()
    assert len(x) == len(document.result.longitudinal_candidates) == 14
    np.testing.assert_allclose(y, document.case.rest.x / FOOT)


def test_clicking_a_solution_marker_selects_it_and_moves_every_cursor(qtbot, panel, document,
                                                                       selection):
    second = document.result.solutions[1]
    widget = panel.plots["lateral"]
    pos = _widget_pos(panel, "lateral", abs(second.roll_number), second.rest_y / FOOT)
    qtbot.mouseMove(widget.viewport(), pos)
    qtbot.mouseClick(widget.viewport(), Qt.MouseButton.LeftButton, pos=pos)
    assert selection.solution == 1
    assert selection.time == pytest.approx(second.t)
    for name in PLOT_NAMES:
        assert panel.selection_view.lines[name].value() == pytest.approx(
            abs(second.roll_number), abs=1e-3)
    assert panel.selection_view.roll_number() == pytest.approx(3.653, abs=5e-4)
    sizes = [p.size() for p in panel.selection_view.stars["longitudinal"].points()]
    assert sizes[1] > sizes[0]  # the selected one is highlighted in the other plot too


def test_a_selection_made_elsewhere_moves_every_cursor(panel, document, selection):
    assert panel.selection_view.roll_number() is None
    first = document.result.solutions[0]
    selection.select_solution(0, first.t)
    for name in PLOT_NAMES:
        assert panel.selection_view.lines[name].value() == pytest.approx(1.946, abs=5e-4)
    sizes = [p.size() for p in panel.selection_view.stars["lateral"].points()]
    assert sizes[0] > sizes[1]
    selection.clear()
    sizes = [p.size() for p in panel.selection_view.stars["lateral"].points()]
    assert sizes[0] == sizes[1]
    assert panel.selection_view.roll_number() is None


def test_moving_the_cursors_leaves_every_plots_range_alone(panel, document, selection):
    # The cursors are added with ignoreBounds: moving them must not make a view
    # work its auto-range out again (pyqtgraph's items ask for that on every move).
    views = [panel.plots[name].getViewBox() for name in PLOT_NAMES]
    panel.grab()
    assert not any(v._autoRangeNeedsUpdate for v in views)
    ranges = [v.viewRange() for v in views]
    selection.select_solution(1, document.result.solutions[1].t)
    assert panel.selection_view.lines["yaw"].value() == pytest.approx(
        abs(document.result.solutions[1].roll_number), abs=1e-3)
    assert not any(v._autoRangeNeedsUpdate for v in views)
    panel.grab()
    assert [v.viewRange() for v in views] == ranges


def test_dragging_the_cursor_sets_the_selection_time(qtbot, panel, document, selection):
    curves = document.result.curves
    roll = np.abs(curves.roll_number)
    selection.select_solution(0, document.result.solutions[0].t)
    widget = panel.plots["yaw"]
    start = _widget_pos(panel, "yaw", panel.selection_view.lines["yaw"].value(), -100.0)
    end = _widget_pos(panel, "yaw", 2.5, -100.0)
    none, left = Qt.MouseButton.NoButton, Qt.MouseButton.LeftButton
    _mouse(widget, QEvent.Type.MouseMove, start, none)
    qtbot.wait(20)  # pyqtgraph drops moves closer together than 10 ms
    _mouse(widget, QEvent.Type.MouseButtonPress, start, left)
    for k in range(1, 6):
        qtbot.wait(20)
        _mouse(widget, QEvent.Type.MouseMove, start + (end - start) * (k / 5), left)
    _mouse(widget, QEvent.Type.MouseButtonRelease, end, none)
    dragged = panel.selection_view.lines["yaw"].value()
    assert dragged == pytest.approx(2.5, abs=0.02)
    assert selection.solution is None  # a cursor, no longer a solution
    assert selection.time == pytest.approx(np.interp(dragged, roll, curves.t), abs=1e-9)
    for name in PLOT_NAMES:
        assert panel.selection_view.lines[name].value() == pytest.approx(dragged)
    # Setting a cursor's value (the keyboard, a script) does the same.
    panel.selection_view.lines["lateral"].setValue(3.0)
    assert selection.time == pytest.approx(np.interp(3.0, roll, curves.t))
    assert panel.selection_view.lines["roll_rate"].value() == pytest.approx(3.0)


def test_x_axes_are_linked(panel):
    panel.plots["lateral"].setXRange(1.0, 2.0, padding=0.0)
    for name in PLOT_NAMES:
        x0, x1 = panel.plots[name].getPlotItem().vb.viewRange()[0]
        assert (x0, x1) == (pytest.approx(1.0), pytest.approx(2.0)), name
    assert panel.yaw_rate_view.viewRange()[0] == [pytest.approx(1.0), pytest.approx(2.0)]


def test_an_invalid_edit_keeps_the_last_result_marked_stale(qtbot, panel, document):
    before = _line(panel, "longitudinal", "por_min_x")[1].copy()
    assert panel.stale_mark.isHidden()
    with qtbot.waitSignal(document.problems_changed):
        document.edit(edit.set_field(document.case, "vehicle.drag_factor", 0.0), "μ")
    assert document.stale
    np.testing.assert_array_equal(_line(panel, "longitudinal", "por_min_x")[1], before)
    assert panel.stale_mark.isVisible()
    assert "stale" in panel.stale_mark.text()
    assert "stale" in panel.plots["lateral"].getPlotItem().titleLabel.text
    document.undo_stack.undo()
    qtbot.waitUntil(lambda: not document.stale)
    assert panel.stale_mark.isHidden()


def test_an_edit_that_changes_the_result_updates_the_plots(qtbot, panel, document):
    case = document.case
    old_solutions = [s.t for s in document.result.solutions]
    _edit(qtbot, document, edit.set_field(case, "rest.x", case.rest.x + 3.0), "x")
    result = document.result
    assert [s.t for s in result.solutions] != old_solutions
    _, y = _data(panel.curves["longitudinal"]["rest"])
    np.testing.assert_allclose(y, (case.rest.x + 3.0) / FOOT)
    sx, sy = panel.selection_view.stars["longitudinal"].getData()
    np.testing.assert_allclose(sx, [abs(s.roll_number) for s in result.solutions])
    np.testing.assert_allclose(sy, [s.rest_x / FOOT for s in result.solutions])
    cx, _ = panel.candidate_markers["longitudinal"].getData()
    np.testing.assert_allclose(cx, [abs(c.roll_number) for c in result.longitudinal_candidates])


def test_si_units_show_metres(qtbot, panel, document):
    _edit(qtbot, document, edit.set_field(document.case, "units", "si"), "units")
    for name in ("longitudinal", "lateral"):
        label = panel.plots[name].getPlotItem().getAxis("left").labelText
        assert "(m)" in label
        assert "(ft)" not in label
    np.testing.assert_allclose(_line(panel, "longitudinal", "vehicle_x")[1],
                               document.result.curves.vehicle_x)
    assert "(deg/s)" in panel.plots["roll_rate"].getPlotItem().getAxis("left").labelText


def test_hovering_reads_the_values_at_that_roll_number(qtbot, panel, document):
    curves = document.result.curves
    roll = np.abs(curves.roll_number)
    widget = panel.plots["longitudinal"]
    qtbot.mouseMove(widget.viewport(), _widget_pos(panel, "longitudinal", 2.0, 100.0))
    text = panel.selection_view.readout.text()
    shown = float(text.split("roll ", 1)[1].split()[0])
    assert shown == pytest.approx(2.0, abs=0.02)
    i = int(np.argmin(np.abs(roll - shown)))
    assert f"t {curves.t[i]:.3f} s" in text
    assert f"vehicle {curves.vehicle_x[i] / FOOT:.1f} ft" in text
    assert "POR μ_max" in text


def test_clicking_an_empty_place_puts_the_cursor_there(qtbot, panel, document, selection):
    widget = panel.plots["roll_rate"]
    pos = _widget_pos(panel, "roll_rate", 1.25, 0.0)
    qtbot.mouseMove(widget.viewport(), pos)
    qtbot.mouseClick(widget.viewport(), Qt.MouseButton.LeftButton, pos=pos)
    assert selection.solution is None
    assert panel.selection_view.roll_number() == pytest.approx(1.25, abs=0.02)
    assert panel.selection_view.lines["lateral"].value() == pytest.approx(
        panel.selection_view.roll_number())


# Ranges ---------------------------------------------------------------------------
def _ranges(panel):
    return {name: panel.plots[name].getPlotItem().vb.viewRange() for name in PLOT_NAMES}


def _shows(panel, name, key):
    """Whether every finite point of a curve lies inside its plot's view."""
    (x0, x1), (y0, y1) = panel.plots[name].getPlotItem().vb.viewRange()
    x, y = _line(panel, name, key)
    keep = np.isfinite(y)
    return bool(((x[keep] >= x0) & (x[keep] <= x1) & (y[keep] >= y0) & (y[keep] <= y1)).all())


def test_the_axes_stand_still_while_a_value_is_nudged(qtbot, panel, document):
    """A small edit moves the curves, not the axes: no plot's range changes."""
    before = _ranges(panel)
    case = document.case
    nudged = edit.set_template_values(case, [(5, "ds", case.templates[5].ds + 0.1 * FOOT)])
    _edit(qtbot, document, nudged)
    panel.grab()
    assert _ranges(panel) == before
    assert _shows(panel, "longitudinal", "vehicle_x")


def test_the_view_follows_data_that_leave_it(qtbot, panel, document):
    """Moving the point of rest 2,000 ft further re-fits the longitudinal plot to it."""
    case = document.case
    far = case.rest.x + 2000 * FOOT
    _edit(qtbot, document, edit.set_field(case, "rest.x", far))
    panel.grab()
    (_, _), (y0, y1) = panel.plots["longitudinal"].getPlotItem().vb.viewRange()
    assert y0 < far / FOOT < y1
    assert _shows(panel, "longitudinal", "por_max_x")
    # Back again: the data fill too little of the range, so it shrinks to them.
    _edit(qtbot, document, edit.set_field(document.case, "rest.x", case.rest.x))
    panel.grab()
    (_, _), (y0, y1) = panel.plots["longitudinal"].getPlotItem().vb.viewRange()
    assert y1 < 0.5 * far / FOOT
    assert _shows(panel, "longitudinal", "por_min_x")


def test_a_zoom_survives_edits_until_auto_range_is_asked_for(qtbot, panel, document):
    vb = panel.plots["longitudinal"].getPlotItem().vb
    vb.setYRange(100.0, 150.0, padding=0.0)  # what a wheel zoom does: auto-range off
    case = document.case
    _edit(qtbot, document, edit.set_field(case, "rest.x", case.rest.x + 200 * FOOT))
    panel.grab()
    assert vb.viewRange()[1] == pytest.approx([100.0, 150.0])
    vb.enableAutoRange()  # the "A" button
    panel.grab()
    assert vb.viewRange()[1][1] > (case.rest.x + 200 * FOOT) / FOOT


# What the lines draw ---------------------------------------------------------------
def test_thinned_keeps_every_gap_exactly():
    from otm.gui.lineset import thinned

    y = np.arange(100.0)
    y[10:20] = np.nan
    y[55] = np.nan
    keep = thinned(7, y, np.zeros(100))
    assert {9, 10, 19, 20, 54, 55, 56, 99} <= set(keep.tolist())  # both sides of each edge
    assert set(range(0, 100, 7)) <= set(keep.tolist())
    drawn = y[keep]
    # A break wherever the full curve breaks, and nowhere else.
    assert (np.isnan(drawn[:-1]) != np.isnan(drawn[1:])).sum() == 4
    assert {3, 4, 61} <= set(thinned(7, y, always=[3, 4, 61, 500]).tolist())


def test_thinned_lines_stay_within_a_pixel_and_keep_the_template_corners(qtbot, panel,
                                                                         document):
    """Drawn through about one sample a pixel, each line still passes within
    a pixel of every full-resolution sample: the corners at the templates
    (where the yaw rate, say, is piecewise linear) are kept."""
    result = document.result
    for name, lines in (("longitudinal", panel.lines["longitudinal"]),
                        ("yaw", panel.lines["yaw_rate"])):
        box = lines.getViewBox()
        (x0, x1), (y0, y1) = box.viewRange()
        px_x, px_y = (x1 - x0) / box.width(), (y1 - y0) / box.height()
        for index in range(len(lines._pens)):
            full_x, full_y = lines.data(index)
            x, y = lines.drawn(index)
            ok = np.isfinite(full_y)
            between = np.interp(full_x[ok], x[np.isfinite(y)], y[np.isfinite(y)])
            assert np.max(np.abs(between - full_y[ok])) < 1.5 * px_y, (name, index)
            assert len(x) < 2 * box.width() + 4 * len(result.templates)
        assert px_x > 0
    t = np.asarray(result.curves.t)
    x, _ = panel.lines["yaw_rate"].drawn(0)
    kept = set(np.searchsorted(np.abs(result.curves.roll_number), x).tolist())
    for row in result.templates[1:-1]:
        assert int(np.searchsorted(t, row.t)) in kept


def test_lines_draw_about_a_sample_a_pixel_and_more_when_zoomed(qtbot, panel, document):
    lines = panel.lines["longitudinal"]
    full_x, full_y = panel.line_data("longitudinal", "por_min_x")
    x, y = lines.drawn(2)  # the μ_min POR curve
    width = panel.plots["longitudinal"].getPlotItem().vb.width()
    assert len(x) < 3 * width < len(full_x)
    assert np.isnan(y).any()  # the gaps are drawn as gaps
    picked = np.searchsorted(full_x, x)
    np.testing.assert_allclose(full_y[picked], y, equal_nan=True)
    vb = panel.plots["longitudinal"].getPlotItem().vb
    vb.setXRange(1.8, 2.1, padding=0.0)  # zoom in on the first solution
    panel.grab()
    zx, _ = lines.drawn(2)
    inside = ((zx >= 1.8) & (zx <= 2.1)).sum()
    assert inside > ((x >= 1.8) & (x <= 2.1)).sum()


def test_finite_path_breaks_at_every_gap_like_pyqtgraphs_finite_lines():
    from otm.gui.pgutil import finite_path

    x = np.linspace(0.0, 1.0, 40)
    y = np.sin(6 * x)
    y[[0, 10, 11, 12, 25, 39]] = np.nan  # a gap at each end, a long one, a single one
    ours, theirs = finite_path(x, y), pg.arrayToQPath(x, y, connect="finite")
    drawn = [(ours.elementAt(i).x, ours.elementAt(i).y, ours.elementAt(i).isMoveTo())
             for i in range(ours.elementCount())]
    finite = np.isfinite(y)
    np.testing.assert_allclose([p[:2] for p in drawn], np.column_stack([x, y])[finite])
    assert [i for i, p in enumerate(drawn) if p[2]] == [0, 9, 21]  # a new stroke after each gap
    assert ours.boundingRect() == theirs.boundingRect()
    assert finite_path(x[:1], y[:1]).isEmpty()


def test_steady_axes_follow_a_resize_a_relink_and_the_grid(qtbot):
    from otm.gui.plot_items import steady_axes

    widget = pg.PlotWidget(axisItems=steady_axes("left", "bottom", "right"))
    qtbot.addWidget(widget)
    widget.resize(400, 300)
    widget.show()
    qtbot.waitExposed(widget)
    item = widget.getPlotItem()
    item.showGrid(x=True, y=True, alpha=0.2)

    def bounds_hold() -> bool:
        return all(item.getAxis(side).boundingRect() == pg.AxisItem.boundingRect(
            item.getAxis(side)) for side in ("left", "bottom", "right"))

    QApplication.processEvents()
    assert bounds_hold()
    before = item.getAxis("left").boundingRect()
    widget.resize(700, 500)
    QApplication.processEvents()
    assert item.getAxis("left").boundingRect() != before
    assert bounds_hold()
    other = pg.ViewBox()
    item.scene().addItem(other)
    item.getAxis("right").linkToView(other)
    other.setGeometry(item.vb.sceneBoundingRect())
    QApplication.processEvents()
    assert bounds_hold()
    item.showGrid(x=False, y=False)
    assert bounds_hold()


def test_each_solution_window_is_shaded_on_the_rest_plots(qtbot, panel, document):
    windows = [sorted((abs(s.window_start_roll_number), abs(s.window_end_roll_number)))
               for s in document.result.solutions]
    for name in ("longitudinal", "lateral"):
        bands = panel.overlays.window_bands[name]
        assert [list(b.getRegion()) for b in bands] == windows
        assert all(b in panel.plots[name].getPlotItem().items for b in bands)
    # A point of rest no ejection reaches: no solution, no window left behind.
    _edit(qtbot, document, edit.set_field(document.case, "rest.x",
                                          document.case.rest.x + 500 * FOOT))
    assert document.result.solutions == ()
    assert panel.overlays.window_bands["longitudinal"] == []


def test_a_band_paints_what_a_fixed_linear_region_paints_and_follows_the_view(qtbot):
    def plot_with(band):
        widget = pg.PlotWidget()
        qtbot.addWidget(widget)
        widget.resize(300, 200)
        widget.getPlotItem().addItem(band, ignoreBounds=True)
        widget.setRange(xRange=(0.0, 10.0), yRange=(-1.0, 1.0), padding=0.0)
        widget.show()
        qtbot.waitExposed(widget)
        return widget

    brush = pg.mkBrush(230, 159, 0, 45)
    band = Band(brush)
    band.setRegion((6.5, 2.25))  # either order
    assert band.getRegion() == (2.25, 6.5)
    region = pg.LinearRegionItem(values=(2.25, 6.5), movable=False, brush=brush,
                                 pen=pg.mkPen(None))
    for line in region.lines:
        line.setPen(pg.mkPen(None))
    ours, theirs = plot_with(band), plot_with(region)
    assert ours.grab().toImage() == theirs.grab().toImage()
    # The band spans the view's whole height after a pan, as the region does.
    for widget in (ours, theirs):
        widget.setRange(yRange=(5.0, 9.0), padding=0.0)
    assert ours.grab().toImage() == theirs.grab().toImage()
    rect = band.boundingRect()
    assert (rect.left(), rect.right()) == (2.25, 6.5)
    assert rect.top() == pytest.approx(5.0)
    assert rect.bottom() == pytest.approx(9.0)


# The project's words and menus -----------------------------------------------------
def test_a_star_says_which_solution_it_is_in_the_case_units(panel, document):
    stars = panel.selection_view.stars["longitudinal"]
    tip = stars.opts["tip"]
    x, y = _data(stars)
    text = tip(x=x[1], y=y[1], data=stars.data["data"][1])
    assert text.startswith("Solution 2\n")
    assert "ft" in text
    assert "data=" not in text


def test_each_plot_has_its_own_menu_and_no_auto_button(qtbot, panel, tmp_path):
    for name in PLOT_NAMES:
        menu = panel.menus[name]
        item = panel.plots[name].getPlotItem()
        assert not item.menuEnabled()
        assert item.autoBtn is None or not item.autoBtn.isVisible()
        texts = [a.text() for a in menu.menu.actions() if not a.isSeparator()]
        assert texts == ["&Copy Image", "Export &PNG…", "Export &SVG…",
                         "Export Curves as &CSV…", "&Reset View"]
    menu = panel.menus["longitudinal"]
    with qtbot.waitSignal(panel.plots["longitudinal"].customContextMenuRequested):
        QApplication.sendEvent(panel.plots["longitudinal"].viewport(), _context_event())
    menu.menu.hide()
    menu.copy_image()
    assert not QApplication.clipboard().image().isNull()
    for suffix in ("png", "svg", "csv"):
        menu.export(tmp_path / f"fig5.{suffix}")
    assert (tmp_path / "fig5.png").read_bytes()[:4] == b"\x89PNG"
    assert "<svg" in (tmp_path / "fig5.svg").read_text(encoding="utf-8")
    lines = (tmp_path / "fig5.csv").read_text(encoding="utf-8").splitlines()
    assert lines[0].split(",")[:3] == ["roll number (rolls)", "vehicle (ft)", "landing (ft)"]
    x, y = panel.line_data("longitudinal", "vehicle_x")
    assert len(lines) == 1 + len(x)
    assert float(lines[-1].split(",")[1]) == pytest.approx(y[-1], rel=1e-5)


def _context_event():
    from PySide6.QtGui import QContextMenuEvent

    return QContextMenuEvent(QContextMenuEvent.Reason.Mouse, QPoint(50, 50),
                             QPoint(50, 50), Qt.KeyboardModifier.NoModifier)


def test_reset_view_undoes_a_zoom(panel):
    vb = panel.plots["longitudinal"].getPlotItem().vb
    before = vb.viewRange()
    vb.setYRange(100.0, 150.0, padding=0.0)
    panel.menus["longitudinal"].actions["reset"].trigger()
    panel.grab()
    assert vb.viewRange()[1] == pytest.approx(before[1])


def test_ranges_follow_the_data_back_after_undo(qtbot, panel, document):
    vb = panel.plots["roll_rate"].getPlotItem().vb
    (x0, x1), _ = vb.viewRange()
    assert x1 < 4.45
    last = len(document.case.templates) - 1
    roll = document.case.templates[last].roll  # the paper's 4 rolls: to 4.5
    longer = edit.set_template_values(document.case, [(last, "roll", roll * 4.5 / 4.0)])
    _edit(qtbot, document, longer)
    panel.grab()
    assert vb.viewRange()[0][1] > 4.5
    with qtbot.waitSignal(document.result_changed, timeout=10000):
        document.undo_stack.undo()
    panel.grab()
    for name in PLOT_NAMES:
        assert panel.plots[name].getPlotItem().vb.viewRange()[0] == pytest.approx([x0, x1])


def test_the_legends_stand_on_whole_pixels(panel):
    # A legend is drawn from a device-coordinate cache that Qt reuses after a
    # move: on a fractional place its text's antialiasing would depend on where
    # the layout first put it, and two starts would not draw the same pixels.
    panel.resize(913, 657)  # a size whose layout falls between pixels
    panel.grab()
    for name, legend in panel.legends.items():
        pos = legend.scenePos()
        assert (pos.x(), pos.y()) == (round(pos.x()), round(pos.y())), name
