"""Several lines of one plot drawn by one graphics item.

A plot of the point-of-rest curves draws four lines of ~6,000 samples each.
As pyqtgraph items (one PlotDataItem per line) every edit costs four rounds
of pyqtgraph's data handling, downsampling and per-item bookkeeping in the
scene; drawn by one item, each line is one thinned QPainterPath: about one
sample per pixel of the visible range plus the samples where the curves'
slopes break (the templates) and either side of every gap (see
:func:`thinned`), rebuilt when the data, the range or the view's size change.
For the paper case's curves the thinned line stays within a pixel of the
full one.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pyqtgraph as pg
from numpy.typing import ArrayLike, NDArray
from PySide6.QtCore import QRectF
from PySide6.QtGui import QPainter, QPainterPath, QPen
from PySide6.QtWidgets import QStyleOptionGraphicsItem, QWidget

from .pgutil import finite_path, pixel_size, span

FloatArray = NDArray[np.float64]

POINTS_PER_PIXEL = 1.0
"""Samples drawn per pixel of the visible range, besides the kept ones (more
looks the same and paints slower)."""

MARGIN_PX = 3.0
"""Room [px] around the data for the pens' width, in the item's bounds."""


def thinned(stride: int, *curves: ArrayLike, always: ArrayLike = ()) -> NDArray[np.intp]:
    """Indices of every ``stride``-th sample of curves sampled together, plus
    the samples ``always`` (where the curves have corners, so that the thinned
    line keeps them), the last sample, and what keeps each curve's gaps
    exact: the samples on both sides of each edge between numbers and NaN (a
    line drawn with ``connect="finite"`` then breaks where the full curve
    breaks)."""
    first = np.asarray(curves[0])
    keep = np.zeros(first.size, dtype=bool)
    keep[::max(1, stride)] = True
    if first.size:
        keep[-1] = True
        corners = np.asarray(always, dtype=np.intp)
        keep[corners[(corners >= 0) & (corners < first.size)]] = True
    for curve in curves:
        gap = np.isnan(np.asarray(curve, dtype=float))
        edges = np.flatnonzero(gap[1:] != gap[:-1])
        keep[edges] = True
        keep[edges + 1] = True
    return np.flatnonzero(keep)


class LineSet(pg.GraphicsObject):
    """Lines over one x (one pen each), drawn as one item; NaN breaks a line.

    ``set_data(x, ys, corners)`` gives the full-resolution samples and the
    indices of samples every thinned line keeps; ``data(i)`` gives line
    ``i``'s back; ``drawn(i)`` the thinned samples its path draws.
    """

    def __init__(self, pens: Sequence[QPen]) -> None:
        super().__init__()
        self._pens = list(pens)
        self._x: FloatArray = np.zeros(0)
        self._ys: list[FloatArray] = [np.zeros(0) for _ in self._pens]
        self._keep: NDArray[np.intp] = np.zeros(0, dtype=np.intp)
        self._corners: NDArray[np.intp] = np.zeros(0, dtype=np.intp)
        self._paths: list[QPainterPath] = [QPainterPath() for _ in self._pens]
        self._span = QRectF()  # the finite data's extent, in data coordinates
        self._bounds = QRectF()
        self._stride = 0

    # Data --------------------------------------------------------------------
    def set_data(self, x: ArrayLike, ys: Sequence[ArrayLike], corners: ArrayLike = ()) -> None:
        """New samples: ``x`` and one array per pen, all of one length; the
        samples at ``corners`` (indices) are drawn at every zoom."""
        self._x = np.asarray(x, dtype=float)
        self._corners = np.asarray(corners, dtype=np.intp)
        self._ys = [np.asarray(y, dtype=float) for y in ys]
        xs, ys_span = span(self._x), span(*self._ys)
        self._span = QRectF(xs[0], ys_span[0], xs[1] - xs[0], ys_span[1] - ys_span[0]) \
            if xs is not None and ys_span is not None else QRectF()
        self._stride = 0
        self._rebuild()

    def data(self, index: int) -> tuple[FloatArray, FloatArray]:
        """Line ``index``'s full samples (x, y)."""
        return self._x, self._ys[index]

    def drawn(self, index: int) -> tuple[FloatArray, FloatArray]:
        """The samples line ``index``'s path goes through (x, y)."""
        return self._x[self._keep], self._ys[index][self._keep]

    # Thinning ----------------------------------------------------------------
    def _view(self) -> pg.ViewBox | None:
        view = self.getViewBox()  # the scene's view while the item is being added
        return view if isinstance(view, pg.ViewBox) else None

    def _wanted_stride(self) -> int:
        view = self._view()
        n = self._x.size
        if view is None or n < 2 or self._span.width() <= 0.0:
            return 1
        (x0, x1), _ = view.viewRange()
        shown = max(0.0, min(x1, self._span.right()) - max(x0, self._span.left()))
        visible = n * shown / self._span.width()
        pixels = max(1.0, float(view.width()))
        return max(1, int(visible / (POINTS_PER_PIXEL * pixels)))

    def _rebuild(self) -> None:
        stride = self._wanted_stride()
        if stride == self._stride:
            self._place()
            return
        self._stride = stride
        keep = self._keep = thinned(stride, *self._ys, always=self._corners) \
            if self._x.size else np.zeros(0, dtype=np.intp)
        x = self._x[keep]
        self._paths = [finite_path(x, y[keep]) for y in self._ys]
        self._place()
        self.update()

    def _place(self) -> None:
        """The bounds: the data with room for the pens, in data units."""
        px, py = pixel_size(self)
        dx, dy = MARGIN_PX * px, MARGIN_PX * py
        bounds = self._span.adjusted(-dx, -dy, dx, dy) if not self._span.isNull() else QRectF()
        if bounds != self._bounds:
            self.prepareGeometryChange()
            self._bounds = bounds

    def viewRangeChanged(self) -> None:  # noqa: N802 (pyqtgraph's hook)
        self._rebuild()

    def viewTransformChanged(self) -> None:  # noqa: N802 (pyqtgraph's hook)
        self._rebuild()

    # Painting ----------------------------------------------------------------
    def boundingRect(self) -> QRectF:  # noqa: N802 (Qt's name)
        return self._bounds

    def paint(self, painter: QPainter, option: QStyleOptionGraphicsItem,
              widget: QWidget | None = None) -> None:
        painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
        for pen, path in zip(self._pens, self._paths, strict=True):
            painter.setPen(pen)
            painter.drawPath(path)
