"""The printed report (gui/report.py): ``otm report`` and ``write_pdf`` write a
complete, exact, reproducible PDF on Letter or A4; tables split with their
header repeated; nothing leaves the page; print and preview paint the same
pages. The PDFs are read back with poppler's pdfinfo, pdftotext and pdffonts.
"""

from __future__ import annotations

import dataclasses
import math
import os
import re
import shutil
import subprocess
import sys
import unicodedata
from datetime import UTC, datetime, timedelta, timezone
from pathlib import Path
from typing import Any

import pytest

from otm.core import Case, solve
from otm.core.files.casefile import case_digest, read_example
from otm.core.files.tables import SOLUTION_COLUMNS
from otm.core.model.case import Template
from otm.core.model.edit import with_path_input
from otm.core.model.units import FOOT

ROOT = Path(__file__).resolve().parents[2]
TITLE = "Four-roll SUV, occupant 3L, left rear cargo window"
DATE = re.compile(r"\d{4}-\d{2}-\d{2}([ T]\d{2}:\d{2}(:\d{2})?([+-]\d{2}:?\d{2}|Z)?)?")


# Helpers ---------------------------------------------------------------------
def tool(name: str) -> str:
    """A poppler tool; the tests need them (``apt-get install poppler-utils``)."""
    found = shutil.which(name)
    if found is None:
        pytest.fail(f"{name} is not installed; install poppler-utils "
                    "(apt-get install -y poppler-utils)")
    return found


def otm_command() -> list[str]:
    """The installed ``otm`` script, or the module if the script is not there."""
    script = Path(sys.executable).with_name("otm")
    return [str(script)] if script.exists() else [sys.executable, "-m", "otm.gui.cli"]


def run_otm(*args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    """``otm ARGS`` in a new process without a display."""
    env = dict(os.environ, QT_QPA_PLATFORM="offscreen")
    return subprocess.run([*otm_command(), *args], cwd=cwd, env=env, capture_output=True,
                          text=True, timeout=120)


def pdfinfo(path: Path) -> dict[str, str]:
    """pdfinfo's fields."""
    out = subprocess.run([tool("pdfinfo"), str(path)], capture_output=True, text=True,
                         check=True).stdout
    return {k.strip(): v.strip() for k, _, v in (line.partition(":") for line in
                                                  out.splitlines()) if v}


def page_size(path: Path) -> tuple[float, float]:
    """The first page's size [pt] as pdfinfo reports it."""
    m = re.match(r"([\d.]+) x ([\d.]+) pts", pdfinfo(path)["Page size"])
    assert m, pdfinfo(path)
    return float(m.group(1)), float(m.group(2))


def pdftext(path: Path) -> str:
    """The PDF's text as laid out (a table row stays one line), NFKC-normalised (Qt sets
    ligatures such as "ﬁ")."""
    out = subprocess.run([tool("pdftotext"), "-layout", str(path), "-"], capture_output=True,
                         text=True, check=True).stdout
    return unicodedata.normalize("NFKC", out)


def pages_of(text: str) -> list[str]:
    """pdftotext's text cut at form feeds, one string per page."""
    pages = text.split("\f")
    return pages[:-1] if pages and not pages[-1].strip() else pages


def flat(text: str) -> str:
    """Text with every run of white space made one space (lines rejoined)."""
    return " ".join(text.split())


def masked(text: str) -> str:
    """Text with dates and times replaced by a placeholder."""
    return DATE.sub("<date>", text)


def word_boxes(path: Path) -> list[tuple[int, float, float, dict[str, float], str]]:
    """(page, width, height, box, word) for every word pdftotext finds."""
    out = subprocess.run([tool("pdftotext"), "-bbox", str(path), "-"], capture_output=True,
                         text=True, check=True).stdout
    boxes = []
    page, width, height = 0, 0.0, 0.0
    for line in out.splitlines():
        m = re.search(r'<page width="([\d.]+)" height="([\d.]+)"', line)
        if m:
            page += 1
            width, height = float(m.group(1)), float(m.group(2))
            continue
        m = re.search(r'<word xMin="([-\d.]+)" yMin="([-\d.]+)" xMax="([-\d.]+)" '
                      r'yMax="([-\d.]+)">(.*)</word>', line)
        if m:
            box = dict(zip(("x0", "y0", "x1", "y1"), map(float, m.groups()[:4]), strict=True))
            boxes.append((page, width, height, box, m.group(5)))
    return boxes


def moved_rest(case: Case, x_ft: float, y_ft: float) -> Case:
    """The case with the occupant's point of rest at (x, y) ft."""
    return dataclasses.replace(case, rest=dataclasses.replace(case.rest, x=x_ft * FOOT,
                                                              y=y_ft * FOOT))


def forty_templates(case: Case) -> Case:
    """A solvable case with 40 templates: 39 steps of 8 ft, 0.1 roll each."""
    rows = [Template(ds=0.0, y=0.0, roll=0.0, yaw=math.radians(-45.0))]
    for i in range(1, 40):
        rows.append(Template(ds=8 * FOOT, y=-0.9 * i * FOOT, roll=-0.2 * math.pi * i,
                             yaw=math.radians(-45.0 - 3.0 * i)))
    return moved_rest(dataclasses.replace(case, templates=tuple(rows),
                                          title="Forty templates"), 330.0, -30.0)


# Fixtures --------------------------------------------------------------------
@pytest.fixture(scope="module")
def example() -> Case:
    """The bundled paper case."""
    return read_example()[0]


@pytest.fixture(scope="module")
def cli_reports(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    """``otm report --example`` on Letter (the default) and on A4."""
    folder = tmp_path_factory.mktemp("cli")
    out = {}
    for paper, args in (("letter", ()), ("a4", ("--paper", "a4"))):
        name = f"r-{paper}.pdf"
        proc = run_otm("report", "--example", "-o", name, *args, cwd=folder)
        assert proc.returncode == 0, proc.stdout + proc.stderr
        out[paper] = folder / name
    return out


@pytest.fixture(scope="module")
def letter_text(cli_reports: dict[str, Path]) -> str:
    """The Letter report's text."""
    return pdftext(cli_reports["letter"])


@pytest.fixture(scope="module")
def no_solution_pdf(tmp_path_factory: pytest.TempPathFactory, example: Case) -> Path:
    """The report of the paper case with the point of rest moved far away."""
    from otm.gui.report import write_pdf

    path = tmp_path_factory.mktemp("none") / "none.pdf"
    case = moved_rest(example, 900.0, 300.0)
    assert solve(case).solutions == ()
    write_pdf(case, path)
    return path


@pytest.fixture(scope="module")
def forty_pdf(tmp_path_factory: pytest.TempPathFactory, example: Case) -> Path:
    """The report of a case with 40 templates."""
    from otm.gui.report import write_pdf

    path = tmp_path_factory.mktemp("forty") / "forty.pdf"
    write_pdf(forty_templates(example), path)
    return path


@pytest.fixture(scope="module")
def long_title_pdf(tmp_path_factory: pytest.TempPathFactory, example: Case) -> Path:
    """The paper case with a title far longer than a line, on A4."""
    from otm.gui.report import write_pdf

    path = tmp_path_factory.mktemp("long") / "long.pdf"
    title = " ".join(f"Rollover case number {i} of a long series, with a long name;"
                     for i in range(8))
    write_pdf(dataclasses.replace(example, title=title), path, paper="a4")
    return path


# The command line ----------------------------------------------------------------
def test_otm_report_writes_a_letter_pdf_of_several_pages(cli_reports: dict[str, Path]):
    info = pdfinfo(cli_reports["letter"])
    assert int(info["Pages"]) >= 5
    assert page_size(cli_reports["letter"]) == pytest.approx((612.0, 792.0), abs=0.5)


def test_otm_report_paper_a4(cli_reports: dict[str, Path]):
    assert page_size(cli_reports["a4"]) == pytest.approx((595.0, 842.0), abs=0.5)
    assert int(pdfinfo(cli_reports["a4"])["Pages"]) >= 5


def test_report_text_has_the_answers(letter_text: str, example: Case):
    text = flat(letter_text)
    assert TITLE in text
    for roll in ("1.95", "3.65", "1.946", "3.653"):  # Table 2 of the paper, this project's fit
        assert roll in text
    assert "Trip speed 68.0 mph" in text
    assert "roll time 6.20 s" in text
    assert case_digest(example) in text


def test_table_2_gives_each_solutions_window(letter_text: str):
    table2 = flat(letter_text).split("Table 2: ejection solutions", 1)[1]
    assert "window" in table2.split("1.946", 1)[0]  # a column heading before the rows
    assert "1.938–1.954" in table2
    assert "3.642–3.666" in table2
    assert "solution window: the roll numbers from and to which" in table2


def test_every_page_says_page_n_of_m(cli_reports: dict[str, Path], letter_text: str):
    count = int(pdfinfo(cli_reports["letter"])["Pages"])
    pages = pages_of(letter_text)
    assert len(pages) == count
    assert f"page 1 of {count}" in letter_text
    for n, page in enumerate(pages, 1):
        assert f"page {n} of {count}" in page
        assert f"OTM — Occupant Trajectory Model {program()}" in page
        assert TITLE in flat(page)
        assert DATE.search(page)


def program() -> str:
    from otm.gui.report import program_version

    return program_version()


def test_sections_come_in_order(letter_text: str):
    text = flat(letter_text)
    order = ["The question", "The answer: 2 ejection solutions", "Inputs", "Vehicle",
             "Occupant", "Table 1: vehicle templates", "Σ 6.203 309.5", "Fig 3 — Roll rate",
             "Fig 4 — Yaw and yaw rate", "Fig 5 — Longitudinal", "Fig 6 — Lateral",
             "Table 2: ejection solutions", "Near misses", "Candidates and bands",
             "Solution 1: ejection at 1.946 rolls", "Solution 2: ejection at 3.653 rolls",
             "Method", "Interpretations this program makes", "Reference", "Audit"]
    at = 0
    for item in order:
        found = text.find(item, at)
        assert found >= 0, f"{item!r} missing after position {at}"
        at = found


def test_inputs_as_entered_and_derived_values_to_four_figures(letter_text: str):
    page = flat(pages_of(letter_text)[1])
    assert "ρ cos φ 3.25 ft" in page  # the example's seat is entered as its offsets
    assert "ρ 4.100 † ft" in page
    assert "φ 37.57 † deg" in page
    assert "4.10030486671" not in page
    assert "derived from the others, to 4 significant figures" in page
    assert re.search(r"\d\.\d{7,}", flat(letter_text)) is None  # no long decimals anywhere


def test_summary_page_answers_the_questions(letter_text: str):
    first = flat(pages_of(letter_text)[0])
    for value in ("1.946", "1.6682", "49.7", "64.2", "-6.0", "-15.9", "39.1", "141.1",
                  "0.686", "3.653", "3.9191", "25.1", "27.6", "22.4", "45.0", "13.4",
                  "0.600"):
        assert value in first
    # One name and one precision per quantity: θ in roll numbers, to 3 decimals.
    assert "roll number 1.95" not in first
    assert " 1.95 " not in first.replace("1.95 rolls (misses", "")
    assert "Trip speed 68.0 mph, roll time 6.20 s" in first
    assert "6.0° below the horizontal" in first
    assert "22.4° above the horizontal" in first


def test_inputs_are_listed_with_the_model_options(letter_text: str):
    text = flat(letter_text)
    for item in ("drag factor (Eqs 1–5) μ 0.5", "height of the centre of mass z0 3.5 ft",
                 "path model (Eqs 6–9) interpolated", "roll-rate scale (Eq 10) κ applied, "
                 "0.90698", "least occupant–ground friction μ_min 0.6",
                 "along the road x 325 ft", "match tolerance 2 ft", "portal leading side",
                 "units US"):
        assert item in text, item
    assert "exactly as entered" in text  # the paper's inputs fit Table 1's decimals


def test_table_1_and_table_2_have_their_rows_and_columns(letter_text: str):
    text = flat(letter_text)
    assert "16 2.107 35.7 -43.50 0.0 -16.27 -4.00 -42.7 -177.0 -8.1" in text  # Table 1, row 16
    assert "1 1.946 701 144.1 49.7 -6.0 64.2 -15.9 6.93 39.1 141.1 180.2 1.6682 0.686 0.00" in text
    assert "2 3.653 1315 267.5 25.1 22.4 27.6 -15.9 8.42 45.0 13.4 58.3 3.9191 0.600 0.15" in text
    table2 = next(p for p in pages_of(letter_text) if "Table 2: ejection solutions" in p)
    for column in SOLUTION_COLUMNS:
        assert unicodedata.normalize("NFKC", column.symbol) in table2, column.symbol


def test_plots_and_views_are_drawn_for_each_solution(letter_text: str):
    text = flat(letter_text)
    for fig in ("Fig 3", "Fig 4", "Fig 5", "Fig 6"):
        assert text.count(fig) >= 1
    assert "solutions (computed POR at μ*)" in text
    assert "actual POR, x = 325.0 ft" in text
    assert "actual POR, y = -34.0 ft" in text
    for n in (1, 2):
        assert f"Top view — solution {n}" in text
    assert text.count("Side view — height along the flight") == 2
    assert text.count("Detail at the point of rest") == 2
    assert "h_max = 6.93 ft" in text
    assert "h_max = 8.42 ft" in text


def test_method_page_names_the_equations_the_paper_and_this_cases_choices(letter_text: str):
    text = flat(letter_text)
    for eqs in ("Eqs 1–10", "Eqs 11–23", "Eqs 27–32", "Eqs 24–26, 33–38"):
        assert eqs in text
    assert "C. B. Hovey, M. L. Kaplan, R. L. Piziali" in text
    assert ("Occupant Trajectory Model using Case-Specific Accident Reconstruction Data for "
            "Vehicle Position, Roll, and Yaw") in text
    assert "the path ends at (306.0, -38.8) ft and the last template is at (305.0, -43.5) ft" \
        in text
    assert "κ = 0.90698 is applied" in text
    assert "4 admissible windows" in text
    assert "μ* is the friction" in text
    assert "no larger than the tolerance, 2.0 ft here" in text


def test_audit_block_has_version_time_and_hash(letter_text: str, example: Case):
    audit = flat(letter_text[letter_text.rindex("Audit"):])
    assert f"version {program()}" in audit
    assert re.search(r"report made \d{4}-\d{2}-\d{2} \d{2}:\d{2}:\d{2}", audit)
    assert f"SHA-256 of the inputs {case_digest(example)}" in audit


def test_fonts_are_embedded(cli_reports: dict[str, Path]):
    out = subprocess.run([tool("pdffonts"), str(cli_reports["letter"])], capture_output=True,
                         text=True, check=True).stdout
    rows = out.splitlines()[2:]
    assert rows, out
    assert any("DejaVu" in row for row in rows)
    for row in rows:
        assert " yes " in row, row  # embedded


# Layout ----------------------------------------------------------------------
def test_long_template_table_splits_with_its_header_repeated(forty_pdf: Path):
    pages = pages_of(pdftext(forty_pdf))
    parts = [p for p in pages if "Table 1: vehicle templates" in p]
    assert len(parts) >= 2
    for page in parts:
        assert "dψ/dt" in page
        assert "(deg/s)" in page
    text = "\f".join(pages)
    assert text.count("dψ/dt") == len(parts)
    assert "(continued)" in flat(parts[1])
    sigma = re.compile(r"^\s*Σ\s+\d", re.MULTILINE)  # the Σ row, only under the last part
    assert sigma.search(parts[-1])
    assert not any(sigma.search(p) for p in parts[:-1])
    rows = flat(" ".join(parts))
    for i in (0, 20, 39):
        assert re.search(rf"(^| ){i} \d\.\d{{3}} ", rows), i


def test_text_never_leaves_the_page_margins(cli_reports: dict[str, Path], forty_pdf: Path,
                                            long_title_pdf: Path, no_solution_pdf: Path):
    from otm.gui.report import MARGIN

    for path in (*cli_reports.values(), forty_pdf, long_title_pdf, no_solution_pdf):
        boxes = word_boxes(path)
        assert boxes
        for page, width, height, box, word in boxes:
            where = f"{path.name} page {page}: {word!r} at {box}"
            assert box["x0"] >= MARGIN - 1.0, where
            assert box["x1"] <= width - MARGIN + 1.0, where
            assert box["y0"] >= MARGIN - 1.0, where
            assert box["y1"] <= height - MARGIN + 1.0, where


def test_a_long_title_wraps_on_the_first_page(long_title_pdf: Path):
    title = " ".join(f"Rollover case number {i} of a long series, with a long name;"
                     for i in range(8))
    first = flat(pages_of(pdftext(long_title_pdf))[0])
    assert title in first
    assert page_size(long_title_pdf) == pytest.approx((595.0, 842.0), abs=0.5)


def test_laid_out_blocks_fit_their_pages(qapp: Any, example: Case):
    from otm.gui.report import PAPERS, Report, page_layout

    for case in (example, forty_templates(example), moved_rest(example, 900.0, 300.0)):
        report = Report(case)
        for paper in PAPERS:
            rect = page_layout(paper).paintRect()
            pageset = report.layout(rect.width(), rect.height())
            assert pageset.pages
            for page in pageset.pages:
                assert any(block.height(rect.width()) > 0 for block, _ in page.placed), \
                    "an empty page"
                for block, y in page.placed:
                    bottom = y + block.height(rect.width()) - block.after
                    assert bottom <= pageset.body_height + 1e-6, (paper, type(block).__name__)


def test_wrapped_lines_fit_their_width(qapp: Any):
    from otm.gui.report import BODY, fonts, parse_runs, wrap

    text = ("A **bold** start, then __italic__ words and a word far too long for any line: "
            + "x" * 300 + " and the end.")
    for width in (60.0, 150.0, 400.0):
        lines = wrap(parse_runs(text, BODY), width)
        assert len(lines) > 1
        for line in lines:
            assert line.width <= width + 0.01
        joined = "".join(t for line in lines for _, t, _ in line.pieces)
        assert joined.replace(" ", "") == text.replace("**", "").replace("__", "").replace(
            " ", "")
    assert fonts().width("abc", BODY) > 0


# Content for other cases ---------------------------------------------------------
def test_a_case_without_a_solution_still_gets_a_complete_report(no_solution_pdf: Path,
                                                                example: Case):
    assert int(pdfinfo(no_solution_pdf)["Pages"]) >= 5
    text = flat(pdftext(no_solution_pdf))
    assert "The answer: no ejection solution" in text
    assert "There is no solution: no ejection time brings the occupant to rest within 2.0 ft" \
        in text
    near = sorted(solve(moved_rest(example, 900.0, 300.0)).near_misses, key=lambda m: m.miss)
    assert near
    assert "Closest near misses (not solutions)" in text
    for m in near[:3]:
        assert f"{abs(m.roll_number):.3f}" in text
    assert "NOT a solution" in text
    for section in ("Inputs", "Table 1: vehicle templates", "Fig 5", "Method", "Audit"):
        assert section in text
    assert case_digest(moved_rest(example, 900.0, 300.0)) in text


def test_si_case_and_xy_polyline_case(qapp: Any, tmp_path: Path, example: Case):
    from otm.gui.report import write_pdf

    si = dataclasses.replace(example, units="si")
    write_pdf(si, tmp_path / "si.pdf", paper="a4")
    text = flat(pdftext(tmp_path / "si.pdf"))
    assert "km/h" in text
    assert "(m)" in text
    assert "Trip speed 109.5 km/h" in text  # 68.0 mph
    assert "Templates as entered" in text  # metres need more digits than Table 1 shows

    xy = dataclasses.replace(with_path_input(example, "xy"), vehicle=dataclasses.replace(
        example.vehicle, path_model="polyline", scale_roll_rate=False))
    write_pdf(xy, tmp_path / "xy.pdf")
    text = flat(pdftext(tmp_path / "xy.pdf"))
    assert "template positions given as x and y" in text
    assert "The path model is polyline" in text
    assert "κ is off" in text


# Reproducible and atomic -------------------------------------------------------
def test_same_case_gives_the_same_text_apart_from_the_date(qapp: Any, tmp_path: Path,
                                                           example: Case):
    from otm.gui.report import write_pdf

    write_pdf(example, tmp_path / "a.pdf")
    write_pdf(example, tmp_path / "b.pdf")
    assert masked(pdftext(tmp_path / "a.pdf")) == masked(pdftext(tmp_path / "b.pdf"))

    early = datetime(2024, 1, 2, 3, 4, 5, tzinfo=UTC)
    late = datetime(2025, 6, 7, 8, 9, 10, tzinfo=timezone(timedelta(hours=-5)))
    write_pdf(example, tmp_path / "c.pdf", when=early)
    write_pdf(example, tmp_path / "d.pdf", when=late)
    c, d = pdftext(tmp_path / "c.pdf"), pdftext(tmp_path / "d.pdf")
    assert "2024-01-02" in c
    assert "2025-06-07 08:09:10-05:00" in d
    differ = [(x, y) for x, y in zip(c.splitlines(), d.splitlines(), strict=True) if x != y]
    assert differ
    assert all(DATE.search(x) and masked(x) == masked(y) for x, y in differ)


def test_write_pdf_is_atomic_when_painting_fails(qapp: Any, tmp_path: Path, example: Case,
                                                 monkeypatch: pytest.MonkeyPatch):
    from otm.gui import report

    target = tmp_path / "r.pdf"
    target.write_bytes(b"the old report")

    def broken(self: object, device: object) -> None:
        raise RuntimeError("painting failed")

    monkeypatch.setattr(report.Report, "paint", broken)
    with pytest.raises(RuntimeError, match="painting failed"):
        report.write_pdf(example, target)
    assert target.read_bytes() == b"the old report"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.pdf"]


def test_write_pdf_is_atomic_when_writing_fails(qapp: Any, tmp_path: Path, example: Case,
                                                monkeypatch: pytest.MonkeyPatch):
    from otm.gui import report

    target = tmp_path / "r.pdf"
    target.write_bytes(b"the old report")

    def half(handle: Any, data: bytes) -> None:
        handle.write(data[: len(data) // 2])
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(report.output, "_write_chunks", half)
    with pytest.raises(OSError, match="No space left"):
        report.write_pdf(example, target)
    assert target.read_bytes() == b"the old report"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.pdf"]


def test_write_pdf_replaces_an_old_file_and_rejects_other_papers(qapp: Any, tmp_path: Path,
                                                                 example: Case):
    from otm.gui.report import write_pdf

    target = tmp_path / "r.pdf"
    target.write_bytes(b"the old report")
    write_pdf(example, target, paper="a4")
    assert target.read_bytes().startswith(b"%PDF")
    assert page_size(target) == pytest.approx((595.0, 842.0), abs=0.5)
    with pytest.raises(ValueError, match="paper"):
        write_pdf(example, target, paper="legal")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.pdf"]


# Print and preview -------------------------------------------------------------
def test_print_and_preview_paint_the_same_pages_as_the_pdf(qapp: Any, tmp_path: Path,
                                                           example: Case):
    from PySide6.QtPrintSupport import QPrinter

    from otm.gui.report import Report, make_printer, preview_dialog, print_report, write_pdf

    when = datetime(2024, 1, 2, 3, 4, 5, tzinfo=UTC)
    report = Report(example, when=when)
    write_pdf(example, tmp_path / "pdf.pdf", when=when)

    printer = make_printer("letter")
    printer.setOutputFormat(QPrinter.OutputFormat.PdfFormat)
    printer.setOutputFileName(str(tmp_path / "printed.pdf"))
    print_report(report, printer)
    assert pdfinfo(tmp_path / "printed.pdf")["Pages"] == str(report.page_count("letter"))
    assert pdftext(tmp_path / "printed.pdf") == pdftext(tmp_path / "pdf.pdf")

    dialog = preview_dialog(example, None, paper="a4")
    preview = make_printer("a4")
    preview.setOutputFormat(QPrinter.OutputFormat.PdfFormat)
    preview.setOutputFileName(str(tmp_path / "preview.pdf"))
    dialog.paintRequested.emit(preview)
    assert pdfinfo(tmp_path / "preview.pdf")["Pages"] == str(dialog.report.page_count("a4"))
    assert page_size(tmp_path / "preview.pdf") == pytest.approx((595.0, 842.0), abs=0.5)
    assert TITLE in flat(pdftext(tmp_path / "preview.pdf"))
    dialog.deleteLater()


def test_paper_sizes_and_printer_setup(qapp: Any, example: Case):
    from PySide6.QtGui import QPageLayout, QPageSize

    from otm.gui.report import PAPERS, Report, default_paper, make_printer

    assert default_paper() in PAPERS
    for paper, size in (("letter", QPageSize.PageSizeId.Letter),
                        ("a4", QPageSize.PageSizeId.A4)):
        layout = make_printer(paper).pageLayout()
        assert layout.pageSize().id() == size
        assert layout.orientation() == QPageLayout.Orientation.Portrait
    with pytest.raises(ValueError, match="result"):
        Report(example, solve(moved_rest(example, 900.0, 300.0)))


def test_report_module_stays_out_of_the_core():
    for module in (ROOT / "gui" / "report").glob("*.py"):
        source = module.read_text(encoding="utf-8")
        assert "from otm.core.model.solutions" not in source, module.name
        assert "from otm.core.model.ejection" not in source, module.name


def test_the_monte_carlo_has_its_own_section(tmp_path):
    """A case with an uncertainty block gets the seeded Monte Carlo section; one
    without does not, and its contents list does not name it."""
    import dataclasses
    import subprocess
    import unicodedata

    from otm.core.files.casefile import read_example
    from otm.gui.report import write_pdf

    def text_of(case, name):
        path = tmp_path / name
        write_pdf(case, path)
        out = subprocess.run(["pdftotext", "-layout", str(path), "-"], check=True,
                             capture_output=True, text=True).stdout
        return unicodedata.normalize("NFKC", out)

    case = read_example()[0]
    with_block = text_of(case, "mc.pdf")
    assert "How sure: Monte Carlo over the uncertain inputs" in with_block
    assert "2,000 variants of the case were drawn (seed 1" in with_block
    assert "1.938 (" in with_block
    assert "3.655 (" in with_block
    assert "with lateral matching: 2 solutions" in with_block
    plain = text_of(dataclasses.replace(case, uncertainty=None), "plain.pdf")
    assert "Monte Carlo" not in plain


def test_the_monte_carlo_section_shows_the_run_kept_with_the_case(tmp_path):
    """A current kept run is the one reported; one made on other inputs is named
    and the seeded run of the report shown instead."""
    import subprocess
    import unicodedata

    from otm.core.analysis.uncertainty import run_uncertainty
    from otm.core.files.casefile import read_example
    from otm.core.model import edit
    from otm.gui.report import write_pdf

    def text_of(case, name, kept_run):
        path = tmp_path / name
        write_pdf(case, path, kept_run=kept_run)
        out = subprocess.run(["pdftotext", "-layout", str(path), "-"], check=True,
                             capture_output=True, text=True).stdout
        return " ".join(unicodedata.normalize("NFKC", out).split())

    case = read_example()[0]
    run = run_uncertainty(case, 600, seed=23)
    shown = text_of(case, "kept.pdf", run)
    assert "600 variants of the case were drawn (seed 23, the run kept with the case" in shown
    first = run.clusters[0]
    assert f"{100 * first.probability:.1f} %" in shown
    moved = edit.set_field(case, "rest.x", case.rest.x + 0.3)
    other = text_of(moved, "moved.pdf", run)
    assert "2,000 variants of the case were drawn (seed 1" in other
    assert "the run kept with the case (600 draws, seed 23) was made on other inputs" in other


def test_the_monte_carlo_page_has_a_histogram_of_ejection_roll_numbers(letter_text: str):
    page = next(p for p in pages_of(letter_text) if "Ejection events over all draws" in p)
    text = flat(page)
    assert "Ejection roll number over all draws" in text
    assert "% of draws" in text
    assert "|roll number| at ejection (rolls; bins of 0.02)" in text
