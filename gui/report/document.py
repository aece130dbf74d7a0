"""The report of one case: :class:`Report` (the case solved once, its units, the
scene kept with it; laid out per page size and painted on any paged device) and
:func:`build_blocks`, which puts every section of the report in order: the
summary (:mod:`.summary`), the inputs and Table 1 (:mod:`.inputs`), the scene
page (:mod:`.scene_page`), the plots (:mod:`.plots`), Table 2
(:mod:`.solutions`), the views of each solution (:mod:`.scene_views`), each
further occupant's part (:mod:`.occupants`), the Monte Carlo
(:mod:`.monte_carlo`), the method and the audit (:mod:`.method`)."""

from __future__ import annotations

from datetime import datetime

import numpy as np
from PySide6.QtGui import (
    QPagedPaintDevice,
    QPageLayout,
    QPainter,
)

from otm.core import Case, Result, solve
from otm.core.analysis.run_result import UncertaintyResult
from otm.core.files.casefile import case_digest
from otm.core.files.tables import format_number
from otm.core.files.version import program_version
from otm.core.model.occupants import for_occupant, occupant_count, occupant_label
from otm.core.model.scene import Scene
from otm.core.model.units import Quantity, UnitSystem, unit_system

from .blocks import Anchor, Block, PageBreak
from .canvas import Canvas, Ink
from .inputs import inputs_section, occupant_inputs, table1_section
from .method import audit_section, method_section
from .monte_carlo import uncertainty_section
from .occupants import occupant_section
from .pages import PROGRAM, PageSet, page_layout, paginate
from .plots import plots_section, por_chart
from .scene_page import scene_section
from .scene_views import views_section
from .solutions import solutions_section
from .styles import FRAME, ensure_app, fonts
from .summary import summary_section
from .text import parse_runs, wrap


class Report:
    """The report of one case: solved once, laid out per page size, painted anywhere.

    ``when`` is the date and time the report shows (now if None); ``result``
    may be given when the case is already solved (it must be that case's);
    ``kept_run`` is the Monte Carlo run kept with the case, which the report
    shows when it was made on the case's inputs as they are; ``scene`` the
    scene diagram kept with it, which gets a page of its own.
    """

    def __init__(self, case: Case, result: Result | None = None,
                 when: datetime | None = None,
                 kept_run: UncertaintyResult | None = None,
                 scene: Scene | None = None) -> None:
        ensure_app()
        if result is not None and result.case != case:
            raise ValueError("the result is not the result of this case")
        self.case = case
        self.kept_run = kept_run
        self.scene = scene
        self.result = result if result is not None else solve(case)
        self.when = when if when is not None else datetime.now().astimezone()
        self.version = program_version()
        self.digest = case_digest(case)
        self.system: UnitSystem = unit_system(case.units)
        self.title = case.title.strip() or "(untitled case)"
        self._blocks: list[Block] | None = None
        self._layouts: dict[tuple[float, float], PageSet] = {}

    def other_occupants(self) -> list[tuple[str, Report]]:
        """The report of each further occupant of a case of several, by name."""
        return [(occupant_label(self.case, i), Report(for_occupant(self.case, i),
                                                      when=self.when))
                for i in range(1, occupant_count(self.case))]

    # Formatting helpers
    def unit(self, quantity: Quantity) -> str:
        """The case's unit label of ``quantity``."""
        return self.system.label(quantity)

    def show(self, value: float, quantity: Quantity, decimals: int, unit: bool = False) -> str:
        """An SI value in the case's units, to ``decimals`` digits (with its unit)."""
        text = format_number(self.system.from_si(value, quantity), decimals)
        label = self.system.label(quantity)
        return f"{text} {label}" if unit and label else text

    def point(self, x: float, y: float, decimals: int = 1) -> str:
        """A position [m] as "(x, y) ft"."""
        return (f"({self.show(x, 'length', decimals)}, {self.show(y, 'length', decimals)}) "
                f"{self.unit('length')}")

    def rolls(self, t: float) -> float:
        """|roll number| at time ``t`` [s], read off the result's curves."""
        c = self.result.curves
        return float(np.interp(t, c.t, np.abs(c.roll_number)))

    @property
    def date_text(self) -> str:
        """The date the header shows."""
        return self.when.strftime("%Y-%m-%d")

    @property
    def time_text(self) -> str:
        """Date, time and UTC offset, for the audit block."""
        return self.when.isoformat(sep=" ", timespec="seconds")

    # Pages
    def blocks(self) -> list[Block]:
        """The whole report as one flow of blocks."""
        if self._blocks is None:
            self._blocks = build_blocks(self)
        return self._blocks

    def layout(self, width: float, height: float) -> PageSet:
        """The pages for a paint area of ``width`` × ``height`` [pt]."""
        key = (round(width, 3), round(height, 3))
        got = self._layouts.get(key)
        if got is not None:
            return got
        f = fonts()
        date_w = f.width(self.date_text, FRAME)
        title_lines = wrap(parse_runs(self.title, FRAME), max(width - date_w - 18.0, 40.0))
        if len(title_lines) > 2:
            rest = " ".join(text for ln in title_lines[1:] for _, text, _ in ln.pieces)
            cut = f.elide(rest, FRAME, width - date_w - 18.0)
            title_lines = [title_lines[0], wrap(parse_runs(cut, FRAME), 1e6)[0]]
        header_h = sum(ln.height for ln in title_lines) + 4.0
        body_top = header_h + 12.0
        footer_h = f.line(FRAME) + 6.0
        body_height = height - body_top - footer_h - 10.0
        pages = paginate(self.blocks(), width, body_height)
        anchors: dict[str, int] = {}
        for n, page in enumerate(pages, start=1):
            for block, _ in page.placed:
                if isinstance(block, Anchor):
                    anchors.setdefault(block.name, n)
        got = PageSet(width, height, title_lines, body_top, body_height, pages, anchors)
        self._layouts[key] = got
        return got

    def page_count(self, paper: str = "letter") -> int:
        """How many pages the report takes on ``paper``."""
        rect = page_layout(paper).paintRect(QPageLayout.Unit.Point)
        return len(self.layout(rect.width(), rect.height()).pages)

    def paint(self, device: QPagedPaintDevice) -> None:
        """Paint every page (or the device's page range) onto ``device``.

        The device's page layout decides the paint area; the report is laid
        out for it in points and scaled to the device's resolution.
        """
        rect = device.pageLayout().paintRect(QPageLayout.Unit.Point)
        pageset = self.layout(rect.width(), rect.height())
        count = len(pageset.pages)
        numbers = list(range(1, count + 1))
        ranges = device.pageRanges()
        if not ranges.isEmpty():
            numbers = [n for n in numbers if ranges.contains(n)] or numbers
        painter = QPainter()
        if not painter.begin(device):
            raise OSError("cannot paint on the output device")
        try:
            sx = device.width() / rect.width()
            sy = device.height() / rect.height()
            for k, n in enumerate(numbers):
                if k:
                    device.newPage()
                painter.save()
                painter.scale(sx, sy)
                self.paint_page(Canvas(painter, pageset.anchors), pageset, n)
                painter.restore()
        finally:
            painter.end()

    def paint_page(self, canvas: Canvas, pageset: PageSet, number: int) -> None:
        """Header, body and footer of page ``number`` (from 1), in points."""
        f = fonts()
        w = pageset.width
        count = len(pageset.pages)
        y = canvas.lines(pageset.header_lines, 0.0, 0.0)
        first = pageset.header_lines[0]
        canvas.text(w, first.ascent, self.date_text, FRAME, "right")
        canvas.line(0.0, y + 2.0, w, y + 2.0, Ink(0.5, grey=60))
        for block, by in pageset.pages[number - 1].placed:
            block.draw(canvas, 0.0, pageset.body_top + by, w)
        base = pageset.height - f.line(FRAME) + f.ascent(FRAME)
        canvas.line(0.0, base - f.ascent(FRAME) - 4.0, w, base - f.ascent(FRAME) - 4.0,
                    Ink(0.5, grey=60))
        canvas.text(0.0, base, f"{PROGRAM} {self.version}", FRAME)
        page_text = f"page {number} of {count}"
        canvas.text(w, base, page_text, FRAME, "right")
        middle = f"inputs SHA-256 {self.digest[:16]}…"
        left_end = f.width(f"{PROGRAM} {self.version}", FRAME)
        room = w - left_end - f.width(page_text, FRAME)
        if f.width(middle, FRAME) + 24.0 < room:
            canvas.text(left_end + room / 2.0, base, middle, FRAME, "center")


def build_blocks(report: Report) -> list[Block]:
    """The report's content in order: summary, inputs, Table 1, plots, Table 2,
    the views of each solution, the method and the audit block."""
    blocks: list[Block] = []
    blocks += summary_section(report)
    blocks += [PageBreak(), *inputs_section(report)]
    blocks += table1_section(report)
    blocks += scene_section(report, report.scene)
    blocks += [PageBreak(), *plots_section(report)]
    blocks += [PageBreak(), *solutions_section(report)]
    blocks += views_section(report)
    for name, other in report.other_occupants():
        figures = [por_chart(other, "x", name), por_chart(other, "y", name)]
        blocks += [PageBreak(), *occupant_section(other, name, solutions_section(other),
                                                  figures, occupant_inputs(other, name))]
    blocks += uncertainty_section(report)
    blocks += [PageBreak(), *method_section(report)]
    blocks += audit_section(report)
    return blocks
