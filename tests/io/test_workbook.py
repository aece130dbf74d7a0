"""Excel workbooks (otm.core.files.workbook): the four sheets OTM writes, lossless round
trips through .xlsx in both unit systems, templates from a reconstructionist's
own Table-1 sheet, formulas, and hostile or broken files refused
with a message that names the sheet and the cell."""

from __future__ import annotations

import dataclasses
import datetime as dt
import math
import re
import subprocess
import sys
import zipfile
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import openpyxl
import openpyxl.xml
import pytest
from openpyxl.chart import ScatterChart

from otm.core import Case, CaseError, load_case, read_case, save_case, solve
from otm.core.files import casefile, workbook, workbook_cells, workbook_open
from otm.core.files.casefile import case_digest, case_to_dict, format_case, read_example
from otm.core.files.tables import SOLUTION_COLUMNS, template_columns
from otm.core.files.workbook import (
    HEADER_ROW,
    PROGRAM,
    case_items,
    input_format,
    number_format,
    program_version,
    read_templates,
    read_workbook,
    write_workbook,
)
from otm.core.model.result import Result
from otm.core.model.units import FOOT, unit_system
from otm.core.model.vehicle import template_path

SHEETS = ["Case", "Templates", "Solutions", "POR curves"]
FIRST = HEADER_ROW + 1  # the first data row of every sheet OTM writes


@pytest.fixture(scope="module")
def case() -> Case:
    case, notes = read_example()
    assert notes == []
    return case


@pytest.fixture(scope="module")
def result(case: Case) -> Result:
    return solve(case)


@pytest.fixture(scope="module")
def book_path(tmp_path_factory: pytest.TempPathFactory, case: Case, result: Result) -> Path:
    """The example written once as a workbook; tests copy it before changing it."""
    path = tmp_path_factory.mktemp("book") / "example.xlsx"
    write_workbook(case, result, path)
    return path


@pytest.fixture(scope="module")
def inputs_path(tmp_path_factory: pytest.TempPathFactory, case: Case) -> Path:
    """The example's inputs only (no derived sheets): quick for openpyxl to edit."""
    path = tmp_path_factory.mktemp("inputs") / "inputs.xlsx"
    path.write_bytes(workbook.workbook_bytes(case, None))
    return path


@pytest.fixture(scope="module")
def book(book_path: Path) -> Any:
    return openpyxl.load_workbook(book_path)


def xy_case(case: Case) -> Case:
    """The example with its templates given as x and y (the diagram positions)."""
    xs = [float(x) for x in template_path(case).x]
    templates = tuple(dataclasses.replace(tp, x=x, ds=None)
                      for tp, x in zip(case.templates, xs, strict=True))
    return dataclasses.replace(case, path_input="xy", templates=templates)


def numbers_of(value: object) -> list[object]:
    """Every leaf of a parsed .otm object, in order (numbers, text, flags)."""
    if isinstance(value, dict):
        return [x for k in value for x in numbers_of(value[k])]
    if isinstance(value, list):
        return [x for v in value for x in numbers_of(v)]
    return [value]


def assert_same_inputs(got: Case, expected: Case) -> None:
    """The same inputs: the same digest, and every number of the .otm object equal
    to openpyxl's 16 significant digits (a typed number comes back exactly)."""
    assert case_digest(got) == case_digest(expected)
    a, b = case_to_dict(got), case_to_dict(expected)
    assert a.keys() == b.keys()
    left, right = numbers_of(a), numbers_of(b)
    assert [x for x in left if not isinstance(x, float)] == \
        [x for x in right if not isinstance(x, float)]
    assert [x for x in left if isinstance(x, float)] == pytest.approx(
        [x for x in right if isinstance(x, float)], rel=1e-15, abs=1e-300)


def problems_of(info: pytest.ExceptionInfo[CaseError] | CaseError) -> dict[str, str]:
    """A CaseError's problems as {where: message}."""
    error = info if isinstance(info, CaseError) else info.value
    return {p.where: p.message for p in error.problems}


def rewrite_zip(source: Path, target: Path, change: Callable[[str, bytes], bytes | None]) -> None:
    """Copy a workbook's zip archive, passing each part through ``change`` (None drops it)."""
    with zipfile.ZipFile(source) as src, zipfile.ZipFile(target, "w",
                                                         zipfile.ZIP_DEFLATED) as dst:
        for info in src.infolist():
            body = change(info.filename, src.read(info))
            if body is not None:
                dst.writestr(info.filename, body)


MAIN = "http://schemas.openxmlformats.org/spreadsheetml/2006/main"
RELS = "http://schemas.openxmlformats.org/package/2006/relationships"
DOC = "http://schemas.openxmlformats.org/officeDocument/2006/relationships"
TYPES = "application/vnd.openxmlformats-officedocument.spreadsheetml"


def raw_xlsx(path: Path, sheet: bytes, shared_strings: bytes | None = None) -> None:
    """The smallest workbook Excel and openpyxl open: one sheet "Templates" with the
    XML ``sheet`` and, if given, a shared-string table."""
    strings = shared_strings is not None
    types = (f'<Types xmlns="http://schemas.openxmlformats.org/package/2006/content-types">'
             f'<Default Extension="rels" ContentType="application/vnd.openxmlformats-package.'
             f'relationships+xml"/><Default Extension="xml" ContentType="application/xml"/>'
             f'<Override PartName="/xl/workbook.xml" ContentType="{TYPES}.sheet.main+xml"/>'
             f'<Override PartName="/xl/worksheets/sheet1.xml" '
             f'ContentType="{TYPES}.worksheet+xml"/>'
             + (f'<Override PartName="/xl/sharedStrings.xml" '
                f'ContentType="{TYPES}.sharedStrings+xml"/>' if strings else "") + "</Types>")
    book = (f'<workbook xmlns="{MAIN}" xmlns:r="{DOC}"><sheets><sheet name="Templates" '
            f'sheetId="1" r:id="rId1"/></sheets></workbook>')
    book_rels = (f'<Relationships xmlns="{RELS}"><Relationship Id="rId1" '
                 f'Type="{DOC}/worksheet" Target="worksheets/sheet1.xml"/>'
                 + (f'<Relationship Id="rId2" Type="{DOC}/sharedStrings" '
                    f'Target="sharedStrings.xml"/>' if strings else "") + "</Relationships>")
    root_rels = (f'<Relationships xmlns="{RELS}"><Relationship Id="rId1" '
                 f'Type="{DOC}/officeDocument" Target="xl/workbook.xml"/></Relationships>')
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as archive:
        archive.writestr("[Content_Types].xml", types)
        archive.writestr("_rels/.rels", root_rels)
        archive.writestr("xl/workbook.xml", book)
        archive.writestr("xl/_rels/workbook.xml.rels", book_rels)
        archive.writestr("xl/worksheets/sheet1.xml", sheet)
        if shared_strings is not None:
            archive.writestr("xl/sharedStrings.xml", shared_strings)


def sheet_xml(rows: Sequence[Sequence[object]]) -> bytes:
    """A worksheet's XML: text cells inline, numbers as numbers, a shared string as ("s", i)."""
    out = [f'<worksheet xmlns="{MAIN}"><sheetData>']
    for r, row in enumerate(rows, 1):
        out.append(f'<row r="{r}">')
        for c, value in enumerate(row):
            ref = f"{'ABCDEFGH'[c]}{r}"
            if isinstance(value, tuple):
                out.append(f'<c r="{ref}" t="s"><v>{value[1]}</v></c>')
            elif isinstance(value, str):
                out.append(f'<c r="{ref}" t="inlineStr"><is><t>{value}</t></is></c>')
            else:
                out.append(f'<c r="{ref}"><v>{value}</v></c>')
        out.append("</row>")
    out.append("</sheetData></worksheet>")
    return "".join(out).encode("utf-8")


def sheet_part(path: Path, title: str) -> str:
    """The zip member that holds the sheet called ``title`` in a workbook openpyxl wrote."""
    names = openpyxl.load_workbook(path, read_only=True).sheetnames
    return f"xl/worksheets/sheet{names.index(title) + 1}.xml"


def table1_sheet(path: Path, case: Case, *, formula_at: int | None = None) -> None:
    """A reconstructionist's Table 1: a title row, shuffled and extra columns, units
    in the headers written three ways, a blank row, a total row and notes below it."""
    book = openpyxl.Workbook()
    ws = book.active
    ws.title = "Scene data"
    ws.append(["Rollover templates from the scene diagram (J. Smith)"])
    ws.append([])
    ws.append(["Yaw [deg]", "Point", "Roll (rolls)", "Notes", "Δt (s)", "Δs (ft)",
               "Speed (mph)", "Lateral y (ft)"])
    rows = case_to_dict(case)["templates"]
    for i, tp in enumerate(rows):
        ds: Any = tp["ds"]
        if formula_at == i:
            ds = f"=15+{ds - 15:g}"
        note = {0: "trip", 5: "Total loss of control"}.get(i)  # not a total row
        ws.append([tp["yaw"], i, tp["roll"], note, 0.25, ds, 60.0, tp["y"]])
        if i == 8:
            ws.append([])
    ws.append(["Total", None, None, None, 6.2, sum(t["ds"] for t in rows), None, None])
    ws.append([None, None, None, None, None, "not a number, but below the total"])
    book.save(path)


# -- the workbook OTM writes -----------------------------------------------------------


def test_defusedxml_is_active() -> None:
    assert openpyxl.xml.DEFUSEDXML is True


def test_four_sheets_each_with_a_title_block(book: Any, case: Case) -> None:
    assert book.sheetnames == SHEETS
    today = dt.date.today().isoformat()
    for ws in book.worksheets:
        assert ws["A1"].value == PROGRAM == "OTM — Occupant Trajectory Model"
        assert program_version() in ws["A2"].value
        assert today in ws["A2"].value
        assert ws["A3"].value == case.title
        assert ws.freeze_panes == f"A{FIRST}"


def test_case_sheet_holds_every_input_as_the_otm_does(book: Any, case: Case) -> None:
    ws = book["Case"]
    assert [c.value for c in ws[HEADER_ROW]] == ["Parameter", "Value", "Unit", "Key", "Notes"]
    rows = {ws.cell(r, 4).value: (ws.cell(r, 2).value, ws.cell(r, 3).value)
            for r in range(FIRST, ws.max_row + 1)}
    expected = dict(case_items(case))
    assert {k: v for k, (v, _) in rows.items()} == expected
    data = case_to_dict(case)
    assert rows["vehicle.cg_height"] == (3.5, "ft")
    # The example gives its seat as offsets from the CG: so does the sheet.
    assert rows["occupant.lateral"] == (3.25, "ft")
    assert rows["occupant.height"] == (2.5, "ft")
    assert "occupant.rho" not in rows
    assert "occupant.phi" not in rows
    assert rows["vehicle.initial_roll_rate"] == (0.0, "deg/s")
    assert rows["occupant.chi_dot"] == (0.0, "ft/s")
    assert rows["vehicle.scale_roll_rate"] == (True, None)
    assert rows["slide.mu_min"] == (0.6, None)
    # Every field of the .otm file but the templates has its row.
    flat = {f"{k}.{n}" if isinstance(v, dict) else k
            for k, v in data.items() if k != "templates"
            for n in (v if isinstance(v, dict) else [None])}
    assert flat == set(rows)


def test_templates_sheet_is_table_1(book: Any, case: Case, result: Result) -> None:
    ws = book["Templates"]
    system = unit_system("us")
    cols = template_columns("ds_y")
    assert [c.value for c in ws[HEADER_ROW]] == [c.header(system) for c in cols]
    assert [c.value for c in ws[HEADER_ROW]][:4] == ["#", "Δt (s)", "Δs (ft)", "y (ft)"]
    inputs = {"ds", "y", "roll", "yaw"}
    for j, col in enumerate(cols, 1):
        cell = ws.cell(FIRST + 1, j)
        # The paper's decimals; the inputs show up to two more where typed.
        shown = input_format if col.key in inputs else number_format
        assert cell.number_format == shown(col.decimals)
        assert ws.column_dimensions[cell.column_letter].width >= len(col.header(system))
    # Table 1, row 1: the inputs exactly as typed, the derived columns computed.
    row = {col.key: ws.cell(FIRST + 1, j).value for j, col in enumerate(cols, 1)}
    assert (row["point"], row["ds"], row["y"], row["roll"], row["yaw"]) == (1, 30.1, 0.0,
                                                                           -0.25, -59.0)
    assert row["dt"] == pytest.approx(0.309, abs=5e-4)
    assert row["roll_rate"] == pytest.approx(-290.9, abs=0.05)
    sigma = FIRST + len(case.templates)
    assert ws.cell(sigma, 1).value == "Σ"
    assert ws.cell(sigma, 2).value == pytest.approx(result.vehicle.roll_time)
    assert ws.cell(sigma, 3).value == pytest.approx(309.5)
    assert ws.cell(sigma, 3).number_format == "0.0"
    assert [input_format(d) for d in (0, 1, 2)] == ["0.##", "0.0##", "0.00##"]


def test_solutions_sheet_is_table_2(book: Any) -> None:
    ws = book["Solutions"]
    system = unit_system("us")
    heads = [c.value for c in ws[HEADER_ROW]]
    assert heads == ["#"] + [h for c in SOLUTION_COLUMNS for h in c.headers(system)]
    assert heads[-2:] == ["window from (roll #)", "window to (roll #)"]
    # Each solution's window as two numbers, around its roll number.
    for row in (FIRST, FIRST + 1):
        start, end = ws.cell(row, len(heads) - 1).value, ws.cell(row, len(heads)).value
        assert start < ws.cell(row, 2).value < end
        assert end - start < 0.05
    # Table 2 of the paper: 1.95 and 3.65 rolls, 144 and 267 ft.
    assert ws.cell(FIRST, 2).value == pytest.approx(1.95, abs=0.01)
    assert ws.cell(FIRST + 1, 2).value == pytest.approx(3.65, abs=0.01)
    assert ws.cell(FIRST, 4).value == pytest.approx(144, abs=1)
    assert ws.cell(FIRST + 1, 4).value == pytest.approx(267, abs=1)
    assert ws.cell(FIRST, 2).number_format == "0.000"
    assert ws.cell(FIRST + 2, 1).value is None
    assert "magnitudes" in ws.cell(FIRST + 3, 1).value


def test_por_curves_sheet_blank_where_no_ejection_and_charts(book: Any, case: Case,
                                                            result: Result) -> None:
    ws = book["POR curves"]
    heads = [c.value for c in ws[HEADER_ROW]]
    assert heads[:3] == ["|roll number| (roll #)", "t (s)", "vehicle x (ft)"]
    assert "POR x, μ_min 0.6 (ft)" in heads
    assert "POR y, μ_max 0.9 (ft)" in heads
    values = list(ws.iter_rows(min_row=FIRST, values_only=True))
    assert 1000 < len(values) <= 2100
    assert all(v is None or isinstance(v, (int, float)) for row in values for v in row)
    roll = [row[0] for row in values]
    assert roll == sorted(roll)
    assert roll[-1] == pytest.approx(4.0)
    por_x = heads.index("POR x, μ_min 0.6 (ft)")
    blank = [row[por_x] is None for row in values]
    assert blank[0]  # no ejection at the trip
    assert not all(blank)
    last = values[-1]
    assert last[2] == pytest.approx(result.curves.vehicle_x[-1] / FOOT)
    assert len(ws._charts) == 2
    for chart in ws._charts:
        assert isinstance(chart, ScatterChart)
        assert len(chart.series) == 4
    assert "Longitudinal" in str(ws._charts[0].title.tx.rich.p[0].r[0].t)


# -- round trips -----------------------------------------------------------------------


@pytest.mark.parametrize("units", ["us", "si"])
@pytest.mark.parametrize("path_input", ["ds_y", "xy"])
def test_otm_to_xlsx_to_otm_is_identical(tmp_path: Path, case: Case, units: str,
                                         path_input: str) -> None:
    original = dataclasses.replace(case, units=units)
    if path_input == "xy":
        original = xy_case(original)
    save_case(original, tmp_path / "a.otm")
    first = load_case(tmp_path / "a.otm")
    save_case(first, tmp_path / "b.xlsx")
    again, notes = read_workbook(tmp_path / "b.xlsx")
    assert notes == []
    assert_same_inputs(again, first)
    templates, given, _ = read_templates(tmp_path / "b.xlsx")
    assert given == path_input
    assert_same_inputs(dataclasses.replace(first, templates=templates), first)
    if (units, path_input) == ("us", "ds_y"):
        # Every number as typed: the case and its file come back exactly.
        assert again == first
        save_case(again, tmp_path / "c.otm")
        assert (tmp_path / "c.otm").read_bytes() == (tmp_path / "a.otm").read_bytes()


def test_round_trip_keeps_options_uncertainty_and_hostile_title(tmp_path: Path,
                                                               case: Case) -> None:
    vehicle = dataclasses.replace(case.vehicle, scale_roll_rate=False, path_model="polyline",
                                  initial_roll_rate=-1.75, initial_yaw_rate=0.1)
    occupant = dataclasses.replace(case.occupant, portal="trailing", chi_dot=0.1 + 0.2)
    block = {"vehicle.drag_factor": {"dist": "uniform", "min": 0.45, "max": 0.55},
             "templates.yaw": {"dist": "normal", "sd": 5.0}}
    for title, uncertainty in (('=HYPERLINK("x")', block), ("-2 rolls, “quoted”", {}),
                               ("", None)):
        changed = dataclasses.replace(case, vehicle=vehicle, occupant=occupant, title=title,
                                      uncertainty=uncertainty)
        path = tmp_path / "options.xlsx"
        save_case(changed, path)
        again, notes = read_case(path)
        assert notes == []
        assert_same_inputs(again, changed)
        assert again.title == title
        assert again.uncertainty == uncertainty


def test_formula_like_title_is_stored_as_text(tmp_path: Path, case: Case) -> None:
    title = '=HYPERLINK("http://example.com","x")'
    path = tmp_path / "title.xlsx"
    save_case(dataclasses.replace(case, title=title), path)
    with zipfile.ZipFile(path) as archive:
        sheets = [archive.read(n) for n in archive.namelist() if n.startswith("xl/worksheets/")]
    assert all(b"<f>" not in xml and b"<f " not in xml for xml in sheets)
    ws = openpyxl.load_workbook(path)["Case"]
    title_cell = next(ws.cell(r, 2) for r in range(FIRST, ws.max_row + 1)
                      if ws.cell(r, 4).value == "title")
    assert title_cell.data_type == "s"
    assert title_cell.value == title
    assert title_cell.quotePrefix
    assert ws["A3"].data_type == "s"
    assert load_case(path).title == title


def test_unsolvable_case_is_saved_with_its_inputs(tmp_path: Path, case: Case) -> None:
    broken = dataclasses.replace(case, slide=dataclasses.replace(case.slide, mu_min=1.5))
    path = tmp_path / "broken.xlsx"
    save_case(broken, path)
    book = openpyxl.load_workbook(path)
    assert "Not solved" in book["Solutions"].cell(FIRST, 1).value
    assert book["Templates"].cell(FIRST + 1, 3).value == 30.1
    assert book["Templates"].cell(FIRST + 1, 2).value is None
    with pytest.raises(CaseError) as info:
        read_workbook(path)
    (where, message), = problems_of(info).items()
    assert re.fullmatch(r"Case!B\d+", where)
    assert message.startswith("slide.mu_min: must not exceed slide.mu_max")


def test_a_save_interrupted_mid_write_leaves_the_old_file(tmp_path: Path, case: Case,
                                                         monkeypatch: pytest.MonkeyPatch
                                                         ) -> None:
    path = tmp_path / "case.xlsx"
    save_case(case, path)
    before = path.read_bytes()
    changed = dataclasses.replace(case, title="changed")

    def no_disk(_fd: int) -> None:
        raise OSError(28, "No space left on device")

    # Interrupted after the bytes went to the temporary file.
    monkeypatch.setattr(casefile.os, "fsync", no_disk)
    with pytest.raises(OSError, match="No space"):
        save_case(changed, path)
    monkeypatch.undo()
    # Interrupted while openpyxl writes the third sheet.
    from openpyxl.writer.excel import ExcelWriter

    original = ExcelWriter.write_worksheet
    calls: list[int] = []

    def fail_third(self: Any, ws: Any) -> None:
        calls.append(1)
        if len(calls) == 3:
            raise KeyboardInterrupt
        original(self, ws)

    monkeypatch.setattr(ExcelWriter, "write_worksheet", fail_third)
    with pytest.raises(KeyboardInterrupt):
        save_case(changed, path)
    assert path.read_bytes() == before
    assert [p.name for p in tmp_path.iterdir()] == ["case.xlsx"]


# -- a reconstructionist's own sheet ---------------------------------------------------


def test_table_1_sheet_of_another_layout_gives_the_example_templates(tmp_path: Path,
                                                                    case: Case) -> None:
    path = tmp_path / "smith.xlsx"
    table1_sheet(path, case)
    templates, path_input, notes = read_templates(path)
    assert templates == case.templates
    assert path_input == "ds_y"
    assert notes[0] == ("Scene data: 17 templates from rows 4–21: Δs (ft), y (ft), "
                        "roll (rolls), yaw (deg)")
    assert len(notes) == 1
    with pytest.raises(CaseError) as info:
        read_workbook(path)
    message = str(info.value)
    assert "case parameters are missing" in message
    assert "Import" in message
    assert "templates only" in message


def test_units_in_headers_are_honoured(tmp_path: Path, case: Case) -> None:
    book = openpyxl.Workbook()
    ws = book.active
    ws.append(["x [m]", "ROLL deg", "heading, rad", "y (cm)", "dθ/dt (deg/s)", "y model"])
    xs = template_path(case).x
    for tp, x in zip(case.templates, xs, strict=True):
        ws.append([float(x), math.degrees(tp.roll), tp.yaw, str(tp.y * 100), 1.0, 2.0])
    path = tmp_path / "metric.xlsx"
    book.save(path)
    templates, path_input, notes = read_templates(path, units="si")
    assert path_input == "xy"
    assert notes[0].endswith("x (m), y (cm), roll (deg), yaw (rad)")
    for got, want, x in zip(templates, case.templates, xs, strict=True):
        assert got.x == pytest.approx(x, rel=1e-12)
        assert got.ds is None
        assert (got.y, got.roll, got.yaw) == pytest.approx((want.y, want.roll, want.yaw),
                                                           rel=1e-12, abs=1e-15)


def test_lengths_without_unit_take_the_open_case_units(tmp_path: Path, case: Case) -> None:
    book = openpyxl.Workbook()
    book.active.append(["ds", "y", "roll", "yaw"])
    for tp in case_to_dict(case)["templates"]:
        book.active.append([tp["ds"], tp["y"], tp["roll"] * 360, tp["yaw"]])
    path = tmp_path / "bare.xlsx"
    book.save(path)
    templates, _, notes = read_templates(path, units="si")
    assert templates[1].ds == 30.1
    assert "Δs (m, assumed)" in notes[0]
    assert any("read in roll numbers" in n and '"(deg)"' in n for n in notes)


def test_every_unreadable_cell_is_reported_at_once(tmp_path: Path, case: Case) -> None:
    path = tmp_path / "smith.xlsx"
    table1_sheet(path, case)
    book = openpyxl.load_workbook(path)
    ws = book.active
    ws["F6"] = "abc"           # template 2, Δs
    ws["A7"] = None            # template 3, yaw
    ws["H8"] = True            # template 4, y
    ws["C9"] = "#N/A"          # template 5, roll: an Excel error value
    book.save(path)
    with pytest.raises(CaseError) as info:
        read_templates(path)
    assert problems_of(info) == {
        "Scene data!F6": '"abc" is not a number',
        "Scene data!A7": "is empty; template 3 needs Δs, y, roll and yaw",
        "Scene data!H8": "TRUE is not a number",
        "Scene data!C9": '"#N/A" is an Excel error, not a number',
    }
    assert str(info.value.problems[0]) == 'Scene data!F6: "abc" is not a number'
    assert info.value.source == str(path)


def test_problems_in_an_otm_workbook_name_sheet_and_cell(tmp_path: Path, inputs_path: Path,
                                                         case: Case) -> None:
    book = openpyxl.load_workbook(inputs_path)
    keys = {book["Case"].cell(r, 4).value: r for r in range(FIRST, 40)}
    book["Case"].cell(keys["vehicle.drag_factor"], 2).value = 0
    book["Case"].cell(keys["occupant.gamma"], 2).value = "two"
    book["Templates"]["C9"] = "abc"
    book["Templates"]["D10"] = 30.0  # template 3 moves 33 ft sideways in 18.6 ft
    path = tmp_path / "bad.xlsx"
    book.save(path)
    with pytest.raises(CaseError) as info:
        read_workbook(path)
    drag, gamma = keys["vehicle.drag_factor"], keys["occupant.gamma"]
    assert problems_of(info) == {
        f"Case!B{drag}": "vehicle.drag_factor: must be greater than 0 (is 0)",
        f"Case!B{gamma}": 'occupant.gamma: "two" is not a number',
        "Templates!C9": '"abc" is not a number',
        "Templates!D10": "template 3, y: moves 31.86 ft sideways from template 2 in only "
                         "18.6 ft of path (|Δy| must not exceed Δs)",
        "Templates!D11": "template 4, y: moves 34.09 ft sideways from template 3 in only "
                         "19.3 ft of path (|Δy| must not exceed Δs)",
    }


def test_case_sheet_unit_column_is_honoured(tmp_path: Path, inputs_path: Path,
                                            case: Case) -> None:
    book = openpyxl.load_workbook(inputs_path)
    ws = book["Case"]
    row = next(r for r in range(FIRST, 40) if ws.cell(r, 4).value == "vehicle.cg_height")
    ws.cell(row, 2).value, ws.cell(row, 3).value = 1.2, "m"
    path = tmp_path / "metric_cg.xlsx"
    book.save(path)
    assert read_workbook(path)[0].vehicle.cg_height == pytest.approx(1.2, rel=1e-15)
    ws.cell(row, 3).value = "furlong"
    book.save(path)
    with pytest.raises(CaseError, match=rf"Case!B{row}: vehicle.cg_height: the unit "
                       r'"furlong" is not one of ft, m'):
        read_workbook(path)


def test_case_sheet_as_a_person_edits_it(tmp_path: Path, inputs_path: Path,
                                         case: Case) -> None:
    book = openpyxl.load_workbook(inputs_path)
    ws = book["Case"]
    keys = {ws.cell(r, 4).value: r for r in range(FIRST, 40) if ws.cell(r, 4).value}
    ws.cell(keys["vehicle.drag_factor"], 2).value = " 0.5 "
    ws.cell(keys["vehicle.scale_roll_rate"], 2).value = "true"
    ws.cell(keys["units"], 2).value = "US"
    ws.cell(keys["title"], 2).value = None  # the title row moves to the end
    ws.cell(keys["title"], 4).value = None
    end = ws.max_row + 3
    ws.cell(end, 4).value, ws.cell(end, 2).value = "title", case.title
    ws.cell(end + 1, 4).value, ws.cell(end + 1, 2).value = "vehicle.colour", "red"
    path = tmp_path / "edited.xlsx"
    book.save(path)
    again, notes = read_workbook(path)
    # openpyxl, saving the edit, keeps 16 digits of φ (OTM writes the 17 it needs).
    assert again.occupant.phi == pytest.approx(case.occupant.phi, rel=1e-15)
    assert dataclasses.replace(again, occupant=case.occupant) == case
    assert notes == [f"Case!B{end + 1}: vehicle.colour: unknown field, ignored"]


# -- formulas --------------------------------------------------------------------------


def test_formula_is_read_from_its_saved_value(tmp_path: Path, case: Case) -> None:
    plain = tmp_path / "plain.xlsx"
    table1_sheet(plain, case, formula_at=1)  # Δs of template 1 is =15+15.1
    part = sheet_part(plain, "Scene data")
    saved = tmp_path / "saved.xlsx"

    def add_value(name: str, body: bytes) -> bytes:
        if name != part:
            return body
        patched = body.replace(b"<f>15+15.1</f><v />", b"<f>15+15.1</f><v>30.1</v>")
        assert patched != body
        return patched

    rewrite_zip(plain, saved, add_value)
    assert read_templates(saved)[0] == case.templates
    # Without a saved value (as openpyxl writes it) the cell is named.
    with pytest.raises(CaseError) as info:
        read_templates(plain)
    (where, message), = problems_of(info).items()
    assert where == "Scene data!F5"
    assert message.startswith("holds the formula =15+15.1 but no saved result")


def test_formula_without_value_in_case_sheet(tmp_path: Path, inputs_path: Path) -> None:
    book = openpyxl.load_workbook(inputs_path)
    ws = book["Case"]
    row = next(r for r in range(FIRST, 40) if ws.cell(r, 4).value == "rest.x")
    ws.cell(row, 2).value = "=300+25"
    path = tmp_path / "formula.xlsx"
    book.save(path)
    with pytest.raises(CaseError) as info:
        read_workbook(path)
    assert problems_of(info) == {
        f"Case!B{row}": "rest.x: holds the formula =300+25 but no saved result; open the "
                        "workbook in Excel or LibreOffice and save it (so the result is "
                        "stored), or type the number"}


# -- hostile and broken files ----------------------------------------------------------

BOMB = (b'<?xml version="1.0"?><!DOCTYPE lolz [<!ENTITY lol "lol">'
        + b"".join(b'<!ENTITY lol%d "%s">' % (i, (b"&lol%d;" % (i - 1) if i > 1 else b"&lol;")
                                             * 10) for i in range(1, 10))
        + b']><sst xmlns="http://schemas.openxmlformats.org/spreadsheetml/2006/main" '
          b'count="1" uniqueCount="1"><si><t>&lol9;</t></si></sst>')
XXE = (b'<?xml version="1.0"?><!DOCTYPE r [<!ENTITY xxe SYSTEM "file:///etc/passwd">]>'
       b'<worksheet xmlns="http://schemas.openxmlformats.org/spreadsheetml/2006/main">'
       b'<sheetData><row r="1"><c r="A1" t="inlineStr"><is><t>&xxe;</t></is></c></row>'
       b"</sheetData></worksheet>")


def refused(path: Path, *fragments: str, reader: Callable[[Path], object] = read_workbook
            ) -> CaseError:
    """Reading ``path`` raises a CaseError naming the file whose text has ``fragments``."""
    with pytest.raises(CaseError) as info:
        reader(path)
    text = str(info.value)
    assert info.value.source == str(path)
    for fragment in fragments:
        assert fragment in text
    return info.value


def test_xml_bomb_in_shared_strings_is_refused(tmp_path: Path,
                                               monkeypatch: pytest.MonkeyPatch) -> None:
    path = tmp_path / "bomb.xlsx"
    raw_xlsx(path, sheet_xml([[("s", 0), "y", "roll", "yaw"]]), shared_strings=BOMB)
    refused(path, "xl/sharedStrings.xml", "<!DOCTYPE", "unsafe")
    refused(path, "unsafe", reader=read_templates)
    # Behind that check, openpyxl itself refuses it through defusedxml,
    # and the reader says so if it gets that far.
    with pytest.raises(Exception, match="could not read strings") as info:
        openpyxl.load_workbook(path)
    assert workbook_open._defused(info.value)
    monkeypatch.setattr(workbook_open, "_DTD_MARKERS", ())
    refused(path, "holds XML with a DTD or entities", "unsafe")


def test_external_entity_is_refused(tmp_path: Path, book_path: Path) -> None:
    path = tmp_path / "xxe.xlsx"
    part = sheet_part(book_path, "Templates")
    rewrite_zip(book_path, path, lambda name, body: XXE if name == part else body)
    refused(path, part, "unsafe", reader=read_templates)


@pytest.mark.parametrize(("content", "message"), [
    (b"format,otm-case\nunits,us\n", "not a zip archive"),
    (b"\xd0\xcf\x11\xe0\xa1\xb1\x1a\xe1" + bytes(600), "(.xls)"),
    (b"", "not a zip archive"),
])
def test_not_a_workbook_is_refused(tmp_path: Path, content: bytes, message: str) -> None:
    path = tmp_path / "case.xlsx"
    path.write_bytes(content)
    refused(path, message)
    refused(path, message, reader=read_templates)


def test_truncated_workbook_is_refused(tmp_path: Path, book_path: Path) -> None:
    path = tmp_path / "half.xlsx"
    data = book_path.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    refused(path, "damaged or incomplete")


def test_damaged_part_is_refused(tmp_path: Path, book_path: Path) -> None:
    path = tmp_path / "broken.xlsx"
    part = sheet_part(book_path, "Case")
    rewrite_zip(book_path, path,
                lambda name, body: body[: len(body) // 2] if name == part else body)
    refused(path, "cannot be read as an Excel workbook: it is damaged")


def test_other_zip_archive_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "notes.xlsx"
    with zipfile.ZipFile(path, "w") as archive:
        archive.writestr("notes.txt", "not a workbook")
    refused(path, "is a zip archive but not an Excel workbook")


def test_file_over_20_mb_is_refused(tmp_path: Path, book_path: Path) -> None:
    path = tmp_path / "padded.xlsx"
    path.write_bytes(book_path.read_bytes())
    with path.open("r+b") as handle:
        handle.truncate(21 * 2**20)
    refused(path, "file: is 21 MB; a workbook OTM reads is at most 20 MB")
    refused(path, "at most 20 MB", reader=read_templates)


def test_zip_bomb_is_refused(tmp_path: Path, book_path: Path,
                             monkeypatch: pytest.MonkeyPatch) -> None:
    # The limit is 256 MB; a smaller one keeps the test quick.
    monkeypatch.setattr(workbook_open, "MAX_UNPACKED_BYTES", 4 * 2**20)
    path = tmp_path / "zipbomb.xlsx"
    rewrite_zip(book_path, path, lambda name, body: body + b" " * (5 * 2**20)
                if name == "xl/styles.xml" else body)
    assert path.stat().st_size < 2**20
    refused(path, "unpacks to", "zip bomb")


def table_rows(count: int) -> list[list[object]]:
    """A header and ``count`` - 1 template rows (a slow roll along a straight line)."""
    rows: list[list[object]] = [["Δs (ft)", "y (ft)", "roll", "yaw"], [0, 0, 0, 0]]
    rows += [[1.5, 0, -0.001 * i, 0] for i in range(1, count - 1)]
    return rows


def test_sheet_of_more_than_10000_templates_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "huge.xlsx"
    raw_xlsx(path, sheet_xml(table_rows(10_002)))
    error = refused(path, reader=read_templates)
    assert problems_of(error) == {
        "Templates!A10002": "more than 10,000 templates; a case has far fewer. Is this the "
                            "right workbook?"}
    raw_xlsx(path, sheet_xml(table_rows(workbook.SHEET_ROWS + 1)))
    refused(path, f"Templates: the sheet has more than {workbook.SHEET_ROWS:,} rows",
            reader=read_templates)
    raw_xlsx(path, sheet_xml(table_rows(10_001)))
    assert len(read_templates(path)[0]) == 10_000


def test_workbook_without_the_expected_sheets_or_header(tmp_path: Path,
                                                        inputs_path: Path) -> None:
    book = openpyxl.load_workbook(inputs_path)
    del book["Templates"]
    path = tmp_path / "no_templates.xlsx"
    book.save(path)
    error = refused(path)
    assert problems_of(error) == {
        "Templates": "the sheet is missing; an OTM workbook has the sheets Case and Templates"}
    empty = tmp_path / "empty.xlsx"
    openpyxl.Workbook().save(empty)
    refused(empty, "case parameters are missing", "no Case sheet")
    refused(empty, "no header row with Δs (or x), y, roll and yaw", reader=read_templates)
    book = openpyxl.load_workbook(inputs_path)
    book["Case"].cell(HEADER_ROW, 4).value = "Field"
    book["Templates"].cell(HEADER_ROW, 7).value = "Angle"
    path = tmp_path / "no_header.xlsx"
    book.save(path)
    assert problems_of(refused(path)) == {
        "Case!A1": "no header row with Key and Value columns in the first 200 rows",
        "Templates!A6": "the header row has no roll column"}
    book["Templates"].cell(HEADER_ROW, 4).value = "Lateral"
    book["Templates"].cell(HEADER_ROW, 9).value = "Heading"
    book["Templates"].cell(HEADER_ROW, 3).value = "Comment"
    book["Templates"].cell(HEADER_ROW, 1).value = "Σ"
    book.save(path)
    # Two columns left are too few to take the row for a header.
    assert problems_of(refused(path))["Templates!A1"].startswith("no header row with Δs")


# -- the command line ------------------------------------------------------------------


def otm(*args: str) -> subprocess.CompletedProcess[str]:
    script = Path(sys.executable).with_name("otm")
    command: Sequence[str] = [str(script)] if script.exists() else [sys.executable, "-m",
                                                                     "otm.gui.cli"]
    return subprocess.run([*command, *args], capture_output=True, text=True, timeout=120)


def test_otm_convert_and_solve_through_a_workbook(tmp_path: Path, case: Case) -> None:
    out, back = tmp_path / "OUT.xlsx", tmp_path / "back.otm"
    done = otm("convert", "--example", "-o", str(out))
    assert done.returncode == 0, done.stderr
    done = otm("convert", str(out), "-o", str(back))
    assert done.returncode == 0, done.stderr
    assert done.stderr == ""
    assert back.read_text(encoding="utf-8") == format_case(case)
    done = otm("solve", str(out))
    assert done.returncode == 0, done.stderr
    table2 = done.stdout.split("Table 2: ejection solutions (2;")[1].splitlines()
    assert table2[4].split()[:2] == ["1", "1.946"]
    assert table2[5].split()[:2] == ["2", "3.653"]
    book = openpyxl.load_workbook(out)
    book["Templates"]["E12"] = "fast"  # a derived column: ignored
    book["Templates"]["G12"] = "left"  # template 5, roll
    book.save(out)
    done = otm("solve", str(out))
    assert done.returncode == 2
    assert done.stderr == f'otm: {out}: Templates!G12: "left" is not a number\n'


def test_unit_table_agrees_with_the_case_units() -> None:
    # Lossless reading needs the header units to convert as the .otm reader does.
    for name in ("us", "si"):
        system = unit_system(name)
        label = system.label("length")
        assert workbook_cells._unit_factor("length", label) == system.factor("length")
        assert workbook_cells._unit_factor("roll", "roll #") == system.factor("roll")
        assert workbook_cells._unit_factor("angle", "deg") == system.factor("angle")
