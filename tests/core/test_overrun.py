"""The overrun check (otm.core.analysis.overrun) on constructed cases whose answer
is known: an occupant dropped in the vehicle's path is reached when the front of
the outline gets there; one thrown well clear is never reached; one sliding ahead
is reached where the vehicle's front meets their slide; and the JSON, text and
table carry it."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest
from scipy.optimize import brentq

from otm.core import solve
from otm.core.analysis.overrun import Overrun, occupant_on_ground, overrun_of, overruns
from otm.core.files.casefile import read_example
from otm.core.files.jsonout import result_to_json
from otm.core.files.tables import SOLUTION_COLUMNS, solution_rows
from otm.core.files.text import solve_report
from otm.core.model.edit import new_case
from otm.core.model.units import SI, G


@pytest.fixture(scope="module")
def straight():
    """A roll straight along e_F1 with the yaw 0: x(t) = s(t), y = 0 (30 m at μ 0.5)."""
    case = new_case("si")
    case = dataclasses.replace(case, vehicle=dataclasses.replace(
        case.vehicle, length=4.0, width=2.0, path_model="polyline"))
    return solve(case)


def dropped(result, t_eject, air, land_x, land_y, slide=0.0, mu=math.nan,
            direction=(1.0, 0.0)):
    """An ejection of ``result``'s case at ``t_eject`` changed to land at (land_x,
    land_y) after ``air`` s and slide ``slide`` m along ``direction`` at μ* ``mu``."""
    e = result.ejection_at(t_eject)
    assert e is not None
    return dataclasses.replace(e, t=t_eject, air_time=air, land_x=land_x, land_y=land_y,
                               direction_x=direction[0], direction_y=direction[1],
                               mu_slide=mu, slide_distance=slide,
                               slide_energy=slide * mu if slide else 0.0,
                               rest_x=land_x + slide * direction[0],
                               rest_y=land_y + slide * direction[1])


def test_an_occupant_dropped_in_the_path_is_reached_by_the_front(straight):
    veh = straight.model.vehicle
    e = dropped(straight, 1.0, 0.2, land_x=20.0, land_y=0.3)
    o = overrun_of(straight, e)
    assert isinstance(o, Overrun)
    # The front (CG + L/2 = 2 m) reaches x = 20 m when s(t) = 18 m.
    expected = brentq(lambda t: float(veh.distance(t)) - 18.0, 0.0, veh.roll_time)
    assert o.t == pytest.approx(expected, abs=2e-6)
    assert (o.x, o.y) == (pytest.approx(20.0), pytest.approx(0.3))
    assert o.vehicle_speed == pytest.approx(float(veh.speed(expected)), rel=1e-5)
    assert o.vehicle_x == pytest.approx(18.0, abs=1e-4)
    assert o.after_landing == pytest.approx(expected - 1.2, abs=2e-6)
    assert not o.sliding


def test_an_occupant_thrown_well_clear_is_not_overrun(straight):
    assert overrun_of(straight, dropped(straight, 1.0, 0.2, land_x=20.0, land_y=8.0)) is None
    # Just outside the half width (1 m) is clear; just inside is reached.
    assert overrun_of(straight, dropped(straight, 1.0, 0.2, 20.0, 1.01)) is None
    assert overrun_of(straight, dropped(straight, 1.0, 0.2, 20.0, 0.99)) is not None
    # Behind the vehicle when it lands: never reached (the vehicle moves away).
    veh = straight.model.vehicle
    behind = float(veh.distance(1.2)) - 3.0
    assert overrun_of(straight, dropped(straight, 1.0, 0.2, behind, 0.0)) is None
    # Landing after the vehicle is at rest: no overrun.
    late = dropped(straight, 1.0, veh.roll_time, 25.0, 0.0)
    assert overrun_of(straight, late) is None


def test_a_sliding_occupant_is_reached_where_the_front_meets_the_slide(straight):
    veh = straight.model.vehicle
    mu, slide = 0.9, 4.0
    e = dropped(straight, 1.0, 0.2, land_x=21.0, land_y=0.0, slide=slide, mu=mu)
    o = overrun_of(straight, e)
    assert o is not None
    u0, a, t_land = math.sqrt(2 * mu * G * slide), mu * G, 1.2

    def occupant(t):
        tau = min(max(t - t_land, 0.0), u0 / a)
        return 21.0 + u0 * tau - 0.5 * a * tau**2

    expected = brentq(lambda t: float(veh.distance(t)) + 2.0 - occupant(t), t_land,
                      veh.roll_time)
    assert o.t == pytest.approx(expected, abs=2e-6)
    assert o.x == pytest.approx(occupant(expected), abs=1e-5)
    assert o.sliding == (expected - t_land < u0 / a)
    # The occupant's slide ends at the computed point of rest.
    px, py, moving = occupant_on_ground(e, np.array([t_land + 10.0]))
    assert (px[0], py[0], moving[0]) == (pytest.approx(25.0), 0.0, False)


def test_a_vehicle_rolling_sideways_covers_its_width_along_the_path(straight):
    case = straight.case
    side = dataclasses.replace(case, templates=tuple(
        dataclasses.replace(tp, yaw=math.pi / 2) for tp in case.templates))
    result = solve(side)
    veh = result.model.vehicle
    o = overrun_of(result, dropped(result, 1.0, 0.2, land_x=20.0, land_y=1.5))
    assert o is not None  # 1.5 m aside is inside half the length (2 m) turned across
    expected = brentq(lambda t: float(veh.distance(t)) - 19.0, 0.0, veh.roll_time)
    assert o.t == pytest.approx(expected, abs=2e-6)  # front = CG + W/2 = 1 m


def test_the_paper_case_has_no_overrun_and_every_output_says_so():
    result = solve(read_example()[0])
    assert overruns(result) == (None, None)
    data = result_to_json(result)
    assert [s["overrun_time_s"] for s in data["solutions"]] == [None, None]
    json.dumps(data, allow_nan=False)
    assert "Overrun: in no solution does the vehicle pass over the occupant" in \
        solve_report(result)


def test_an_overrun_shows_in_the_table_text_and_json(straight, monkeypatch):
    import otm.core.files.tables as tables

    hit = Overrun(t=1.234, x=20.0, y=0.3, vehicle_x=18.0, vehicle_y=0.0, vehicle_yaw=0.0,
                  vehicle_speed=9.0, after_landing=0.5, sliding=False)
    result = solve(read_example()[0])
    monkeypatch.setattr(tables, "overruns", lambda r: (None, hit))
    rows = solution_rows(result)
    column = next(c for c in SOLUTION_COLUMNS if c.key == "overrun_time")
    assert [column.text(r, SI) for r in rows] == ["—", "1.234"]
    assert rows[1].roll_number == result.solutions[1].roll_number  # reads through
    data = result_to_json(result)
    assert data["solutions"][1]["overrun_time_s"] == 1.234
    assert data["solutions"][1]["overrun_vehicle_speed_mps"] == 9.0
    assert data["solutions"][0]["overrun_x_m"] is None
    assert "solution 2 at t = 1.234 s (0.500 s after landing, occupant at rest at " \
           "(65.6, 1.0) ft, vehicle at 20.1 mph)" in solve_report(result)


def test_a_solution_that_lands_under_the_vehicle_is_an_overrun_end_to_end():
    """The paper's vehicle with the point of rest moved to (218.7, −14.5) ft: the
    solution at 2.45 rolls flies 26 ms and lands inside the vehicle's outline."""
    case = read_example()[0]
    case = dataclasses.replace(case, rest=dataclasses.replace(
        case.rest, x=218.7 * 0.3048, y=-14.5 * 0.3048))
    result = solve(case)
    rows = solution_rows(result)
    hit = [r for r in rows if r.overrun is not None]
    assert len(hit) == 1
    o, s = hit[0].overrun, hit[0].solution
    assert abs(s.roll_number) == pytest.approx(2.447, abs=1e-3)
    assert o.t == pytest.approx(s.t + s.air_time, abs=1e-9)  # at the landing itself
    # The occupant is inside the outline then: |along| ≤ L/2, |across| ≤ W/2.
    dx, dy = o.x - o.vehicle_x, o.y - o.vehicle_y
    c, sn = math.cos(o.vehicle_yaw), math.sin(o.vehicle_yaw)
    assert abs(dx * c + dy * sn) <= case.vehicle.length / 2
    assert abs(-dx * sn + dy * c) <= case.vehicle.width / 2
    data = result_to_json(result)
    times = [x["overrun_time_s"] for x in data["solutions"]]
    assert times.count(None) == len(times) - 1
    assert o.t in times


@pytest.mark.parametrize("step", [0.002, 0.05, 0.5, 1.3])
def test_the_answer_does_not_depend_on_the_step(straight, step):
    """At 1.3 s apart the samples step over an occupant the 4 m outline covers for
    only ~0.3 s; the search between them still finds the same first contact."""
    e = dropped(straight, 1.0, 0.2, land_x=24.0, land_y=0.95)
    fine = overrun_of(straight, e)
    coarse = overrun_of(straight, e, step=step)
    assert fine is not None
    assert coarse is not None
    assert coarse.t == pytest.approx(fine.t, abs=2e-6)
    assert overrun_of(straight, dropped(straight, 1.0, 0.2, 24.0, 1.05), step=step) is None


def test_the_answers_for_a_result_are_kept_and_equal_to_each_solutions_own():
    from otm.core.analysis.overrun import overrun_at

    result = solve(read_example()[0])
    first = overruns(result)
    assert overruns(result) is first  # asked again: the kept answer
    assert first == tuple(overrun_of(result, s) for s in result.solutions)
    assert overrun_at(result, result.solutions[1]) == first[1]
    other = solve(dataclasses.replace(result.case, title="again"))
    assert overruns(other) is not first  # another result is worked out anew
    assert overruns(other) == first
