"""Starting the application: the QApplication and the main window."""

from __future__ import annotations

import os
import sys
from pathlib import Path

from PySide6.QtCore import QCoreApplication, Qt, QTimer
from PySide6.QtGui import QGuiApplication, QIcon
from PySide6.QtWidgets import QApplication

ORGANIZATION = "OTM"
APPLICATION = "OTM"


def make_app() -> QApplication:
    """The QApplication, created once, named for its settings, high-DPI aware."""
    existing = QApplication.instance()
    if isinstance(existing, QApplication):
        return existing
    QGuiApplication.setHighDpiScaleFactorRoundingPolicy(
        Qt.HighDpiScaleFactorRoundingPolicy.PassThrough)
    QCoreApplication.setOrganizationName(ORGANIZATION)
    QCoreApplication.setApplicationName(APPLICATION)
    app = QApplication(sys.argv[:1])
    app.setApplicationDisplayName("OTM")
    app.setDesktopFileName("otm")
    from otm.resources import resource

    app.setWindowIcon(QIcon(str(resource("icons/otm.svg"))))
    return app


def run_app(path: str | None = None) -> int:
    """Open the main window with ``path`` (or the bundled example) and run.

    Python's cycle collector runs on the GUI thread only, from a timer: run by
    a worker thread (a solve, a workbook read) it could delete widgets there,
    which deadlocks or crashes Qt.
    """
    app = make_app()
    from pyqtgraph.util.garbage_collector import GarbageCollector

    from otm.gui.main_window import MainWindow, show_soon

    collector = GarbageCollector(interval=1.0)  # noqa: F841 (lives while the app runs)

    window = MainWindow()
    window.show()
    window.document.solver.settle(FIRST_PAINT_WAIT)
    show_soon(window, Path(path) if path else None)
    if os.environ.get(QUIT_WHEN_SHOWN) == "1":
        _quit_when_shown(app, window)
    return app.exec()


FIRST_PAINT_WAIT = 0.15
"""How long [s] a window just shown waits for the example's first solve before
its first paint, so that it paints once, solved (the solve is mostly done by
then; a slower one comes a paint later, as any slow solve does)."""

QUIT_WHEN_SHOWN = "OTM_QUIT_WHEN_SHOWN"
"""With this variable set to 1 the program quits as soon as its window shows a
solved case, saying so on stdout: a check that a built program starts
(installer/README.md), however long the machine takes."""


def _quit_when_shown(app: QApplication, window: object) -> None:
    from otm.gui.main_window import MainWindow

    assert isinstance(window, MainWindow)
    document = window.document
    said: list[bool] = []

    def check(*_: object) -> None:
        result = document.result
        if not said and result is not None and result.case is document.case:
            said.append(True)
            print("otm: the window shows the solved case", flush=True)
            QTimer.singleShot(0, app.quit)  # after the views have taken the result

    document.result_changed.connect(check)
    QTimer.singleShot(0, check)  # the result may be there already
