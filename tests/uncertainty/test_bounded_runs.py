"""A Monte Carlo run of any size works in batches (its memory does not grow
with the draws beyond their solutions), has a documented maximum, and the
uncertainty block is checked by every command that reads a case."""

from __future__ import annotations

import dataclasses
import json
import threading
from typing import Any

import numpy as np
import pytest

import otm.core.analysis.uncertainty as unc
from otm.core import CaseError
from otm.core.analysis.case_draws import draw_cases
from otm.core.analysis.chunked_solve import CHUNK_DRAWS, CHUNK_SAMPLES, Cancelled, chunk_draws
from otm.core.analysis.run_output import uncertainty_to_json
from otm.core.analysis.uncertainty import run_uncertainty
from otm.core.analysis.uncertainty_specs import EXAMPLE_UNCERTAINTY, specs_of
from otm.core.files.casefile import case_from_dict, case_to_dict, read_example
from otm.gui.cli import EXIT_USER_ERROR, main


@pytest.fixture(scope="module")
def example():
    return dataclasses.replace(read_example()[0], uncertainty=EXAMPLE_UNCERTAINTY)


def test_a_run_in_batches_draws_and_solves_the_same_draws(example, monkeypatch):
    whole = run_uncertainty(example, 130, seed=8, workers=1)
    monkeypatch.setattr(unc, "MAX_BATCH_DRAWS", 40)
    assert unc.batch_draws(example) == 40
    seen: list[tuple[int, int]] = []
    batched = run_uncertainty(example, 130, seed=8, workers=1,
                              progress=lambda done, total: seen.append((done, total)))
    # The block makes no impossible draw, so the streams give the same draws.
    assert whole.replaced == batched.replaced == 0
    np.testing.assert_array_equal(whole.solution_draws, batched.solution_draws)
    np.testing.assert_array_equal(whole.roll_numbers, batched.roll_numbers)
    assert uncertainty_to_json(whole) == uncertainty_to_json(batched)
    # Progress counts every batch's draws up to the total, in order.
    assert seen[0] == (0, 130)
    assert seen[-1] == (130, 130)
    assert [d for d, _ in seen] == sorted(d for d, _ in seen)
    assert {40, 80, 120} <= {d for d, _ in seen}


def test_batches_are_smaller_for_cases_with_many_templates(example):
    many = dataclasses.replace(example, templates=example.templates * 50)
    assert unc.batch_draws(many) * len(many.templates) <= unc.DRAW_BATCH_VALUES
    assert unc.batch_draws(example) == unc.MAX_BATCH_DRAWS


@pytest.mark.parametrize("draws", [0, -3, unc.MAX_DRAWS + 1, 99999999999999999999, 2.5, True])
def test_draws_outside_the_range_are_refused_before_any_work(example, draws: Any):
    with pytest.raises(ValueError, match="from 1 to 1,000,000"):
        run_uncertainty(example, draws, seed=1)


def test_cancel_stops_between_batches(example, monkeypatch):
    monkeypatch.setattr(unc, "MAX_BATCH_DRAWS", 20)
    cancel = threading.Event()

    def progress(done: int, total: int) -> None:
        if done >= 20:
            cancel.set()

    with pytest.raises(Cancelled):
        run_uncertainty(example, 200, seed=1, workers=1, progress=progress, cancel=cancel)


BAD_BLOCKS: list[tuple[Any, str]] = [
    ({"vehicle.drag_factor": {"dist": []}}, "uncertainty.vehicle.drag_factor"),
    ({"vehicle.drag_factor": {"dist": {}}}, "uncertainty.vehicle.drag_factor"),
    ({"vehicle.drag_factor": {}}, "uncertainty.vehicle.drag_factor"),
    ({"vehicle.drag_factor": []}, "uncertainty.vehicle.drag_factor"),
    ({"vehicle.drag_factr": {"dist": "normal", "sd": 0.1}}, "uncertainty.vehicle.drag_factr"),
    ({"vehicle.drag_factor": {"dist": "uniform", "min": 0.4}}, "uncertainty.vehicle.drag_factor"),
    ({"vehicle.drag_factor": {"dist": "normal", "sd": [1]}}, "uncertainty.vehicle.drag_factor"),
    ({"vehicle.drag_factor": {"dist": "normal", "sd": 0.1, "mode": 2}},
     "uncertainty.vehicle.drag_factor"),
    ({"templates.99.yaw": {"dist": "normal", "sd": 1}}, "uncertainty.templates.99.yaw"),
    ({"occupant.portal": {"dist": "normal", "sd": 1}}, "uncertainty.occupant.portal"),
]


@pytest.mark.parametrize(("block", "where"), BAD_BLOCKS)
@pytest.mark.parametrize("command", [["solve"], ["convert", "-o", "copy.otm"],
                                     ["uncertainty", "--draws", "5"]])
def test_every_command_refuses_a_bad_block_naming_its_key(
        block, where, command, tmp_path, monkeypatch, capsys):
    data = case_to_dict(read_example()[0])
    data["uncertainty"] = block
    (tmp_path / "bad.otm").write_text(json.dumps(data), encoding="utf-8")
    monkeypatch.chdir(tmp_path)
    status = main([command[0], "bad.otm", *command[1:]])
    out, err = capsys.readouterr()
    assert status == EXIT_USER_ERROR
    assert out == ""
    assert err.startswith(f"otm: bad.otm: {where}: ")
    assert not (tmp_path / "copy.otm").exists()


@pytest.mark.parametrize(("block", "where"), BAD_BLOCKS[:3])
def test_a_bad_block_is_kept_when_the_case_is_read(block, where):
    """The application opens such a case and marks the block's entry to be fixed."""
    data = case_to_dict(read_example()[0])
    data["uncertainty"] = block
    case, _ = case_from_dict(data, "bad.otm")
    assert case.uncertainty == block
    with pytest.raises(CaseError) as info:
        specs_of(case)
    assert [p.where for p in info.value.problems] == [where]


def test_a_long_roll_is_solved_in_smaller_chunks(example):
    batch, _ = draw_cases(example, 10, 1)
    assert chunk_draws(batch) == CHUNK_DRAWS
    longer = dataclasses.replace(example, templates=tuple(
        dataclasses.replace(t, ds=t.ds * 20) for t in example.templates))
    slow = dataclasses.replace(longer, vehicle=dataclasses.replace(longer.vehicle,
                                                                   drag_factor=0.03))
    long_batch, _ = draw_cases(slow, 10, 1, {"rest.position": {"dist": "normal", "sd": 1}})
    # A roll of 113 s: its chunks hold CHUNK_SAMPLES of solve's samples.
    assert chunk_draws(long_batch) == CHUNK_SAMPLES // 113_447
