"""Starting the application: the QApplication and the main window."""

from __future__ import annotations

import sys

from PySide6.QtGui import QFont
from PySide6.QtWidgets import QApplication, QMainWindow, QMessageBox, QPlainTextEdit

from core import CaseError, read_case, solve
from core.casefile import read_example
from core.text import solve_report


class MainWindow(QMainWindow):
    """The case's tables as text (the full editor comes with the GUI work)."""

    def __init__(self, path: str | None = None) -> None:
        super().__init__()
        self.view = QPlainTextEdit(readOnly=True)
        self.view.setFont(QFont("monospace"))
        self.setCentralWidget(self.view)
        self.resize(1100, 760)
        try:
            case, _ = read_case(path) if path else read_example()
        except CaseError as exc:
            QMessageBox.warning(self, "OTM", exc.describe())
            case, _ = read_example()
        self.setWindowTitle(f"{case.title or 'Untitled'} — OTM")
        self.view.setPlainText(solve_report(solve(case)))


def run_app(path: str | None = None) -> int:
    """Open the main window with ``path`` (or the bundled example) and run."""
    app = QApplication.instance() or QApplication(sys.argv[:1])
    window = MainWindow(path)
    window.show()
    return app.exec()
