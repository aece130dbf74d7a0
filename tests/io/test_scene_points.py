"""Survey points (text point files and DXF drawings) into a case's templates:
the columns and units as asked, every bad line named, the frame and yaws, and a
case built from points solving as the same case typed in."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import ezdxf
import pytest

from otm.core import Case, CaseError, Template, solve
from otm.core.files.casefile import read_example
from otm.core.files.dxf_points import read_dxf_points
from otm.core.files.scene_files import read_points
from otm.core.files.survey_points import parse_points, read_point_file
from otm.core.model.scene_points import Frame, SurveyPoint, case_from_points
from otm.core.model.units import FOOT

ANGLE = math.radians(30.0)  # the survey's east to the road's x axis
ORIGIN = (5000.0, 2000.0)  # T0 in survey coordinates [file units]


def typed_case() -> Case:
    """The paper's example with its templates typed as x, y (the Δs, y rows laid
    end to end along the path lines)."""
    case = read_example()[0]
    x, rows = 0.0, []
    for i, tp in enumerate(case.templates):
        if i:
            dy = tp.y - case.templates[i - 1].y
            assert tp.ds is not None
            x += math.sqrt(tp.ds ** 2 - dy ** 2)
        rows.append(Template(x=x, y=tp.y, roll=tp.roll, yaw=tp.yaw))
    return dataclasses.replace(case, templates=tuple(rows), path_input="xy")


def survey_lines(case: Case, scale: float, order: str) -> list[str]:
    """The case's templates (and fronts 10 units ahead) and POR as point-file lines
    in survey coordinates, lengths / ``scale``."""
    frame = Frame(ORIGIN[0] * scale, ORIGIN[1] * scale, ANGLE)
    lines = []
    rows: list[tuple[str, float, float]] = []
    for i, tp in enumerate(case.templates):
        assert tp.x is not None
        rows.append((f"T{i}", tp.x, tp.y))
        ahead = 10 * scale
        rows.append((f"T{i}F", tp.x + ahead * math.cos(tp.yaw), tp.y + ahead * math.sin(tp.yaw)))
    rows.append(("POR", case.rest.x, case.rest.y))
    rows.append(("gouge", 40 * FOOT, -3 * FOOT))
    for n, (name, x, y) in enumerate(rows, start=1):
        e, nn = frame.to_survey(x, y)
        e, nn = e / scale, nn / scale
        if order == "PNEZD":
            lines.append(f"{n},{nn:.9f},{e:.9f},100.0,{name}")
        else:
            lines.append(f"{e:.9f} {nn:.9f} 100.0 {name}")
    return lines


def assert_same_solve(a: Case, b: Case) -> None:
    ra, rb = solve(a), solve(b)
    assert len(ra.solutions) == len(rb.solutions) == 2
    for sa, sb in zip(ra.solutions, rb.solutions, strict=True):
        assert sa.t == pytest.approx(sb.t, abs=1e-6)
        assert sa.roll_number == pytest.approx(sb.roll_number, abs=1e-6)
        assert sa.ejection_speed == pytest.approx(sb.ejection_speed, rel=1e-6)


@pytest.mark.parametrize(("order", "units", "scale"),
                         [("PNEZD", "ft", FOOT), ("XYZD", "m", 1.0), ("XYZD", "ft", FOOT),
                          ("PNEZD", "m", 1.0)])
def test_points_give_the_typed_case(tmp_path: Path, order: str, units: str,
                                    scale: float) -> None:
    typed = typed_case()
    path = tmp_path / ("scene.csv" if order == "PNEZD" else "scene.txt")
    path.write_text("\n".join(["# survey of the scene", *survey_lines(typed, scale, order)]))
    read = read_points(path, order, units)
    made = case_from_points(list(read.points), typed)
    case = made.case
    assert case.path_input == "xy"
    for got, want in zip(case.templates, typed.templates, strict=True):
        assert got.x == pytest.approx(want.x, abs=1e-6)
        assert got.y == pytest.approx(want.y, abs=1e-6)
        assert got.yaw == pytest.approx(want.yaw, abs=1e-7)  # continuous, as in the case
        assert got.roll == want.roll
    assert case.rest.x == pytest.approx(typed.rest.x, abs=1e-6)
    assert made.frame.angle == pytest.approx(ANGLE)
    assert any("gouge" in s for s in made.skipped)
    assert_same_solve(case, typed)


def test_units_are_always_asked() -> None:
    with pytest.raises(CaseError, match="units are not given"):
        parse_points("1,0,0,0,T0\n", "PNEZD", None)
    with pytest.raises(CaseError, match="'yd' is not ft or m"):
        parse_points("1,0,0,0,T0\n", "PNEZD", "yd")
    with pytest.raises(CaseError, match="'NEDZ' is not one of"):
        parse_points("1,0,0,0,T0\n", "NEDZ", "m")


def test_feet_are_converted() -> None:
    read = parse_points("7 100 200 10 T0 left front\n", "PENZD", "ft")
    (p,) = read.points
    assert (p.number, p.east, p.north, p.elevation) == ("7", 100 * FOOT, 200 * FOOT, 10 * FOOT)
    assert p.description == "T0 left front"


def test_every_bad_line_is_named(tmp_path: Path) -> None:
    text = "P,N,E,Z,D\n1,10,20,0,T0\n2,ten,20,0,T1\n\n4,10,,0,T2\n5,1,2,zed,T3\n"
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(CaseError) as info:
        read_point_file(path, "PNEZD", "m")
    message = str(info.value)
    assert "line 3: N 'ten' is not a number" in message
    assert "line 5: E is missing" in message
    assert "line 6: Z 'zed' is not a number" in message
    assert "line 2" not in message
    assert "line 1" not in message


def test_header_noted() -> None:
    read = parse_points("Point N E Z Desc\n1 0 0 0 T0\n", "PNEZD", "m")
    assert read.notes
    assert read.notes[0].startswith("line 1: read as a header")


def points(*rows: tuple[str, float, float]) -> list[SurveyPoint]:
    return [SurveyPoint("", e, n, None, d, f"line {i + 1}") for i, (d, e, n) in enumerate(rows)]


def test_default_frame_and_quarter_rolls() -> None:
    base = read_example()[0]
    made = case_from_points(points(("T0", 10, 10), ("T1", 10, 20), ("T2", 5, 30),
                                   ("T1F", 9, 22), ("T0F", 10, 11), ("T2F", 4, 31)),
                            base, base_templates=False, quarter_rolls="left")
    t = made.case.templates
    assert (t[0].x, t[0].y) == (0, 0)
    assert (t[1].x, t[1].y) == pytest.approx((10, 0))
    assert (t[2].x, t[2].y) == pytest.approx((20, 5))  # 5 m to the left of the x axis
    assert [tp.roll / (2 * math.pi) for tp in t] == [0, -0.25, -0.5]
    assert math.degrees(t[0].yaw) == pytest.approx(0)
    assert math.degrees(t[1].yaw) == pytest.approx(math.degrees(math.atan2(1, 2)))
    assert math.degrees(t[2].yaw) == pytest.approx(45)
    assert made.case.rest == base.rest
    assert any("no POR" in s for s in made.skipped)


def test_missing_roll_yaw_and_gaps_are_named() -> None:
    base = read_example()[0]
    with pytest.raises(CaseError) as info:
        case_from_points(points(("T0", 0, 0), ("T1", 10, 0)), base, base_templates=False)
    message = str(info.value)
    assert "template 0, yaw: no yaw" in message
    assert "template 1, roll" in message
    with pytest.raises(CaseError, match="missing T1, T2"):
        case_from_points(points(("T0", 0, 0), ("T3", 10, 0)), base)
    with pytest.raises(CaseError, match="line 2: a second T0 point"):
        case_from_points(points(("T0", 0, 0), ("t0", 1, 0), ("T1", 10, 0)), base)
    with pytest.raises(CaseError, match="T4F has no T4"):
        case_from_points(points(("T0", 0, 0), ("T1", 10, 0), ("T4F", 1, 1)), base)


def write_dxf(path: Path, insunits: int | None, scale: float) -> None:
    """A drawing with three templates as INSERTs with rotation and ID attributes,
    a labelled POINT for the POR and a stray TEXT."""
    doc = ezdxf.new()
    if insunits is not None:
        doc.header["$INSUNITS"] = insunits
    block = doc.blocks.new("CAR")
    block.add_lwpolyline([(-2, -1), (2, -1), (2, 1), (-2, 1)], close=True)
    block.add_attdef("ID", (0, 0))
    msp = doc.modelspace()
    for n, (x, y, rot) in enumerate([(100, 50, 90), (100, 60, 100), (98, 70, 135)]):
        ref = msp.add_blockref("CAR", (x / scale, y / scale), dxfattribs={"rotation": rot})
        ref.add_attrib("ID", f"T{n}", (x / scale, y / scale))
    msp.add_blockref("CAR", (0, 0))  # no ID: read past
    msp.add_point((90 / scale, 80 / scale))
    msp.add_text("POR", dxfattribs={"height": 0.5 / scale}).set_placement(
        (90.5 / scale, 80.3 / scale))
    msp.add_mtext("skid start", dxfattribs={"char_height": 0.5}).set_location((0, 500))
    doc.saveas(path)


@pytest.mark.parametrize(("insunits", "scale"), [(6, 1.0), (2, FOOT)])
def test_dxf_inserts_give_positions_and_yaws(tmp_path: Path, insunits: int,
                                              scale: float) -> None:
    path = tmp_path / "scene.dxf"
    write_dxf(path, insunits, scale)
    read = read_dxf_points(path, None)
    assert any("no ID attribute" in n for n in read.notes)
    made = case_from_points(list(read.points), read_example()[0], base_templates=False,
                            quarter_rolls="right")
    t = made.case.templates
    assert [(round(tp.x, 9), round(tp.y, 9)) for tp in t] == [(0, 0), (10, 0), (20, 2)]
    assert [round(math.degrees(tp.yaw), 9) for tp in t] == [0, 10, 45]
    assert [tp.roll / (2 * math.pi) for tp in t] == [0, 0.25, 0.5]
    assert (made.case.rest.x, made.case.rest.y) == pytest.approx((30, 10))
    assert any("skid start" in s for s in made.skipped)


def test_dxf_units_unset_are_asked(tmp_path: Path) -> None:
    path = tmp_path / "scene.dxf"
    write_dxf(path, 0, 1.0)
    with pytest.raises(CaseError, match=r"\$INSUNITS: the drawing's units are not set"):
        read_dxf_points(path, None)
    read = read_points(path, None, "ft")
    assert read.points[0].east == pytest.approx(100 * FOOT)


def test_dxf_given_units_win_with_a_note(tmp_path: Path) -> None:
    path = tmp_path / "scene.dxf"
    write_dxf(path, 6, 1.0)
    read = read_dxf_points(path, "ft")
    assert any("$INSUNITS says m" in n for n in read.notes)
    assert read.points[0].east == pytest.approx(100 * FOOT)


def test_not_a_dxf(tmp_path: Path) -> None:
    path = tmp_path / "scene.dxf"
    path.write_text("this is not a drawing")
    with pytest.raises(CaseError, match="is not a DXF drawing"):
        read_dxf_points(path, "m")
