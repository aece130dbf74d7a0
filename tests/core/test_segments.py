"""Drag-factor segments: each template interval at its own μ_i (otm.core.model.segments)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from otm.core import solve
from otm.core.files.casefile import read_example
from otm.core.model.case import validate
from otm.core.model.segments import template_speeds, template_times
from otm.core.model.units import FOOT, MPH, G
from otm.core.model.vehicle import VehicleMotion
from tests.core.paper import TABLE1


@pytest.fixture(scope="module")
def case():
    return read_example()[0]


def with_segments(case, mus):
    """``case`` with template i's own μ = mus[i] (None: the case's)."""
    temps = tuple(dataclasses.replace(tp, drag_factor=mu)
                  for tp, mu in zip(case.templates, mus, strict=True))
    return dataclasses.replace(case, templates=temps)


def test_every_interval_at_the_case_mu_is_table_1(case):
    n = len(case.templates)
    seg = with_segments(case, [None] + [case.vehicle.drag_factor] * (n - 1))
    plain, segmented = VehicleMotion(case), VehicleMotion(seg)
    assert segmented.segmented
    assert not plain.segmented
    np.testing.assert_allclose(segmented.t, plain.t, atol=1e-12)
    assert segmented.trip_speed == pytest.approx(plain.trip_speed, rel=1e-14)
    t = np.linspace(0.0, plain.roll_time, 777)
    np.testing.assert_allclose(segmented.speed(t), plain.speed(t), atol=1e-11)
    np.testing.assert_allclose(segmented.distance(t), plain.distance(t), atol=1e-11)
    np.testing.assert_allclose(segmented.position(t), plain.position(t), atol=1e-9)
    rows = solve(seg).templates
    for row, printed in zip(rows, TABLE1, strict=True):
        _, dt, _, _, speed, *_rest = printed
        assert row.dt == pytest.approx(dt, abs=0.004)
        assert row.speed / MPH == pytest.approx(speed, abs=0.15)
    assert [s.t for s in solve(seg).solutions] == pytest.approx(
        [s.t for s in solve(case).solutions], abs=1e-9)


def test_hand_worked_two_segments():
    # 10 m at μ 0.8 then 20 m at μ 0.4: ṡ_1² = 2·0.4·g·20, ṡ_0² = ṡ_1² + 2·0.8·g·10.
    ds = np.array([0.0, 10.0, 20.0])
    mu = np.array([0.5, 0.8, 0.4])
    v = template_speeds(ds, mu)
    v1 = np.sqrt(2 * 0.4 * G * 20)
    v0 = np.sqrt(v1**2 + 2 * 0.8 * G * 10)
    np.testing.assert_allclose(v, [v0, v1, 0.0])
    t = template_times(ds, v)
    np.testing.assert_allclose(np.diff(t), [(v0 - v1) / (0.8 * G), v1 / (0.4 * G)])


def test_segment_speeds_and_distances_follow_each_interval(case):
    n = len(case.templates)
    mus = [None] * n
    mus[8:] = [0.8] * (n - 8)  # off the road from template 8 on
    motion = VehicleMotion(with_segments(case, mus))
    plain = VehicleMotion(case)
    assert motion.trip_speed > plain.trip_speed
    assert motion.speed(motion.roll_time) == pytest.approx(0.0, abs=1e-9)
    np.testing.assert_allclose(motion.distance(motion.t), motion.s, atol=1e-9)
    # Continuous at each template; the deceleration is μ_i g inside interval i.
    for i in range(1, n):
        mid = 0.5 * (motion.t[i - 1] + motion.t[i])
        slope = (motion.speed(mid + 1e-4) - motion.speed(mid - 1e-4)) / 2e-4
        assert slope == pytest.approx(-(0.8 if i >= 8 else 0.5) * G, rel=1e-6)
        assert motion.speed(motion.t[i] - 1e-9) == pytest.approx(
            motion.speed(motion.t[i] + 1e-9), abs=1e-6)
    rows = solve(with_segments(case, mus)).templates
    assert rows[0].speed == pytest.approx(motion.trip_speed)


@pytest.mark.parametrize(("i", "mu", "words"), [
    (3, 0.0, "must be greater than 0"),
    (3, 9.0, "must be at most 5"),
    (3, float("nan"), "not a finite number"),
    (0, 0.5, "trip point"),
])
def test_a_bad_segment_mu_names_its_template(case, i, mu, words):
    mus = [None] * len(case.templates)
    mus[i] = mu
    problems = validate(with_segments(case, mus))
    assert [p.where for p in problems] == [f"template {i}, drag_factor"]
    assert words in problems[0].message
    assert (problems[0].row, problems[0].field) == (i, "drag_factor")


def test_segments_count_in_the_roll_time_limit(case):
    mus = [None] * len(case.templates)
    mus[-1] = 0.01  # the last 35.7 ft at μ 0.01 still rolls within 120 s
    assert validate(with_segments(case, mus)) == []
    # 3,095 ft at μ 0.5 rolls in 19.6 s; at μ 0.01 in every interval in 139 s.
    long_case = dataclasses.replace(case, templates=tuple(
        dataclasses.replace(tp, ds=tp.ds * 10) if i else tp for i, tp in enumerate(
            with_segments(case, [None] + [0.01] * (len(case.templates) - 1)).templates)))
    assert VehicleMotion(long_case).roll_time == pytest.approx(138.7, abs=0.1)
    messages = [p.message for p in validate(long_case)]
    assert any("the roll takes 138.7 s (from the intervals" in m for m in messages)
    assert validate(dataclasses.replace(long_case, templates=tuple(
        dataclasses.replace(tp, drag_factor=None) for tp in long_case.templates))) == []
    assert 3095 * FOOT < 2000


def test_an_unusual_segment_mu_is_a_warning_at_its_cell(case):
    from otm.core.analysis.plausibility import check

    mus = [None] * len(case.templates)
    mus[9], mus[10] = 0.15, 0.7
    warnings = [w for w in check(solve(with_segments(case, mus))) if w.rule == "drag_factor"]
    assert [(w.where, w.row, w.field) for w in warnings] == [
        ("template 9, drag_factor", 9, "drag_factor")]
    assert "0.15 is outside the usual 0.25–0.9" in warnings[0].message
