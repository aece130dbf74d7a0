"""The main window's message boxes: why a file could not be read or written,
the notes a file was read with, the problems that stop a report.

Each box opens window-modal and is kept on the window (``last_error``,
``last_info``), so that it stays alive while shown and a script can read it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from PySide6.QtWidgets import QMessageBox

from otm.core import CaseError, Problem

if TYPE_CHECKING:
    from .main_window import MainWindow


def show_error(window: MainWindow, headline: str, exc: Exception) -> None:
    """A warning with ``headline`` and what went wrong (a CaseError's problems, each in turn)."""
    detail = exc.describe() if isinstance(exc, CaseError) else str(exc)
    box = QMessageBox(QMessageBox.Icon.Warning, "OTM", headline, parent=window)
    box.setInformativeText(detail)
    box.open()
    window.last_error = box


def show_problems(window: MainWindow, headline: str, problems: list[Problem]) -> None:
    """A warning with ``headline`` and the first eight of ``problems``."""
    box = QMessageBox(QMessageBox.Icon.Warning, "OTM", headline, parent=window)
    box.setInformativeText("\n".join(str(p) for p in problems[:8]))
    box.open()
    window.last_error = box


def show_notes(window: MainWindow, title: str, notes: list[str]) -> None:
    """``notes`` as a bulleted list under ``title``."""
    box = QMessageBox(QMessageBox.Icon.Information, title,
                      "\n".join(f"• {n}" for n in notes), parent=window)
    box.open()
    window.last_info = box
