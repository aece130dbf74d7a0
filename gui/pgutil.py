"""Small helpers for the pyqtgraph views."""

from __future__ import annotations

import pyqtgraph as pg


def settle(*views: pg.PlotWidget | pg.ViewBox) -> None:
    """Bring each view's auto-range and transform up to date now.

    pyqtgraph defers both to the start of the next paint; when the range
    changes there, the view paints a second time. Settling right after new
    data does the same work once and saves the second paint.
    """
    for view in views:
        box = view.getViewBox() if isinstance(view, pg.PlotWidget) else view
        box.prepareForPaint()
