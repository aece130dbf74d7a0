"""Drag-factor segments in the batched model and the Monte Carlo: the batched
states, windows and solutions of segmented draws equal the single-case model's,
and ``templates.<i>.drag_factor`` varies one interval's μ."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from otm.core import CaseError, solve
from otm.core.analysis.batch import BatchModel, CaseBatch, draw_problems
from otm.core.analysis.case_draws import draw_cases
from otm.core.analysis.uncertainty import run_uncertainty
from otm.core.analysis.uncertainty_specs import EXAMPLE_UNCERTAINTY
from otm.core.files.casefile import read_example
from otm.core.model.ejection import EjectionModel
from otm.core.model.solutions import admissible_windows

WIDE = {**EXAMPLE_UNCERTAINTY, "templates.roll": {"dist": "normal", "sd": 0.02},
        "rest.position": {"dist": "normal", "sd": 6.0},
        "templates.12.drag_factor": {"dist": "uniform", "min": 0.6, "max": 0.9}}


def segmented(case, first=8, mu=0.7):
    temps = tuple(dataclasses.replace(tp, drag_factor=mu if i >= first else None)
                  for i, tp in enumerate(case.templates))
    return dataclasses.replace(case, templates=temps)


@pytest.fixture(scope="module")
def case():
    return segmented(read_example()[0])


@pytest.fixture(scope="module")
def batches(case):
    veh = case.vehicle
    variants = {"segments": case,
                "segments, polyline": dataclasses.replace(
                    case, vehicle=dataclasses.replace(veh, path_model="polyline")),
                "one segment varied": read_example()[0]}
    return {name: draw_cases(c, 24, 5, WIDE)[0] for name, c in variants.items()}


@pytest.mark.parametrize("name", ["segments", "segments, polyline", "one segment varied"])
def test_batched_states_equal_single_case_states(batches, name):
    batch = batches[name]
    model = BatchModel(batch)
    assert model.segmented
    fields = [f.name for f in dataclasses.fields(EjectionModel(batch.case(0)).states(0.0))]
    for i in (0, 9, 23):
        single = EjectionModel(batch.case(i))
        veh = single.vehicle
        assert veh.segmented
        np.testing.assert_allclose(model.t[i], veh.t, rtol=1e-13)
        t = np.concatenate([np.linspace(0.0, veh.roll_time, 2001), veh.t,
                            np.maximum(veh.t - 1e-9, 0.0)])
        a, b = single.states(t), model.states(np.full(t.shape, i), t)
        for f in fields:
            x, y = np.asarray(getattr(a, f), float), np.asarray(getattr(b, f), float)
            np.testing.assert_array_equal(np.isnan(x), np.isnan(y), err_msg=f)
            np.testing.assert_allclose(y, x, rtol=1e-12, atol=1e-9, equal_nan=True, err_msg=f)


@pytest.mark.parametrize("name", ["segments", "one segment varied"])
def test_batched_solutions_equal_solve(batches, name):
    batch = batches[name]
    model = BatchModel(batch)
    windows, found = model.windows(), model.solutions()
    for i in range(batch.size):
        single = batch.case(i)
        np.testing.assert_allclose(windows.of_draw(i), admissible_windows(EjectionModel(single)),
                                   atol=1e-12)
        expected = solve(single)
        assert found.of_draw(i).size == len(expected.solutions), f"draw {i}"
        np.testing.assert_allclose(found.of_draw(i), [s.t for s in expected.solutions],
                                   atol=1e-4)


def test_the_key_draws_that_interval_only(batches, case):
    plain = batches["one segment varied"]
    mu = plain.segment_mu
    assert np.isnan(mu[:, :12]).all()
    assert np.isnan(mu[:, 13:]).all()
    assert ((mu[:, 12] >= 0.6) & (mu[:, 12] <= 0.9)).all()
    assert len(set(mu[:, 12].tolist())) == plain.size
    # A normal is centred on the case's μ where the template has none of its own.
    normal = {"templates.3.drag_factor": {"dist": "normal", "sd": 0.0}}
    drawn = draw_cases(read_example()[0], 4, 1, normal)[0]
    assert (drawn.segment_mu[:, 3] == 0.5).all()
    drawn = draw_cases(case, 4, 1, {"templates.9.drag_factor": {"dist": "normal", "sd": 0.0}})[0]
    assert (drawn.segment_mu[:, 9] == 0.7).all()
    # A draw comes back as a case with its segment.
    assert batches["segments"].case(0).templates[9].drag_factor == 0.7
    assert batches["segments"].case(0).templates[2].drag_factor is None


@pytest.mark.parametrize(("block", "words"), [
    ({"templates.0.drag_factor": {"dist": "normal", "sd": 0.1}}, "trip point"),
    ({"templates.3.drag_factor": {"dist": "uniform", "min": -0.1, "max": 0.5}},
     "min must be greater than 0"),
    ({"templates.3.mu": {"dist": "normal", "sd": 0.1}}, "drag_factor"),
])
def test_bad_segment_keys_name_the_key(case, block, words):
    with pytest.raises(CaseError, match=words):
        draw_cases(case, 4, 1, block)


def test_draws_beyond_the_limits_are_drawn_again(case):
    batch = CaseBatch.repeat(case, 3)
    mu = batch.segment_mu.copy()
    mu[1, 10] = 9.0
    assert draw_problems(batch.replace(segment_mu=mu))["templates.drag_factor"].tolist() == [
        False, True, False]
    result = run_uncertainty(dataclasses.replace(case, uncertainty={
        "templates.10.drag_factor": {"dist": "normal", "sd": 3.0}}), 40, seed=3)
    assert result.replaced > 0
