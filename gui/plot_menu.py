"""The context menu of a plot: copy its image, export it as PNG or SVG
(pyqtgraph's exporters), export its curves as CSV, reset its view.

It replaces pyqtgraph's generic menu, and the plot's bare "A" button, with
the project's own words. Right-click, the Menu key or Shift+F10 opens it.
"""

from __future__ import annotations

import csv
import os
import tempfile
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np
import pyqtgraph as pg
from numpy.typing import NDArray
from PySide6.QtCore import QPoint, Qt
from PySide6.QtGui import QAction, QKeySequence, QPainter, QShortcut
from PySide6.QtWidgets import QApplication, QFileDialog, QMenu

Columns = tuple[list[str], list[NDArray[np.float64]]]
"""A plot's curves as CSV columns: headers (with units) and equally long arrays."""


def write_csv(path: Path, columns: Columns) -> None:
    """Write ``columns`` to ``path`` as CSV (whole or not at all: a temporary
    file beside it, renamed over it)."""
    headers, values = columns
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    try:
        with os.fdopen(fd, "w", newline="", encoding="utf-8") as out:
            writer = csv.writer(out)
            writer.writerow(headers)
            for row in zip(*values, strict=True):
                writer.writerow(["" if not np.isfinite(v) else f"{v:.6g}" for v in row])
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


class PlotMenu:
    """The menu of one :class:`pyqtgraph.PlotWidget` (``actions`` by name:
    ``copy``, ``png``, ``svg``, ``csv``, ``reset``).

    ``columns`` gives the plot's curves as CSV columns; ``reset`` shows the
    plot's data whole again; ``name`` is the file name offered.
    """

    def __init__(self, widget: pg.PlotWidget, name: str,
                 columns: Callable[[], Columns] | None, reset: Callable[[], None]) -> None:
        self.widget = widget
        self.name = name
        self.columns = columns
        item = widget.getPlotItem()
        item.setMenuEnabled(False)  # pyqtgraph's own menu, and its scene's "Export..."
        item.hideButtons()  # the bare "A"
        self.menu = QMenu(widget)
        self.actions: dict[str, QAction] = {}
        for key, text, slot in (
                ("copy", "&Copy Image", self.copy_image),
                ("png", "Export &PNG…", lambda: self._ask("png")),
                ("svg", "Export &SVG…", lambda: self._ask("svg")),
                ("csv", "Export Curves as &CSV…", lambda: self._ask("csv")),
                ("reset", "&Reset View", reset)):
            if key == "csv" and columns is None:
                self.menu.addSeparator()
                continue
            action = self.menu.addAction(text)
            action.triggered.connect(slot)
            self.actions[key] = action
            if key == "csv":
                self.menu.addSeparator()
        widget.setContextMenuPolicy(Qt.ContextMenuPolicy.CustomContextMenu)
        widget.customContextMenuRequested.connect(self.show_at)
        shortcut = QShortcut(QKeySequence("Shift+F10"), widget)
        shortcut.setContext(Qt.ShortcutContext.WidgetShortcut)
        shortcut.activated.connect(lambda: self.show_at(widget.rect().center()))

    def show_at(self, pos: QPoint) -> None:
        """Open the menu at ``pos`` (the widget's coordinates)."""
        self.menu.popup(self.widget.mapToGlobal(pos))

    def copy_image(self) -> None:
        """The plot as it is shown, onto the clipboard."""
        QApplication.clipboard().setImage(self.widget.grab().toImage())

    def export(self, path: Path) -> None:
        """Write the plot to ``path``: PNG or SVG by pyqtgraph's exporters, or its curves as CSV."""
        from pyqtgraph import exporters  # only when asked for: about 8 ms at start-up otherwise

        suffix = path.suffix.lower()
        item = self.widget.getPlotItem()
        if suffix == ".csv" and self.columns is not None:
            write_csv(path, self.columns())
        elif suffix == ".svg":
            try:
                exporters.SVGExporter(item).export(str(path))
            except ValueError:
                # pyqtgraph 0.14 cannot read back the paths newer Qt writes
                # ("M x y" without a comma): draw the plot into an SVG with Qt.
                self._svg_by_qt(path)
        else:
            exporter = exporters.ImageExporter(item)
            exporter.parameters()["width"] = max(int(item.sceneBoundingRect().width() * 2), 800)
            exporter.export(str(path))

    def _svg_by_qt(self, path: Path) -> None:
        from PySide6.QtSvg import QSvgGenerator

        widget = self.widget
        generator = QSvgGenerator()
        generator.setFileName(str(path))
        generator.setSize(widget.size())
        generator.setViewBox(widget.rect())
        generator.setTitle(self.name)
        painter = QPainter(generator)
        try:
            widget.render(painter)
        finally:
            painter.end()

    def _ask(self, kind: str) -> None:
        filters = {"png": "PNG images (*.png)", "svg": "SVG drawings (*.svg)",
                   "csv": "CSV files (*.csv)"}
        name, _ = QFileDialog.getSaveFileName(self.widget, "Export", f"{self.name}.{kind}",
                                              filters[kind])
        if name:
            self.export(Path(name).with_suffix(f".{kind}"))


def columns_of(x_header: str, x: NDArray[np.float64],
               curves: Sequence[tuple[str, NDArray[np.float64]]]) -> Columns:
    """CSV columns: ``x`` under ``x_header``, then each (header, values) curve."""
    return [x_header, *[h for h, _ in curves]], [x, *[np.asarray(v, float) for _, v in curves]]
