"""The ``otm`` command line (interfaces.md §2): ``otm solve`` prints Table 1
and Table 2 or JSON in SI; user errors exit 2 with a message, never a
traceback; no Qt is imported."""

from __future__ import annotations

import dataclasses
import itertools
import json
import math
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from otm.core import save_case
from otm.core.files.casefile import read_example
from otm.core.model.units import FOOT, G
from otm.gui.cli import EXIT_USER_ERROR, main
from otm.resources import EXAMPLE, resource

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE_DATA: dict[str, Any] = json.loads(resource(EXAMPLE).read_text(encoding="utf-8"))


def otm_command() -> list[str]:
    """The installed ``otm`` script, or the module if the script is not there."""
    script = Path(sys.executable).with_name("otm")
    return [str(script)] if script.exists() else [sys.executable, "-m", "otm.gui.cli"]


def run(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    """``otm ARGS`` in this process: status, stdout, stderr."""
    status = main(list(args))
    out, err = capsys.readouterr()
    return status, out, err


def section(text: str, heading: str) -> list[str]:
    """The table rows under the line starting with ``heading``: the lines after the
    symbol and unit headers and the rule that start with a row number or Σ."""
    lines = text.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith(heading))
    assert set(lines[start + 3].replace(" ", "")) == {"-"}
    rows = []
    for line in lines[start + 4:]:
        first = line.split()[0] if line.strip() else ""
        if not (first.isdigit() or first == "Σ"):
            break
        rows.append(line)
    return rows


def write(tmp_path: Path, data: object, name: str = "case.otm") -> Path:
    path = tmp_path / name
    path.write_text(json.dumps(data), encoding="utf-8")
    return path


# -- otm solve, text -------------------------------------------------------------------


def test_solve_example_prints_table1(capsys: pytest.CaptureFixture[str]) -> None:
    status, out, err = run(capsys, "solve", "--example")
    assert status == 0
    assert err == ""
    assert out.startswith("Four-roll SUV, occupant 3L, left rear cargo window\n")
    rows = section(out, "Table 1")
    assert len(rows) == 18  # 17 templates and the Σ row
    assert [int(r.split()[0]) for r in rows[:17]] == list(range(17))
    sigma = rows[17].split()
    assert sigma[0] == "Σ"
    assert "309.5" in sigma
    assert "6.203" in sigma
    header = out.splitlines()[out.splitlines().index("Table 1: vehicle templates") + 2]
    assert "(ft)" in header
    assert "(mph)" in header
    # Row 1 as Table 1 prints it: Δs 30.1 ft, y 0, θ −0.25 roll, ψ −59°.
    cells = rows[1].split()
    assert "30.1" in cells
    assert "-0.25" in cells
    assert "-59.0" in cells
    assert "Trip speed 68.0 mph" in out


def test_solve_example_prints_table2(capsys: pytest.CaptureFixture[str]) -> None:
    _, out, _ = run(capsys, "solve", "--example")
    heading = next(line for line in out.splitlines() if line.startswith("Table 2"))
    assert "(2;" in heading
    rows = section(out, "Table 2")
    assert [r.split()[0] for r in rows] == ["1", "2"]
    assert [float(r.split()[1]) for r in rows] == [1.946, 3.653]
    assert "left-side (driver-side) leading" in out


def test_solve_file_prints_what_example_prints(tmp_path: Path,
                                               capsys: pytest.CaptureFixture[str]) -> None:
    path = write(tmp_path, EXAMPLE_DATA)
    status, out, err = run(capsys, "solve", str(path))
    assert status == 0
    assert err == ""
    _, example_out, _ = run(capsys, "solve", "--example")
    assert out == example_out


def test_solve_si_case_prints_metres(tmp_path: Path,
                                     capsys: pytest.CaptureFixture[str]) -> None:
    case, _ = read_example()
    path = tmp_path / "si.otm"
    save_case(dataclasses.replace(case, units="si"), path)
    status, out, _ = run(capsys, "solve", str(path))
    assert status == 0
    rows = section(out, "Table 1")
    assert "94.3" in rows[17].split()  # 309.5 ft
    lines = out.splitlines()
    assert "(m)" in lines[lines.index("Table 1: vehicle templates") + 2]
    assert "(ft)" not in out
    assert [float(r.split()[1]) for r in section(out, "Table 2")] == [1.946, 3.653]


def test_unknown_field_is_a_warning_on_stderr(tmp_path: Path,
                                              capsys: pytest.CaptureFixture[str]) -> None:
    data = json.loads(json.dumps(EXAMPLE_DATA))
    data["vehicle"]["colour"] = "red"
    path = write(tmp_path, data)
    status, out, err = run(capsys, "solve", str(path))
    assert status == 0
    assert "Table 2" in out
    assert "warning" in err
    assert str(path) in err
    assert "vehicle.colour" in err


# -- otm solve --json ------------------------------------------------------------------


@pytest.fixture(scope="module")
def example_json() -> dict[str, Any]:
    result = subprocess.run([*otm_command(), "solve", "--example", "--json"], cwd=ROOT,
                            capture_output=True, text=True, timeout=60, check=False)
    assert result.returncode == 0, result.stderr
    assert result.stderr == ""
    data: dict[str, Any] = json.loads(result.stdout)
    return data


def test_json_has_the_documented_keys(example_json: dict[str, Any]) -> None:
    assert {"vehicle", "templates", "solutions", "longitudinal_candidates",
            "lateral_candidates", "longitudinal_bands", "lateral_bands"} <= set(example_json)
    assert {"trip_speed_mps", "roll_time_s", "roll_distance_m",
            "roll_rate_scale"} <= set(example_json["vehicle"])
    template_keys = {"t_s", "dt_s", "ds_m", "x_m", "y_m", "speed_mps", "path_angle_deg",
                     "roll_deg", "roll_rate_dps", "yaw_deg", "yaw_rate_dps"}
    assert all(template_keys <= set(row) for row in example_json["templates"])
    solution_keys = {"eject_time_s", "roll_number", "roll_angle_deg", "vehicle_distance_m",
                     "vehicle_speed_mps", "launch_angle_deg", "ejection_speed_mps",
                     "vertical_landing_speed_mps", "max_height_m", "air_distance_m",
                     "slide_distance_m", "total_distance_m", "mu_slide", "miss_m",
                     "landing_x_m", "landing_y_m", "rest_x_m", "rest_y_m"}
    assert all(solution_keys <= set(s) for s in example_json["solutions"])
    assert all(set(c) >= {"eject_time_s", "roll_number", "mu_slide"}
               for c in example_json["longitudinal_candidates"]
               + example_json["lateral_candidates"])
    assert all(set(b) >= {"start_s", "end_s"}
               for b in example_json["longitudinal_bands"] + example_json["lateral_bands"])


def test_json_vehicle_in_si(example_json: dict[str, Any]) -> None:
    v = example_json["vehicle"]
    distance = 309.5 * FOOT
    assert v["roll_distance_m"] == pytest.approx(distance, rel=1e-12)
    assert v["trip_speed_mps"] == pytest.approx(math.sqrt(2 * 0.5 * G * distance), rel=1e-12)
    assert v["trip_speed_mps"] == pytest.approx(30.4, abs=0.05)
    assert v["roll_time_s"] == pytest.approx(6.20, abs=0.005)
    assert v["roll_rate_scale"] == pytest.approx(0.90698, abs=1e-5)


def test_json_templates_in_si(example_json: dict[str, Any]) -> None:
    rows = example_json["templates"]
    assert len(rows) == 17
    times = [r["t_s"] for r in rows]
    assert times[0] == 0.0
    assert all(b > a for a, b in itertools.pairwise(times))
    assert times[-1] == pytest.approx(example_json["vehicle"]["roll_time_s"])
    assert [r["dt_s"] for r in rows[1:]] == pytest.approx(
        [b - a for a, b in itertools.pairwise(times)])
    assert rows[1]["ds_m"] == pytest.approx(30.1 * FOOT)
    assert rows[16]["y_m"] == pytest.approx(-43.5 * FOOT)
    assert rows[0]["speed_mps"] == pytest.approx(example_json["vehicle"]["trip_speed_mps"])
    assert rows[16]["speed_mps"] == pytest.approx(0.0, abs=1e-9)
    assert rows[16]["roll_deg"] == pytest.approx(-1440.0)
    assert rows[0]["yaw_deg"] == pytest.approx(-45.0)
    assert rows[1]["roll_rate_dps"] == pytest.approx(-291.0, abs=2.0)  # Table 1
    assert rows[2]["yaw_rate_dps"] == pytest.approx(-139.0, abs=0.5)
    assert rows[13]["path_angle_deg"] == pytest.approx(-19.1, abs=0.25)


def test_json_solutions(example_json: dict[str, Any]) -> None:
    solutions = example_json["solutions"]
    assert len(solutions) == 2
    times = [s["eject_time_s"] for s in solutions]
    assert times == sorted(times)
    rolls = [s["roll_number"] for s in solutions]
    assert all(r < 0 for r in rolls)  # left-side leading: the case's sign is kept
    assert rolls == pytest.approx([-1.946, -3.653], abs=5e-4)
    for s in solutions:
        assert s["roll_angle_deg"] == pytest.approx(360.0 * s["roll_number"])
        assert 0.6 - 1e-9 <= s["mu_slide"] <= 0.9 + 1e-9
        assert s["total_distance_m"] == pytest.approx(s["air_distance_m"]
                                                      + s["slide_distance_m"])
        assert s["miss_m"] <= 2.0 * FOOT
        assert math.hypot(s["rest_x_m"] - 325.0 * FOOT,
                          s["rest_y_m"] + 34.0 * FOOT) == pytest.approx(s["miss_m"], abs=1e-6)
    # SI: Table 2's 144.1 ft and 49.7 mph for the first solution.
    assert solutions[0]["vehicle_distance_m"] == pytest.approx(144.1 * FOOT, abs=0.05)
    assert solutions[0]["vehicle_speed_mps"] == pytest.approx(49.7 * 0.44704, abs=0.05)


def test_json_candidates_and_bands_sorted(example_json: dict[str, Any]) -> None:
    for key in ("longitudinal_candidates", "lateral_candidates"):
        times = [c["eject_time_s"] for c in example_json[key]]
        assert times
        assert times == sorted(times)
    for key, count in (("longitudinal_bands", 7), ("lateral_bands", 4)):
        bands = example_json[key]
        assert len(bands) == count
        assert all(b["start_s"] <= b["end_s"] for b in bands)
        assert [b["start_s"] for b in bands] == sorted(b["start_s"] for b in bands)


def test_json_is_si_whatever_the_units(tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                       example_json: dict[str, Any]) -> None:
    case, _ = read_example()
    path = tmp_path / "si.otm"
    save_case(dataclasses.replace(case, units="si"), path)
    status, out, _ = run(capsys, "solve", str(path), "--json")
    assert status == 0
    si = json.loads(out)
    assert si["vehicle"]["trip_speed_mps"] == pytest.approx(
        example_json["vehicle"]["trip_speed_mps"], rel=1e-12)
    assert [r["x_m"] for r in si["templates"]] == pytest.approx(
        [r["x_m"] for r in example_json["templates"]], rel=1e-12)
    assert [s["ejection_speed_mps"] for s in si["solutions"]] == pytest.approx(
        [s["ejection_speed_mps"] for s in example_json["solutions"]], rel=1e-9)


def test_json_in_process_matches_the_script(capsys: pytest.CaptureFixture[str],
                                            example_json: dict[str, Any]) -> None:
    status, out, _ = run(capsys, "solve", "--example", "--json")
    assert status == 0
    assert json.loads(out) == example_json


# -- user errors -----------------------------------------------------------------------


def assert_user_error(status: int, out: str, err: str, *names: str) -> None:
    assert status == EXIT_USER_ERROR == 2
    assert out == ""
    assert err.startswith("otm: ")
    assert "Traceback" not in err
    for name in names:
        assert name in err, (name, err)


def test_missing_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "nowhere.otm"
    assert_user_error(*run(capsys, "solve", str(path)), str(path), "does not exist")


def test_folder(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert_user_error(*run(capsys, "solve", str(tmp_path)), str(tmp_path), "folder")


def test_bad_json(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "broken.otm"
    path.write_text('{\n  "format": "otm-case",\n  "version": 1,,\n}\n', encoding="utf-8")
    assert_user_error(*run(capsys, "solve", str(path)), str(path), "line 3, column 16",
                      "JSON")


def test_bad_field(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    data = json.loads(json.dumps(EXAMPLE_DATA))
    data["vehicle"]["drag_factor"] = -0.5
    path = write(tmp_path, data)
    status, out, err = run(capsys, "solve", str(path))
    assert_user_error(status, out, err, str(path), "vehicle.drag_factor", "greater than 0")
    assert err.count("\n") == 1


def test_bad_template_row(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    data = json.loads(json.dumps(EXAMPLE_DATA))
    data["templates"][16]["y"] = -73.5
    path = write(tmp_path, data)
    assert_user_error(*run(capsys, "solve", str(path), "--json"), str(path),
                      "template 16, y", "40 ft")


def test_several_problems_one_a_line(tmp_path: Path,
                                     capsys: pytest.CaptureFixture[str]) -> None:
    data = json.loads(json.dumps(EXAMPLE_DATA))
    data["vehicle"]["drag_factor"] = "fast"
    data["slide"]["mu_min"] = 2.0
    del data["rest"]
    path = write(tmp_path, data)
    status, out, err = run(capsys, "solve", str(path))
    assert_user_error(status, out, err, str(path), "3 problems")
    lines = err.splitlines()
    assert len(lines) == 4
    assert {line.split(":")[0].strip() for line in lines[1:]} == {
        "vehicle.drag_factor", "slide.mu_min", "rest"}


def test_not_utf8(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "latin1.otm"
    path.write_bytes(json.dumps({**EXAMPLE_DATA, "title": "café"}, ensure_ascii=False)
                     .encode("latin-1"))
    assert_user_error(*run(capsys, "solve", str(path)), str(path), "UTF-8")


@pytest.mark.parametrize("args", [["solve"], ["solve", "--json"],
                                  ["solve", "--example", "case.otm"]])
def test_neither_or_both_case_and_example(args: list[str],
                                          capsys: pytest.CaptureFixture[str]) -> None:
    assert_user_error(*run(capsys, *args), "--example")


def test_unknown_word_is_neither_command_nor_case(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["frobnicate"]) == 2
    err = capsys.readouterr().err
    assert "'frobnicate'" in err
    assert "solve" in err


def test_unknown_option_is_a_usage_error(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["solve", "--example", "--bogus"]) == 2
    err = capsys.readouterr().err
    assert "--bogus" in err
    assert "Traceback" not in err


# -- real processes ----------------------------------------------------------------------


def test_script_solves_the_example() -> None:
    result = subprocess.run([*otm_command(), "solve", "--example"], cwd=ROOT,
                            capture_output=True, text=True, timeout=60, check=False)
    assert result.returncode == 0, result.stderr
    assert [float(r.split()[1]) for r in section(result.stdout, "Table 2")] == [1.946, 3.653]
    assert "309.5" in section(result.stdout, "Table 1")[17].split()


def test_script_user_error_has_no_traceback(tmp_path: Path) -> None:
    path = tmp_path / "missing.otm"
    result = subprocess.run([*otm_command(), "solve", str(path)], cwd=ROOT,
                            capture_output=True, text=True, timeout=60, check=False)
    assert result.returncode == 2
    assert result.stdout == ""
    assert str(path) in result.stderr
    assert "Traceback" not in result.stderr


def test_solve_does_not_import_qt() -> None:
    code = (
        "import sys\n"
        "from otm.gui.cli import main\n"
        "status = main(['solve', '--example', '--json'])\n"
        "sys.stdout.flush()\n"
        "loaded = sorted(m for m in sys.modules\n"
        "                if m.split('.')[0] in ('PySide6', 'shiboken6', 'pyqtgraph'))\n"
        "sys.stderr.write('QT:' + ','.join(loaded) + '\\n')\n"
        "sys.exit(status)\n"
    )
    result = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True,
                            text=True, timeout=60, check=False)
    assert result.returncode == 0, result.stderr
    assert json.loads(result.stdout)["solutions"]
    assert result.stderr.strip() == "QT:"


def test_uncertainty_command_is_reproducible_and_names_the_clusters(
        capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["uncertainty", "--example", "--draws", "300", "--seed", "7", "--json"]) == 0
    first = json.loads(capsys.readouterr().out)
    assert main(["uncertainty", "--example", "--draws", "300", "--seed", "7", "--json"]) == 0
    assert json.loads(capsys.readouterr().out) == first
    assert first["draws"] == 300
    assert first["seed"] == 7
    top = sorted(first["clusters"], key=lambda c: -c["probability"])[:2]
    rolls = sorted(abs(c["roll_number"]["median"]) for c in top)
    assert rolls == [pytest.approx(1.95, abs=0.05), pytest.approx(3.65, abs=0.05)]
    assert main(["uncertainty", "--example", "--draws", "200", "--seed", "7"]) == 0
    text = capsys.readouterr().out
    assert "longitudinal-only" in text
    assert "ejection speed (mph)" in text


def test_uncertainty_without_a_block_is_a_user_error(tmp_path: Path,
                                                     capsys: pytest.CaptureFixture[str]) -> None:
    from otm.core.files.casefile import read_example

    case = dataclasses.replace(read_example()[0], uncertainty=None)
    path = tmp_path / "plain.otm"
    save_case(case, path)
    assert main(["uncertainty", str(path), "--draws", "10"]) == 2
    err = capsys.readouterr().err
    assert "uncertainty" in err
    assert "Traceback" not in err
    assert main(["uncertainty", "--example", "--draws", "0"]) == 2


def test_uncertainty_keep_writes_the_case_with_its_run(tmp_path: Path,
                                                      capsys: pytest.CaptureFixture[str]) -> None:
    """--keep writes the case with the run in it; the file reads back with it, current."""
    from otm.core.files.casefile import read_document

    out = tmp_path / "kept.otm"
    assert main(["uncertainty", "--example", "--draws", "120", "--seed", "3", "--json",
                 "--keep", str(out)]) == 0
    printed = json.loads(capsys.readouterr().out)
    kept, _ = read_document(out)
    run = kept.kept_run
    assert run is not None
    assert (run.draws, run.seed) == (120, 3)
    assert kept.run_is_current
    assert [c.probability for c in run.clusters] == \
        [c["probability"] for c in printed["clusters"]]
    assert main(["uncertainty", "--example", "--draws", "10", "--keep",
                 str(tmp_path / "kept.pdf")]) == 2
    assert "--keep" in capsys.readouterr().err


def test_json_solutions_carry_their_windows(example_json: dict[str, Any]) -> None:
    for s in example_json["solutions"]:
        assert s["window_start_s"] < s["eject_time_s"] < s["window_end_s"]
        assert abs(s["window_start_roll_number"]) < abs(s["roll_number"])
        assert abs(s["roll_number"]) < abs(s["window_end_roll_number"])
        assert s["window_end_s"] - s["window_start_s"] < 0.05


def test_solve_text_prints_each_solutions_window() -> None:
    result = subprocess.run([*otm_command(), "solve", "--example"], cwd=ROOT,
                            capture_output=True, text=True, timeout=60, check=False)
    assert result.returncode == 0, result.stderr
    rows = [line for line in result.stdout.splitlines() if line.startswith(("1 ", "2 "))]
    assert rows[-2].split()[-1] == "1.938–1.954"
    assert rows[-1].split()[-1] == "3.642–3.666"
