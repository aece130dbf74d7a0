"""A plot's legend drawn by one item: a sample of each entry's line or marker
and its name, in rows of a set number of columns.

It shows what pyqtgraph's ``LegendItem`` shows, but each of that item's
entries is two graphics widgets, one of them a rich-text document laid out
on every change; the window has some thirty entries, and building them cost
the window's start about 40 ms. :class:`Legend` keeps the part of
``LegendItem``'s interface that PlotItem and the views use (``addItem``,
``removeItem``, ``getLabel``, ``items``, ``setColumnCount``, ``columnCount``),
so that a PlotItem whose ``legend`` it is lists its named items in it.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pyqtgraph as pg
from numpy.typing import NDArray
from pyqtgraph.graphicsItems.ScatterPlotItem import drawSymbol
from PySide6.QtCore import QPointF, QRectF, Qt
from PySide6.QtGui import QFont, QFontMetricsF, QPainter
from PySide6.QtWidgets import QGraphicsItem, QSizePolicy, QStyleOptionGraphicsItem, QWidget

FloatArray = NDArray[np.float64]

SAMPLE_WIDTH = 20.0
"""Width [px] of an entry's sample: a line across it, a marker at its middle."""

SAMPLE_GAP = 6.0
"""Room [px] between an entry's sample and its name."""

CORNERS = ((0, 1), (1, 1), (0, 0), (1, 0))
"""Where an anchored legend may sit, in order of preference: lower left, lower
right, upper left, upper right (x: 0 left, 1 right; y: 0 top, 1 bottom)."""


class LegendEntry:
    """One entry: the plot item it stands for and the text beside its sample."""

    def __init__(self, legend: Legend, item: Any, text: str) -> None:
        self.legend = legend
        self.item = item
        self.text = text

    def setText(self, text: str) -> None:  # noqa: N802 (LabelItem's name)
        """Show ``text`` instead (the legend lays itself out again)."""
        if text != self.text:
            self.text = text
            self.legend.lay_out()

    def width(self) -> float:
        """Width [px] of the sample and the text."""
        return SAMPLE_WIDTH + SAMPLE_GAP + self.legend.metrics.horizontalAdvance(self.text)


class Legend(pg.GraphicsWidgetAnchor, pg.GraphicsWidget):
    """Entries in rows of ``columns``, text of ``text_size`` points in ``text_color``.

    offset : with a parent item, the legend's corner's offset [px] from the
        parent's same corner (negative: from the right or bottom), as
        ``PlotItem.addLegend`` places it; it can then be dragged. None for a
        legend in a layout.
    pen, brush : its frame and background (None: none).
    row_gap : room [px] added between rows (negative: rows closer).
    column_gap : room [px] between columns.
    """

    def __init__(self, columns: int = 1, text_size: float = 8.0,
                 text_color: Any = (40, 40, 40), offset: tuple[float, float] | None = None,
                 pen: Any = None, brush: Any = None, row_gap: float = 0.0,
                 column_gap: float = 8.0, margin: float = 0.0) -> None:
        pg.GraphicsWidget.__init__(self)
        pg.GraphicsWidgetAnchor.__init__(self)
        self.setSizePolicy(QSizePolicy.Policy.Fixed, QSizePolicy.Policy.Fixed)
        self.items: list[tuple[Any, LegendEntry]] = []
        self.columnCount = max(1, columns)
        self.offset = offset
        self.text_font = QFont()
        self.text_font.setPointSizeF(text_size)
        self.metrics = QFontMetricsF(self.text_font)
        self.text_color = pg.mkColor(text_color)
        self.pen = pg.mkPen(pen) if pen is not None else None
        self.brush = pg.mkBrush(brush) if brush is not None else None
        self.row_height = max(self.metrics.height(), 12.0) + row_gap
        self.column_gap = column_gap
        self.margin = margin
        self.corner = (1 if offset[0] <= 0 else 0, 1 if offset[1] <= 0 else 0) \
            if offset is not None else (0, 1)
        self.dragged = False
        self._cells: list[tuple[QPointF, LegendEntry]] = []
        self.lay_out()

    def setGeometry(self, rect: QRectF) -> None:  # noqa: N802 (Qt's name)
        # On whole pixels: the legend is drawn from a device-coordinate cache,
        # which Qt reuses after a move; made at a fractional place, the text's
        # antialiasing would depend on where the layout first put the legend.
        # Placed by a layout, not anchored (``offset`` is not set yet while the
        # base class is built, which sets a geometry too).
        if getattr(self, "offset", None) is None:
            rect = QRectF(QPointF(round(rect.x()), round(rect.y())), rect.size())
        super().setGeometry(rect)

    # PlotItem's and LegendItem's interface ------------------------------------
    def addItem(self, item: Any, name: str) -> None:  # noqa: N802 (pyqtgraph's name)
        """List ``item`` (a curve, markers or line with ``opts``) as ``name``."""
        self.items.append((item, LegendEntry(self, item, name)))
        self.lay_out()

    def removeItem(self, item: Any) -> None:  # noqa: N802 (pyqtgraph's name)
        """Take ``item`` (or the entry named ``item``) off the legend."""
        for pair in self.items:
            if pair[0] is item or pair[1].text == item:
                self.items.remove(pair)
                self.lay_out()
                return

    def getLabel(self, item: Any) -> LegendEntry | None:  # noqa: N802 (pyqtgraph's name)
        """The entry of ``item``, or None where it is not listed."""
        return next((entry for listed, entry in self.items if listed is item), None)

    def clear(self) -> None:
        """No entries."""
        self.items = []
        self.lay_out()

    def setColumnCount(self, columns: int) -> None:  # noqa: N802 (pyqtgraph's name)
        """Lay the entries out in rows of ``columns``."""
        if max(1, columns) != self.columnCount:
            self.columnCount = max(1, columns)
            self.lay_out()

    def setParentItem(self, parent: QGraphicsItem) -> None:  # noqa: N802 (Qt's name)
        """Put the legend on ``parent``, anchored at ``offset`` from its corner."""
        super().setParentItem(parent)
        if self.offset is not None:
            self._anchor_at(self.corner)

    def _anchor_at(self, corner: tuple[int, int]) -> None:
        """Anchor the legend's ``corner`` (x: 0 left, 1 right; y: 0 top, 1 bottom)
        to the parent's same corner, ``offset`` in from it."""
        assert self.offset is not None
        gap_x, gap_y = abs(self.offset[0]), abs(self.offset[1])
        self.corner = corner
        self.anchor(itemPos=corner, parentPos=corner,
                    offset=(-gap_x if corner[0] else gap_x, -gap_y if corner[1] else gap_y))

    def keep_clear(self, view: pg.ViewBox) -> None:
        """Move an anchored legend to the corner of ``view`` where it hides the
        fewest of the drawn points (its own corner when that is as good), so
        that it stays off the data; not once the user has dragged it."""
        if self.offset is None or self.dragged or not self.items:
            return
        xs, ys = drawn_points(view, exclude=self)
        width, height = self.size().width(), self.size().height()
        room_x, room_y = view.width(), view.height()
        if xs.size == 0 or room_x <= width or room_y <= height:
            return
        to_view = view.childTransform()  # data → the view's own pixels
        px = to_view.m11() * xs + to_view.m21() * ys + to_view.m31()
        py = to_view.m12() * xs + to_view.m22() * ys + to_view.m32()
        gap_x, gap_y = abs(self.offset[0]), abs(self.offset[1])

        def hidden(corner: tuple[int, int]) -> int:
            left = room_x - width - gap_x if corner[0] else gap_x
            top = room_y - height - gap_y if corner[1] else gap_y
            inside = (px >= left) & (px <= left + width) & (py >= top) & (py <= top + height)
            return int(np.count_nonzero(inside))

        best = min(CORNERS, key=lambda c: (hidden(c), c != self.corner, CORNERS.index(c)))
        if best != self.corner:
            self._anchor_at(best)

    # Layout and painting ---------------------------------------------------------
    def cell_width(self) -> float:
        """Width [px] of the widest entry."""
        return max((entry.width() for _, entry in self.items), default=0.0)

    def lay_out(self) -> None:
        """Place the entries row by row, each column as wide as its widest
        entry, and take the size that holds them."""
        entries = [entry for _, entry in self.items]
        columns = min(self.columnCount, max(1, len(entries)))
        widths = [0.0] * columns
        for i, entry in enumerate(entries):
            widths[i % columns] = max(widths[i % columns], entry.width())
        lefts = [self.margin]
        for width in widths[:-1]:
            lefts.append(lefts[-1] + width + self.column_gap)
        self._cells = [(QPointF(lefts[i % columns], self.margin + (i // columns) * self.row_height),
                        entry) for i, entry in enumerate(entries)]
        rows = -(-len(entries) // columns)
        width = height = 0.0
        if entries:
            width = sum(widths) + self.column_gap * (columns - 1) + 2 * self.margin
            height = rows * self.row_height + 2 * self.margin
        for setter in (self.setMinimumSize, self.setMaximumSize, self.setPreferredSize):
            setter(width, height)
        self.resize(width, height)
        self.updateGeometry()
        self.update()

    def boundingRect(self) -> QRectF:  # noqa: N802 (Qt's name)
        return QRectF(0.0, 0.0, self.size().width(), self.size().height())

    def paint(self, painter: QPainter, option: QStyleOptionGraphicsItem,
              widget: QWidget | None = None) -> None:
        if not self._cells:
            return
        if self.pen is not None or self.brush is not None:
            painter.setPen(self.pen if self.pen is not None else Qt.PenStyle.NoPen)
            painter.setBrush(self.brush if self.brush is not None else Qt.BrushStyle.NoBrush)
            painter.drawRect(self.boundingRect())
        painter.setFont(self.text_font)
        ascent = self.metrics.ascent()
        text_top = (self.row_height - self.metrics.height()) / 2.0
        for at, entry in self._cells:
            middle = at.y() + self.row_height / 2.0
            painter.save()
            painter.translate(at.x(), middle)
            _draw_sample(painter, entry.item)
            painter.restore()
            painter.setPen(self.text_color)
            painter.drawText(QPointF(at.x() + SAMPLE_WIDTH + SAMPLE_GAP,
                                     at.y() + text_top + ascent), entry.text)

    # Dragging an anchored legend, as pyqtgraph's can be -------------------------------
    def hoverEvent(self, event: Any) -> None:  # noqa: N802 (pyqtgraph's name)
        if self.offset is not None:
            event.acceptDrags(Qt.MouseButton.LeftButton)

    def mouseDragEvent(self, event: Any) -> None:  # noqa: N802 (pyqtgraph's name)
        if self.offset is not None and event.button() == Qt.MouseButton.LeftButton:
            event.accept()
            self.dragged = True  # where the user puts it, it stays
            self.autoAnchor(self.pos() + (event.pos() - event.lastPos()))


def _draw_sample(painter: QPainter, item: Any) -> None:
    """``item``'s sample, as pyqtgraph's legend draws it, about the point
    (SAMPLE_WIDTH / 2, 0): its line across, its marker at the middle; a hidden
    item's sample is left out."""
    if not item.isVisible():
        return
    opts = item.opts
    if opts.get("antialias"):
        painter.setRenderHint(QPainter.RenderHint.Antialiasing)
    if not isinstance(item, pg.ScatterPlotItem):
        pen = pg.mkPen(opts.get("pen"))
        if pen.style() != Qt.PenStyle.NoPen:
            painter.setPen(pen)
            painter.drawLine(QPointF(0.0, 1.0), QPointF(SAMPLE_WIDTH, 1.0))
    symbol = opts.get("symbol")
    if symbol is not None:
        if isinstance(item, pg.PlotDataItem):
            opts = item.scatter.opts
        painter.translate(SAMPLE_WIDTH / 2.0, 0.0)
        drawSymbol(painter, symbol, opts["size"], pg.mkPen(opts["pen"]), pg.mkBrush(opts["brush"]))


def add_legend(plot: pg.PlotItem, columns: int) -> Legend:
    """A framed legend of ``columns`` in the lower left corner of ``plot``'s data,
    where the plot lists its named items (``PlotItem.addLegend``'s place)."""
    legend = Legend(columns=columns, text_size=7.0, offset=(6.0, -6.0), pen=(200, 200, 200),
                    brush=(255, 255, 255, 225), column_gap=10.0, margin=3.0)
    legend.setParentItem(plot.vb)
    plot.legend = legend
    return legend


def drawn_points(view: pg.ViewBox, exclude: object = None) -> tuple[FloatArray, FloatArray]:
    """The points [data units] of the visible items in ``view`` that have data
    (curves, markers, lines), with the midpoint of each pair of neighbours, so
    that a line's long segment counts as well as its ends."""
    xs: list[FloatArray] = []
    ys: list[FloatArray] = []
    for item in view.addedItems:
        if item is exclude or not item.isVisible() or not hasattr(item, "getData"):
            continue
        data = item.getData()
        if not isinstance(data, tuple) or len(data) != 2 or data[0] is None:
            continue
        x, y = (np.asarray(a, dtype=float).ravel() for a in data)
        if x.size != y.size or x.size == 0:
            continue
        xs += [x, (x[1:] + x[:-1]) / 2.0]
        ys += [y, (y[1:] + y[:-1]) / 2.0]
    if not xs:
        return np.zeros(0), np.zeros(0)
    x, y = np.concatenate(xs), np.concatenate(ys)
    keep = np.isfinite(x) & np.isfinite(y)
    return x[keep], y[keep]
