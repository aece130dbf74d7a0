"""Writing OTM's workbook (:func:`otm.core.files.workbook.write_workbook`): the Case,
Templates, Solutions and POR curves sheets under their title blocks, the charts
of Figs 5–6, and the kept Monte Carlo run's sheets (:mod:`otm.core.files.workbook_run`).
Numbers are written as openpyxl writes them (16 significant digits).
"""

from __future__ import annotations

import datetime as dt
import io
import json
import math
import os
import re
from collections.abc import Sequence
from typing import Any

from openpyxl import Workbook
from openpyxl.cell.cell import ILLEGAL_CHARACTERS_RE
from openpyxl.chart import Reference, ScatterChart, Series
from openpyxl.styles import Border, Font, PatternFill, Side
from openpyxl.utils import get_column_letter
from openpyxl.worksheet.datavalidation import DataValidation

from ..analysis.run_result import UncertaintyResult
from ..model.case import Case, CaseError, Problem
from ..model.case_dict import case_to_dict
from ..model.occupants import for_occupant, occupant_count, occupant_label
from ..model.result import Result
from ..model.solutions import solve
from ..model.units import UNIT_NAMES, Quantity, unit_system
from .case_json import write_atomic
from .tables import SOLUTION_COLUMNS, Column, solution_rows, table1_sums, template_columns
from .text import direction_name
from .version import program_version
from .workbook_layout import (
    HEADER_ROW,
    MAX_ROWS,
    PROGRAM,
    SHEET_CASE,
    SHEET_CURVES,
    SHEET_SOLUTIONS,
    SHEET_TEMPLATES,
    _Param,
    _param,
    case_items,
    input_format,
    number_format,
    occupant_key,
)
from .workbook_run import (
    SHEET_RUN,
    SHEET_RUN_SOLUTIONS,
    write_run_sheets,
)

MAX_CURVE_ROWS = 2_000
"""About how many samples of the POR curves the workbook lists (of the solver's ~6,000)."""

_INPUT_FILL = PatternFill("solid", fgColor="FFF2CC")
_HEADER_FILL = PatternFill("solid", fgColor="E7E6E6")
_BOLD = Font(bold=True)
_RULE = Border(bottom=Side(style="thin"))
_TOP_RULE = Border(top=Side(style="thin"))


# -- writing ---------------------------------------------------------------------------


def write_workbook(case: Case, result: Result, path: str | os.PathLike[str],
                   kept_run: UncertaintyResult | None = None) -> None:
    """Write ``case``, its solved ``result`` and the Monte Carlo run kept with it
    (if any) to the workbook ``path``, atomically.

    The file is built in memory and then written through
    :func:`otm.core.files.casefile.write_atomic`: an interrupted save leaves the old
    file as it was. ``result`` must be ``solve(case)``.
    """
    if result.case != case:
        raise ValueError("write_workbook: the result is not the result of this case")
    data = workbook_bytes(case, result, kept_run=kept_run)
    write_atomic(path, lambda handle: handle.write(data), binary=True)


def save_workbook(case: Case, path: str | os.PathLike[str],
                  kept_run: UncertaintyResult | None = None) -> None:
    """Solve ``case`` and write it to the workbook ``path`` (``save_case`` for .xlsx),
    with the Monte Carlo run kept with it, if any.

    A case that cannot be solved is still saved: the Case and Templates
    sheets hold its inputs, the derived columns and sheets stay empty and
    say why, so that work in progress is never lost.
    """
    try:
        result: Result | None = solve(case)
        unsolved: list[Problem] = []
    except CaseError as exc:
        result, unsolved = None, exc.problems
    data = workbook_bytes(case, result, unsolved, kept_run)
    write_atomic(path, lambda handle: handle.write(data), binary=True)


def workbook_bytes(case: Case, result: Result | None, unsolved: Sequence[Problem] = (),
                   kept_run: UncertaintyResult | None = None) -> bytes:
    """The ``.xlsx`` file of ``case`` (and ``result``, if it was solved, and the
    Monte Carlo run kept with it) as bytes.

    Raises CaseError for a case of more than :data:`MAX_ROWS` templates, which a
    workbook OTM reads cannot hold.
    """
    if len(case.templates) > MAX_ROWS:
        raise CaseError([Problem("templates", f"{len(case.templates):,} templates; a workbook "
                                 f"holds at most {MAX_ROWS:,} (OTM would refuse to read it "
                                 "back): save the case as .otm")])
    return _Writer(case, result, unsolved, kept_run).build()


class _Writer:
    """Builds the four sheets of one workbook."""

    def __init__(self, case: Case, result: Result | None, unsolved: Sequence[Problem],
                 kept_run: UncertaintyResult | None = None) -> None:
        self.case = case
        self.kept_run = kept_run
        self.result = result
        self.unsolved = list(unsolved)
        self.system = unit_system(case.units if case.units in UNIT_NAMES else "us")
        self.stamp = f"Version {program_version()}, written {dt.date.today().isoformat()}"
        self.book = Workbook()

    def build(self) -> bytes:
        book = self.book
        book.remove(book.active)
        book.properties.creator = f"OTM {program_version()}"
        book.properties.title = _clean(self.case.title)
        self._case_sheet(book.create_sheet(SHEET_CASE))
        self._templates_sheet(book.create_sheet(SHEET_TEMPLATES))
        self._solutions_sheet(book.create_sheet(SHEET_SOLUTIONS))
        for i in range(1, occupant_count(self.case)):
            self._occupant_solutions(book.create_sheet(occupant_sheet_name(self.case, i)), i)
        self._curves_sheet(book.create_sheet(SHEET_CURVES))
        run = self.kept_run
        if run is not None:
            write_run_sheets(self, run, book.create_sheet(SHEET_RUN),
                             book.create_sheet(SHEET_RUN_SOLUTIONS), HEADER_ROW)
        buffer = io.BytesIO()
        book.save(buffer)
        return buffer.getvalue()

    # cells

    def text(self, ws: Any, row: int, column: int, value: str) -> Any:
        """A text cell that stays text, even if it starts with =, +, - or @."""
        cell = ws.cell(row=row, column=column)
        cell.value = clean = _clean(value)
        cell.data_type = "s"
        if clean.lstrip()[:1] in ("=", "+", "-", "@"):
            cell.quotePrefix = True
        return cell

    def number(self, ws: Any, row: int, column: int, value: float | None,
               fmt: str | None = None) -> Any:
        """A number cell; blank for None, NaN or ±inf (never a "nan" string).

        openpyxl writes 16 significant digits: a typed number is kept exactly,
        a computed one to within 1e-16 (the case's digest does not see it).
        """
        cell = ws.cell(row=row, column=column)
        if value is None or not math.isfinite(value):
            return cell
        cell.value = value
        if fmt is not None:
            cell.number_format = fmt
        return cell

    def value(self, ws: Any, row: int, column: int, value: object) -> Any:
        """A Case-sheet value as the ``.otm`` holds it: text, TRUE/FALSE or an exact number."""
        if isinstance(value, str):
            return self.text(ws, row, column, value)
        if isinstance(value, bool):
            cell = ws.cell(row=row, column=column)
            cell.value = value
            return cell
        if isinstance(value, (int, float)):
            return self.number(ws, row, column, value)
        return self.text(ws, row, column, json.dumps(value, ensure_ascii=False))

    # layout

    def title_block(self, ws: Any, caption: str) -> None:
        """Program, version and date, the case's title and what the sheet shows."""
        ws.cell(row=1, column=1, value=PROGRAM).font = Font(bold=True, size=14)
        ws.cell(row=2, column=1, value=self.stamp)
        self.text(ws, 3, 1, self.case.title or "(untitled case)").font = _BOLD
        ws.cell(row=4, column=1, value=caption).font = Font(italic=True)

    def header(self, ws: Any, headers: Sequence[str], widths: Sequence[float],
               inputs: Sequence[bool] = ()) -> None:
        """The header row, frozen and repeated on printed pages."""
        for j, (head, width) in enumerate(zip(headers, widths, strict=True), 1):
            cell = self.text(ws, HEADER_ROW, j, head)
            cell.font = _BOLD
            cell.border = _RULE
            cell.fill = _INPUT_FILL if j <= len(inputs) and inputs[j - 1] else _HEADER_FILL
            ws.column_dimensions[get_column_letter(j)].width = width
        ws.freeze_panes = ws.cell(row=HEADER_ROW + 1, column=1).coordinate
        ws.print_title_rows = f"{HEADER_ROW}:{HEADER_ROW}"

    # sheets

    def _case_sheet(self, ws: Any) -> None:
        system = self.system
        self.title_block(ws, "Case parameters, in the case's units, as the .otm file holds "
                         "them; the Key column is what OTM reads back")
        self.header(ws, ["Parameter", "Value", "Unit", "Key", "Notes"], [44, 24, 9, 30, 50])
        occupant = self.case.occupant
        for i, (key, value) in enumerate(case_items(self.case)):
            row = HEADER_ROW + 1 + i
            spec = _param(key) or _Param(key, "text")
            index, inner = occupant_key(key)
            label = spec.label if not inner.startswith("uncertainty.") else \
                f"Uncertainty of {inner.removeprefix('uncertainty.')}"
            if index is not None and index < occupant_count(self.case):
                label = f"{occupant_label(self.case, index)}: {label}"
            self.text(ws, row, 1, label)
            cell = self.value(ws, row, 2, value)
            cell.fill = _INPUT_FILL
            if spec.kind == "number" and spec.quantity != "none":
                self.text(ws, row, 3, system.label(spec.quantity))
            self.text(ws, row, 4, key).font = Font(color="595959")
            note = spec.note
            if key == "occupant.rho" and math.isfinite(occupant.lateral):
                length = system.label("length")
                note = (f"{note}; seat offsets: {system.from_si(occupant.lateral, 'length'):.3g} "
                        f"{length} left, {system.from_si(occupant.height, 'length'):.3g} "
                        f"{length} up")
            if note:
                self.text(ws, row, 5, note)
            if spec.options:
                choice = DataValidation(type="list", formula1=f'"{",".join(spec.options)}"',
                                        allow_blank=False)
                ws.add_data_validation(choice)
                choice.add(cell)

    def _templates_sheet(self, ws: Any) -> None:
        case, result, system = self.case, self.result, self.system
        segments = any(tp.drag_factor is not None for tp in case.templates)
        cols = template_columns(case.path_input, segments)
        inputs = {"x", "y", "roll", "yaw", "drag_factor"} if case.path_input == "xy" else \
            {"ds", "y", "roll", "yaw", "drag_factor"}
        length = system.label("length")
        self.title_block(ws, f"Table 1: vehicle templates, lengths in {length}, angles in "
                         "degrees, roll in roll numbers; shaded columns are the inputs")
        heads = [c.header(system) for c in cols]
        self.header(ws, heads, [max(len(h) + 3, 9) for h in heads],
                    [c.key in inputs for c in cols])
        typed = case_to_dict(case)["templates"]
        derived = result.templates if result is not None else ()
        first = HEADER_ROW + 1
        for i, given in enumerate(typed):
            row = first + i
            for j, col in enumerate(cols, 1):
                fmt = number_format(col.decimals)
                if col.key in inputs:
                    # The paper's decimals, and up to two more where a user typed them.
                    self.number(ws, row, j, given.get(col.key),
                                input_format(col.decimals)).fill = _INPUT_FILL
                elif col.key == "point":
                    self.number(ws, row, j, i, fmt)
                elif i < len(derived):
                    self.number(ws, row, j, col.value(derived[i], system), fmt)
        sigma = first + len(typed)
        sums = table1_sums(result.vehicle) if result is not None else {}
        for j, col in enumerate(cols, 1):
            ws.cell(row=sigma, column=j).border = _TOP_RULE
            if col.key == "point":
                self.text(ws, sigma, j, "Σ").font = _BOLD
            elif col.key in sums:
                self.number(ws, sigma, j, system.from_si(sums[col.key], col.quantity),
                            number_format(col.decimals))
        self._summary(ws, sigma + 2)

    def _summary(self, ws: Any, row: int) -> None:
        result, system = self.result, self.system
        if result is None:
            self._unsolved(ws, row)
            return
        v = result.vehicle
        length, road = system.label("length"), system.label("road_speed")

        def show(value: float, quantity: Quantity, decimals: int) -> str:
            return f"{system.from_si(value, quantity):.{decimals}f}"

        lines = [
            f"Trip speed {show(v.trip_speed, 'road_speed', 1)} {road}, roll time "
            f"{v.roll_time:.2f} s, roll distance {show(v.roll_distance, 'length', 1)} {length}, "
            f"{abs(v.total_roll) / (2 * math.pi):.2f} rolls, {direction_name(v.roll_direction)}.",
            (f"Roll-rate scale κ = {v.roll_rate_scale_eq10:.5f} (applied)"
             if self.case.vehicle.scale_roll_rate else
             f"Roll-rate scale κ = 1 (off; Eq 10 would give {v.roll_rate_scale_eq10:.5f})")
            + f"; path model {self.case.vehicle.path_model}: the path ends at "
            f"({show(v.path_end_x, 'length', 1)}, {show(v.path_end_y, 'length', 1)}) {length}.",
        ]
        for k, line in enumerate(lines):
            self.text(ws, row + k, 1, line)

    def _unsolved(self, ws: Any, row: int) -> None:
        self.text(ws, row, 1, "Not solved: the case has problems, so the derived values "
                  "are left empty.").font = _BOLD
        for k, problem in enumerate(self.unsolved[:20], 1):
            self.text(ws, row + k, 1, str(problem))

    def _occupant_solutions(self, ws: Any, index: int) -> None:
        """Table 2 of occupant ``index`` (from 1) of a case of several."""
        view = for_occupant(self.case, index)
        try:
            result: Result | None = solve(view)
        except CaseError:
            result = None
        self._solutions_sheet(ws, view, result)

    def _solutions_sheet(self, ws: Any, case: Case | None = None,
                         result: Result | None = None) -> None:
        if case is None:
            case, result = self.case, self.result
        system = self.system
        length = system.label("length")
        n = len(result.solutions) if result is not None else 0

        def show(value: float) -> str:
            return f"{system.from_si(value, 'length'):.1f}"

        whose = f", occupant {case.occupant_name}" if self.case.others else ""
        self.title_block(ws, f"Table 2{whose}: ejection solutions ({n}; point of rest "
                         f"({show(case.rest.x)}, {show(case.rest.y)}) {length}, tolerance "
                         f"{show(case.rest.tolerance)} {length}, μ_slide "
                         f"{case.slide.mu_min:g}–{case.slide.mu_max:g})")
        cols: tuple[Column, ...] = SOLUTION_COLUMNS
        heads = ["#"] + [h for c in cols for h in c.headers(system)]
        self.header(ws, heads, [max(len(h) + 3, 8) for h in heads])
        first = HEADER_ROW + 1
        if result is None:
            self._unsolved(ws, first)
            return
        for k, solution in enumerate(solution_rows(result)):
            self.number(ws, first + k, 1, k + 1, "0")
            cells = [(v, c.decimals) for c in cols for v in c.values(solution, system)]
            for j, (value, decimals) in enumerate(cells, 2):
                self.number(ws, first + k, j, value, number_format(decimals))
        note = (f"Roll numbers and angles are magnitudes; the roll is "
                f"{direction_name(result.vehicle.roll_direction)}." if n else
                "No ejection time brings the occupant within the tolerance of the point of rest.")
        self.text(ws, first + n + 1, 1, note)

    def _curves_sheet(self, ws: Any) -> None:
        case, result, system = self.case, self.result, self.system
        length = system.label("length")
        self.title_block(ws, "Points of rest over the roll (the paper's Figs 5–6), in "
                         f"{length}; blank where no ejection is admissible")
        lo, hi = f"{case.slide.mu_min:g}", f"{case.slide.mu_max:g}"
        heads = ["|roll number| (roll #)", "t (s)", f"vehicle x ({length})",
                 f"vehicle y ({length})", f"landing x ({length})", f"landing y ({length})",
                 f"POR x, μ_min {lo} ({length})", f"POR y, μ_min {lo} ({length})",
                 f"POR x, μ_max {hi} ({length})", f"POR y, μ_max {hi} ({length})",
                 f"actual POR x ({length})", f"actual POR y ({length})"]
        self.header(ws, heads, [max(len(h) + 2, 10) for h in heads])
        if result is None:
            self._unsolved(ws, HEADER_ROW + 1)
            return
        c = result.curves
        rest_x = system.from_si(case.rest.x, "length")
        rest_y = system.from_si(case.rest.y, "length")
        series = [(c.vehicle_x, c.vehicle_y), (c.land_x, c.land_y), (c.por_min_x, c.por_min_y),
                  (c.por_max_x, c.por_max_y)]
        factor = system.factor("length")
        keep = curve_samples(c.admissible)
        columns = [[abs(float(c.roll_number[i])) for i in keep], [float(c.t[i]) for i in keep]]
        for xs, ys in series:
            columns.append([float(xs[i]) / factor for i in keep])
            columns.append([float(ys[i]) / factor for i in keep])
        formats = ["0.000", "0.0000"] + ["0.00"] * (len(heads) - 2)
        first = HEADER_ROW + 1
        for k in range(len(keep)):
            row = first + k
            for j, values in enumerate(columns, 1):
                self.number(ws, row, j, values[k], formats[j - 1])
            self.number(ws, row, 11, rest_x, "0.00")
            self.number(ws, row, 12, rest_y, "0.00")
        last = first + len(keep) - 1
        if not keep:
            return
        roll = Reference(ws, min_col=1, min_row=first, max_row=last)
        anchor = get_column_letter(len(heads) + 2)
        ws.add_chart(self._chart(ws, roll, last, [3, 7, 9, 11],
                                 "Longitudinal point of rest over the roll (Fig 5)",
                                 f"x ({length})"), f"{anchor}{HEADER_ROW}")
        ws.add_chart(self._chart(ws, roll, last, [4, 8, 10, 12],
                                 "Lateral point of rest over the roll (Fig 6)",
                                 f"y ({length})"), f"{anchor}{HEADER_ROW + 24}")

    def _chart(self, ws: Any, roll: Reference, last: int, columns: Sequence[int],
               title: str, axis: str) -> ScatterChart:
        chart = ScatterChart()
        chart.title = title
        chart.style = 2
        chart.height, chart.width = 11.0, 22.0
        chart.x_axis.title = "|roll number|"
        chart.y_axis.title = axis
        # openpyxl 3.1 hides both axes unless told otherwise.
        chart.x_axis.delete = False
        chart.y_axis.delete = False
        chart.x_axis.scaling.min = 0
        chart.x_axis.axPos = "b"
        # Each axis at the other's minimum: lateral positions are negative.
        chart.x_axis.crosses = "min"
        chart.y_axis.crosses = "min"
        chart.display_blanks = "gap"
        chart.legend.position = "b"
        for column in columns:
            values = Reference(ws, min_col=column, min_row=HEADER_ROW, max_row=last)
            line = Series(values, roll, title_from_data=True)
            line.marker.symbol = "none"
            line.smooth = False
            chart.series.append(line)
        return chart


def occupant_sheet_name(case: Case, index: int) -> str:
    """The name of occupant ``index``'s Solutions sheet (from the second occupant):
    "Solutions NAME", at most 31 characters, none of those a sheet name cannot hold."""
    name = re.sub(r"[\[\]:*?/\\']", "_", occupant_label(case, index))
    return f"{SHEET_SOLUTIONS} {index + 1} {name}"[:31].rstrip()


def curve_samples(admissible: Sequence[bool] | Any, most: int = MAX_CURVE_ROWS) -> list[int]:
    """Indices of the solver's samples that the POR curves sheet lists.

    Every k-th sample, k chosen so that about ``most`` rows remain, and the
    samples on both sides of each change of admissibility, so that the blank
    gaps start and end where the solver's do, and the last sample.
    """
    n = len(admissible)
    if n == 0:
        return []
    step = max(1, math.ceil(n / most))
    keep = set(range(0, n, step)) | {n - 1}
    for i in range(1, n):
        if bool(admissible[i]) != bool(admissible[i - 1]):
            keep.update((i - 1, i))
    return sorted(keep)


_SURROGATE = re.compile("[\ud800-\udfff]")


def _clean(text: str) -> str:
    """``text`` without the control characters an .xlsx cannot hold, and with U+FFFD
    for a lone surrogate (``"\\ud800"`` in a JSON file), which no XML can hold."""
    return _SURROGATE.sub("\ufffd", ILLEGAL_CHARACTERS_RE.sub("", text))


