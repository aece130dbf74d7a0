"""Hard limits (otm.core.model.limits): what no rollover can be is refused by the case's
validation, naming the field and the limit, so that solve's work stays bounded."""

from __future__ import annotations

import copy
import json
import math
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

from otm.core import CaseError, solve
from otm.core.analysis.case_draws import draw_cases
from otm.core.files.casefile import case_from_dict, read_example
from otm.core.model import limits
from otm.core.model.units import unit_system
from otm.resources import EXAMPLE, resource

BASE: dict[str, Any] = json.loads(resource(EXAMPLE).read_text(encoding="utf-8"))


def changed(change: Callable[[dict[str, Any]], object]) -> dict[str, Any]:
    data = copy.deepcopy(BASE)
    data.pop("uncertainty", None)
    change(data)
    return data


def refused(change: Callable[[dict[str, Any]], object]) -> list[str]:
    with pytest.raises(CaseError) as info:
        case_from_dict(changed(change), "hostile.otm")
    return [str(p) for p in info.value.problems]


def scale(key: str, factor: float) -> Callable[[dict[str, Any]], None]:
    def change(data: dict[str, Any]) -> None:
        for row in data["templates"]:
            row[key] *= factor
    return change


@pytest.mark.parametrize(("change", "expected"), [
    (lambda d: d["templates"][3].update(ds=1e9), "template 3, ds: must be at most 6,560 ft "),
    (lambda d: d["templates"][3].update(ds=1e308), "template 3, ds: must be at most"),
    (lambda d: d["vehicle"].update(drag_factor=1e308), "vehicle.drag_factor: must be at most 5 "),
    (lambda d: d["vehicle"].update(drag_factor=1e-300),
     "vehicle.drag_factor: must be at least 0.01 "),
    (lambda d: d["vehicle"].update(length=1e308), "vehicle.length: must be at most 164 ft "),
    (lambda d: d["vehicle"].update(cg_height=1e6), "vehicle.cg_height: must be at most"),
    (lambda d: d["vehicle"].update(initial_roll_rate=-1e9),
     "vehicle.initial_roll_rate: must lie between -36,000 deg/s and 36,000 deg/s"),
    (lambda d: d["occupant"].update(phi=1e300), "occupant.phi: must lie between"),
    (lambda d: d["occupant"].update(gamma=1e5), "occupant.gamma: must be at most"),
    (lambda d: d["slide"].update(mu_min=1e-9), "slide.mu_min: must be at least 0.01"),
    (lambda d: d["rest"].update(x=-1e12), "rest.x: must lie between -32,800 ft and 32,800 ft"),
    (lambda d: d["rest"].update(tolerance=1e9), "rest.tolerance: must be at most 328 ft "),
    (scale("roll", 1e6), "template 1, roll: must lie between -100 roll # and 100 roll #"),
    (scale("yaw", 1e6), "template 1, yaw: must lie between -36,000 deg and 36,000 deg"),
    (lambda d: d["vehicle"].update(known_trip_speed=-10.0),
     "vehicle.known_trip_speed: must be greater than 0 (is -6.81818 mph)"),
])
def test_what_no_rollover_can_be_is_refused_naming_field_and_limit(
        change: Callable[[dict[str, Any]], object], expected: str) -> None:
    problems = refused(change)
    assert any(p.startswith(expected) for p in problems), problems


def test_a_huge_integer_is_not_a_finite_number() -> None:
    problems = refused(lambda d: d["templates"][3].update(ds=10**400))
    assert any(p.startswith("template 3, ds:") and "not a finite number" in p for p in problems)


def test_roll_distance_and_time_are_bounded() -> None:
    # Each Δs within its own limit, their sum not.
    far = refused(scale("ds", 25.0))
    assert any(p.startswith("templates: the roll distance (the sum of Δs) is 7737")
               and "at most 6,560 ft" in p for p in far), far
    # 20 × the paper's roll distance at μ = 0.01 takes 196.2 s.
    slow = refused(lambda d: (scale("ds", 20.0)(d), d["vehicle"].update(drag_factor=0.01)))
    assert slow == ["templates: the roll takes 196.2 s (Eq 3, from the drag factor and the roll "
                    "distance); it must take at most 120 s"]


def test_templates_closer_than_a_millimetre_are_refused() -> None:
    problems = refused(lambda d: d["templates"][4].update(ds=1e-300, y=d["templates"][3]["y"]))
    assert problems == ["template 4, ds: is only 1e-300 ft from template 3; templates must be "
                        "at least 0.00329 ft apart"]


def test_too_many_templates_are_refused_once() -> None:
    def many(data: dict[str, Any]) -> None:
        data["templates"] = [{"ds": 0.0 if i == 0 else 0.1, "y": 0.0, "roll": 0.0, "yaw": 0.0}
                             for i in range(limits.MAX_TEMPLATES + 1)]
    assert refused(many) == ["templates: has 1001 templates; a case may have at most 1000"]


def test_the_largest_case_within_the_limits_solves() -> None:
    """1,000 templates, 100 rolls, a roll of 2 km lasting nearly 120 s: accepted
    and solved (its samples are bounded by the roll time)."""
    n = limits.MAX_TEMPLATES
    total = 0.999 * limits.MAX_ROLL_DISTANCE / 0.3048  # ft

    def big(data: dict[str, Any]) -> None:
        data["templates"] = [{"ds": 0.0 if i == 0 else total / (n - 1), "y": 0.0,
                              "roll": -99.0 * i / (n - 1), "yaw": 3.0 * i} for i in range(n)]
        data["vehicle"]["drag_factor"] = 2 * total * 0.3048 / (9.80665 * 119.0**2)
        data["rest"].update(x=6000.0, y=0.0, tolerance=300.0)

    case, _ = case_from_dict(changed(big))
    result = solve(case)
    assert result.vehicle.roll_time == pytest.approx(119.0)
    assert result.curves.t.size < 121_000 + 4 * len(result.windows)
    assert result.solutions


def test_monte_carlo_draws_beyond_the_limits_are_drawn_again() -> None:
    case = read_example()[0]
    block = {"vehicle.drag_factor": {"dist": "uniform", "min": 0.001, "max": 0.5}}
    batch, replaced = draw_cases(case, 400, 3, block)
    assert replaced > 0
    assert np.all(batch.drag_factor >= limits.MIN_DRAG_FACTOR)


@pytest.mark.parametrize("units", ["us", "si"])
def test_a_limit_shown_rounded_is_itself_accepted(units: str) -> None:
    """The limit a message shows (3 significant figures, in the case's units)
    lies inside the limit: typed back, it is accepted."""
    system = unit_system(units)
    data = changed(lambda d: d["templates"][3].update(ds=1e9))
    data["units"] = units
    with pytest.raises(CaseError) as info:
        case_from_dict(data, "hostile.otm")
    message = str(info.value.problems[0])
    shown = message.split("must be at most ")[1].split(" ")[0]
    typed = float(shown.replace(",", ""))
    assert system.to_si(typed, "length") <= limits.MAX_ROLL_DISTANCE
    assert system.to_si(typed, "length") > 0.99 * limits.MAX_ROLL_DISTANCE


def test_one_number_is_judged_as_an_array_of_them_is() -> None:
    """limits.beyond (one number, what validation asks) agrees with limits.outside
    (arrays, what the Monte Carlo asks) on every limit, NaN and ±inf included."""
    values = [0.0, -0.0, 1e-3, 0.0099, 0.01, 4.99, 5.0, 5.0001, 2000.0, 2000.5, -2000.5,
              1e308, -1e308, math.inf, -math.inf, math.nan, -36000.0, 36000.1]
    every = [*limits.FIELD_LIMITS.values(), *limits.TEMPLATE_LIMITS.values()]
    for limit in every:
        expected = limits.outside(limit, values).tolist()
        assert [limits.beyond(limit, v) for v in values] == expected, limit
