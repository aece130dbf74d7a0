"""Reading and writing ``.otm`` case files (interfaces.md §1): the bundled
example, lossless round trips in both unit systems, warnings for unknown
fields and atomic saving."""

from __future__ import annotations

import dataclasses
import json
import math
import os
import stat
import warnings
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import otm.core.files.casefile
from otm.core import Case, CaseError, CaseWarning, load_case, read_case, save_case, validate
from otm.core.files.casefile import (
    case_to_dict,
    format_case,
    parse_case,
    read_example,
    write_atomic,
)
from otm.core.model.case import Occupant, Rest, Slide, Template, Vehicle
from otm.core.model.units import FOOT
from otm.core.model.vehicle import template_path
from otm.resources import EXAMPLE, as_file, resource

DEG = math.pi / 180.0
ROLL = 2.0 * math.pi


def example_text() -> str:
    """The bundled example's text, as shipped."""
    return resource(EXAMPLE).read_text(encoding="utf-8")


def example_dict() -> dict[str, Any]:
    """The bundled example as parsed JSON (a fresh copy each call)."""
    data: dict[str, Any] = json.loads(example_text())
    return data


@pytest.fixture(scope="module")
def case() -> Case:
    case, notes = read_example()
    assert notes == []
    return case


def round_trip(case: Case, folder: Path) -> tuple[Case, str, str]:
    """Save, load, save again: the case read back and the two texts written."""
    first, second = folder / "first.otm", folder / "second.otm"
    save_case(case, first)
    with warnings.catch_warnings():
        warnings.simplefilter("error", CaseWarning)
        again = load_case(first)
    save_case(again, second)
    return again, first.read_text(encoding="utf-8"), second.read_text(encoding="utf-8")


# -- the bundled example ---------------------------------------------------------------


def test_example_reads_without_warnings_in_si(case: Case) -> None:
    assert case.units == "us"
    assert case.path_input == "ds_y"
    assert case.title == "Four-roll SUV, occupant 3L, left rear cargo window"
    assert len(case.templates) == 17
    t1 = case.templates[1]
    assert t1.ds == pytest.approx(30.1 * FOOT, rel=1e-15)
    assert t1.x is None
    assert t1.roll == pytest.approx(-0.25 * 2 * math.pi, rel=1e-15)
    assert t1.yaw == pytest.approx(math.radians(-59.0), rel=1e-15)
    t16 = case.templates[16]
    assert t16.ds == pytest.approx(35.7 * FOOT)
    assert t16.y == pytest.approx(-43.5 * FOOT)
    assert t16.roll == pytest.approx(-4.0 * ROLL)
    assert t16.yaw == pytest.approx(math.radians(-177.0))
    assert case.templates[0].ds == 0.0
    assert case.templates[0].yaw == pytest.approx(math.radians(-45.0))
    assert sum(tp.ds or 0.0 for tp in case.templates) == pytest.approx(309.5 * FOOT)


def test_example_vehicle_occupant_slide_rest(case: Case) -> None:
    v = case.vehicle
    assert v.drag_factor == 0.5
    assert v.cg_height == pytest.approx(3.5 * FOOT)
    assert (v.initial_roll_rate, v.initial_yaw_rate) == (0.0, 0.0)
    assert v.scale_roll_rate is True
    assert v.path_model == "interpolated"
    o = case.occupant
    assert o.chi == pytest.approx(-4.0 * FOOT)
    assert o.rho == pytest.approx(math.hypot(3.25, 2.5) * FOOT, rel=1e-12)
    assert o.phi == pytest.approx(math.atan2(2.5, 3.25), rel=1e-12)
    assert o.rho / FOOT == pytest.approx(4.1003, abs=5e-5)  # interfaces.md's rounding
    assert math.degrees(o.phi) == pytest.approx(37.569, abs=5e-4)
    assert o.lateral == pytest.approx(3.25 * FOOT)
    assert o.height == pytest.approx(2.5 * FOOT)
    assert o.chi_dot == 0.0
    assert o.gamma == pytest.approx(2.0 * FOOT)
    assert o.portal == "leading"
    assert (case.slide.mu_min, case.slide.mu_max) == (0.6, 0.9)
    assert case.rest.x == pytest.approx(325.0 * FOOT)
    assert case.rest.y == pytest.approx(-34.0 * FOOT)
    assert case.rest.tolerance == pytest.approx(2.0 * FOOT)
    assert case.uncertainty is not None
    assert case.uncertainty["vehicle.cg_height"] == {"dist": "normal", "sd": 0.25}
    assert validate(case) == []


def test_example_file_reads_like_read_example(case: Case) -> None:
    with as_file(resource(EXAMPLE)) as path:
        from_file, notes = read_case(path)
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            loaded = load_case(path)
    assert notes == []
    assert from_file == case
    assert loaded == case


def test_reader_accepts_a_utf8_byte_order_mark(tmp_path: Path, case: Case) -> None:
    path = tmp_path / "bom.otm"
    path.write_bytes(b"\xef\xbb\xbf" + example_text().encode("utf-8"))
    assert read_case(path) == (case, [])


# -- lossless round trips ----------------------------------------------------------------


def test_round_trip_us(tmp_path: Path, case: Case) -> None:
    again, first, second = round_trip(case, tmp_path)
    assert again == case
    assert second == first
    # The numbers a user typed are written as typed, not as 30.100000000000001.
    written = json.loads(first)
    assert written["templates"][1] == {"ds": 30.1, "y": 0.0, "roll": -0.25, "yaw": -59.0}
    assert written["templates"][12] == {"ds": 18.2, "y": -22.3, "roll": -3.0, "yaw": -147.0}
    assert written["vehicle"]["cg_height"] == 3.5
    assert written["rest"] == {"x": 325.0, "y": -34.0, "tolerance": 2.0}
    assert written["occupant"]["chi"] == -4.0
    assert written["occupant"]["gamma"] == 2.0


def test_round_trip_si(tmp_path: Path, case: Case) -> None:
    si = dataclasses.replace(case, units="si")
    again, first, second = round_trip(si, tmp_path)
    assert again == si
    assert second == first
    written = json.loads(first)
    assert written["units"] == "si"
    # Lengths in metres, angles still in degrees and roll numbers.
    assert written["templates"][1]["ds"] == pytest.approx(30.1 * FOOT, rel=1e-15)
    assert written["templates"][1]["roll"] == -0.25
    assert written["templates"][1]["yaw"] == -59.0
    assert written["vehicle"]["cg_height"] == pytest.approx(3.5 * FOOT)
    assert written["rest"]["x"] == pytest.approx(325.0 * FOOT)
    # The seat stays in the form the example gives it: offsets from the CG.
    assert written["occupant"]["lateral"] == pytest.approx(3.25 * FOOT, rel=1e-15)
    assert written["occupant"]["height"] == pytest.approx(2.5 * FOOT, rel=1e-15)


def xy_case(case: Case, digits: int | None = None) -> Case:
    """The example with the template positions of its ds/y input as x and y.

    With ``digits``, x is rounded to that many decimals in the case's units,
    as a user would type it.
    """
    scale = FOOT if case.units == "us" else 1.0
    xs = [float(x) for x in template_path(case).x]
    if digits is not None:
        xs = [round(x / scale, digits) * scale for x in xs]
    templates = tuple(dataclasses.replace(tp, x=x, ds=None)
                      for tp, x in zip(case.templates, xs, strict=True))
    return dataclasses.replace(case, path_input="xy", templates=templates)


@pytest.mark.parametrize("units", ["us", "si"])
def test_round_trip_xy_as_typed(tmp_path: Path, case: Case, units: str) -> None:
    typed = xy_case(dataclasses.replace(case, units=units), digits=2)
    assert validate(typed) == []
    text = format_case(typed)
    loaded, notes = parse_case(text)
    assert notes == []
    again, first, second = round_trip(loaded, tmp_path)
    assert again == loaded
    assert second == first == text
    rows = json.loads(first)["templates"]
    assert all(set(row) == {"x", "y", "roll", "yaw"} for row in rows)
    assert rows[1] == {"x": 30.1 if units == "us" else 9.17, "y": 0.0, "roll": -0.25,
                       "yaw": -59.0}
    assert all(round(row["x"], 2) == row["x"] for row in rows)


@pytest.mark.parametrize("units", ["us", "si"])
def test_round_trip_xy_from_template_positions(tmp_path: Path, case: Case,
                                               units: str) -> None:
    xy = xy_case(dataclasses.replace(case, units=units))
    assert validate(xy) == []
    path = template_path(case)
    loaded, first, second = round_trip(xy, tmp_path)
    # An SI value has no exact counterpart in feet now and then; after the
    # first save the case is what the file says, and stays so.
    assert second == first
    assert round_trip(loaded, tmp_path)[0] == loaded
    if units == "si":
        assert loaded == xy
    assert [tp.x for tp in loaded.templates] == pytest.approx(list(path.x), rel=1e-13)
    rows = json.loads(first)["templates"]
    scale = FOOT if units == "us" else 1.0
    assert [row["x"] * scale for row in rows] == pytest.approx(list(path.x), rel=1e-13)
    # The positions give back the path lengths of the ds/y input.
    assert list(template_path(loaded).ds) == pytest.approx(list(path.ds), rel=1e-9)
    assert list(template_path(loaded).alpha) == pytest.approx(list(path.alpha), abs=1e-9)


@pytest.mark.parametrize("units", ["us", "si"])
def test_seat_as_offsets_or_polar(tmp_path: Path, units: str) -> None:
    scale = FOOT if units == "us" else 1.0
    offsets = example_dict()
    offsets["units"] = units
    offsets["occupant"].update(lateral=3.25, height=2.5)
    polar = json.loads(json.dumps(offsets))
    del polar["occupant"]["lateral"], polar["occupant"]["height"]
    polar["occupant"].update(rho=math.hypot(3.25, 2.5),
                             phi=math.degrees(math.atan2(2.5, 3.25)))
    from_offsets, notes_o = parse_case(json.dumps(offsets))
    from_polar, notes_p = parse_case(json.dumps(polar))
    assert notes_o == notes_p == []
    for seat in (from_offsets.occupant, from_polar.occupant):
        assert seat.rho == pytest.approx(math.hypot(3.25, 2.5) * scale, rel=1e-12)
        assert seat.phi == pytest.approx(math.atan2(2.5, 3.25), rel=1e-12)
        assert seat.lateral == pytest.approx(3.25 * scale, rel=1e-12)
        assert seat.height == pytest.approx(2.5 * scale, rel=1e-12)
    typed: dict[str, float]
    for case, typed in ((from_offsets, {"lateral": 3.25, "height": 2.5}),
                        (from_polar, {"rho": polar["occupant"]["rho"],
                                      "phi": polar["occupant"]["phi"]})):
        again, first, second = round_trip(case, tmp_path)
        assert again == case
        assert second == first
        # The seat is written in the form the file gave it, as typed (not ρ/φ of 16 digits).
        written = json.loads(first)["occupant"]
        assert set(written) == {"chi", *typed, "chi_dot", "gamma", "portal"}
        assert {k: written[k] for k in typed} == typed


def test_right_side_seat_has_negative_lateral() -> None:
    data = example_dict()
    data["occupant"].update(lateral=-3.25, height=2.5)
    seat = parse_case(json.dumps(data))[0].occupant
    assert seat.lateral == pytest.approx(-3.25 * FOOT)
    assert seat.height == pytest.approx(2.5 * FOOT)
    assert math.degrees(seat.phi) == pytest.approx(180.0 - 37.5686, abs=1e-3)


def test_round_trip_keeps_uncertainty_and_options(tmp_path: Path, case: Case) -> None:
    block = {"vehicle.drag_factor": {"dist": "uniform", "min": 0.45, "max": 0.55},
             "templates.yaw": {"dist": "normal", "sd": 5.0}}
    vehicle = dataclasses.replace(case.vehicle, scale_roll_rate=False, path_model="polyline",
                                  initial_roll_rate=-100.0 * DEG, initial_yaw_rate=7.5 * DEG)
    occupant = dataclasses.replace(case.occupant, portal="trailing", chi_dot=1.5 * FOOT)
    changed = dataclasses.replace(case, uncertainty=block, vehicle=vehicle, occupant=occupant,
                                  title="Ünïcode title — “quoted” \\ and \"escaped\"")
    again, first, second = round_trip(changed, tmp_path)
    assert again == changed
    assert second == first
    written = json.loads(first)
    assert written["uncertainty"] == block
    assert written["vehicle"]["initial_roll_rate"] == -100.0
    assert written["vehicle"]["initial_yaw_rate"] == 7.5
    assert written["occupant"]["chi_dot"] == 1.5
    assert written["title"] == changed.title


def test_written_file_shape(case: Case) -> None:
    text = format_case(case)
    assert text.endswith("}\n")
    data = json.loads(text)
    assert data == case_to_dict(case)
    assert (data["format"], data["version"]) == ("otm-case", 1)
    assert list(data) == ["format", "version", "title", "units", "vehicle", "path_input",
                          "templates", "occupant", "slide", "rest", "uncertainty"]
    # One template a line, as Table 1 reads.
    template_lines = [line for line in text.splitlines() if line.strip().startswith('{"ds"')]
    assert len(template_lines) == 17


def finite(lo: float, hi: float) -> st.SearchStrategy[float]:
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False)


@st.composite
def valid_cases(draw: st.DrawFn) -> Case:
    """Random cases that pass validation, in SI, in either unit system and path input."""
    n = draw(st.integers(2, 7))
    xy = draw(st.booleans())
    ys, xs, dss = [draw(finite(-50.0, 50.0))], [draw(finite(-50.0, 50.0))], [0.0]
    for _ in range(n - 1):
        if xy:
            step = draw(finite(0.05, 40.0))
            angle = draw(finite(-math.pi, math.pi))
            xs.append(xs[-1] + step * math.cos(angle))
            ys.append(ys[-1] + step * math.sin(angle))
        else:
            ds = draw(finite(0.05, 40.0))
            dss.append(ds)
            ys.append(ys[-1] + ds * draw(finite(-0.95, 0.95)))
    templates = tuple(
        Template(y=ys[i], roll=draw(finite(-30.0, 30.0)), yaw=draw(finite(-10.0, 10.0)),
                 ds=None if xy else dss[i], x=xs[i] if xy else None)
        for i in range(n))
    mu_min = draw(finite(0.05, 1.5))
    uncertainty = draw(st.none() | st.fixed_dictionaries({
        "vehicle.cg_height": st.fixed_dictionaries({"dist": st.just("normal"),
                                                    "sd": finite(0.0, 1.0)})}))
    return Case(
        vehicle=Vehicle(drag_factor=draw(finite(0.05, 2.0)), cg_height=draw(finite(0.05, 3.0)),
                        initial_roll_rate=draw(finite(-20.0, 20.0)),
                        initial_yaw_rate=draw(finite(-20.0, 20.0)),
                        scale_roll_rate=draw(st.booleans()),
                        path_model=draw(st.sampled_from(["interpolated", "polyline"]))),
        templates=templates,
        occupant=Occupant(chi=draw(finite(-5.0, 5.0)), rho=draw(finite(0.0, 3.0)),
                          phi=draw(finite(-7.0, 7.0)), chi_dot=draw(finite(-10.0, 10.0)),
                          gamma=draw(finite(0.01, 3.0)),
                          portal=draw(st.sampled_from(["leading", "trailing"]))),
        slide=Slide(mu_min=mu_min, mu_max=mu_min + draw(finite(0.0, 1.0))),
        rest=Rest(x=draw(finite(-500.0, 500.0)), y=draw(finite(-500.0, 500.0)),
                  tolerance=draw(finite(0.01, 5.0))),
        title=draw(st.text(max_size=30)),
        units=draw(st.sampled_from(["us", "si"])),
        path_input="xy" if xy else "ds_y",
        uncertainty=uncertainty,
    )


def numbers(case: Case) -> list[float]:
    """Every number of a case, in a fixed order."""
    out: list[float] = []

    def walk(value: object) -> None:
        if isinstance(value, (tuple, list)):
            for item in value:
                walk(item)
        elif isinstance(value, float) or (isinstance(value, int)
                                          and not isinstance(value, bool)):
            out.append(float(value))

    walk(dataclasses.astuple(dataclasses.replace(case, uncertainty=None)))
    return out


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(valid_cases())
def test_random_cases_survive_write_read_write(case: Case) -> None:
    assert validate(case) == []
    first = format_case(case)
    read, notes = parse_case(first)
    assert notes == []
    # Reading changes a number at most in its last digits (units, tidy decimals).
    assert numbers(read) == pytest.approx(numbers(case), rel=1e-12, abs=1e-300)
    assert (read.units, read.path_input, read.title) == (case.units, case.path_input, case.title)
    assert read.uncertainty == case.uncertainty
    # After that first normalisation, writing and reading change nothing.
    second = format_case(read)
    assert second == first
    assert parse_case(second)[0] == read


@settings(max_examples=60, deadline=None)
@given(finite(-1e6, 1e6), st.sampled_from(["length", "speed", "angle", "rate", "roll", "none"]),
       st.sampled_from(["us", "si"]))
def test_file_value_reads_back_exactly_or_settles(value: float, quantity: Any, units: str) -> None:
    from otm.core.model.units import unit_system

    system = unit_system(units)
    shown = otm.core.files.casefile.file_value(value, quantity, system)
    back = system.to_si(shown, quantity)
    assert back == pytest.approx(value, rel=1e-14, abs=1e-300)
    assert otm.core.files.casefile.file_value(back, quantity, system) == shown
    if units == "si" and quantity in ("length", "speed", "none"):
        assert back == value  # SI lengths need no conversion: always exact


# -- unknown fields --------------------------------------------------------------------


def with_unknown_fields() -> dict[str, Any]:
    data = example_dict()
    data["colour"] = "red"
    data["vehicle"]["mass_kg"] = 2000
    data["templates"][2]["pitch"] = 5.0
    data["occupant"]["belted"] = False
    data["slide"]["surface"] = "grass"
    data["rest"]["note"] = "by the fence"
    return data


UNKNOWN = ["colour", "mass_kg", "pitch", "belted", "surface", "note"]


def test_unknown_fields_are_warnings_that_name_them(tmp_path: Path, case: Case) -> None:
    path = tmp_path / "extra.otm"
    path.write_text(json.dumps(with_unknown_fields()), encoding="utf-8")
    read, notes = read_case(path)
    assert read == case  # ignored, not an error, and nothing else changes
    assert len(notes) == len(UNKNOWN)
    for name in UNKNOWN:
        assert sum(name in note for note in notes) == 1, name
    assert any(note.startswith("vehicle.mass_kg") for note in notes)
    assert any("template 2" in note and "pitch" in note for note in notes)
    assert all("unknown" in note for note in notes)


def test_load_case_issues_case_warnings(tmp_path: Path, case: Case) -> None:
    path = tmp_path / "extra.otm"
    path.write_text(json.dumps(with_unknown_fields()), encoding="utf-8")
    with pytest.warns(CaseWarning) as record:
        loaded = load_case(path)
    assert loaded == case
    messages = [str(w.message) for w in record if issubclass(w.category, CaseWarning)]
    assert len(messages) == len(UNKNOWN)
    for name in UNKNOWN:
        assert any(name in m for m in messages), name
    assert all(str(path) in m for m in messages)


def test_known_file_gives_no_case_warning(tmp_path: Path, case: Case) -> None:
    path = tmp_path / "plain.otm"
    save_case(case, path)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert load_case(path) == case


# -- atomic saving ---------------------------------------------------------------------


@pytest.fixture
def saved(tmp_path: Path, case: Case) -> tuple[Path, bytes]:
    path = tmp_path / "case.otm"
    save_case(case, path)
    return path, path.read_bytes()


def test_failed_format_leaves_old_file(saved: tuple[Path, bytes], case: Case,
                                       monkeypatch: pytest.MonkeyPatch) -> None:
    path, before = saved

    def boom(_case: Case) -> str:
        raise RuntimeError("disk on fire")

    monkeypatch.setattr(otm.core.files.casefile, "format_document", boom)
    other = dataclasses.replace(case, title="changed")
    with pytest.raises(RuntimeError, match="disk on fire"):
        save_case(other, path)
    assert path.read_bytes() == before
    assert sorted(p.name for p in path.parent.iterdir()) == [path.name]


@pytest.mark.parametrize("error", [OSError("No space left on device"), KeyboardInterrupt()])
def test_write_failing_midway_leaves_old_file(saved: tuple[Path, bytes],
                                              error: BaseException) -> None:
    path, before = saved

    def half(handle: Any) -> None:
        handle.write('{"format": "otm-case", "templ')
        handle.flush()
        raise error

    with pytest.raises(type(error)):
        write_atomic(path, half)
    assert path.read_bytes() == before
    assert sorted(p.name for p in path.parent.iterdir()) == [path.name]


def test_failed_rename_leaves_old_file(saved: tuple[Path, bytes], case: Case,
                                       monkeypatch: pytest.MonkeyPatch) -> None:
    path, before = saved

    def refuse(_src: object, _dst: object) -> None:
        raise PermissionError("locked by another program")

    monkeypatch.setattr(os, "replace", refuse)
    with pytest.raises(PermissionError):
        save_case(dataclasses.replace(case, title="changed"), path)
    monkeypatch.undo()
    assert path.read_bytes() == before
    assert sorted(p.name for p in path.parent.iterdir()) == [path.name]


def test_failed_first_save_leaves_nothing(tmp_path: Path) -> None:
    def fail(_handle: Any) -> None:
        raise ValueError("nothing to write")

    with pytest.raises(ValueError, match="nothing to write"):
        write_atomic(tmp_path / "new.otm", fail)
    assert list(tmp_path.iterdir()) == []


def test_successful_save_replaces_and_keeps_mode(saved: tuple[Path, bytes],
                                                 case: Case) -> None:
    path, before = saved
    path.chmod(0o640)
    save_case(dataclasses.replace(case, title="changed"), path)
    assert path.read_bytes() != before
    assert read_case(path)[0].title == "changed"
    assert stat.S_IMODE(path.stat().st_mode) == 0o640
    assert sorted(p.name for p in path.parent.iterdir()) == [path.name]


def test_new_file_gets_the_umask_mode(tmp_path: Path, case: Case) -> None:
    mask = os.umask(0o022)
    try:
        save_case(case, tmp_path / "new.otm")
    finally:
        os.umask(mask)
    assert stat.S_IMODE((tmp_path / "new.otm").stat().st_mode) == 0o644


def test_binary_write_atomic(tmp_path: Path) -> None:
    path = tmp_path / "blob.bin"
    write_atomic(path, lambda handle: handle.write(b"\x00\xffdata"), binary=True)
    assert path.read_bytes() == b"\x00\xffdata"


def test_saving_as_xlsx_writes_a_workbook_that_reads_back(tmp_path: Path, case: Case) -> None:
    save_case(case, tmp_path / "case.xlsx")
    assert [p.name for p in tmp_path.iterdir()] == ["case.xlsx"]
    assert read_case(tmp_path / "case.xlsx")[0] == case


def test_a_file_with_problems_is_read_for_editing_with_them(tmp_path):
    """read_case refuses it; read_case_for_editing gives the case, NaN where a
    number is unusable, the problems as read_case names them, and a choice
    read as its default as a warning."""
    from otm.core.files.casefile import read_case_for_editing

    data = case_to_dict(read_example()[0])
    data["vehicle"]["drag_factor"] = "abc"
    data["vehicle"]["path_model"] = "spline"
    data["templates"][4]["y"] = "abc"
    path = tmp_path / "broken.otm"
    path.write_text(json.dumps(data))
    with pytest.raises(CaseError) as refused:
        read_case(path)
    case, notes, problems = read_case_for_editing(path)
    assert [str(p) for p in problems] == ['vehicle.drag_factor: "abc" is not a number',
                                          'template 4, y: "abc" is not a number']
    assert {str(p) for p in refused.value.problems} == {*map(str, problems),
                                                        'vehicle.path_model: "spline" is not '
                                                        'one of interpolated, polyline'}
    assert any("spline" in n and "default" in n for n in notes)
    assert math.isnan(case.vehicle.drag_factor)
    assert math.isnan(case.templates[4].y)
    assert case.vehicle.path_model == "interpolated"
    assert case.templates[5] == read_example()[0].templates[5]


@pytest.mark.parametrize("content", [
    "{", "[]", '{"format": "otm-case", "version": 2, "units": "us"}',
    '{"format": "otm-case", "version": 1, "units": "furlongs"}'])
def test_a_file_that_is_no_case_is_refused_even_for_editing(tmp_path, content):
    from otm.core.files.casefile import read_case_for_editing

    path = tmp_path / "no.otm"
    path.write_text(content)
    with pytest.raises(CaseError):
        read_case_for_editing(path)
    with pytest.raises(CaseError):
        read_case_for_editing(tmp_path / "missing.otm")


def test_a_good_file_read_for_editing_has_no_problems():
    from otm.core.files.casefile import read_case_for_editing

    with as_file(resource(EXAMPLE)) as path:
        case, _notes, problems = read_case_for_editing(path)
    assert problems == []
    assert case == read_example()[0]
