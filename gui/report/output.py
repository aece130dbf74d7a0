"""The report's outputs: PDF bytes and files (written atomically), printing,
and the print preview dialog. Every output paints the same pages."""

from __future__ import annotations

import os
from datetime import datetime
from typing import IO

from PySide6.QtCore import QBuffer, QByteArray, QIODevice, QMarginsF
from PySide6.QtGui import (
    QPageLayout,
    QPdfWriter,
)
from PySide6.QtPrintSupport import QPrinter, QPrintPreviewDialog
from PySide6.QtWidgets import QWidget

from otm.core import Case, Result
from otm.core.analysis.run_result import UncertaintyResult
from otm.core.files.casefile import write_atomic
from otm.core.model.scene import Scene

from ..paper import PAPERS, default_paper
from .document import Report
from .pages import MARGIN, PAGE_SIZES, PROGRAM, page_layout
from .styles import ensure_app


# Output ----------------------------------------------------------------------
def pdf_bytes(report: Report, paper: str = "letter") -> bytes:
    """The report as the bytes of a PDF on ``paper`` (portrait)."""
    buffer = QBuffer()
    buffer.open(QIODevice.OpenModeFlag.WriteOnly)
    writer = QPdfWriter(buffer)
    writer.setResolution(1200)
    writer.setPageLayout(page_layout(paper))
    writer.setTitle(f"OTM report: {report.title}")
    writer.setCreator(f"{PROGRAM} {report.version}")
    report.paint(writer)
    del writer
    data = buffer.data()
    buffer.close()
    return bytes(data.data()) if isinstance(data, QByteArray) else bytes(data)


def _write_chunks(handle: IO[bytes], data: bytes) -> None:
    """Write ``data`` to ``handle`` (the step write_pdf hands to the atomic writer)."""
    view = memoryview(data)
    for start in range(0, len(view), 1 << 20):
        handle.write(view[start:start + (1 << 20)])


def write_pdf(case: Case, path: str | os.PathLike[str], paper: str = "letter",
              result: Result | None = None, when: datetime | None = None,
              kept_run: UncertaintyResult | None = None, scene: Scene | None = None) -> None:
    """Write the report of ``case`` (with the Monte Carlo run and the scene diagram
    kept with it) as a PDF at ``path`` on Letter or A4, portrait.

    The whole PDF is made in memory, then written to a temporary file in the
    same folder and moved over ``path`` (``otm.core.files.casefile.write_atomic``): a
    failure at any step leaves any old file as it was and no temporary file.
    """
    if paper not in PAGE_SIZES:
        raise ValueError(f"unknown paper {paper!r}; use one of {', '.join(PAPERS)}")
    report = Report(case, result, when, kept_run, scene)
    data = pdf_bytes(report, paper)
    write_atomic(path, lambda handle: _write_chunks(handle, data), binary=True)


def make_printer(paper: str | None = None) -> QPrinter:
    """A high-resolution printer set up for the report: ``paper`` (default from the
    locale), portrait, the report's margins."""
    ensure_app()
    printer = QPrinter(QPrinter.PrinterMode.HighResolution)
    printer.setPageLayout(page_layout(paper or default_paper()))
    return printer


def print_report(report: Report, printer: QPrinter) -> None:
    """Print ``report`` on ``printer`` (as the print dialog left it).

    Keeps the paper size the user chose; sets portrait and the report's
    margins (or the printer's own least margins where they are larger).
    """
    layout = printer.pageLayout()
    layout.setUnits(QPageLayout.Unit.Point)
    layout.setOrientation(QPageLayout.Orientation.Portrait)
    least = layout.minimumMargins()
    layout.setMargins(QMarginsF(max(MARGIN, least.left()), max(MARGIN, least.top()),
                                max(MARGIN, least.right()), max(MARGIN, least.bottom())))
    printer.setPageLayout(layout)
    report.paint(printer)


class ReportPreviewDialog(QPrintPreviewDialog):
    """A print preview of a report; keeps the report and its printer alive."""

    def __init__(self, report: Report, printer: QPrinter, parent: QWidget | None = None) -> None:
        super().__init__(printer, parent)
        self.report = report
        self.report_printer = printer
        self.setWindowTitle(f"Print preview — {report.title}")
        self.paintRequested.connect(self._on_paint_requested)

    def _on_paint_requested(self, printer: QPrinter) -> None:
        self.report.paint(printer)


def preview_dialog(case: Case, parent: QWidget | None = None, paper: str | None = None,
                   result: Result | None = None,
                   kept_run: UncertaintyResult | None = None,
                   scene: Scene | None = None) -> ReportPreviewDialog:
    """A print preview of the report of ``case``; its Print button prints the same pages.

    ``paper`` is "letter" or "a4" (default from the locale); ``result`` saves
    solving again when the window already has it; ``kept_run`` is the Monte
    Carlo run kept with the case, ``scene`` its scene diagram.
    """
    report = Report(case, result, kept_run=kept_run, scene=scene)
    return ReportPreviewDialog(report, make_printer(paper), parent)


