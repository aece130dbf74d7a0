"""The command line with a case of several occupants: ``otm solve`` prints each
occupant's Table 2 under its name and gains ``occupants`` in its JSON;
``otm uncertainty --occupant``; ``otm convert`` to a workbook and back."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import openpyxl
import pytest

from otm.core import read_case
from otm.core.files.casefile import read_example
from otm.core.model.occupants import for_occupant, solve_occupants
from otm.gui.cli import EXIT_USER_ERROR, main
from otm.resources import EXAMPLES, resource

ROOT = Path(__file__).resolve().parents[2]


def run(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    status = main(list(args))
    out, err = capsys.readouterr()
    return status, out, err


def test_solve_prints_each_occupants_table_2_under_its_name(capsys):
    status, out, _ = run(capsys, "solve", "--example", "two-occupants")
    assert status == 0
    assert out.count("Table 1: vehicle templates") == 1
    assert out.count("Table 2: ejection solutions") == 2
    first, second = out.index("Occupant 3L (1 of 2)"), out.index("Occupant 2L (2 of 2)")
    assert first < second
    assert "point of rest (292.0, -15.5) ft" in out[second:]
    assert "point of rest (325.0, -34.0) ft" in out[first:second]


def test_solve_json_keeps_the_one_occupant_keys_and_adds_occupants(capsys):
    status, out, _ = run(capsys, "solve", "--example", "two-occupants", "--json")
    assert status == 0
    data = json.loads(out)
    paper = json.loads(run(capsys, "solve", "--example", "--json")[1])
    assert set(paper) < set(data)
    assert set(data) - set(paper) == {"occupants"}
    assert [o["name"] for o in data["occupants"]] == ["3L", "2L"]
    assert data["occupants"][0]["solutions"] == data["solutions"] == paper["solutions"]
    results = solve_occupants(read_example("two-occupants")[0])
    times = [s["eject_time_s"] for s in data["occupants"][1]["solutions"]]
    assert times == pytest.approx([s.t for s in results[1].solutions])
    assert data["occupants"][1]["rest_x_m"] == pytest.approx(292.0 * 0.3048)
    assert "longitudinal_bands" in data["occupants"][1]


def test_a_one_occupant_case_prints_no_occupants_key(capsys):
    data = json.loads(run(capsys, "solve", "--example", "--json")[1])
    assert "occupants" not in data
    assert "Occupant " not in run(capsys, "solve", "--example")[1]


def test_example_names(capsys):
    status, _, err = run(capsys, "solve", "--example", "nosuch")
    assert status == EXIT_USER_ERROR
    assert "paper, two-occupants" in err
    assert run(capsys, "solve", "--example", "paper", "--json")[1] == \
        run(capsys, "solve", "--example", "--json")[1]


def test_uncertainty_of_a_chosen_occupant(capsys, tmp_path):
    out_path = tmp_path / "kept.otm"
    status, out, _ = run(capsys, "uncertainty", "--example", "two-occupants", "--draws", "40",
                         "--seed", "3", "--occupant", "2L", "--json", "--keep", str(out_path))
    assert status == 0
    data = json.loads(out)
    assert data["occupant"] == "2L"
    first = json.loads(run(capsys, "uncertainty", "--example", "two-occupants", "--draws",
                           "40", "--seed", "3", "--json")[1])
    assert first["occupant"] == "3L"
    assert first["clusters"] != data["clusters"]
    from otm.core import read_document
    from otm.core.files.saved_run import run_occupant

    document, _ = read_document(out_path)
    assert run_occupant(document.kept_run, document.case) == 1
    assert document.run_is_current
    status, _, err = run(capsys, "uncertainty", "--example", "two-occupants", "--draws", "5",
                         "--occupant", "1R")
    assert status == EXIT_USER_ERROR
    assert "its occupants are 3L, 2L" in err


def test_convert_to_a_workbook_and_back_keeps_every_occupant(capsys, tmp_path):
    book = tmp_path / "two.xlsx"
    assert run(capsys, "convert", "--example", "two-occupants", "-o", str(book))[0] == 0
    wb = openpyxl.load_workbook(book)
    assert "Solutions 2 2L" in wb.sheetnames
    keys = [row[3] for row in wb["Case"].iter_rows(values_only=True)]
    assert "occupants[1].rest.x" in keys
    assert "occupants[1].uncertainty.rest.position" in keys
    assert read_case(book)[0] == read_example("two-occupants")[0]
    back = tmp_path / "back.otm"
    assert run(capsys, "convert", str(book), "-o", str(back))[0] == 0
    assert read_case(back)[0] == read_example("two-occupants")[0]
    solved = wb["Solutions 2 2L"]
    assert str(solved["A4"].value).startswith("Table 2, occupant 2L")


def test_a_workbook_problem_in_occupant_2_names_its_cell(capsys, tmp_path):
    book = tmp_path / "two.xlsx"
    run(capsys, "convert", "--example", "two-occupants", "-o", str(book))
    wb = openpyxl.load_workbook(book)
    ws = wb["Case"]
    for row in ws.iter_rows():
        if row[3].value == "occupants[1].occupant.portal":
            row[1].value = "roof"
            cell = row[1].coordinate
    wb.save(book)
    status, _, err = run(capsys, "solve", str(book))
    assert status == EXIT_USER_ERROR
    assert f"Case!{cell}" in err
    assert "occupants[1].occupant.portal" in err


def test_the_second_example_is_installed_and_no_qt_is_imported():
    code = ("import sys; from otm.gui.cli import main; main(['solve', '--example', "
            "'two-occupants']); assert 'PySide6' not in sys.modules")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          cwd=ROOT, check=False)
    assert done.returncode == 0, done.stderr
    assert resource(EXAMPLES["two-occupants"]).is_file()
    assert for_occupant(read_example("two-occupants")[0], 1).occupant_name == "2L"


def test_a_workbook_row_of_occupant_60_is_refused_by_its_cell(capsys, tmp_path):
    book = tmp_path / "two.xlsx"
    run(capsys, "convert", "--example", "two-occupants", "-o", str(book))
    wb = openpyxl.load_workbook(book)
    ws = wb["Case"]
    row = ws.max_row + 1
    ws.cell(row, 2, "9L")
    ws.cell(row, 4, "occupants[60].name")
    wb.save(book)
    status, _, err = run(capsys, "solve", str(book))
    assert status == EXIT_USER_ERROR
    assert f"Case!B{row}" in err
    assert "at most 50 occupants" in err


def test_a_bad_uncertainty_key_of_occupant_2_is_named_by_its_place(capsys, tmp_path):
    data = json.loads(resource(EXAMPLES["two-occupants"]).read_text(encoding="utf-8"))
    data["occupants"][1]["uncertainty"]["occupant.chi"] = {"dist": "normal", "sd": -1}
    path = tmp_path / "bad.otm"
    path.write_text(json.dumps(data), encoding="utf-8")
    status, _, err = run(capsys, "solve", str(path))
    assert status == EXIT_USER_ERROR
    assert "occupants[1].uncertainty.occupant.chi: sd must not be negative" in err
