"""The main window's docks and how the room is shared out among them.

The left column (the template table, the case parameters and the uncertainty
as tabbed docks, the trajectory views under them) runs the window's full
height; the solutions table sits under the plots, as tall as its rows. At
first start the window is sized for the screen; after that its geometry and
dock state are those the last session left (QSettings).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from PySide6.QtCore import QByteArray, QSettings, Qt
from PySide6.QtWidgets import QDockWidget, QWidget

from .lazy_panel import LazyPanel

if TYPE_CHECKING:
    from .main_window import MainWindow

SMALL_SCREEN = (1500, 900)
"""A screen narrower or lower than this [px] gets the window maximised at first start."""
MIN_WINDOW = (1280, 700)
"""The least first-start window [px] the layout is made for."""


def add_dock(window: MainWindow, title: str, widget: QWidget,
             area: Qt.DockWidgetArea) -> QDockWidget:
    """A movable, floatable, closable dock named ``title`` holding ``widget``
    in ``area``; a :class:`LazyPanel` is built when the dock first comes into view."""
    dock = QDockWidget(title, window)
    dock.setObjectName(f"{title}Dock")
    dock.setWidget(widget)
    if isinstance(widget, LazyPanel):
        widget.build_when_seen(dock)
    dock.setFeatures(QDockWidget.DockWidgetFeature.DockWidgetMovable
                     | QDockWidget.DockWidgetFeature.DockWidgetFloatable
                     | QDockWidget.DockWidgetFeature.DockWidgetClosable)
    window.addDockWidget(area, dock)
    return dock


def restore_layout(window: MainWindow) -> None:
    """The geometry and docks the last session saved, else a first layout for the screen."""
    settings = QSettings()
    geometry = settings.value("window/geometry")
    state = settings.value("window/state")
    if isinstance(geometry, QByteArray) and window.restoreGeometry(geometry) \
            and isinstance(state, QByteArray) and window.restoreState(state):
        return
    resize_for_screen(window)


def save_layout(window: MainWindow) -> None:
    """Remember the window's geometry and docks for the next session."""
    settings = QSettings()
    settings.setValue("window/geometry", window.saveGeometry())
    settings.setValue("window/state", window.saveState())


def resize_for_screen(window: MainWindow) -> None:
    """A first layout that fits the screen: nine tenths of it, at least
    MIN_WINDOW and at most 1920×1200; on a screen smaller than SMALL_SCREEN
    (a 1366×768 laptop) but not than MIN_WINDOW, the whole screen,
    maximised, since nine tenths of it would leave Table 2 and Figs 5–6 too
    little room."""
    screen = window.screen().availableGeometry() if window.screen() else None
    if screen is None:
        window.fit_to(1360, 740)
        return
    small = screen.width() < SMALL_SCREEN[0] or screen.height() < SMALL_SCREEN[1]
    if small and screen.width() >= MIN_WINDOW[0] and screen.height() >= MIN_WINDOW[1]:
        window.fit_to(screen.width(), screen.height())
        window.move(screen.topLeft())
        window.setWindowState(window.windowState() | Qt.WindowState.WindowMaximized)
        return
    window.fit_to(min(1920, max(MIN_WINDOW[0], int(screen.width() * 0.9))),
                  min(1200, max(MIN_WINDOW[1], int(screen.height() * 0.9))))


def fit_to(window: MainWindow, width: int, height: int) -> None:
    """Resize to ``width``×``height`` [px] and share the room out: the
    left column as wide as Table 1's columns need (a third of a wide
    window), the template table tall enough for its rows and Σ, the
    trajectory under it; Table 2 as tall as its rows; the plots the rest."""
    window.resize(width, height)
    left = min(max(575, int(width * 0.33), window.templates.content_width()), 760)
    window.resizeDocks([window.templates_dock], [left], Qt.Orientation.Horizontal)
    column = (height - window.menuBar().sizeHint().height()
              - window.statusBar().sizeHint().height())
    templates = min(window.templates.content_height() + 48,  # dock title and tabs
                    int(column * 0.68))
    window.resizeDocks([window.templates_dock, window.trajectory_dock],
                       [templates, column - templates], Qt.Orientation.Vertical)
    table = min(window.solutions.content_height() + 24, int(height * 0.3))
    window.resizeDocks([window.solutions_dock], [table], Qt.Orientation.Vertical)


def widen_templates_dock(window: MainWindow) -> None:
    """As wide as every column of Table 1 needs, up to 45 % of the window;
    never narrower than the user made it."""
    need = min(window.templates.content_width(), int(window.width() * 0.45))
    if window.templates_dock.isVisible() and need > window.templates_dock.width():
        window.resizeDocks([window.templates_dock], [need], Qt.Orientation.Horizontal)
