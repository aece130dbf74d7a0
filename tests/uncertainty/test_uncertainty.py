"""The Monte Carlo of otm.core.analysis.uncertainty and the batched model of
otm.core.analysis.batch: reproducibility, agreement with the single-case model and
solve() draw by draw, the paper's two solutions as the most probable events, the block's
validation, and the shape of the JSON (interfaces.md §3)."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import otm.core.analysis.chunked_solve as chunked_solve
from otm.core import CaseError, Template, solve
from otm.core.analysis.batch import BatchModel, CaseBatch, solve_batch
from otm.core.analysis.case_draws import draw_cases
from otm.core.analysis.longitudinal_baseline import baseline_candidates
from otm.core.analysis.run_output import uncertainty_report, uncertainty_to_json
from otm.core.analysis.run_result import STATISTICS
from otm.core.analysis.solution_clusters import cluster_solutions
from otm.core.analysis.uncertainty import run_uncertainty
from otm.core.analysis.uncertainty_specs import EXAMPLE_UNCERTAINTY, specs_of
from otm.core.files.casefile import case_from_dict, case_to_dict, read_example
from otm.core.files.uncertainty_text import run_cli
from otm.core.model.ejection import EjectionModel
from otm.core.model.solutions import admissible_windows
from otm.core.model.units import FOOT
from otm.core.model.vehicle import template_path

# model.md, "The paper's case": this project's solutions of Table 2.
PAPER_ROLLS = (1.946, 3.653)


@pytest.fixture(scope="module")
def case():
    return read_example()[0]


@pytest.fixture(scope="module")
def example(case):
    """The bundled example with the block that belongs in its file."""
    return dataclasses.replace(case, uncertainty=EXAMPLE_UNCERTAINTY)


@pytest.fixture(scope="module")
def example_run(example):
    return run_uncertainty(example, 300, seed=2024)


def _xy(case):
    """The case with its templates given as x, y positions (path_input "xy")."""
    x = template_path(case).x
    return dataclasses.replace(case, path_input="xy", templates=tuple(
        Template(y=tp.y, roll=tp.roll, yaw=tp.yaw, x=float(xi))
        for tp, xi in zip(case.templates, x, strict=True)))


def _variants(case):
    occ, veh = case.occupant, case.vehicle
    return {
        "paper": case,
        "trailing portal": dataclasses.replace(
            case, occupant=dataclasses.replace(occ, portal="trailing")),
        "xy input": _xy(case),
        "polyline path": dataclasses.replace(
            case, vehicle=dataclasses.replace(veh, path_model="polyline")),
        "no roll-rate scale": dataclasses.replace(
            case, vehicle=dataclasses.replace(veh, scale_roll_rate=False)),
    }


WIDE = {**EXAMPLE_UNCERTAINTY, "templates.roll": {"dist": "normal", "sd": 0.02},
        "rest.position": {"dist": "normal", "sd": 6.0}}


# Reproducibility ------------------------------------------------------------
def test_same_seed_gives_identical_results(example):
    a = run_uncertainty(example, 120, seed=7)
    b = run_uncertainty(example, 120, seed=7)
    assert uncertainty_to_json(a) == uncertainty_to_json(b)
    np.testing.assert_array_equal(a.roll_numbers, b.roll_numbers)
    np.testing.assert_array_equal(a.solution_draws, b.solution_draws)


def test_different_seeds_give_different_draws(example):
    a = run_uncertainty(example, 120, seed=7)
    b = run_uncertainty(example, 120, seed=8)
    assert a.roll_numbers.shape != b.roll_numbers.shape or not np.array_equal(
        a.roll_numbers, b.roll_numbers)
    assert uncertainty_to_json(a) != uncertainty_to_json(b)


def test_result_does_not_depend_on_threads_or_chunks(example, monkeypatch):
    a = run_uncertainty(example, 150, seed=3, workers=1)
    monkeypatch.setattr(chunked_solve, "CHUNK_DRAWS", 37)
    b = run_uncertainty(example, 150, seed=3, workers=2)
    np.testing.assert_array_equal(a.roll_numbers, b.roll_numbers)
    assert uncertainty_to_json(a) == uncertainty_to_json(b)


def test_draws_do_not_depend_on_the_order_of_the_keys(example):
    reordered = dict(reversed(list(EXAMPLE_UNCERTAINTY.items())))
    a, _ = draw_cases(example, 50, 11, EXAMPLE_UNCERTAINTY)
    b, _ = draw_cases(example, 50, 11, reordered)
    for name in ("drag_factor", "cg_height", "chi", "gamma", "lead", "y", "yaw", "rest_x"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))


def test_no_seed_draws_one_and_records_it(example):
    r = run_uncertainty(example, 20)
    again = run_uncertainty(example, 20, seed=r.seed)
    assert isinstance(r.seed, int)
    assert uncertainty_to_json(r) == uncertainty_to_json(again)


# Zero-width distributions: every draw is the deterministic case ---------------
def test_zero_width_distributions_reproduce_solve(case):
    # Table 1 / model.md values of the bundled example, in its units (ft, deg).
    block = {
        "vehicle.drag_factor": {"dist": "uniform", "min": 0.5, "max": 0.5},
        "vehicle.cg_height": {"dist": "normal", "sd": 0.0},
        "occupant.chi": {"dist": "triangular", "min": -4.0, "mode": -4.0, "max": -4.0},
        "occupant.gamma": {"dist": "uniform", "min": 2.0, "max": 2.0},
        "slide.mu_max": {"dist": "normal", "sd": 0.0},
        "templates.position": {"dist": "normal", "sd": 0.0},
        "templates.roll": {"dist": "normal", "sd": 0.0},
        "templates.yaw": {"dist": "normal", "sd": 0.0},
        "templates.5.ds": {"dist": "uniform", "min": 16.4, "max": 16.4},
        "rest.position": {"dist": "normal", "sd": 0.0},
    }
    draws = 25
    expected = [s.t for s in solve(case).solutions]
    r = run_uncertainty(case, draws, seed=1, block=block)
    assert r.no_solution_share == 0.0
    assert np.bincount(r.solution_draws, minlength=draws).tolist() == [len(expected)] * draws
    times = r.values["eject_time_s"].reshape(draws, len(expected))
    assert np.max(np.abs(times - np.array(expected))) <= 1e-4
    assert [c.probability for c in r.clusters] == [1.0] * len(expected)
    for c, t in zip(r.clusters, expected, strict=True):
        assert c.percentiles["eject_time_s"].median == pytest.approx(t, abs=1e-4)


# The paper's case ------------------------------------------------------------
def test_paper_solutions_are_the_two_most_probable_clusters(example_run):
    ranked = sorted(example_run.clusters, key=lambda c: -c.probability)
    top = sorted(abs(c.percentiles["roll_number"].median) for c in ranked[:2])
    assert top == pytest.approx(PAPER_ROLLS, abs=0.03)
    assert ranked[1].probability > 0.4
    assert all(c.probability < ranked[1].probability for c in ranked[2:])


def test_cluster_statistics_bracket_their_median(example_run):
    for c in example_run.clusters:
        assert set(c.percentiles) == set(STATISTICS)
        for p in c.percentiles.values():
            assert p.p05 <= p.median <= p.p95
        assert c.draws == round(c.probability * example_run.draws)
    # The solution at 3.65 rolls: Table 2's row 2 within the spread.
    late = max(example_run.clusters, key=lambda c: c.percentiles["eject_time_s"].median)
    assert late.percentiles["vehicle_speed_mps"].median / 0.44704 == pytest.approx(25, abs=2)
    assert late.percentiles["roll_number"].median < 0  # left-side leading keeps its sign


def test_per_solution_arrays_for_a_histogram(example_run):
    r = example_run
    n = r.roll_numbers.size
    assert r.solution_draws.shape == r.solution_clusters.shape == (n,)
    assert all(v.shape == (n,) for v in r.values.values())
    np.testing.assert_array_equal(r.values["roll_number"], r.roll_numbers)
    assert np.all(np.diff(r.solution_draws) >= 0)
    counts = np.bincount(r.solution_clusters, minlength=len(r.clusters))
    assert np.all(counts >= [c.draws for c in r.clusters])


# Properties -------------------------------------------------------------------
_SD = st.floats(0.0, 3.0, allow_nan=False)


@st.composite
def blocks(draw):
    block = {}
    if draw(st.booleans()):
        lo = draw(st.floats(0.3, 0.6))
        block["vehicle.drag_factor"] = {"dist": "uniform", "min": lo,
                                        "max": lo + draw(st.floats(0.0, 0.3))}
    for key in ("vehicle.cg_height", "templates.position", "rest.position", "rest.x",
                "occupant.chi"):
        if draw(st.booleans()):
            block[key] = {"dist": "normal", "sd": draw(_SD)}
    if draw(st.booleans()):
        block["templates.yaw"] = {"dist": "normal", "sd": draw(st.floats(0.0, 15.0))}
    if draw(st.booleans()):
        block["occupant.gamma"] = {"dist": "triangular", "min": 1.0, "mode": 2.0,
                                   "max": draw(st.floats(2.0, 4.0))}
    return block


@settings(max_examples=20, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                  HealthCheck.function_scoped_fixture])
@given(block=blocks(), draws=st.integers(1, 40), seed=st.integers(0, 2**32 - 1))
def test_shares_are_probabilities(case, block, draws, seed):
    r = run_uncertainty(case, draws, seed=seed, block=block)
    assert 0.0 <= r.no_solution_share <= 1.0
    assert r.solution_share + r.no_solution_share == pytest.approx(1.0)
    for c in r.clusters:
        assert 0.0 < c.probability <= 1.0
        assert c.probability <= 1.0 - r.no_solution_share + 1e-12
    if r.clusters:
        assert max(c.probability for c in r.clusters) <= r.solution_share + 1e-12
    json.dumps(uncertainty_to_json(r), allow_nan=False)


# The block's validation ---------------------------------------------------------
@pytest.mark.parametrize(("block", "key", "words"), [
    ({"vehicle.drag_fctor": {"dist": "normal", "sd": 0.1}}, "vehicle.drag_fctor",
     "did you mean vehicle.drag_factor"),
    ({"vehicle.cg_height": {"dist": "lognormal", "sd": 0.1}}, "vehicle.cg_height",
     "unknown dist"),
    ({"vehicle.cg_height": {"sd": 0.1}}, "vehicle.cg_height", "dist is missing"),
    ({"occupant.chi": {"dist": "normal"}}, "occupant.chi", "sd is missing"),
    ({"occupant.chi": {"dist": "normal", "sd": "big"}}, "occupant.chi", "not a finite number"),
    ({"occupant.chi": {"dist": "normal", "sd": -1.0}}, "occupant.chi", "negative"),
    ({"occupant.chi": {"dist": "normal", "sd": True}}, "occupant.chi", "not a finite number"),
    ({"occupant.chi": {"dist": "normal", "sd": 1, "max": 2}}, "occupant.chi",
     "not a parameter"),
    ({"occupant.gamma": {"dist": "uniform", "min": 2.5, "max": 1.5}}, "occupant.gamma",
     "greater than max"),
    ({"occupant.gamma": {"dist": "uniform", "min": 1.5}}, "occupant.gamma", "max is missing"),
    ({"occupant.chi": {"dist": "triangular", "min": -4.5, "mode": -3.0, "max": -3.5}},
     "occupant.chi", "mode"),
    ({"vehicle.drag_factor": {"dist": "uniform", "min": 0.0, "max": 0.5}},
     "vehicle.drag_factor", "greater than 0"),
    ({"templates.position": {"dist": "uniform", "min": 0, "max": 1}}, "templates.position",
     "only a normal"),
    ({"templates.40.yaw": {"dist": "normal", "sd": 1}}, "templates.40.yaw", "no template 40"),
    ({"templates.3.x": {"dist": "normal", "sd": 1}}, "templates.3.x", "no field 'x'"),
    ({"templates.0.ds": {"dist": "normal", "sd": 1}}, "templates.0.ds", "trip point"),
    ({"rest.y": 2.0}, "rest.y", "must be an object"),
    ({"occupant.portal": {"dist": "normal", "sd": 1}}, "occupant.portal", "not a number"),
    ({"rest.x": {"dist": "normal", "sd": 10**400}}, "rest.x", "not a finite number"),
])
def test_bad_blocks_raise_case_error_naming_the_key(case, block, key, words):
    with pytest.raises(CaseError) as err:
        run_uncertainty(case, 10, seed=1, block=block)
    problems = err.value.problems
    assert len(problems) == 1
    assert problems[0].where == f"uncertainty.{key}"
    assert problems[0].field == key
    assert words in problems[0].message


def test_every_problem_of_a_block_is_reported_at_once(case):
    block = {"vehicle.nope": {"dist": "normal", "sd": 1},
             "occupant.gamma": {"dist": "uniform", "min": 3, "max": 1},
             "rest.position": {"dist": "gauss", "sd": 1},
             "vehicle.cg_height": {"dist": "normal", "sd": 0.25}}
    with pytest.raises(CaseError) as err:
        run_uncertainty(case, 10, seed=1, block=block)
    assert [p.field for p in err.value.problems] == ["vehicle.nope", "occupant.gamma",
                                                      "rest.position"]
    assert "uncertainty.occupant.gamma" in str(err.value)


def test_seat_as_polar_and_as_offsets_is_a_problem(case):
    block = {"occupant.rho": {"dist": "normal", "sd": 0.1},
             "occupant.height": {"dist": "normal", "sd": 0.1}}
    with pytest.raises(CaseError, match="either as rho and phi"):
        run_uncertainty(case, 10, seed=1, block=block)


def test_no_block_and_bad_arguments(case):
    with pytest.raises(CaseError, match="no uncertainty block"):
        run_cli(dataclasses.replace(case, uncertainty=None), 10, 1)
    with pytest.raises(ValueError, match="draws"):
        run_uncertainty(case, 0, seed=1, block={})
    with pytest.raises(ValueError, match="seed"):
        run_uncertainty(case, 5, seed=-1, block={})


def test_impossible_draws_are_drawn_again(case):
    block = {"vehicle.drag_factor": {"dist": "normal", "sd": 0.4}}  # ~10% below zero
    batch, replaced = draw_cases(case, 300, 5, block)
    assert batch.size == 300
    assert replaced > 0
    assert np.all(batch.drag_factor > 0)
    assert not batch.problems()


def test_a_block_that_gives_only_impossible_cases_is_a_case_error(case):
    block = {"slide.mu_min": {"dist": "uniform", "min": 0.95, "max": 1.2}}  # above μ_max 0.9
    with pytest.raises(CaseError, match=r"slide\.mu_min"):
        run_uncertainty(case, 10, seed=1, block=block)


# Drawing ----------------------------------------------------------------------
def test_position_jitter_of_a_ds_y_case_moves_the_template_positions(case):
    """Template CG positions jittered by sd 1 ft in x and y, Δs and y recomputed;
    the frame follows template 0 along e_F1, and the POR with it."""
    block = {"templates.position": {"dist": "normal", "sd": 1.0}}
    batch, _ = draw_cases(case, 1500, 9, block)
    nominal = template_path(case)
    dx, dy = [], []
    for i in range(0, batch.size, 10):
        drawn = batch.case(i)
        path = template_path(drawn)
        shift = drawn.rest.x - case.rest.x  # = −(template 0's x jitter)
        dx.append(path.x - shift - nominal.x)
        dy.append(path.y - nominal.y)
        assert drawn.templates[0].ds == 0.0
        assert not batch.take([i]).problems()
    dx, dy = np.array(dx), np.array(dy)
    assert np.std(dx[:, 1:]) == pytest.approx(FOOT, rel=0.1)
    assert np.std(dy) == pytest.approx(FOOT, rel=0.1)
    assert np.std(batch.rest_x) == pytest.approx(FOOT, rel=0.15)
    np.testing.assert_allclose(batch.rest_y, case.rest.y)


def test_distributions_in_the_case_units(case):
    block = {"vehicle.cg_height": {"dist": "normal", "sd": 0.25},
             "occupant.gamma": {"dist": "uniform", "min": 1.5, "max": 2.5},
             "occupant.chi": {"dist": "triangular", "min": -4.5, "mode": -4.0, "max": -3.5},
             "templates.yaw": {"dist": "normal", "sd": 5.0},
             "templates.2.roll": {"dist": "uniform", "min": -0.6, "max": -0.4}}
    batch, _ = draw_cases(case, 4000, 1, block)
    assert np.mean(batch.cg_height) == pytest.approx(case.vehicle.cg_height, abs=0.01 * FOOT)
    assert np.std(batch.cg_height) == pytest.approx(0.25 * FOOT, rel=0.05)
    assert batch.gamma.min() >= 1.5 * FOOT
    assert batch.gamma.max() <= 2.5 * FOOT
    assert np.median(batch.chi) == pytest.approx(-4.0 * FOOT, abs=0.03 * FOOT)
    assert batch.chi.min() >= -4.5 * FOOT
    assert np.std(batch.yaw - [tp.yaw for tp in case.templates]) == pytest.approx(
        math.radians(5.0), rel=0.05)
    assert batch.roll[:, 2].min() >= -0.6 * 2 * math.pi
    assert batch.roll[:, 2].max() <= -0.4 * 2 * math.pi


def test_an_si_case_reads_its_block_in_metres(case):
    si = dataclasses.replace(case, units="si")
    block = {"vehicle.cg_height": {"dist": "normal", "sd": 0.1},
             "occupant.gamma": {"dist": "uniform", "min": 0.5, "max": 0.7}}
    batch, _ = draw_cases(si, 3000, 2, block)
    assert np.std(batch.cg_height) == pytest.approx(0.1, rel=0.05)
    assert batch.gamma.min() >= 0.5
    assert batch.gamma.max() <= 0.7


def test_the_block_read_from_a_case_file_is_used(case):
    data = case_to_dict(case)
    data["uncertainty"] = EXAMPLE_UNCERTAINTY
    loaded, _ = case_from_dict(data)
    a = run_uncertainty(loaded, 40, seed=4)
    b = run_uncertainty(case, 40, seed=4, block=EXAMPLE_UNCERTAINTY)
    assert uncertainty_to_json(a) == uncertainty_to_json(b)
    assert a.keys == tuple(EXAMPLE_UNCERTAINTY)


# The batched model against the single-case model ---------------------------------
@pytest.fixture(scope="module")
def wide_batches(case):
    return {name: draw_cases(c, 30, 17, WIDE)[0] for name, c in _variants(case).items()}


@pytest.mark.parametrize("name", ["paper", "trailing portal", "xy input", "polyline path",
                                  "no roll-rate scale"])
def test_batched_states_equal_single_case_states(wide_batches, name):
    batch = wide_batches[name]
    model = BatchModel(batch)
    fields = [f.name for f in dataclasses.fields(EjectionModel(batch.case(0)).states(0.0))]
    for i in (0, 7, 13, 29):
        single = EjectionModel(batch.case(i))
        veh = single.vehicle
        t = np.concatenate([np.linspace(0.0, veh.roll_time, 2001), veh.t,
                            np.maximum(veh.t - 1e-9, 0.0)])
        a, b = single.states(t), model.states(np.full(t.shape, i), t)
        for f in fields:
            x, y = np.asarray(getattr(a, f), float), np.asarray(getattr(b, f), float)
            np.testing.assert_array_equal(np.isnan(x), np.isnan(y), err_msg=f)
            np.testing.assert_allclose(y, x, rtol=1e-12, atol=1e-9, equal_nan=True, err_msg=f)


def test_batched_states_take_any_shape(wide_batches):
    batch = wide_batches["paper"]
    model = BatchModel(batch)
    t = np.linspace(0.5, 5.0, 12).reshape(3, 4)
    draws = np.array([[0], [5], [9]])
    st_ = model.states(draws, t)
    assert st_.land_x.shape == (3, 4)
    one = EjectionModel(batch.case(5)).states(t[1])
    np.testing.assert_allclose(st_.land_x[1], one.land_x, rtol=1e-12, atol=1e-9)


@pytest.mark.parametrize("name", ["paper", "trailing portal", "xy input", "polyline path",
                                  "no roll-rate scale"])
def test_batched_windows_and_solutions_equal_solve(wide_batches, name):
    batch = wide_batches[name]
    model = BatchModel(batch)
    windows = model.windows()
    found = model.solutions()
    for i in range(batch.size):
        single = batch.case(i)
        np.testing.assert_allclose(windows.of_draw(i), admissible_windows(EjectionModel(single)),
                                   atol=1e-12)
        expected = solve(single)
        times = found.of_draw(i)
        assert times.size == len(expected.solutions), f"draw {i}"
        np.testing.assert_allclose(times, [s.t for s in expected.solutions], atol=1e-4)
        sel = found.draw == i
        np.testing.assert_allclose(found.miss[sel], [s.miss for s in expected.solutions],
                                   atol=1e-6)
        np.testing.assert_allclose(found.slide_distance[sel],
                                   [s.slide_distance for s in expected.solutions], atol=1e-4)


def test_a_batch_of_identical_cases_solves_like_solve(case):
    found = solve_batch(CaseBatch.repeat(case, 3))
    expected = [s.t for s in solve(case).solutions]
    for i in range(3):
        np.testing.assert_allclose(found.of_draw(i), expected, atol=1e-9)


def test_stacked_cases_come_back_as_they_went_in(case):
    other = dataclasses.replace(case, rest=dataclasses.replace(case.rest, x=case.rest.x + 1))
    batch = CaseBatch.stack([case, other])
    # A draw is a case without the block it was drawn from.
    assert batch.case(0) == dataclasses.replace(case, uncertainty=None)
    assert batch.case(1) == dataclasses.replace(other, uncertainty=None)
    with pytest.raises(ValueError, match="share"):
        CaseBatch.stack([case, _xy(case)])


# Clustering -------------------------------------------------------------------------
def test_clusters_split_at_density_valleys_and_windows():
    rng = np.random.default_rng(0)
    rolls = np.concatenate([rng.normal(1.65, 0.02, 300), rng.normal(1.93, 0.02, 500),
                            rng.normal(3.65, 0.03, 400), [3.99, 4.45]])
    labels = cluster_solutions(-rolls * 2 * np.pi, -1.0, "leading")
    # Three events, a lone solution far from the third, and one in the next
    # portal window (open from 4.375 rolls).
    assert np.unique(labels).size == 5
    assert np.unique(labels[:300]).size == 1
    assert np.unique(labels[300:800]).size == 1
    assert labels[0] != labels[300] != labels[800]
    one = cluster_solutions(rng.normal(2.0, 0.05, 1000) * 2 * np.pi, 1.0, "leading")
    assert np.unique(one).size == 1
    assert cluster_solutions(np.zeros(0), 1.0, "leading").size == 0
    assert cluster_solutions(np.array([1.0]), 1.0, "trailing").tolist() == [0]


# Output --------------------------------------------------------------------------------
def test_json_has_the_shape_of_interfaces_section_3(example_run):
    data = uncertainty_to_json(example_run)
    assert list(data) == ["draws", "seed", "no_solution_share", "clusters"]
    assert data["draws"] == 300
    assert data["seed"] == 2024
    for c in data["clusters"]:
        assert list(c) == ["probability", *STATISTICS]
        for name in STATISTICS:
            assert list(c[name]) == ["median", "p05", "p95"]
    text = json.dumps(data, allow_nan=False)
    assert json.loads(text) == data


def test_text_report_in_the_case_units(example_run):
    text = uncertainty_report(example_run)
    assert "300 draws (seed 2024)" in text
    assert "slide distance (ft)" in text
    assert "vehicle speed (mph)" in text
    assert "1.9" in text
    si = uncertainty_report(example_run, "si")
    assert "slide distance (m)" in si
    assert "km/h" in si


def test_report_of_a_run_without_solutions(case):
    block = {"rest.x": {"dist": "uniform", "min": 2000.0, "max": 2001.0}}
    r = run_uncertainty(case, 5, seed=1, block=block)
    assert r.no_solution_share == 1.0
    assert r.clusters == ()
    assert "No draw has a solution" in uncertainty_report(r)


def test_baseline_longitudinal_only_against_lateral_matching(case):
    """The paper: seven longitudinal ejection points, two that also match laterally."""
    base = baseline_candidates(case)
    assert base.summary == ("longitudinal-only: 14 candidates in 7 bands; "
                            "with lateral matching: 2 solutions")
    assert len(base.longitudinal_candidates) == 14
    assert baseline_candidates(solve(case)).summary == base.summary


def test_cli_text_and_json(example):
    text = run_cli(example, 60, 5)
    assert text.startswith(example.title)
    assert "longitudinal-only: 14 candidates in 7 bands" in text
    data = json.loads(run_cli(example, 60, 5, as_json=True))
    assert data["draws"] == 60
    assert data["seed"] == 5


def test_example_block_is_valid_for_the_example(case):
    specs = specs_of(case, EXAMPLE_UNCERTAINTY)
    assert [s.key for s in specs] == list(EXAMPLE_UNCERTAINTY)
