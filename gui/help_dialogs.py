"""Help › How the Model Works and Help › About OTM."""

from __future__ import annotations

from PySide6.QtWidgets import (
    QDialog,
    QDialogButtonBox,
    QMessageBox,
    QTextBrowser,
    QVBoxLayout,
    QWidget,
)

from otm.core.files.version import program_version
from otm.resources import resource

PAPER = ("C. B. Hovey, M. L. Kaplan, R. L. Piziali: Occupant Trajectory Model using "
         "Case-Specific Accident Reconstruction Data for Vehicle Position, Roll, and Yaw")


def open_model_help(parent: QWidget) -> QDialog:
    """The bundled help page on the model (resources/help/model.html), opened
    over ``parent``; the caller keeps it alive."""
    dialog = QDialog(parent)
    dialog.setWindowTitle("How the model works")
    layout = QVBoxLayout(dialog)
    text = QTextBrowser()
    text.setHtml(resource("help/model.html").read_text(encoding="utf-8"))
    text.setOpenExternalLinks(False)
    layout.addWidget(text)
    buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Close)
    buttons.rejected.connect(dialog.reject)
    layout.addWidget(buttons)
    dialog.resize(720, 640)
    dialog.open()
    return dialog


def show_about(parent: QWidget) -> None:
    """The program's name, version and purpose, and the paper it implements."""
    QMessageBox.about(
        parent, "About OTM",
        f"<h3>OTM — Occupant Trajectory Model</h3><p>Version {program_version()}</p>"
        "<p>When, how fast and how far an occupant was ejected in a vehicle rollover.</p>"
        f"<p>The model: {PAPER}. Piziali and Associates, Inc.</p>")
