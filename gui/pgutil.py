"""Helpers for the pyqtgraph views: ranges that stand still, data set only
when it changed, cached furniture, and the cheap bounds and paths the lean
items of :mod:`otm.gui.plot_items` and :mod:`otm.gui.lineset` are built on."""

from __future__ import annotations

import itertools
import math
from typing import Final

import numpy as np
import pyqtgraph as pg
from numpy.typing import ArrayLike, NDArray
from PySide6.QtCore import QRectF
from PySide6.QtGui import QPainterPath
from PySide6.QtWidgets import QGraphicsItem

Span = tuple[float, float]
FloatArray = NDArray[np.float64]


def settle(*views: pg.PlotWidget | pg.ViewBox) -> None:
    """Bring each view's auto-range and transform up to date now.

    pyqtgraph defers both to the start of the next paint; when the range
    changes there, the view paints a second time. Settling right after new
    data does the same work once and saves the second paint.
    """
    for view in views:
        box = view.getViewBox() if isinstance(view, pg.PlotWidget) else view
        box.prepareForPaint()


def bounds_never_count(item: pg.GraphicsObject) -> None:
    """Stop ``item``, added to its view with ``ignoreBounds``, telling the view
    that its bounds moved.

    pyqtgraph's items tell their view whenever they move (a cursor line, a
    label put at a new place), and the view then works its auto-range out
    again before the next paint, although an item added with ``ignoreBounds``
    never counts in it: every edit that moved the cursors did so in every plot.
    """
    item.informViewBoundsChanged = _nothing


def _nothing() -> None:
    return None


def span(*values: ArrayLike) -> Span | None:
    """Smallest and largest finite value over all of ``values`` (None if there is none)."""
    lo, hi = math.inf, -math.inf
    for v in values:
        a = np.asarray(v, dtype=float).ravel()
        if a.size == 0:
            continue
        # fmin/fmax skip NaN without nanmin's copy; NaN only if all are NaN.
        a_lo, a_hi = float(np.fmin.reduce(a)), float(np.fmax.reduce(a))
        if math.isfinite(a_lo):
            lo = min(lo, a_lo)
        if math.isfinite(a_hi):
            hi = max(hi, a_hi)
    return (lo, hi) if lo <= hi else None


def pixel_size(item: pg.GraphicsItem) -> Span:
    """How much one device pixel is in ``item``'s x and y units ((0, 0) when
    the item is not on screen).

    pyqtgraph's ``pixelVectors`` gives the same for an unrotated view, at
    several times the cost; the scene asks each item for its bounds on every
    paint, and the bounds need this.
    """
    view = item.getViewWidget()
    if view is None:
        return 0.0, 0.0
    t = item.deviceTransform(view.viewportTransform())
    sx, sy = math.hypot(t.m11(), t.m12()), math.hypot(t.m21(), t.m22())
    if sx == 0.0 or sy == 0.0:
        return 0.0, 0.0
    return 1.0 / sx, 1.0 / sy


def padded_rect(x: ArrayLike, y: ArrayLike, item: pg.GraphicsItem, pad_px: float) -> QRectF:
    """The finite extent of (x, y) with ``pad_px`` pixels of room all round."""
    xs, ys = span(x), span(y)
    if xs is None or ys is None:
        return QRectF()
    px, py = pixel_size(item)
    dx, dy = pad_px * px, pad_px * py
    return QRectF(xs[0] - dx, ys[0] - dy, xs[1] - xs[0] + 2 * dx, ys[1] - ys[0] + 2 * dy)


def finite_path(x: FloatArray, y: FloatArray) -> QPainterPath:
    """The line through (x, y), broken wherever y is NaN: one subpath per run
    of numbers (what pyqtgraph's ``connect="finite"`` draws, built from a
    polygon per run rather than pyqtgraph's byte stream, in two thirds of
    the time)."""
    path = QPainterPath()
    if y.size < 2:
        return path
    ok = np.isfinite(y) & np.isfinite(x)
    edges = (np.flatnonzero(ok[1:] != ok[:-1]) + 1).tolist()
    for lo, hi in itertools.pairwise([0, *edges, y.size]):
        if ok[lo] and hi - lo > 1:
            path.addPath(pg.arrayToQPath(x[lo:hi], y[lo:hi], connect="all", finiteCheck=False))
    return path


class RangeFrame:
    """An invisible item that alone decides its view's auto-range.

    The drawn items are added with ``ignoreBounds=True``, so new data does not
    make pyqtgraph measure every curve again before each paint; the owner
    gives :meth:`fit` the span of what it drew. The frame is a function of
    that span alone (:meth:`frame_of`): the span with a little room, its ends
    rounded out to a step of a tenth of its order of magnitude. So while a
    value is edited the axes mostly stand still (their ticks are not laid out
    again), and whenever the data change — an undo included — the view is
    the one those data always get. Zoom and pan work as for any item; the
    plots' "Reset view" returns to the frame.
    """

    SLACK: Final = 0.02
    """The frame leaves at least this share of the data's span free on each side."""

    def __init__(self, box: pg.ViewBox) -> None:
        # A curve with no pen draws nothing but has bounds (a PlotDataItem without
        # pen and symbol would have none).
        self.item = pg.PlotCurveItem(pen=pg.mkPen(None))
        # Nothing to paint: the scene then neither paints it nor asks its bounds.
        self.item.setFlag(QGraphicsItem.GraphicsItemFlag.ItemHasNoContents, True)
        box.addItem(self.item)
        self.x: Span | None = None
        self.y: Span | None = None

    @classmethod
    def frame_of(cls, data: Span | None) -> Span | None:
        """The frame shown for data spanning ``data``: the span, widened by
        :attr:`SLACK` each side, its ends rounded out to a multiple of a tenth
        of the width's power of ten (a span of 0–4 rolls shows −0.1–4.1)."""
        if data is None:
            return None
        lo, hi = data
        width = hi - lo
        if width <= 0.0:
            width = max(abs(lo) * 0.1, 1.0)
            lo, hi = lo - width / 2, hi + width / 2
        step = 10.0 ** math.floor(math.log10(width)) / 10.0
        return (math.floor((lo - cls.SLACK * width) / step) * step,
                math.ceil((hi + cls.SLACK * width) / step) * step)

    def fit(self, x: Span | None, y: Span | None) -> None:
        """Make sure the view's auto-range shows ``x`` and ``y`` (spans of the data)."""
        new_x = self.frame_of(x) if x is not None else self.x
        new_y = self.frame_of(y) if y is not None else self.y
        if (new_x, new_y) == (self.x, self.y) or new_x is None or new_y is None:
            return
        self.x, self.y = new_x, new_y
        self.item.setData(list(new_x), list(new_y))


def set_data(item: pg.PlotDataItem, x: ArrayLike, y: ArrayLike, **options: object) -> bool:
    """``item.setData(x, y, **options)`` unless it already shows exactly these.

    Every setData costs pyqtgraph a pass over the data and a repaint of the
    item, whether or not anything changed; an edit leaves many items as they
    were (the point of rest, the outline at trip). True if the data were set.
    """
    xs, ys = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    last = getattr(item, "_otm_shown", None)
    if last is not None and last[2] == options and np.array_equal(last[0], xs, equal_nan=True) \
            and np.array_equal(last[1], ys, equal_nan=True):
        return False
    item.setData(xs, ys, **options)
    item._otm_shown = (xs, ys, options)
    return True


def cache_static(*items: QGraphicsItem) -> None:
    """Paint each item (and its children) from a pixmap until it changes.

    Legends, titles and axes are the same from one edit to the next (the
    ranges stand still, see :class:`RangeFrame`), but a new curve repaints the
    whole view; drawn from a cache, their text is not laid out and drawn again.
    """
    stack = list(items)
    while stack:
        item = stack.pop()
        item.setCacheMode(QGraphicsItem.CacheMode.DeviceCoordinateCache)
        stack.extend(item.childItems())


def cache_plot_furniture(plot: pg.PlotItem) -> None:
    """:func:`cache_static` for a plot's title, axes and legend."""
    parts: list[QGraphicsItem] = [plot.titleLabel]
    parts += [plot.getAxis(name) for name in ("left", "bottom", "right", "top")
              if plot.getAxis(name).isVisible()]
    if plot.legend is not None:
        parts.append(plot.legend)
    cache_static(*parts)
