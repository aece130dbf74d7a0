"""``otm scene``: a case from survey points on the command line; what it took and
skipped printed, user mistakes exit 2 naming the line or field, nothing written."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from otm.core import load_case, save_case, solve
from otm.core.model.units import FOOT
from otm.gui.cli import EXIT_USER_ERROR, main
from tests.io.test_scene_points import survey_lines, typed_case, write_dxf


def run(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    status = main(list(args))
    out, err = capsys.readouterr()
    return status, out, err


def test_scene_from_a_point_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    typed = typed_case()
    base = tmp_path / "base.otm"
    save_case(typed, base)
    points = tmp_path / "scene.csv"
    points.write_text("\n".join(survey_lines(typed, FOOT, "PNEZD")))
    out = tmp_path / "case.otm"
    status, text, err = run(capsys, "scene", str(points), "-o", str(out), "--case", str(base),
                            "--units", "ft")
    assert status == 0, err
    assert "took template 16: T16 at line 33, yaw from T16F at line 34" in text
    assert "took the occupant's point of rest: POR at line 35" in text
    assert "skipped line 36: gouge" in text
    case = load_case(out)
    assert case.path_input == "xy"
    assert [s.roll_number for s in solve(case).solutions] == pytest.approx(
        [s.roll_number for s in solve(typed).solutions], abs=1e-6)


def test_scene_from_a_dxf_with_quarter_rolls(tmp_path: Path,
                                              capsys: pytest.CaptureFixture[str]) -> None:
    drawing = tmp_path / "scene.dxf"
    write_dxf(drawing, 6, 1.0)
    out = tmp_path / "case.otm"
    status, text, err = run(capsys, "scene", str(drawing), "-o", str(out),
                            "--quarter-rolls", "left")
    assert status == 0, err
    assert "no ID attribute" in err
    assert "the bundled example" in text
    case = load_case(out)
    assert [round(t.roll / (2 * math.pi), 9) for t in case.templates] == [0, -0.25, -0.5]


def test_scene_mistakes_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    points = tmp_path / "scene.txt"
    points.write_text("1 0 0 0 T0\n2 10 0 zero T1\n")
    out = tmp_path / "case.otm"
    status, _, err = run(capsys, "scene", str(points), "-o", str(out), "--units", "m")
    assert status == EXIT_USER_ERROR
    assert "line 2: Z 'zero' is not a number" in err
    points.write_text("1 0 0 0 T0\n2 10 0 0 T1\n")
    status, _, err = run(capsys, "scene", str(points), "-o", str(out))
    assert status == EXIT_USER_ERROR
    assert "units are not given" in err
    status, _, err = run(capsys, "scene", str(points), "-o", str(out), "--units", "m")
    assert status == EXIT_USER_ERROR
    assert "template 0, yaw: no yaw" in err
    assert "template 1, roll: no roll number" in err
    drawing = tmp_path / "scene.dxf"
    write_dxf(drawing, 0, 1.0)
    status, _, err = run(capsys, "scene", str(drawing), "-o", str(out), "--quarter-rolls",
                         "left")
    assert status == EXIT_USER_ERROR
    assert "$INSUNITS" in err
    status, _, err = run(capsys, "scene", str(tmp_path / "none.csv"), "-o", str(out),
                         "--units", "m")
    assert status == EXIT_USER_ERROR
    assert "none.csv" in err
    assert not out.exists()


def test_scene_keeps_the_points_and_takes_the_base_frame(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from otm.core.files.casefile import read_document

    typed = typed_case()
    base = tmp_path / "base.otm"
    save_case(typed, base)
    points = tmp_path / "scene.csv"
    points.write_text("\n".join(survey_lines(typed, FOOT, "PNEZD")))
    first = tmp_path / "first.otm"
    assert run(capsys, "scene", str(points), "-o", str(first), "--case", str(base),
               "--units", "ft")[0] == 0
    record, _ = read_document(first)
    (layer,) = record.scene.layers
    assert (layer.order, layer.units, len(layer.points)) == ("PNEZD", "ft", 36)
    # A second survey of the same scene with T0 moved: the base's frame is kept.
    lines = points.read_text().splitlines()
    lines[0] = lines[0].replace("T0", "T0 old")
    lines.append("99,2000.5,5000.5,100,T0")
    points.write_text("\n".join(lines))
    second = tmp_path / "second.otm"
    status, text, err = run(capsys, "scene", str(points), "-o", str(second), "--case",
                            str(first), "--units", "ft")
    assert status == 0, err
    assert "the frame is that of" in text
    moved = load_case(second).templates[0]
    assert (moved.x, moved.y) != (0.0, 0.0)
    assert load_case(second).templates[3].x == pytest.approx(typed.templates[3].x, abs=1e-6)
