"""The plots' legend (otm.gui.legend): entries in rows of columns, sized by
what they hold, drawn with each item's own pen and marker."""

from __future__ import annotations

import pyqtgraph as pg
import pytest
from PySide6.QtCore import QPointF
from PySide6.QtGui import QColor, QImage, QPainter

from otm.gui.legend import SAMPLE_WIDTH, Legend, add_legend


@pytest.fixture
def plot(qtbot: object) -> pg.PlotWidget:
    widget = pg.PlotWidget()
    qtbot.addWidget(widget)  # type: ignore[attr-defined]
    widget.resize(500, 300)
    return widget


def curve(color: str) -> pg.PlotCurveItem:
    return pg.PlotCurveItem(pen=pg.mkPen(color, width=3))


def test_entries_fill_rows_of_columns_and_the_legend_takes_their_size() -> None:
    legend = Legend(columns=2, column_gap=10.0)
    names = ["vehicle", "landing", "POR μ_min", "POR μ_max", "actual POR"]
    for name in names:
        legend.addItem(curve("k"), name)
    assert [entry.text for _, entry in legend.items] == names
    widest = max(entry.width() for _, entry in legend.items)
    assert legend.cell_width() == pytest.approx(widest)
    assert legend.size().height() == pytest.approx(3 * legend.row_height)
    two_rows = legend.size()
    legend.setColumnCount(5)
    assert legend.size().height() == pytest.approx(legend.row_height)
    assert legend.size().width() > two_rows.width()
    legend.setColumnCount(1)
    assert legend.size().height() == pytest.approx(5 * legend.row_height)


def test_an_entry_is_found_renamed_and_removed_by_its_item() -> None:
    legend = Legend(columns=3)
    first, second = curve("r"), curve("b")
    legend.addItem(first, "short")
    legend.addItem(second, "other")
    narrow = legend.size().width()
    entry = legend.getLabel(first)
    assert entry is not None
    assert entry.text == "short"
    entry.setText("a much longer name than before")
    assert legend.size().width() > narrow
    legend.removeItem(first)
    assert legend.getLabel(first) is None
    assert [e.text for _, e in legend.items] == ["other"]
    legend.removeItem("other")  # by its name, as pyqtgraph's legend allows
    assert legend.items == []
    assert legend.size().width() == 0.0


def test_a_plot_lists_its_named_items_in_the_legend_in_its_lower_left_corner(
        plot: pg.PlotWidget, qtbot: object) -> None:
    legend = add_legend(plot.getPlotItem(), columns=2)
    plot.plot([0, 1, 2], [2, 1, 3], pen="r", name="path")
    plot.plot([0, 1], [1, 1], pen=None, symbol="o", name="points")
    assert [e.text for _, e in legend.items] == ["path", "points"]
    plot.show()
    qtbot.waitExposed(plot)  # type: ignore[attr-defined]
    view = plot.getPlotItem().vb.sceneBoundingRect()
    box = legend.sceneBoundingRect()
    assert view.contains(box)
    assert box.left() - view.left() == pytest.approx(6.0, abs=1.0)
    assert view.bottom() - box.bottom() == pytest.approx(6.0, abs=1.0)


def test_each_sample_is_drawn_in_its_items_pen_and_a_hidden_item_is_left_out() -> None:
    legend = Legend(columns=1)
    shown, hidden = curve("#ff0000"), curve("#0000ff")
    hidden.setVisible(False)
    legend.addItem(shown, "red line")
    legend.addItem(hidden, "blue line")
    size = legend.size().toSize()
    image = QImage(size, QImage.Format.Format_ARGB32)
    image.fill(QColor("white"))
    painter = QPainter(image)
    legend.paint(painter, None, None)  # type: ignore[arg-type]
    painter.end()

    def colours_in_row(row: int) -> set[tuple[int, int, int]]:
        top = int(row * legend.row_height)
        return {QColor(image.pixel(x, y)).getRgb()[:3]
                for x in range(int(SAMPLE_WIDTH)) for y in range(top, top + int(legend.row_height))}

    assert (255, 0, 0) in colours_in_row(0)
    assert (0, 0, 255) not in colours_in_row(1)


def test_an_anchored_legend_moves_to_the_corner_that_hides_no_data(
        plot: pg.PlotWidget, qtbot: object) -> None:
    from PySide6.QtWidgets import QApplication

    from otm.gui.legend import drawn_points

    item = plot.getPlotItem()
    legend = add_legend(item, columns=1)
    # A cloud of points filling the lower left quarter of the view, named in the legend.
    xs = [x / 4 for x in range(21) for _ in range(21)]
    ys = [y / 4 for _ in range(21) for y in range(21)]
    plot.plot(xs, ys, pen=None, symbol="o", name="survey points")
    item.vb.setRange(xRange=(0, 10), yRange=(0, 10), padding=0)
    plot.show()
    qtbot.waitExposed(plot)  # type: ignore[attr-defined]
    QApplication.processEvents()
    assert legend.corner == (0, 1)  # lower left, over the points

    legend.keep_clear(item.vb)
    QApplication.processEvents()
    assert legend.corner == (1, 1)  # lower right: the first corner with nothing under it
    box = legend.mapRectToItem(item.vb, legend.boundingRect())
    to_view = item.vb.childTransform()
    px, py = drawn_points(item.vb, exclude=legend)
    under = [(x, y) for x, y in zip(px, py, strict=True)
             if box.contains(to_view.map(QPointF(float(x), float(y))))]
    assert under == []

    legend.dragged = True  # put where the user wants it: left alone
    item.vb.setRange(xRange=(-10, 0), yRange=(0, 10), padding=0)
    QApplication.processEvents()
    legend.keep_clear(item.vb)
    assert legend.corner == (1, 1)
