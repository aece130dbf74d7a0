"""Lean pyqtgraph items for views that are redrawn on every edit.

pyqtgraph's general items pay, on every ``setData`` and every paint, for
options these views never use, and the scene asks each item for its bounds
several times a paint. These draw the same things at a fraction of the cost:
markers (:class:`Markers`), lines (:class:`Polyline`), texts at points
(:class:`PointLabels`), vertical bands (:class:`Band`) and axes that keep
their bounds (:class:`SteadyAxis`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Final, cast

import numpy as np
import pyqtgraph as pg
from numpy.typing import ArrayLike
from PySide6.QtCore import QRectF, Qt
from PySide6.QtGui import (
    QBrush,
    QColor,
    QFont,
    QFontMetricsF,
    QPainter,
    QPainterPath,
    QPen,
    QStaticText,
)
from PySide6.QtWidgets import QStyleOptionGraphicsItem, QWidget

from .pgutil import FloatArray, finite_path, padded_rect


class Polyline(pg.GraphicsObject):
    """A line through points, broken where a coordinate is NaN, in one pen.

    What a PlotCurveItem draws for the trajectory views' few short lines, at
    a fraction of its cost per ``setData`` and per paint (it has none of the
    curve's fill, shadow, step, log or downsampling options). Shown in a
    legend like a curve (``opts`` holds what the legend's sample reads).
    """

    def __init__(self, pen: QPen, name: str | None = None, antialias: bool = False) -> None:
        super().__init__()
        self.opts: dict[str, object] = {"pen": pen, "antialias": antialias, "name": name}
        self._pen = pen
        self._x: FloatArray = np.zeros(0)
        self._y: FloatArray = np.zeros(0)
        self._path = QPainterPath()
        self._rect: QRectF | None = None

    def name(self) -> str | None:
        """The legend's name for the line."""
        return cast("str | None", self.opts["name"])

    def getData(self) -> tuple[FloatArray, FloatArray]:  # noqa: N802 (pyqtgraph's name)
        """The points (x, y)."""
        return self._x, self._y

    def setData(self, x: ArrayLike, y: ArrayLike, **_options: object) -> None:  # noqa: N802
        """Draw the line through (x, y) (``connect`` and the like are accepted and
        ignored: a NaN always breaks the line)."""
        self._x, self._y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
        self._path = finite_path(self._x, self._y)
        self.prepareGeometryChange()
        self._rect = None
        self.update()

    def viewTransformChanged(self) -> None:  # noqa: N802 (pyqtgraph's hook)
        self.prepareGeometryChange()  # the pen's width in data units changed
        self._rect = None

    def boundingRect(self) -> QRectF:  # noqa: N802 (Qt's name)
        if self._rect is None:
            self._rect = padded_rect(self._x, self._y, self, self._pen.widthF() + 1.0) \
                if self._x.size else QRectF()
        return self._rect

    def paint(self, p: QPainter, option: QStyleOptionGraphicsItem,
              widget: QWidget | None = None) -> None:
        p.setRenderHint(QPainter.RenderHint.Antialiasing, bool(self.opts["antialias"]))
        p.setPen(self._pen)
        p.drawPath(self._path)


class Band(pg.GraphicsObject):
    """A fixed vertical band over the whole height of its view, from x = lo to hi.

    What a LinearRegionItem that cannot be moved and has no pens draws, without
    its two InfiniteLines: those are moved, bounded and painted on every
    ``setRegion``, which an edit does to each solution's window.
    """

    def __init__(self, brush: QBrush) -> None:
        super().__init__()
        self._brush = brush
        self._no_pen = QPen(Qt.PenStyle.NoPen)
        self._region = (0.0, 0.0)
        self._rect: QRectF | None = None

    def getRegion(self) -> tuple[float, float]:  # noqa: N802 (LinearRegionItem's name)
        """The band's ends (lo, hi) [x units], lo ≤ hi."""
        return self._region

    def setRegion(self, region: Sequence[float]) -> None:  # noqa: N802
        """Span the band from one x to the other (in either order)."""
        lo, hi = sorted((float(region[0]), float(region[1])))
        if (lo, hi) == self._region:
            return
        self.prepareGeometryChange()
        self._region = (lo, hi)
        self._rect = None
        self.update()

    def brush(self) -> QBrush:
        """The band's fill."""
        return self._brush

    def setBrush(self, brush: QBrush) -> None:  # noqa: N802 (LinearRegionItem's name)
        """Fill the band with ``brush``."""
        self._brush = brush
        self.update()

    def viewTransformChanged(self) -> None:  # noqa: N802 (pyqtgraph's hook)
        super().viewTransformChanged()  # forgets the view's rectangle
        self.prepareGeometryChange()  # the band spans the view's height, which moved
        self._rect = None

    def boundingRect(self) -> QRectF:  # noqa: N802 (Qt's name)
        if self._rect is None:
            view = self.viewRect()
            if view is None:
                return QRectF()
            lo, hi = self._region
            self._rect = QRectF(lo, view.top(), hi - lo, view.height()).normalized()
        return self._rect

    def paint(self, p: QPainter, option: QStyleOptionGraphicsItem,
              widget: QWidget | None = None) -> None:
        p.setBrush(self._brush)
        p.setPen(self._no_pen)
        p.drawRect(self.boundingRect())


class SteadyAxis(pg.AxisItem):
    """An AxisItem that works its bounds out again only when it, its view or
    its style change.

    With a grid, an axis's bounds take in its whole view, and pyqtgraph maps
    the view's rectangle into the axis on every call; the scene asks each
    axis several times a paint.
    """

    def __init__(self, orientation: str, **options: object) -> None:
        self._rect: QRectF | None = None
        self._label_html: str | None = None
        super().__init__(orientation, **options)
        self.geometryChanged.connect(self._forget)

    def _updateLabel(self) -> None:  # noqa: N802 (pyqtgraph's name)
        # pyqtgraph sets the label's text again on every new range (for an SI
        # prefix) and every new pen; laying the same text out again costs a
        # tenth of a millisecond each time, some 250 times while a window is built.
        html = self.labelString()
        if html != self._label_html:
            self._label_html = html
            self.label.setHtml(html)
        self._adjustSize()
        self.picture = None
        self.update()

    def _forget(self) -> None:
        self._rect = None

    def boundingRect(self) -> QRectF:  # noqa: N802 (Qt's name)
        if self._rect is None:
            self._rect = super().boundingRect()
        return QRectF(self._rect)

    def setGrid(self, grid: float | bool) -> None:  # noqa: N802 (pyqtgraph's name)
        self._rect = None
        super().setGrid(grid)

    def setStyle(self, **kwargs: object) -> None:  # noqa: N802 (pyqtgraph's name)
        self._rect = None
        super().setStyle(**kwargs)

    def _linkToView_internal(self, view: pg.ViewBox) -> None:  # noqa: N802 (pyqtgraph's name)
        super()._linkToView_internal(view)
        view.geometryChanged.connect(self._forget)
        self._rect = None

    def unlinkFromView(self) -> None:  # noqa: N802 (pyqtgraph's name)
        view = self.linkedView()
        if view is not None:
            view.geometryChanged.disconnect(self._forget)
        self._rect = None
        super().unlinkFromView()


def steady_axes(*sides: str) -> dict[str, SteadyAxis]:
    """``axisItems`` for a PlotWidget: a :class:`SteadyAxis` on each of ``sides``
    (default left and bottom; a PlotItem shows every axis it is given)."""
    return {side: SteadyAxis(side) for side in sides or ("left", "bottom")}


class Markers(pg.ScatterPlotItem):
    """A ScatterPlotItem with the cheap paths an edit needs.

    * Bounds are worked out once per change, and cheaply: the scene asks
      every item for them several times a paint, and pyqtgraph starts a new
      ``bounds`` list whenever the data or the pixel size change, so the
      rectangle is kept for as long as that list is the same one.
    * ``setData(x, y)`` with as many points as before, none styled on its own,
      moves the points: their symbols stay in the atlas, and pyqtgraph's pass
      that rebuilds every point's record and looks its symbol up is skipped.
    * On screen, the symbols are drawn from the atlas straight away: the
      markers are few, so working out which are in view (pyqtgraph's pixel
      vectors) costs more than handing Qt the few outside it to clip. Where
      they go on the device is kept until the points or the view change.
    """

    _rect = QRectF()
    _rect_for: object = None

    def boundingRect(self) -> QRectF:  # noqa: N802 (Qt's name)
        if self._rect_for is not self.bounds:
            data = self.data
            if not self.opts["pxMode"]:
                self._rect = super().boundingRect()
            else:  # symbols sized in pixels: the padding is all in pixels
                self._rect = padded_rect(data["x"], data["y"], self, self.pixelPadding()) \
                    if data.size else QRectF()
            self._rect_for = self.bounds
        return self._rect

    def setData(self, *args: object, **kargs: object) -> None:  # noqa: N802 (pyqtgraph's name)
        if len(args) == 2 and not kargs and self._move(args[0], args[1]):
            return
        super().setData(*args, **kargs)

    def _move(self, x: object, y: object) -> bool:
        """``setData(x, y)`` for the same points, none styled on its own, at new
        places (False: not such points)."""
        data = self.data
        if np.any(data["size"] != -1) or any(v is not None for v in data["pen"]) \
                or any(v is not None for v in data["brush"]) \
                or any(v is not None for v in data["symbol"]):
            return False  # setData(x, y) would give them the item's style
        return self.move_to(x, y)

    def move_to(self, x: object, y: object) -> bool:
        """Put the points at new places, each keeping its look and data
        (False, and nothing done, if they are not as many as before)."""
        xs, ys = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
        data = self.data
        if xs.shape != ys.shape or xs.shape != data.shape or xs.ndim != 1 or not xs.size \
                or np.any(data["sourceRect"]["w"] == 0):
            return False
        data["item"][...] = None  # pyqtgraph's SpotItems hold old records
        data["x"], data["y"] = xs, ys
        self.prepareGeometryChange()
        self.informViewBoundsChanged()
        self.bounds = [None, None]
        self.invalidate()
        self.sigPlotChanged.emit(self)
        return True

    def informViewBoundsChanged(self) -> None:  # noqa: N802 (pyqtgraph's name)
        # Only markers whose bounds count in the view's auto-range (added without
        # ignoreBounds) tell it: otherwise the view would work its range out again
        # before the next paint for nothing.
        view = self.getViewBox()
        if view is not None and self in getattr(view, "addedItems", ()):
            super().informViewBoundsChanged()

    def invalidate(self) -> None:
        # pyqtgraph calls this whenever the points or their symbols change.
        self._fragments_for = None
        super().invalidate()

    _fragments_for: tuple[float, ...] | None = None
    _fragments_args: tuple[object, int] = (None, 0)

    def paint(self, p: QPainter, option: QStyleOptionGraphicsItem,
              widget: QWidget | None = None) -> None:
        atlas = self.fragmentAtlas
        dpr = atlas.devicePixelRatio()
        if self._exportOpts is not False or not (self.opts["pxMode"] and self.opts["useCache"]) \
                or self.opts.get("compositionMode") is not None or not self.data.size \
                or (widget is not None and widget.devicePixelRatioF() != dpr):
            super().paint(p, option, widget)  # export, or the atlas must be drawn again
            return
        t = p.transform()
        key = (t.m11(), t.m12(), t.m21(), t.m22(), t.dx(), t.dy(), dpr)
        if key != self._fragments_for:  # new points, or the view moved
            self._fragments_args = self._fragments(key)
            self._fragments_for = key
        if self._fragments_args[1]:
            p.resetTransform()
            # (pointer, count, pixmap): the overload pyqtgraph uses, missing from the stubs
            p.drawPixmapFragments(*self._fragments_args, atlas.pixmap)  # type: ignore[arg-type]

    def _fragments(self, key: tuple[float, ...]) -> tuple[object, int]:
        """Where each shown point's symbol goes on the device, and which part of
        the atlas it is, as ``drawPixmapFragments`` takes them."""
        m11, m12, m21, m22, dx, dy, dpr = key
        data = self.data
        x = m11 * data["x"] + m21 * data["y"] + dx
        y = m12 * data["x"] + m22 * data["y"] + dy
        shown = data["visible"] & np.isfinite(x) & np.isfinite(y) \
            & (np.abs(x) < 2.0**30) & (np.abs(y) < 2.0**30)  # Qt crashes on huge coordinates
        count = int(np.count_nonzero(shown))
        self._pixmapFragments.resize(count)
        if count:
            frags = self._pixmapFragments.ndarray()
            frags[:, 0] = x[shown]
            frags[:, 1] = y[shown]
            rects = data["sourceRect"][shown]  # a packed copy of the records
            frags[:, 2:6] = np.frombuffer(rects, dtype=int).reshape((-1, 4))
            frags[:, 6:10] = [1 / dpr, 1 / dpr, 0.0, 1.0]
        return self._pixmapFragments.drawargs()[0], count


class PointLabels(pg.GraphicsObject):
    """Short texts, each centred just above a data point, drawn by one item.

    The template numbers of the top view: as one TextItem each, every edit
    moved 17 items, and every paint asked each for its bounds and laid its
    text out; here one item draws pre-laid-out texts at the points' pixels.
    Texts that would overlap are thinned out (:func:`apart`): the first and
    the last always stand, the others where they have room at this zoom.
    """

    GAP_PX: Final = 4.0
    """Room [px] between a point and the bottom of its text."""

    def __init__(self, colour: tuple[int, int, int]) -> None:
        super().__init__()
        self._pen = QPen(QColor(*colour))
        self._texts: list[str] = []
        self._static: list[QStaticText] = []
        self._x: np.ndarray = np.zeros(0)
        self._y: np.ndarray = np.zeros(0)
        self._rect: QRectF | None = None

    def texts(self) -> list[str]:
        """The texts shown, in the order given."""
        return list(self._texts)

    def positions(self) -> tuple[np.ndarray, np.ndarray]:
        """Where the texts stand (x, y), in data units."""
        return self._x, self._y

    def set_labels(self, texts: list[str], x: ArrayLike, y: ArrayLike) -> None:
        """Show ``texts[i]`` above (``x[i]``, ``y[i]``)."""
        xs, ys = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
        if texts == self._texts and np.array_equal(xs, self._x) and np.array_equal(ys, self._y):
            return
        if texts != self._texts:
            self._static = [QStaticText(t) for t in texts]
            for s in self._static:
                s.setTextFormat(Qt.TextFormat.PlainText)
            self._texts = list(texts)
        self.prepareGeometryChange()
        self._x, self._y, self._rect = xs, ys, None
        self.update()

    def viewTransformChanged(self) -> None:  # noqa: N802 (pyqtgraph's hook)
        self.prepareGeometryChange()  # the texts' size in data units changed
        self._rect = None

    def boundingRect(self) -> QRectF:  # noqa: N802 (Qt's name)
        if self._rect is None:
            metrics = QFontMetricsF(QFont())
            wide = max((metrics.horizontalAdvance(t) for t in self._texts), default=0.0)
            self._rect = padded_rect(self._x, self._y, self,
                                 max(wide / 2, metrics.height() + self.GAP_PX) + 2)
        return self._rect

    def paint(self, p: QPainter, option: QStyleOptionGraphicsItem,
              widget: QWidget | None = None) -> None:
        if not self._texts:
            return
        t = p.transform()
        x = t.m11() * self._x + t.m21() * self._y + t.dx()
        y = t.m12() * self._x + t.m22() * self._y + t.dy()
        # A text over a point near the top of the view is drawn lower, inside it.
        top = -math.inf
        view = self.getViewBox()
        if isinstance(view, pg.ViewBox) and t.m12() == 0.0:
            _, (y0, y1) = view.viewRange()
            top = min(t.m22() * y0, t.m22() * y1) + t.dy()
        p.resetTransform()
        p.setPen(self._pen)
        p.setFont(QFont())
        rects = [QRectF(px - text.size().width() / 2,
                        max(py - text.size().height() - self.GAP_PX, top),
                        text.size().width(), text.size().height())
                 if math.isfinite(px) and math.isfinite(py) else None
                 for text, px, py in zip(self._static, x.tolist(), y.tolist(), strict=True)]
        self._drawn = apart(rects)
        self.drawn_rects = [QRectF(rects[i]) for i in self._drawn]  # type: ignore[arg-type]
        for i in self._drawn:
            p.drawStaticText(rects[i].topLeft(), self._static[i])  # type: ignore[union-attr]

    def drawn(self) -> list[str]:
        """The texts the last paint drew (those that had room)."""
        return [self._texts[i] for i in getattr(self, "_drawn", []) if i < len(self._texts)]


def apart(rects: list[QRectF | None], gap: float = 3.0) -> list[int]:
    """Which of the texts' rectangles [px] to draw so that none overlaps
    another (with ``gap`` px between): the first and the last, then each
    other in order where it has room. None is a text with no place."""
    order = [i for i in (0, len(rects) - 1) if 0 <= i < len(rects)]
    order = list(dict.fromkeys(order)) + list(range(1, len(rects) - 1))
    placed: list[QRectF] = []
    kept: list[int] = []
    for i in order:
        rect = rects[i]
        if rect is None:
            continue
        grown = rect.adjusted(-gap, -gap / 2, gap, gap / 2)
        if any(grown.intersects(other) for other in placed):
            continue
        placed.append(rect)
        kept.append(i)
    return sorted(kept)
