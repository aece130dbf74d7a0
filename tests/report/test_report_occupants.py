"""The report of a case of several occupants: each occupant's Table 2 under its
name and a page of views per solution, read back from the PDF with pdftotext."""

from __future__ import annotations

import shutil
import subprocess
from pathlib import Path

import pytest

from otm.core.files.casefile import read_example
from otm.core.model.occupants import solve_occupants
from otm.gui.cli import main

pytestmark = pytest.mark.skipif(shutil.which("pdftotext") is None, reason="needs poppler")


def pdf_text(path: Path) -> str:
    done = subprocess.run(["pdftotext", "-layout", str(path), "-"], capture_output=True,
                          text=True, check=True)
    return done.stdout


@pytest.fixture(scope="module")
def two_text(tmp_path_factory: pytest.TempPathFactory) -> str:
    out = tmp_path_factory.mktemp("report") / "two.pdf"
    assert main(["report", "--example", "two-occupants", "-o", str(out)]) == 0
    return pdf_text(out)


def test_each_occupant_has_its_table_2_under_its_name(two_text: str) -> None:
    first = two_text.index("Occupant 3L: ejection solutions (Table 2)")
    second = two_text.index("Occupant 2L: ejection solutions (Table 2)")
    assert first < second
    assert two_text.count("Table 2: ejection solutions") == 2
    assert "(292.0, -15.5) ft" in two_text[second:]


def test_each_further_occupant_has_its_inputs_as_the_case_holds_them(two_text: str) -> None:
    """2L's seat, slide and point of rest in its own part, as entered (an
    opposing expert checks every input)."""
    case = read_example("two-occupants")[0]
    second = case.others[0]
    start = two_text.index("Occupant 2L: inputs")
    part = two_text[start:two_text.index("Occupant 2L: ejection solutions (Table 2)")]
    lines = {" ".join(line.split()) for line in part.splitlines()}
    assert any(line.startswith("seat to the left of the ρ cos φ 2.5 ft") for line in lines)
    assert "Occupant 2L's point of rest" in part
    assert "Occupant 2L's slide (Eq 38)" in part
    flowing = " ".join(part.split())
    assert "along the road x 292 ft" in flowing
    assert f"least occupant–ground friction μ_min {second.slide.mu_min:g}" in flowing
    assert f"greatest occupant–ground friction μ_max {second.slide.mu_max:g}" in flowing
    assert "leading side (Eq 27)" in flowing


def test_each_solution_of_the_second_occupant_has_its_views(two_text: str) -> None:
    results = solve_occupants(read_example("two-occupants")[0])
    for i, s in enumerate(results[1].solutions, 1):
        assert f"Occupant 2L, solution {i}: ejection at {abs(s.roll_number):.3f} rolls" in \
            two_text
    assert "Occupant 3L's point of rest" in two_text  # the first occupant's inputs named


def test_the_second_occupant_has_its_own_point_of_rest_plots(two_text: str) -> None:
    second = two_text.index("Occupant 2L: ejection solutions (Table 2)")
    rest = two_text[second:]
    assert "Fig 5, occupant 2L — Longitudinal: along the road" in rest
    assert "Fig 6, occupant 2L — Lateral: across the road" in rest
    assert "actual POR, x = 292.0 ft" in rest  # 2L's own point of rest
    assert "actual POR, y = -15.5 ft" in rest
    assert two_text.count("Fig 5 — Longitudinal: along the road") >= 1  # 3L's, as before


def test_the_monte_carlo_names_the_occupant_it_draws(two_text: str) -> None:
    flowing = " ".join(two_text.split())
    assert "for the ejection of occupant 3L" in flowing


def test_a_one_occupant_report_names_no_occupant(tmp_path: Path) -> None:
    out = tmp_path / "paper.pdf"
    assert main(["report", "--example", "-o", str(out)]) == 0
    text = pdf_text(out)
    assert "Occupant 3L" not in text
    assert "Ejection solutions (Table 2)" in text
