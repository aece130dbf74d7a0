"""The printed report: one builder for print preview, print and PDF.

A :class:`Report` solves a case and describes its pages once, as a flow of
blocks (paragraphs, tables, charts) measured in points. The flow is cut into
pages for the page size of the device it is painted on, tables split between
rows with their header repeated, and :meth:`Report.paint` paints the pages
with QPainter onto any paged device: a QPdfWriter (:func:`write_pdf`), a
QPrinter (:func:`print_report`) or the printer of a print preview
(:func:`preview_dialog`). Every output therefore shows the same pages.

Everything is drawn as vectors in black and greys: text in an installed font
(DejaVu Sans where there is one), the plots as painter paths whose lines
differ by dash pattern and marker, not by colour, so a black-and-white copy
reads like the original.

The report computes no physics. Its numbers come from the
:class:`~otm.core.model.result.Result` and are shown with the column specifications of
:mod:`otm.core.files.tables` (headers, units, decimals) in the case's units.

The package: :mod:`.styles` (fonts and text styles), :mod:`.text` (marked-up
runs and wrapping), :mod:`.canvas` (inks and drawing in points), :mod:`.blocks`
and :mod:`.table` (the blocks of the flow), :mod:`.pages` (paper, margins,
pagination), :mod:`.charts` (the plots, drawn from :mod:`.chart_data`,
:mod:`.chart_axes`, :mod:`.chart_paths`, :mod:`.chart_legend`, :mod:`.chart_layout`
and :mod:`.chart_labels`), :mod:`.document` (:class:`Report` and
the sections in order), :mod:`.summary`, :mod:`.inputs` (the inputs and
Table 1), :mod:`.scene_page`, :mod:`.plots` (Figs 3–6), :mod:`.solutions`
(Table 2), :mod:`.scene_views` (the views of each solution), :mod:`.occupants`
(each further occupant's part), :mod:`.monte_carlo`, :mod:`.method` (the method
and the audit), :mod:`.section_parts` (what they share) and :mod:`.output` (PDF,
printing, preview).
"""

from __future__ import annotations

from otm.core.files.version import program_version

from ..paper import PAPERS, default_paper
from .document import Report
from .output import (
    ReportPreviewDialog,
    make_printer,
    pdf_bytes,
    preview_dialog,
    print_report,
    write_pdf,
)
from .pages import MARGIN, page_layout
from .styles import BODY, fonts
from .text import parse_runs, wrap

__all__ = [
    "BODY", "MARGIN", "PAPERS", "Report", "ReportPreviewDialog", "default_paper", "fonts",
    "make_printer", "page_layout", "parse_runs", "pdf_bytes", "preview_dialog", "print_report",
    "program_version", "wrap", "write_pdf",
]
