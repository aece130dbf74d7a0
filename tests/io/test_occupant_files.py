"""Case files with the occupants list (docs/case-file.md, "Several occupants")."""

from __future__ import annotations

import json

import pytest

from otm.core import CaseError, read_case, save_case
from otm.core.files.case_json import format_case, parse_case
from otm.core.files.casefile import read_case_for_editing, read_example
from otm.resources import EXAMPLES, resource


def _two_data() -> dict:
    return json.loads(resource(EXAMPLES["two-occupants"]).read_text(encoding="utf-8"))


def _problems(data: dict) -> list[str]:
    with pytest.raises(CaseError) as info:
        parse_case(json.dumps(data))
    return [str(p) for p in info.value.problems]


def test_the_two_occupant_example_reads_with_no_warning():
    case, warnings = read_example("two-occupants")
    assert warnings == []
    assert case.occupant_name == "3L"
    assert [e.name for e in case.others] == ["2L"]
    assert case.others[0].rest.x == pytest.approx(292.0 * 0.3048)
    # The second occupant's own uncertainty keys; the shared ones at the top.
    assert set(case.others[0].uncertainty) == {"occupant.chi", "rest.position"}
    assert "vehicle.drag_factor" in case.uncertainty
    assert "occupant.gamma" in case.uncertainty


def test_a_case_of_two_saved_and_read_back_is_the_same(tmp_path):
    case = read_example("two-occupants")[0]
    path = tmp_path / "two.otm"
    save_case(case, path)
    assert read_case(path)[0] == case
    text = path.read_text(encoding="utf-8")
    data = json.loads(text)
    assert "occupant" not in data
    assert [e["name"] for e in data["occupants"]] == ["3L", "2L"]
    assert set(data["uncertainty"]) == {"vehicle.drag_factor", "vehicle.cg_height",
                                        "templates.position", "templates.yaw"}
    assert set(data["occupants"][0]["uncertainty"]) == {"occupant.chi", "occupant.gamma",
                                                        "rest.position"}
    assert format_case(read_case(path)[0]) == text


def test_a_one_occupant_file_writes_as_before():
    case = read_example()[0]
    data = json.loads(format_case(case))
    assert "occupants" not in data
    assert {"occupant", "slide", "rest"} <= set(data)
    assert format_case(parse_case(format_case(case))[0]) == format_case(case)


def test_a_list_of_one_named_occupant_keeps_its_name():
    data = _two_data()
    data["occupants"] = data["occupants"][:1]
    case, _ = parse_case(json.dumps(data))
    assert case.occupant_name == "3L"
    assert case.others == ()
    assert json.loads(format_case(case))["occupants"][0]["name"] == "3L"


def test_problems_in_an_entry_name_its_place():
    data = _two_data()
    data["occupants"][1]["occupant"]["portal"] = "roof"
    del data["occupants"][1]["rest"]
    data["occupants"][1]["slide"]["mu_min"] = "low"
    problems = _problems(data)
    assert any(p.startswith("occupants[1].occupant.portal:") for p in problems)
    assert "occupants[1].rest: is missing" in problems
    assert any(p.startswith("occupants[1].slide.mu_min:") for p in problems)
    assert not any("rest.x" in p for p in problems)  # the missing section only, once
    assert not any(p.startswith("occupants[0]") for p in problems)


def test_a_seat_by_offsets_is_named_by_its_fields():
    data = _two_data()
    data["occupants"][1]["occupant"]["lateral"] = 0.0
    data["occupants"][1]["occupant"]["height"] = 0.0
    data["occupants"][1]["occupant"]["gamma"] = 0.0
    problems = _problems(data)
    assert any(p.startswith("occupants[1].occupant.gamma:") for p in problems)


def test_both_forms_at_once_and_an_empty_list_are_refused():
    data = _two_data()
    data["occupant"] = data["occupants"][0]["occupant"]
    assert any(p.startswith("occupants: give either") for p in _problems(data))
    data = _two_data()
    data["occupants"] = []
    assert any(p.startswith("occupants: must be a list of at least one")
               for p in _problems(data))
    data["occupants"] = "3L"
    assert any("not a string" in p for p in _problems(data))


def test_uncertainty_keys_in_the_wrong_block_are_named():
    data = _two_data()
    data["uncertainty"]["occupant.chi"] = {"dist": "normal", "sd": 0.1}
    data["occupants"][1]["uncertainty"]["vehicle.cg_height"] = {"dist": "normal", "sd": 0.1}
    problems = _problems(data)
    assert any(p.startswith("uncertainty.occupant.chi: names one occupant's input")
               for p in problems)
    assert any(p.startswith("occupants[1].uncertainty.vehicle.cg_height: is not an "
                            "occupant's own input") for p in problems)


def test_duplicate_names_and_unknown_entry_fields():
    data = _two_data()
    data["occupants"][1]["name"] = "3L"
    assert any(p.startswith("occupants[1].name:") for p in _problems(data))
    data = _two_data()
    data["occupants"][1]["seat"] = 3
    _, warnings = parse_case(json.dumps(data))
    assert warnings == ["occupants[1].seat: unknown field, ignored"]


def test_a_file_with_problems_in_occupant_2_opens_for_editing(tmp_path):
    data = _two_data()
    data["occupants"][1]["occupant"]["gamma"] = -2.0
    path = tmp_path / "bad.otm"
    path.write_text(json.dumps(data), encoding="utf-8")
    case, _, problems = read_case_for_editing(path)
    assert [p.where for p in problems] == ["occupants[1].occupant.gamma"]
    assert case.others[0].occupant.gamma == pytest.approx(-2.0 * 0.3048)


def _mutations(data: object, path: tuple = ()):
    """Every place in ``data`` with a few hostile replacements for its value."""
    if isinstance(data, dict):
        for key, value in data.items():
            yield from _mutations(value, (*path, key))
    elif isinstance(data, list):
        for i, value in enumerate(data):
            yield from _mutations(value, (*path, i))
    for bad in (None, "x", [], {}, -1e308, True):
        yield path, bad


def _set(data: object, path: tuple, value: object) -> object:
    if not path:
        return value
    out = json.loads(json.dumps(data))
    here = out
    for key in path[:-1]:
        here = here[key]
    here[path[-1]] = value
    return out


def test_no_value_anywhere_in_an_occupants_list_crashes_the_reader():
    data = {k: v for k, v in _two_data().items() if k != "templates"}
    data["templates"] = _two_data()["templates"][:3]
    count = refused = 0
    for path, bad in _mutations(data["occupants"], ("occupants",)):
        try:
            parse_case(json.dumps(_set(data, path, bad)))
        except CaseError as exc:  # the only way a case file is refused: with its problems
            refused += bool(exc.problems)
        count += 1
    assert count > 200
    assert refused > count // 2
