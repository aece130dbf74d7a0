"""A case of several occupants (core/model/occupants.py): each occupant as a
single-occupant case and back, validation by occupant, one result each."""

from __future__ import annotations

import dataclasses

import pytest

from otm.core import CaseError, solve, validate
from otm.core.files.casefile import read_example
from otm.core.model import occupants as occ
from otm.core.model.case import Ejectee, Rest
from otm.core.model.edit import set_field


@pytest.fixture(scope="module")
def two():
    return read_example("two-occupants")[0]


def test_the_first_occupant_is_the_case_itself(two):
    assert occ.occupant_count(two) == 2
    first = occ.for_occupant(two, 0)
    assert first.occupant == two.occupant
    assert first.rest == two.rest
    assert first.others == ()
    assert [occ.occupant_label(two, i) for i in range(2)] == ["3L", "2L"]
    assert occ.occupant_index(two, "2L") == 1


def test_the_second_occupant_as_a_case_of_its_own(two):
    second = occ.for_occupant(two, 1)
    e = two.others[0]
    assert (second.occupant, second.slide, second.rest) == (e.occupant, e.slide, e.rest)
    assert second.occupant_name == "2L"
    assert second.templates == two.templates
    # The shared keys stay, the first occupant's own keys give way to the second's.
    assert second.uncertainty["vehicle.drag_factor"] == two.uncertainty["vehicle.drag_factor"]
    assert second.uncertainty["occupant.chi"]["mode"] == 0.5
    assert "occupant.gamma" not in second.uncertainty


def test_a_view_put_back_unchanged_gives_the_same_case(two):
    for i in range(2):
        assert occ.with_occupant(two, i, occ.for_occupant(two, i)) == two


def test_an_edit_of_occupant_2_leaves_occupant_1_alone(two):
    view = occ.for_occupant(two, 1)
    edited = set_field(set_field(view, "occupant.portal", "trailing"), "vehicle.drag_factor", 0.6)
    whole = occ.with_occupant(two, 1, edited)
    assert whole.others[0].occupant.portal == "trailing"
    assert whole.occupant == two.occupant
    assert whole.occupant_name == "3L"
    assert whole.vehicle.drag_factor == 0.6  # the vehicle is shared
    assert occ.for_occupant(whole, 0).vehicle.drag_factor == 0.6


def test_a_units_switch_in_a_view_converts_every_occupants_own_keys(two):
    view = set_field(occ.for_occupant(two, 1), "units", "si")
    whole = occ.with_occupant(two, 1, view)
    assert whole.units == "si"
    assert whole.uncertainty["occupant.chi"]["mode"] == pytest.approx(-4.0 * 0.3048)
    assert whole.others[0].uncertainty["occupant.chi"]["mode"] == pytest.approx(0.5 * 0.3048)
    whole_switched = set_field(two, "units", "si")
    assert whole_switched.others[0].uncertainty == whole.others[0].uncertainty


def test_add_rename_remove():
    case = read_example()[0]
    more = occ.add_occupant(case)
    assert occ.occupant_count(more) == 2
    assert [occ.occupant_label(more, i) for i in range(2)] == ["Occupant 1", "Occupant 2"]
    assert more.others[0].occupant == case.occupant
    renamed = occ.rename_occupant(more, 1, "1R")
    assert occ.occupant_label(renamed, 1) == "1R"
    back = occ.remove_occupant(renamed, 1)
    assert occ.occupant_count(back) == 1
    assert back.occupant == case.occupant
    with pytest.raises(ValueError, match="at least one occupant"):
        occ.remove_occupant(back, 0)
    first_gone = occ.remove_occupant(renamed, 0)
    assert first_gone.occupant_name == "1R"
    assert first_gone.others == ()


def test_problems_are_named_by_the_occupant(two):
    bad = dataclasses.replace(two.others[0], occupant=dataclasses.replace(
        two.others[0].occupant, portal="roof", gamma=-1.0))
    case = dataclasses.replace(two, others=(bad,))
    wheres = [p.where for p in validate(case)]
    assert "occupants[1].occupant.portal" in wheres
    assert "occupants[1].occupant.gamma" in wheres
    assert not any(w.startswith("occupants[0]") for w in wheres)
    with pytest.raises(CaseError, match=r"occupants\[1\]\.occupant\.portal"):
        occ.solve_occupants(case)
    # The first occupant's view has none of occupant 2's problems.
    assert validate(occ.for_occupant(case, 0)) == []


def test_names_must_differ_and_not_be_blank(two):
    same = dataclasses.replace(two, others=(dataclasses.replace(two.others[0], name="3L"),))
    assert [p.where for p in validate(same)] == ["occupants[1].name"]
    blank = dataclasses.replace(two, occupant_name=" ")
    assert [p.where for p in validate(blank)] == ["occupants[0].name"]


def test_one_result_per_occupant_each_that_occupants_solve(two):
    results = occ.solve_occupants(two)
    assert len(results) == 2
    assert results[0].solutions == solve(read_example()[0]).solutions
    second = solve(occ.for_occupant(two, 1))
    assert [s.t for s in results[1].solutions] == [s.t for s in second.solutions]
    assert [s.t for s in results[0].solutions] != [s.t for s in results[1].solutions]


def test_with_occupants_builds_the_case_from_entries(two):
    entries = list(occ.occupants(two))
    extra = Ejectee("1L", two.occupant, two.slide, Rest(90.0, -10.0, 0.6))
    three = occ.with_occupants(two, [*entries, extra])
    assert occ.occupant_count(three) == 3
    assert occ.occupants(three)[2] == extra
    assert occ.occupants(three)[:2] == tuple(entries)
