"""What the report says: :class:`Report` (a case, its result and its pages)
and the sections built from the :class:`~otm.core.model.result.Result` with the
column specifications of :mod:`otm.core.files.tables`: the summary, the inputs,
Table 1, the plots and Table 2 here; the views of each solution
(:mod:`.scene_views`), the Monte Carlo (:mod:`.monte_carlo`), the method and the
audit (:mod:`.method`) in their own modules."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterable, Sequence
from datetime import datetime
from typing import Final

import numpy as np
from PySide6.QtGui import (
    QPagedPaintDevice,
    QPageLayout,
    QPainter,
)

from otm.core import Case, Result, solve
from otm.core.analysis.plausibility import check
from otm.core.analysis.run_result import UncertaintyResult
from otm.core.files.casefile import case_digest, case_to_dict
from otm.core.files.tables import (
    SOLUTION_COLUMNS,
    TEMPLATE_COLUMNS,
    Column,
    format_number,
    solution_rows,
    table1_sum_texts,
    template_columns,
)
from otm.core.files.text import direction_name, known_speed_sentence, segments_sentence
from otm.core.files.version import program_version
from otm.core.model.occupants import for_occupant, occupant_count, occupant_label
from otm.core.model.result import Ejection, Minimum
from otm.core.model.scene import Scene
from otm.core.model.units import Quantity, UnitSystem, tidy, unit_system

from .blocks import Anchor, Block, Contents, PageBreak, Paragraph, Row, heading
from .canvas import DASH, DASH_DOT, DOT, SOLID, THIN_GREY, Canvas, Ink
from .charts import Chart, Mark, Series, Span
from .method import audit_section, method_section
from .monte_carlo import uncertainty_section
from .occupants import occupant_section
from .pages import PROGRAM, PageSet, page_layout, paginate
from .scene_page import scene_section
from .scene_views import views_section
from .section_parts import near_misses, plural, side_by_side
from .styles import FRAME, H2, MONO, SMALL, TITLE, Style, ensure_app, fonts
from .table import Col, Table
from .text import parse_runs, wrap


def exact_text(value: float) -> str:
    """An input number as typed (shortest form of 12 significant digits)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if not math.isfinite(value):
        return "—"
    text = repr(tidy(float(value), 12))
    text = text[:-2] if text.endswith(".0") else text
    return "0" if text == "-0" else text


DERIVED_DIGITS = 4
"""Significant figures of a value the report derives from the inputs (marked †)."""


def significant_text(value: float, digits: int = DERIVED_DIGITS) -> str:
    """``value`` to ``digits`` significant figures, without an exponent (4.100, 37.57)."""
    if not math.isfinite(value):
        return "—"
    if value == 0.0:
        return "0"
    decimals = max(0, digits - 1 - math.floor(math.log10(abs(value))))
    return format_number(round(value, decimals), decimals)


def held_text(value: float) -> str:
    """An input as the case holds it: as typed, or — where it was computed
    from other inputs (x from Δs, a unit conversion) and has more than 8
    significant digits — to :data:`DERIVED_DIGITS` significant figures, marked †."""
    if isinstance(value, bool) or not math.isfinite(value) or _is_typed(value):
        return exact_text(value)
    return f"{significant_text(value)} †"


def _is_typed(value: float) -> bool:
    """Whether a number reads as typed (few digits), not as computed from others."""
    digits = exact_text(value).lstrip("-").replace(".", "").strip("0")
    return len(digits) <= 8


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


# Content ---------------------------------------------------------------------
SOLUTION_BY_KEY: Final = {c.key: c for c in SOLUTION_COLUMNS}
TEMPLATE_BY_KEY: Final = {c.key: c for c in TEMPLATE_COLUMNS}

SECTIONS: Final = (
    ("summary", "Summary: the question and the answer"),
    ("inputs", "Inputs"),
    ("table1", "Vehicle templates (Table 1)"),
    ("scene", "The scene diagram"),
    ("plots", "Plots over the roll (Figs 3–6)"),
    ("table2", "Ejection solutions (Table 2), near misses, candidates and bands"),
    ("views", "Top and side view of each solution"),
    ("uncertainty", "How sure: Monte Carlo over the uncertain inputs"),
    ("method", "Method and the interpretations this program makes"),
    ("audit", "Audit"),
)
"""The report's sections in order: (anchor, contents entry)."""


KV_COLS: Final = (Col(align="left", wrap=True), Col(align="left"), Col(align="right"),
                  Col(align="left"))
"""Input tables: quantity, symbol, value, unit."""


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


def _header(col: Column, system: UnitSystem, word: str | None = None) -> tuple[str, ...]:
    """A column's header lines: an optional word, the symbol, the unit in brackets."""
    unit = col.unit(system)
    return ((word,) if word else ()) + (col.symbol,) + ((f"({unit})",) if unit else ())


def near_miss_table(report: Report, misses: Sequence[Minimum], caption: str) -> Table:
    """Local minima of the miss that are not solutions."""
    length = report.unit("length")
    cols = (Col(("#",)), Col(("θ", "(roll #)")), Col(("t", "(s)")),
            Col(("miss", f"({length})")), Col(("μ*",)),
            Col(("computed POR", f"x ({length})")), Col(("", f"y ({length})")))
    rows = [[str(i), format_number(abs(m.roll_number), 3), format_number(m.t, 4),
             report.show(m.miss, "length", 1), format_number(m.mu_slide, 3),
             report.show(m.rest_x, "length", 1), report.show(m.rest_y, "length", 1)]
            for i, m in enumerate(misses, 1)]
    return Table(cols, rows, caption=caption, stretch=False)


def summary_table(report: Report) -> Table:
    """The answers, one row per solution."""
    s, c = report.system, SOLUTION_BY_KEY
    keys = [("t", None), ("vehicle_speed", "vehicle"), ("ejection_speed", "ejection"),
            ("launch_angle", "launch"), ("vertical_landing_speed", "landing"),
            ("air_distance", None), ("slide_distance", None), ("mu_slide", None)]
    cols = [Col(("#",)), Col(("θ", "(roll #)"))]
    cols += [Col(_header(c[k], s, word)) for k, word in keys]
    rows = []
    for i, e in enumerate(report.result.solutions, 1):
        rows.append([str(i), c["roll"].text(e, s)] + [c[k].text(e, s) for k, _ in keys])
    return Table(cols, rows, caption="The ejection solutions", zebra=True)


def solution_sentence(report: Report, index: int, e: Ejection) -> str:
    """One solution in words, with every number of the summary table."""
    s, c = report.system, SOLUTION_BY_KEY

    def v(key: str) -> str:
        return c[key].text(e, s)

    length, speed = report.unit("length"), report.unit("road_speed")
    beta = s.from_si(e.launch_angle, "angle")
    beta_text = format_number(abs(beta), c["launch_angle"].decimals)
    if float(beta_text) == 0.0:
        launch = "horizontally"
    else:
        launch = f"{beta_text}° {'above' if beta > 0 else 'below'} the horizontal"
    vz = format_number(abs(s.from_si(e.vertical_landing_speed, "road_speed")), 1)
    if math.isfinite(e.slide_distance):
        slide = (f"slid {v('slide_distance')} {length} (friction μ* = {v('mu_slide')}) to a "
                 f"point of rest {v('miss')} {length} from the actual one")
    else:
        slide = f"did not slide; the landing point is {v('miss')} {length} from the point of rest"
    return (f"**Solution {index}: ejection at θ = {v('roll')} rolls** "
            f"({v('roll_angle')}°), {v('t')} s after the trip, with the "
            f"vehicle {v('vehicle_distance')} {length} along its path at "
            f"{v('vehicle_speed')} {speed}. The occupant left at {v('ejection_speed')} {speed} "
            f"{launch}, flew at most {v('max_height')} {length} above the ground, landed with "
            f"a vertical speed of {vz} {speed} after {v('air_distance')} {length} in the air "
            f"and {slide}.")


def vehicle_sentence(report: Report) -> str:
    """Trip speed, roll time, distance, rolls and direction."""
    v, case = report.result.vehicle, report.case
    return (f"Trip speed **{report.show(v.trip_speed, 'road_speed', 1, True)}**, roll time "
            f"**{report.show(v.roll_time, 'time', 2, True)}**, roll distance "
            f"{report.show(v.roll_distance, 'length', 1, True)}, "
            f"{format_number(abs(v.total_roll) / (2 * math.pi), 2)} rolls, "
            f"{direction_name(v.roll_direction)}; drag factor "
            f"{exact_text(case.vehicle.drag_factor)}.")


def kappa_sentence(report: Report) -> str:
    """Whether κ is applied, and its value."""
    v = report.result.vehicle
    total = format_number(math.degrees(v.total_roll), 1)
    integral = format_number(math.degrees(v.integrated_roll), 1)
    if report.case.vehicle.scale_roll_rate:
        return (f"Roll-rate scale κ = {v.roll_rate_scale_eq10:.5f} (Eq 10, applied): the roll "
                f"from the first to the last template, {total}°, over the integral of the "
                f"unscaled roll rate, {integral}°.")
    return (f"Roll-rate scale κ is off (κ = 1); Eq 10 would give "
            f"{v.roll_rate_scale_eq10:.5f} ({total}° over {integral}°).")


def path_sentence(report: Report) -> str:
    """Where the model's path ends against the last template."""
    v = report.result.vehicle
    apart = math.hypot(v.path_end_x - v.rest_x, v.path_end_y - v.rest_y)
    model = report.case.vehicle.path_model
    return (f"Path model {model}: the model's path ends at "
            f"{report.point(v.path_end_x, v.path_end_y)}, the last template is at "
            f"{report.point(v.rest_x, v.rest_y)}, "
            f"{report.show(apart, 'length', 1, True)} apart.")


def summary_section(report: Report) -> list[Block]:
    """Page 1: the case, the question, the answer, the vehicle, the contents."""
    res, case = report.result, report.case
    tol = report.show(case.rest.tolerance, "length", 1, True)
    out: list[Block] = [
        Anchor("summary"),
        Paragraph(report.title, TITLE, after=3.0),
        Paragraph(f"Occupant trajectory report · {PROGRAM} {report.version} · "
                  f"{report.date_text}", Style(9.0, grey=70), after=8.0),
        heading("The question", H2, before=2.0),
        Paragraph(f"At what moment of the rollover could the occupant have been ejected and "
                  f"still come to rest where they were found, at "
                  f"{report.point(case.rest.x, case.rest.y)} within {tol}? For each such "
                  "moment: how fast was the vehicle going, how fast and at what angle did the "
                  "occupant leave it, how hard did they land, and how far did they fly and "
                  "slide?"),
    ]
    n = len(res.solutions)
    if n:
        out.append(heading(f"The answer: {plural(n, 'ejection solution')}", H2))
        out.append(summary_table(report))
        for i, e in enumerate(res.solutions, 1):
            out.append(Paragraph(solution_sentence(report, i, e), after=5.0))
        near = near_misses(report, 3)
        if near:
            length = report.unit("length")
            items = "; ".join(f"{format_number(abs(m.roll_number), 3)} rolls (misses by "
                              f"{report.show(m.miss, 'length', 1)} {length})" for m in near)
            out.append(Paragraph(f"Closest rejected minima, not solutions: {items}."))
    else:
        out.append(heading("The answer: no ejection solution", H2))
        out.append(Paragraph(f"**There is no solution: no ejection time brings the occupant "
                             f"to rest within {tol} of the point of rest.**"))
        near = near_misses(report, 3)
        if near:
            out.append(Paragraph("The closest near misses (local minima of the miss distance "
                                 "larger than the tolerance) are:"))
            out.append(near_miss_table(report, near, "Closest near misses (not solutions)"))
        else:
            out.append(Paragraph("The miss distance has no local minimum at any admissible "
                                 "ejection time."))
    out.append(heading("The vehicle", H2))
    out.append(Paragraph(vehicle_sentence(report)))
    lc, lb = len(res.longitudinal_candidates), len(res.longitudinal_bands)
    ac, ab = len(res.lateral_candidates), len(res.lateral_bands)
    out.append(Paragraph(f"Along the road {plural(lc, 'candidate ejection time')} in "
                         f"{plural(lb, 'band')}, across it {plural(ac, 'candidate')} in "
                         f"{plural(ab, 'band')} (Figs 5 and 6); a solution must match both "
                         "at once."))
    out += warnings_blocks(report)
    out.append(heading("Contents", H2))
    out.append(Contents([(a, t) for a, t in SECTIONS
                         if a != "uncertainty" or report.case.uncertainty]))
    out.append(Paragraph(f"Inputs SHA-256: {report.digest}", MONO, before=6.0))
    return out


def warnings_blocks(report: Report) -> list[Block]:
    """The case's plausibility warnings (otm.core.analysis.plausibility), none if it has none."""
    warnings = check(report.result)
    if not warnings:
        return []
    out: list[Block] = [
        heading(f"Plausibility: {plural(len(warnings), 'warning')}", H2),
        Paragraph("These values lie outside the usual range of a rollover (OTM's "
                  "docs/plausibility.md gives the ranges and their sources). The case was "
                  "solved as given; check them before relying on the answer.", after=3.0)]
    out += [Paragraph(f"• **{w.where}**: {w.message}.", after=2.0) for w in warnings]
    return out


def _kv_rows(rows: Iterable[tuple[str, str, str, str]]) -> list[list[str]]:
    return [list(r) for r in rows]


def template_inputs_exact(report: Report) -> bool:
    """Whether Table 1 shows every template input exactly as the case holds it."""
    for row in case_to_dict(report.case)["templates"]:
        for key, value in row.items():
            decimals = TEMPLATE_BY_KEY[key].decimals
            if not math.isfinite(value) or abs(round(value, decimals) - value) > 1e-9 * max(
                    1.0, abs(value)):
                return False
    return True


def inputs_section(report: Report) -> list[Block]:
    """Every input of the case, as the case holds it, in its units."""
    case, s = report.case, report.system
    # The first occupant's inputs (the others' are in their own parts of the report).
    data = case_to_dict(dataclasses.replace(case, others=(), occupant_name=""))
    veh = data["vehicle"]
    length, rate = s.label("length"), s.label("rate")
    res = report.result
    units = {"us": "US customary: lengths in ft, vehicle and occupant speeds in mph",
             "si": "SI: lengths in m, vehicle and occupant speeds in km/h"}[case.units]
    vehicle = Table(KV_COLS, _kv_rows([
        ("drag factor (Eqs 1–5)", "μ", held_text(veh["drag_factor"]), ""),
        ("height of the centre of mass", "z₀", held_text(veh["cg_height"]), length),
        ("roll rate at trip", "θ̇₀", held_text(veh["initial_roll_rate"]), rate),
        ("yaw rate at trip", "ψ̇₀", held_text(veh["initial_yaw_rate"]), rate),
        ("length (for the drawings only)", "", held_text(veh["length"]), length),
        ("width (for the drawings only)", "", held_text(veh["width"]), length),
        *([("known trip speed (a check, not an input)", "ṡ₀",
            held_text(veh["known_trip_speed"]), s.label("speed"))]
          if "known_trip_speed" in veh else []),
    ]), caption="Vehicle", zebra=False, keep=True)
    kappa = (f"applied, {res.vehicle.roll_rate_scale_eq10:.5f}" if case.vehicle.scale_roll_rate
             else "off (1)")
    given = "Δs and y" if case.path_input != "xy" else "x and y"
    options = Table(KV_COLS, _kv_rows([
        ("path model (Eqs 6–9)", "", case.vehicle.path_model, ""),
        ("roll-rate scale (Eq 10)", "κ", kappa, ""),
        ("template positions given as", "", given, ""),
        ("number of templates", "", str(len(case.templates)), ""),
        ("units", "", case.units.upper(), ""),
    ]), caption="Model options", zebra=False, keep=True)
    occupant, slide, rest = occupant_inputs(report, occupant_label(case, 0) if case.others
                                            else None)
    out: list[Block] = [
        Anchor("inputs"), heading("Inputs", before=0.0),
        Paragraph(f"{units}; angles in degrees; roll angles in roll numbers (1 roll = 360°, "
                  "negative when the left side leads). Values are shown as the case holds "
                  "them; the audit block's SHA-256 is computed from exactly these inputs. "
                  f"Values marked † are derived from the others, to {DERIVED_DIGITS} "
                  "significant figures."),
        Row([(0.5, [vehicle, options, slide]), (0.5, [occupant, rest])]),
    ]
    segments = segments_sentence(res)
    if segments is not None:
        own = ", ".join(f"{i}: {held_text(row['drag_factor'])}"
                        for i, row in enumerate(data["templates"]) if "drag_factor" in row)
        out.append(Paragraph(f"{segments} The templates' own drag factors, for the interval "
                             f"arriving at each (template: μ), as entered: {own}; the other "
                             "intervals have the vehicle's.", after=6.0))
    if template_inputs_exact(report):
        out.append(Paragraph("Table 1 below shows every template input (the columns "
                             f"{'Δs' if case.path_input != 'xy' else 'x'}, y, θ and ψ) "
                             "exactly as entered.", after=6.0))
    else:
        lead = "x" if case.path_input == "xy" else "ds"
        cols = (Col(("#",)), Col((TEMPLATE_BY_KEY[lead].symbol, f"({length})")),
                Col(("y", f"({length})")), Col(("θ", "(roll #)")), Col(("ψ", "(deg)")))
        rows = [[str(i), held_text(row[lead]), held_text(row["y"]), held_text(row["roll"]),
                 held_text(row["yaw"])] for i, row in enumerate(data["templates"])]
        out.append(Table(cols, rows, caption="Templates as entered (Table 1 rounds them)",
                         stretch=False))
    return out


def occupant_inputs(report: Report, name: str | None) -> tuple[Table, Table, Table]:
    """The tables of the report's occupant's inputs as the case holds them: its
    seat and portal, its slide and its point of rest (``name``: the occupant's,
    in a case of several)."""
    case, s = report.case, report.system
    data = case_to_dict(dataclasses.replace(case, others=(), occupant_name=""))
    occ = data["occupant"]
    length = s.label("length")
    o = case.occupant

    def seat(key: str, value: float, quantity: Quantity) -> str:
        """The seat as the file holds it where it was given so, else derived
        (to DERIVED_DIGITS significant figures, marked †)."""
        if key in occ:
            return held_text(occ[key])
        return f"{significant_text(s.from_si(value, quantity))} †"

    occupant = Table(KV_COLS, _kv_rows([
        ("seat forward of the CG", "χ", held_text(occ["chi"]), length),
        ("seat to the left of the CG", "ρ cos φ", seat("lateral", o.lateral, "length"),
         length),
        ("seat above the CG", "ρ sin φ", seat("height", o.height, "length"), length),
        ("seat radius", "ρ", seat("rho", o.rho, "length"), length),
        ("seat angle", "φ", seat("phi", o.phi, "angle"), "deg"),
        ("fore–aft speed in the vehicle", "χ̇", held_text(occ["chi_dot"]), s.label("speed")),
        ("travel to the portal (Eq 30)", "γ", held_text(occ["gamma"]), length),
        ("portal", "", f"{o.portal} side (Eq {27 if o.portal == 'leading' else 28})", ""),
    ]), caption="Occupant" if name is None else f"Occupant {name}", zebra=False, keep=True)
    slide = Table(KV_COLS, _kv_rows([
        ("least occupant–ground friction", "μ_min", held_text(data["slide"]["mu_min"]), ""),
        ("greatest occupant–ground friction", "μ_max", held_text(data["slide"]["mu_max"]),
         ""),
    ]), caption="Slide (Eq 38)" if name is None else f"Occupant {name}'s slide (Eq 38)",
        zebra=False, keep=True)
    rest = Table(KV_COLS, _kv_rows([
        ("along the road", "x", held_text(data["rest"]["x"]), length),
        ("to the left", "y", held_text(data["rest"]["y"]), length),
        ("match tolerance", "", held_text(data["rest"]["tolerance"]), length),
    ]), caption="Occupant's point of rest" if name is None else
        f"Occupant {name}'s point of rest", zebra=False, keep=True)
    return occupant, slide, rest




def table1_section(report: Report) -> list[Block]:
    """Table 1 in the paper's layout with its Σ row, then the vehicle summary."""
    res, case, s = report.result, report.case, report.system
    v = res.vehicle
    cols = template_columns(case.path_input, segments_sentence(res) is not None)
    sigma = table1_sum_texts(cols, v, s)
    rows = [[c.text(row, s) for c in cols] for row in res.templates]
    table = Table([Col(_header(c, s)) for c in cols], rows, footer=[sigma],
                  caption="Table 1: vehicle templates (θ̇ and ψ̇ are backward differences, "
                          "before κ; Σ: roll time and roll distance)")
    return [
        Anchor("table1"), heading("Vehicle templates (Table 1)"),
        table,
        Paragraph(" ".join(filter(None, (
            vehicle_sentence(report), known_speed_sentence(res), kappa_sentence(report),
            path_sentence(report)))), SMALL),
    ]


def _solution_marks(report: Report) -> list[Mark]:
    return [Mark(abs(e.roll_number), str(i)) for i, e in enumerate(report.result.solutions, 1)]


def _roll_axis(report: Report) -> tuple[str, tuple[float, float]]:
    res = report.result
    end = float(np.nanmax(np.abs(res.curves.roll_number))) if res.curves.t.size else 1.0
    side = "left-side leading" if res.vehicle.roll_direction < 0 else "right-side leading"
    return f"roll number at ejection, |θ|/360° (rolls; {side})", (0.0, max(end, 1e-6))


PLOT_HEIGHT: Final = 222.0
"""Height of each plot area on the plot pages [pt]."""


def roll_rate_chart(report: Report) -> Chart:
    """Fig 3: the roll rate at the templates and interpolated, with and without κ."""
    res, s = report.result, report.system
    c = res.curves
    x = np.abs(c.roll_number)
    rate = s.factor("rate")
    kappa = res.vehicle.roll_rate_scale
    series = []
    if abs(kappa - 1.0) > 1e-12:
        series.append(Series(x, c.roll_rate_unscaled / rate, "θ̇ interpolated, before κ",
                             Ink(0.8, (3.0, 2.0), grey=110)))
    series.append(Series(x, c.roll_rate / rate, f"κθ̇ interpolated (κ = {kappa:.5f})", SOLID))
    series.append(Series(np.array([abs(r.roll_number) for r in res.templates]),
                         np.array([r.roll_rate for r in res.templates]) / rate,
                         "θ̇ at the templates (Table 1)", marker="square", fill=None, size=4.5))
    xlabel, xr = _roll_axis(report)
    return Chart("Fig 3 — Roll rate", xlabel, f"roll rate ({s.label('rate')})", series,
                 height=PLOT_HEIGHT, xrange=xr, marks=_solution_marks(report))


def yaw_chart(report: Report) -> Chart:
    """Fig 4: yaw (left axis) and yaw rate (right axis)."""
    res, s = report.result, report.system
    c = res.curves
    x = np.abs(c.roll_number)
    tx = np.array([abs(r.roll_number) for r in res.templates])
    angle, rate = s.factor("angle"), s.factor("rate")
    series = [
        Series(x, c.yaw / angle, "yaw ψ (left axis)", SOLID),
        Series(tx, np.array([r.yaw for r in res.templates]) / angle, "ψ at the templates",
               marker="square", fill=0, size=4.0),
        Series(x, c.yaw_rate / rate, "yaw rate ψ̇ (right axis)", DASH, right=True),
        Series(tx, np.array([r.yaw_rate for r in res.templates]) / rate,
               "ψ̇ at the templates", marker="triangle", fill=None, size=5.0, right=True),
    ]
    xlabel, xr = _roll_axis(report)
    return Chart("Fig 4 — Yaw and yaw rate", xlabel, f"yaw ψ ({s.label('angle')})", series,
                 height=PLOT_HEIGHT, ylabel_right=f"yaw rate ψ̇ ({s.label('rate')})",
                 xrange=xr, marks=_solution_marks(report))


def por_chart(report: Report, axis: str, occupant: str | None = None) -> Chart:
    """Fig 5 (``axis`` "x") or Fig 6 ("y"): landing and points of rest over the roll
    (of the named ``occupant``, for a further occupant of a case of several)."""
    res, case, s = report.result, report.case, report.system
    c = res.curves
    x = np.abs(c.roll_number)
    k = s.factor("length")
    length = s.label("length")
    rest = (case.rest.x if axis == "x" else case.rest.y) / k
    xlabel, xr = _roll_axis(report)
    cands = res.longitudinal_candidates if axis == "x" else res.lateral_candidates
    bands = res.longitudinal_bands if axis == "x" else res.lateral_bands
    sols = res.solutions
    series = [
        Series(x, getattr(c, f"vehicle_{axis}") / k, "vehicle CG", THIN_GREY),
        Series(x, getattr(c, f"land_{axis}") / k, "landing point", DOT),
        Series(x, getattr(c, f"por_min_{axis}") / k, f"POR, μ_min = {case.slide.mu_min:g}",
               SOLID),
        Series(x, getattr(c, f"por_max_{axis}") / k, f"POR, μ_max = {case.slide.mu_max:g}",
               DASH),
        Series(np.array(xr), np.array([rest, rest]),
               f"actual POR, {axis} = {format_number(rest, 1)} {length}", DASH_DOT),
        Series(np.array([abs(cd.roll_number) for cd in cands]), np.full(len(cands), rest),
               "candidates", marker="circle", fill=None, size=5.0),
        Series(np.array([abs(e.roll_number) for e in sols]),
               np.array([(e.rest_x if axis == "x" else e.rest_y) / k for e in sols]),
               "solutions (computed POR at μ*)", marker="star", fill=0, size=8.5,
               edge=Ink(0.4), halo=True, texts=[str(i) for i in range(1, len(sols) + 1)]),
    ]
    figure = "Fig 5" if axis == "x" else "Fig 6"
    if occupant is not None:
        figure += f", occupant {occupant}"
    if axis == "x":
        title, ylabel = f"{figure} — Longitudinal: along the road", f"x, along the road ({length})"
    else:
        title, ylabel = f"{figure} — Lateral: across the road", f"y, to the left ({length})"
    spans = [Span(abs(b.start_roll_number), abs(b.end_roll_number)) for b in bands]
    return Chart(title, xlabel, ylabel, series, height=PLOT_HEIGHT, xrange=xr, spans=spans,
                 span_label="band: actual POR between the two POR curves",
                 marks=_solution_marks(report))


def plots_section(report: Report) -> list[Block]:
    """Figs 3–6, two to a page."""
    res = report.result
    note = ("Gaps are roll angles at which no ejection is possible (the portal faces the "
            "ground or the seat is below it). Dotted vertical lines mark the solutions."
            if res.solutions else
            "Gaps are roll angles at which no ejection is possible (the portal faces the "
            "ground or the seat is below it). There is no solution to mark.")
    return [
        Anchor("plots"), heading("Plots over the roll (Figs 3–6)", before=0.0),
        Paragraph(note, SMALL, after=6.0),
        roll_rate_chart(report), yaw_chart(report), PageBreak(),
        por_chart(report, "x"), por_chart(report, "y"),
    ]


def solutions_section(report: Report) -> list[Block]:
    """Table 2 with every column, the near misses, the candidates and the bands."""
    res, case, s = report.result, report.case, report.system
    out: list[Block] = [
        Anchor("table2"), heading("Ejection solutions (Table 2)" if not case.others else
                                  f"Occupant {occupant_label(case, 0)}: ejection solutions "
                                  "(Table 2)", before=0.0),
        Paragraph(f"Point of rest {report.point(case.rest.x, case.rest.y)}, tolerance "
                  f"{report.show(case.rest.tolerance, 'length', 1, True)}, occupant–ground "
                  f"friction μ_slide from {case.slide.mu_min:g} to {case.slide.mu_max:g}."),
    ]
    if res.solutions:
        cols = [Col(("#",))] + [Col(_header(c, s)) for c in SOLUTION_COLUMNS]
        rows = [[str(i)] + [c.text(e, s) for c in SOLUTION_COLUMNS]
                for i, e in enumerate(solution_rows(res), 1)]
        out.append(Table(cols, rows, caption="Table 2: ejection solutions"))
        names = "; ".join(f"{c.symbol}: {c.name}" for c in SOLUTION_COLUMNS)
        out.append(Paragraph(f"Columns — {names}.", SMALL))
        out.append(Paragraph(f"Roll numbers and angles are magnitudes; the roll is "
                             f"{direction_name(res.vehicle.roll_direction)}. The column "
                             "v_z,land is the vertical speed at landing (the paper's Table 2 "
                             "prints it under v_z,eject).", SMALL, after=8.0))
    else:
        out.append(Paragraph(f"**There is no solution:** no ejection time brings the occupant "
                             f"to rest within "
                             f"{report.show(case.rest.tolerance, 'length', 1, True)} of the "
                             "point of rest.", after=8.0))
    out.append(heading("Near misses", H2))
    if res.near_misses:
        out.append(Paragraph("Local minima of the miss distance D(t) larger than the "
                             "tolerance, by time. None of them is a solution.", SMALL))
        out.append(near_miss_table(report, res.near_misses, "Rejected minima (near misses)"))
    else:
        out.append(Paragraph("The miss distance has no other local minimum."))
    out.append(heading("Candidates and bands (Figs 5 and 6)", H2))
    along = [[str(i), format_number(abs(b.start_roll_number), 3),
              format_number(abs(b.end_roll_number), 3), f"{format_number(b.start, 4)}–"
              f"{format_number(b.end, 4)}"] for i, b in enumerate(res.longitudinal_bands, 1)]
    across = [[str(i), format_number(abs(b.start_roll_number), 3),
               format_number(abs(b.end_roll_number), 3), f"{format_number(b.start, 4)}–"
               f"{format_number(b.end, 4)}"] for i, b in enumerate(res.lateral_bands, 1)]
    if along or across:
        band_cols = (Col(("along the road (x)", "band")), Col(("", "from", "(roll #)")),
                     Col(("", "to", "(roll #)")), Col(("", "t", "(s)")))
        out.append(side_by_side(
            band_cols, along, across, "across the road (y)",
            "Bands: ejection times at which the actual point of rest lies between the μ_min "
            "and μ_max curves"))
    for label, cands in (("Along the road (x)", res.longitudinal_candidates),
                         ("Across the road (y)", res.lateral_candidates)):
        items = "; ".join(f"{format_number(abs(cd.roll_number), 3)} ({format_number(cd.t, 4)} s, "
                          f"μ {format_number(cd.mu_slide, 2)})" for cd in cands)
        out.append(Paragraph(f"**{label}, {plural(len(cands), 'candidate')}** (roll number, "
                             f"time, the μ of the curve that meets the actual point of rest)"
                             f"{': ' + items if items else ''}.", SMALL))
    if not (res.longitudinal_bands or res.lateral_bands or res.longitudinal_candidates
            or res.lateral_candidates):
        out.append(Paragraph("No point-of-rest curve meets the actual point of rest along "
                             "either axis."))
    return out
