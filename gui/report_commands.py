"""The main window's report commands: print preview, print, PDF, and the
report's paper (Letter or A4, the user's choice or by the case's units).

A report, like a workbook, is made of the whole case (every occupant) and
its result, and only of a solved, current one. The report's layout engine is
imported when first needed, not at start-up.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from PySide6.QtCore import QSettings, Qt
from PySide6.QtWidgets import QApplication, QDialog, QFileDialog

from otm.core import Case, Result, solve, validate

from .document import Document
from .paper import PAPERS, paper_for_units
from .window_messages import show_error, show_problems

if TYPE_CHECKING:
    from .main_window import MainWindow


def whole_result(document: Document) -> tuple[Case, Result]:
    """The whole case (every occupant) and its result, which workbooks and
    reports are made of: the shown result for a case of one occupant."""
    result = document.result
    assert result is not None
    if not document.whole_case.others:
        return document.case, result
    return document.whole_case, solve(document.whole_case)


def can_report(window: MainWindow, what: str) -> bool:
    """A workbook or report needs a solved, current case (every occupant's);
    if there is none, say which problems stop the user's ``what``."""
    document = window.document
    others = validate(document.whole_case) if document.whole_case.others else []
    if document.result is not None and not document.stale and not others:
        return True
    show_problems(window, f"The case has problems; fix them before you {what}.",
                  document.problems or others)
    return False


def open_preview(window: MainWindow) -> QDialog:
    """The print preview, opened now: as tall as the window, a page wide."""
    from .report import preview_dialog

    QApplication.setOverrideCursor(Qt.CursorShape.WaitCursor)
    try:
        case, result = whole_result(window.document)
        dialog = preview_dialog(case, window, paper=window.paper(), result=result,
                                kept_run=window.document.kept_run,
                                scene=window.document.scene)
        height = max(600, window.height() - 40)
        dialog.resize(max(760, min(window.width() - 40, int(height * 0.9))), height)
        dialog.open()
    finally:
        QApplication.restoreOverrideCursor()
    return dialog


def print_report(window: MainWindow) -> None:
    """Ask for a printer (on the report's paper) and print the report."""
    if not can_report(window, "print"):
        return
    from PySide6.QtPrintSupport import QPrintDialog

    from .report import Report, make_printer
    from .report import print_report as print_pages

    printer = make_printer(window.paper())
    dialog = QPrintDialog(printer, window)
    if dialog.exec() == QDialog.DialogCode.Accepted:
        case, result = whole_result(window.document)
        print_pages(Report(case, result=result, kept_run=window.document.kept_run,
                           scene=window.document.scene), printer)


def export_pdf(window: MainWindow) -> None:
    """Ask where, then write the report as a PDF."""
    if not can_report(window, "export a report"):
        return
    path = window.document.path
    start = path.with_suffix(".pdf") if path else Path.home() / "report.pdf"
    name, _ = QFileDialog.getSaveFileName(window, "Export PDF", str(start),
                                          "PDF documents (*.pdf)")
    if name:
        window.export_pdf_to(Path(name).with_suffix(".pdf"))


def export_pdf_to(window: MainWindow, path: Path, paper: str | None = None) -> bool:
    """Write the report as a PDF on the chosen paper (Letter or A4)."""
    from .report import write_pdf

    try:
        case, result = whole_result(window.document)
        write_pdf(case, path, paper=paper or window.paper(), result=result,
                  kept_run=window.document.kept_run, scene=window.document.scene)
    except (OSError, ValueError) as exc:
        show_error(window, f"“{path.name}” could not be written", exc)
        return False
    window.statusBar().showMessage(f"Wrote {path}", 4000)
    return True


def paper_choice() -> str:
    """The paper the user chose: "letter", "a4", or "units" (by the case's units)."""
    chosen = QSettings().value("report/paper", "units")
    return chosen if isinstance(chosen, str) and chosen in PAPERS else "units"


def paper(document: Document) -> str:
    """The report's paper, "letter" or "a4": the user's choice, else by
    the case's units (Letter for US, A4 for SI)."""
    chosen = paper_choice()
    return chosen if chosen in PAPERS else paper_for_units(document.case.units)


def set_paper(window: MainWindow, choice: str) -> None:
    """Remember the report's paper: "letter", "a4", or "units" (by the case's units)."""
    QSettings().setValue("report/paper", choice)
    for action in window.paper_actions.actions():
        action.setChecked(action.data() == choice)
