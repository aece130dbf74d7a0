"""The window's layout at the screen sizes reconstructionists work at: the
point-of-rest plots get room for their data, the template table shows Σ,
Table 2 is as tall as its rows, legends stay out of the data, the
uncertainty block's texts are whole. Screenshots are saved for review."""

from __future__ import annotations

import pytest
from PySide6.QtCore import QSettings
from PySide6.QtWidgets import QApplication

from otm.gui.main_window import MainWindow
from otm.gui.plot_look import PLOT_NAMES
from otm.gui.uncertainty_inputs import INPUT_COLUMN, INPUTS

SIZES = [(1366, 768), (1920, 1080)]


@pytest.fixture(autouse=True)
def _fresh_settings(tmp_path, monkeypatch):
    QSettings.setDefaultFormat(QSettings.Format.IniFormat)
    QSettings.setPath(QSettings.Format.IniFormat, QSettings.Scope.UserScope, str(tmp_path))


def _window(qtbot, tmp_path, width, height) -> MainWindow:
    window = MainWindow(autosave_folder=tmp_path / "autosave")
    qtbot.addWidget(window)
    window.fit_to(width, height)
    window.show()
    for _ in range(4):
        QApplication.processEvents()
    return window


@pytest.mark.parametrize(("width", "height"), SIZES)
def test_the_layout_shares_the_room(qtbot, tmp_path, width, height):
    window = _window(qtbot, tmp_path, width, height)
    shots = tmp_path / "screenshots"
    shots.mkdir()
    assert window.grab().save(str(shots / f"window_{width}x{height}.png"))
    assert (shots / f"window_{width}x{height}.png").stat().st_size > 10_000

    assert window.width() == width
    assert window.height() == height
    plots = window.plots
    for name in PLOT_NAMES:
        view = plots.plots[name].getPlotItem().vb.sceneBoundingRect()
        legend = plots.legends[name].sceneBoundingRect()
        assert not view.intersects(legend), name  # the legend never hides data
        assert legend.bottom() <= plots.plots[name].height() + 1, name
    for name in ("longitudinal", "lateral"):
        height_px = plots.plots[name].getPlotItem().vb.sceneBoundingRect().height()
        assert height_px >= (150 if width < 1600 else 300), (name, height_px)

    # Every template row and Σ in view, without scrolling.
    view = window.templates.view
    model = window.templates.model
    sigma = view.visualRect(model.index(model.sum_row, 1))
    assert sigma.isValid()
    assert view.viewport().rect().contains(sigma)

    # Table 2: its rows and summary fit, without much empty room under them.
    table = window.solutions
    last = table.visualRect(table.model().index(table.model().rowCount() - 1, 0))
    assert table.viewport().rect().contains(last)
    assert window.solutions_dock.height() <= table.content_height() + 60

    # The trajectory sits under the templates with room for its views.
    assert window.trajectory_dock.height() >= 200
    assert window.trajectory_dock.x() == window.templates_dock.x()


@pytest.mark.parametrize(("width", "height"), SIZES)
def test_the_uncertainty_block_shows_its_texts_whole(qtbot, tmp_path, width, height):
    window = _window(qtbot, tmp_path, width, height)
    window.uncertainty_dock.raise_()
    QApplication.processEvents()
    shots = tmp_path / "screenshots"
    shots.mkdir()
    assert window.grab().save(str(shots / f"uncertainty_{width}x{height}.png"))
    table = window.uncertainty.table
    metrics = table.fontMetrics()
    longest = max(metrics.horizontalAdvance(s.label) for s in INPUTS)
    assert table.columnWidth(INPUT_COLUMN) >= longest + 30  # text, frame and arrow
    assert table.columnWidth(7) >= metrics.horizontalAdvance("each x, y") + 8


@pytest.mark.parametrize(("width", "height"), SIZES)
@pytest.mark.parametrize("change", ["drag factor", "x, y entry"])
def test_a_column_added_to_table_1_widens_the_left_column_to_show_it(qtbot, tmp_path, width,
                                                                    height, change):
    from otm.core.model.edit import set_field, set_template_values

    window = _window(qtbot, tmp_path, width, height)
    document, view = window.document, window.templates.view
    before = window.templates_dock.width()
    case = document.case
    document.edit(set_template_values(case, [(9, "drag_factor", 0.75)])
                  if change == "drag factor" else set_field(case, "path_input", "xy"), change)
    qtbot.waitUntil(lambda: window.templates_dock.width() > before)
    for _ in range(4):
        QApplication.processEvents()
    model = window.templates.model
    last = view.visualRect(model.index(model.sum_row, model.columnCount() - 1))
    assert view.viewport().rect().contains(last)  # the new column and Σ whole, no scrolling
    assert window.templates_dock.width() <= 0.45 * width + 1
    assert window.plots.plots["longitudinal"].getPlotItem().vb.sceneBoundingRect().height() \
        >= 150


@pytest.mark.parametrize(("width", "height"), SIZES)
def test_every_table_1_number_shows_whole_at_start_and_after_opening_a_case(qtbot, tmp_path,
                                                                           width, height,
                                                                           monkeypatch):
    """As in the program, the first result arrives after the table has been laid
    out (here always: no edit waits for its solve)."""
    from PySide6.QtCore import Qt

    import otm.gui.solver

    monkeypatch.setattr(otm.gui.solver, "DEFAULT_WAIT", 0.0)
    window = _window(qtbot, tmp_path, width, height)
    view, model = window.templates.view, window.templates.model
    qtbot.waitUntil(lambda: window.document.result is not None)
    for _ in range(4):
        QApplication.processEvents()

    def elided() -> list[str]:
        metrics = view.fontMetrics()
        cut = []
        for column in range(model.columnCount()):
            room = view.horizontalHeader().sectionSize(column) - 8  # margins and grid line
            for row in range(model.rowCount()):
                text = str(model.data(model.index(row, column), Qt.ItemDataRole.DisplayRole)
                           or "")
                if metrics.horizontalAdvance(text) > room:
                    cut.append(f"row {row}, column {column}: {text!r}")
        return cut

    assert window.document.result is not None
    assert elided() == []
    window.open_example()
    qtbot.waitUntil(lambda: window.document.result.case is window.document.case)
    for _ in range(4):
        QApplication.processEvents()
    assert elided() == []


@pytest.mark.parametrize(("width", "height"), SIZES)
def test_every_table_2_column_is_in_view(qtbot, tmp_path, width, height):
    """At 1366 px the longest symbols break over two lines so that the overrun
    and window columns are in view, with no sideways scrolling; at 1920 px
    they stay whole."""
    from PySide6.QtCore import Qt

    window = _window(qtbot, tmp_path, width, height)
    qtbot.waitUntil(lambda: window.document.result is not None)
    for _ in range(4):
        QApplication.processEvents()
    table = window.solutions
    model = table.model()
    header = table.horizontalHeader()
    right = max(header.sectionViewportPosition(c) + header.sectionSize(c)
                for c in range(model.columnCount()))
    assert right <= table.viewport().width()
    assert table.horizontalScrollBar().maximum() == 0
    headers = [model.headerData(c, Qt.Orientation.Horizontal) for c in range(model.columnCount())]
    assert ("air+\nslide\n(ft)" in headers) == (width < 1600), headers
    last = table.visualRect(model.index(model.rowCount() - 1, model.columnCount() - 1))
    assert table.viewport().rect().contains(last)  # both rows whole under the taller header
    window.solutions.grab().save(str(tmp_path / f"table2_{width}x{height}.png"))


@pytest.mark.parametrize(("screen", "maximised", "size"), [
    ((1366, 740), True, (1366, 740)),    # a 1366×768 laptop's room under its panel
    ((1280, 720), True, (1280, 720)),
    ((1920, 1040), False, (1728, 936)),  # nine tenths of a large screen
    ((2560, 1400), False, (1920, 1200)),
    ((800, 800), False, (1280, 720)),    # smaller than the layout is made for
])
def test_the_first_window_fills_a_small_screen(qtbot, tmp_path, monkeypatch, screen,
                                              maximised, size):
    from PySide6.QtCore import QRect, Qt

    window = MainWindow(autosave_folder=tmp_path / "autosave")
    qtbot.addWidget(window)

    class Screen:
        def availableGeometry(self) -> QRect:  # noqa: N802 (Qt's name)
            return QRect(0, 0, *screen)

    monkeypatch.setattr(window, "screen", Screen)
    window.resize_for_screen()
    assert bool(window.windowState() & Qt.WindowState.WindowMaximized) == maximised
    assert (window.width(), window.height()) == size
