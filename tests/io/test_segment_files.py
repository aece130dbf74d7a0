"""Drag-factor segments and the known trip speed in the files and on the command
line: the .otm template row's ``drag_factor`` and ``vehicle.known_trip_speed``
(written only when set), the workbook's μ column (written and read back, a
colleague's μ column read), ``otm solve`` text and JSON, ``otm fit-drag``."""

from __future__ import annotations

import dataclasses
import json

import openpyxl
import pytest

from otm.core import CaseError, read_case, save_case, solve
from otm.core.analysis.drag_fit import fit_drag_factor
from otm.core.files.casefile import case_to_dict, read_example
from otm.core.files.workbook import read_templates, read_workbook, write_workbook
from otm.core.model.units import FOOT, MPH, G
from otm.core.model.vehicle import VehicleMotion
from otm.gui.cli import main
from tests.io.test_workbook_import import rows_of

MUS = {8: 0.7, 9: 0.7, 10: 0.75}


@pytest.fixture(scope="module")
def example():
    return read_example()[0]


@pytest.fixture(scope="module")
def case(example):
    temps = tuple(dataclasses.replace(tp, drag_factor=MUS.get(i))
                  for i, tp in enumerate(example.templates))
    return dataclasses.replace(example, templates=temps, vehicle=dataclasses.replace(
        example.vehicle, known_trip_speed=72.0 * MPH))


def test_the_otm_file_keeps_segments_and_known_speed(tmp_path, case, example):
    path = tmp_path / "seg.otm"
    save_case(case, path)
    data = json.loads(path.read_text(encoding="utf-8"))
    assert [row.get("drag_factor") for row in data["templates"]][7:12] == [
        None, 0.7, 0.7, 0.75, None]
    assert "drag_factor" not in data["templates"][0]
    assert data["vehicle"]["known_trip_speed"] == pytest.approx(72.0 * MPH / FOOT)
    back, _ = read_case(path)
    assert back == case
    # A case without them writes neither key.
    plain = case_to_dict(example)
    assert "known_trip_speed" not in plain["vehicle"]
    assert all("drag_factor" not in row for row in plain["templates"])


def test_a_bad_drag_factor_in_the_file_names_template_and_field(tmp_path, case):
    data = case_to_dict(case)
    data["templates"][3]["drag_factor"] = "high"
    data["templates"][5]["drag_factor"] = 0
    data["vehicle"]["known_trip_speed"] = -4
    path = tmp_path / "bad.otm"
    path.write_text(json.dumps(data), encoding="utf-8")
    with pytest.raises(CaseError) as err:
        read_case(path)
    text = str(err.value)
    assert "template 3, drag_factor: \"high\" is not a number" in text
    assert "template 5, drag_factor: must be greater than 0" in text
    assert "vehicle.known_trip_speed: must be greater than 0" in text


def test_the_workbook_writes_and_reads_back_the_mu_column(tmp_path, case, example):
    path = tmp_path / "seg.xlsx"
    write_workbook(case, solve(case), path)
    ws = openpyxl.load_workbook(path)["Templates"]
    heads = [c.value for c in next(r for r in ws.iter_rows() if "#" in [c.value for c in r])]
    assert "μ" in heads
    back, _ = read_workbook(path)
    assert [tp.drag_factor for tp in back.templates] == [tp.drag_factor for tp in case.templates]
    assert back.vehicle.known_trip_speed == pytest.approx(case.vehicle.known_trip_speed)
    # A case without segments has no μ column (its workbook is as before).
    write_workbook(example, solve(example), tmp_path / "plain.xlsx")
    ws = openpyxl.load_workbook(tmp_path / "plain.xlsx")["Templates"]
    assert "μ" not in [c.value for row in ws.iter_rows() for c in row]


def test_a_colleagues_mu_column_is_read_with_blanks_as_the_case_mu(tmp_path, example):
    book = openpyxl.Workbook()
    ws = book.active
    ws.append(["Δs (ft)", "y (ft)", "Roll (rolls)", "Yaw (deg)", "Drag factor"])
    rows = rows_of(example)
    for i, tp in enumerate(rows):
        ws.append([tp["ds"], tp["y"], tp["roll"], tp["yaw"], MUS.get(i)])
    # A row of the column sums (typed) ends the table, though μ has blanks.
    ws.append([sum(tp[k] for tp in rows) for k in ("ds", "y", "roll", "yaw")])
    book.save(tmp_path / "smith.xlsx")
    templates, _, _ = read_templates(tmp_path / "smith.xlsx")
    assert [tp.drag_factor for tp in templates] == [MUS.get(i) for i in range(len(templates))]
    assert len(templates) == len(example.templates)


def test_solve_prints_the_segments_and_the_known_speed(tmp_path, case, capsys):
    path = tmp_path / "seg.otm"
    save_case(case, path)
    assert main(["solve", str(path)]) == 0
    out = capsys.readouterr().out
    model = VehicleMotion(case).trip_speed / MPH
    assert "Drag factors: μ 0.50 from template 0 to 7, 0.70 from 7 to 9, 0.75 from 9 to 10, " \
           "0.50 from 10 to 16." in out
    assert (f"Known trip speed 72.0 mph (reconstruction); the model's is {model:.1f} mph, "
            f"{abs(model - 72.0):.1f} mph") in out
    header = next(line for line in out.splitlines() if line.lstrip().startswith("#"))
    assert header.split()[-1] == "μ"
    assert main(["solve", str(path), "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["vehicle"]["known_trip_speed_mps"] == pytest.approx(72.0 * MPH)
    assert data["vehicle"]["trip_speed_difference_mps"] == pytest.approx(
        (model - 72.0) * MPH)
    assert [row["drag_factor"] for row in data["templates"]][7:12] == [0.5, 0.7, 0.7, 0.75,
                                                                        0.5]
    assert data["templates"][0]["drag_factor"] is None
    assert main(["solve", "--example", "--json"]) == 0
    plain = json.loads(capsys.readouterr().out)
    assert "known_trip_speed_mps" not in plain["vehicle"]
    assert "drag_factor" not in plain["templates"][1]


def test_fit_drag_without_segments_is_eq1_inverted(example, capsys, tmp_path):
    assert main(["fit-drag", "--example", "--trip-speed", "70", "--json",
                 "-o", str(tmp_path / "fit.otm")]) == 0
    data = json.loads(capsys.readouterr().out)
    distance = VehicleMotion(example).roll_distance
    assert data["drag_factor"] == pytest.approx((70 * MPH) ** 2 / (2 * G * distance), rel=1e-12)
    fitted, _ = read_case(tmp_path / "fit.otm")
    assert VehicleMotion(fitted).trip_speed == pytest.approx(70 * MPH, rel=1e-12)
    assert main(["fit-drag", "--example", "--trip-speed", "70"]) == 0
    assert capsys.readouterr().out.startswith("Drag factor 0.5293 gives the trip speed 70.0 mph")


def test_fit_drag_with_segments_keeps_their_mu(case, tmp_path, capsys):
    fit = fit_drag_factor(case)
    assert fit.trip_speed == pytest.approx(72.0 * MPH, rel=1e-12)
    assert [tp.drag_factor for tp in fit.case.templates] == [
        tp.drag_factor for tp in case.templates]
    assert fit.drag_factor != pytest.approx(case.vehicle.drag_factor)
    path = tmp_path / "seg.otm"
    save_case(case, path)
    assert main(["fit-drag", str(path), "-o", str(tmp_path / "fit.xlsx")]) == 0
    assert read_workbook(tmp_path / "fit.xlsx")[0].vehicle.drag_factor == pytest.approx(
        fit.drag_factor)


@pytest.mark.parametrize(("args", "words"), [
    (["--example"], "vehicle.known_trip_speed: is not given"),
    (["--example", "--trip-speed", "600"], "cannot be reached: even the largest drag factor"),
    (["--example", "--trip-speed", "1"], "cannot be reached: even the least drag factor"),
])
def test_fit_drag_says_why_it_cannot(args, words, capsys):
    assert main(["fit-drag", *args]) == 2
    err = capsys.readouterr().err
    assert words in err
    assert "Traceback" not in err


def test_the_known_trip_speed_does_not_date_a_kept_run_but_a_segment_does(example, case):
    from otm.core.model.case_dict import inputs_digest

    known = dataclasses.replace(example, vehicle=dataclasses.replace(
        example.vehicle, known_trip_speed=60 * MPH))
    assert inputs_digest(known) == inputs_digest(example)
    assert inputs_digest(case) != inputs_digest(example)


@pytest.mark.parametrize("target_mph", [55.0, 72.0, 90.0])
@pytest.mark.parametrize("segments", [False, True])
def test_the_fitted_drag_factor_is_the_root_scipy_finds(example, case, target_mph, segments):
    """The fit's closed form and interpolation of ṡ0² against a general root
    finder on the model's own trip speed."""
    from scipy.optimize import brentq

    base = case if segments else example

    def gap(mu: float) -> float:
        varied = dataclasses.replace(base, vehicle=dataclasses.replace(base.vehicle,
                                                                       drag_factor=mu))
        return VehicleMotion(varied).trip_speed - target_mph * MPH

    expected = brentq(gap, 0.01, 5.0, xtol=1e-14, rtol=1e-15)
    fit = fit_drag_factor(base, target_mph * MPH)
    assert fit.drag_factor == pytest.approx(expected, rel=1e-10)
    assert fit.trip_speed == pytest.approx(target_mph * MPH, rel=1e-12)
