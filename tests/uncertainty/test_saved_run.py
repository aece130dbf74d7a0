"""A Monte Carlo run kept with its case (otm.core.files.saved_run, in a CaseDocument):
in the .otm file, in the workbook, and whether it still belongs to the case's inputs."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest
from openpyxl import load_workbook

from otm.core.analysis.run_output import uncertainty_to_json
from otm.core.analysis.run_result import STATISTICS
from otm.core.analysis.uncertainty import run_uncertainty
from otm.core.files.casefile import (
    CaseDocument,
    case_digest,
    format_case,
    format_document,
    parse_case,
    parse_document,
    read_document,
    read_example,
    save_document,
)
from otm.core.files.saved_run import FIELD, inputs_digest, is_current, run_from_dict, run_to_dict
from otm.core.files.workbook_run import SHEET_RUN, SHEET_RUN_SOLUTIONS
from otm.core.model import edit
from otm.core.model.case import Case


@pytest.fixture(scope="module")
def case():
    return read_example()[0]


@pytest.fixture(scope="module")
def run(case):
    return run_uncertainty(case, 400, seed=7)


@pytest.fixture(scope="module")
def kept(case, run):
    return CaseDocument(case, run)


def test_a_run_knows_the_inputs_it_was_made_on(case, run, kept):
    assert run.inputs == inputs_digest(case)
    assert kept.run_is_current
    assert is_current(run, case)
    assert not CaseDocument(case).run_is_current  # it keeps no run
    moved = kept.with_case(edit.set_field(case, "rest.x", case.rest.x + 0.5))
    assert moved.kept_run is run  # an edit keeps the run ...
    assert not moved.run_is_current  # ... out of date
    widened = kept.with_case(edit.set_field(case, "uncertainty", {
        **case.uncertainty, "vehicle.drag_factor": {"dist": "uniform", "min": 0.4,
                                                    "max": 0.6}}))
    assert not widened.run_is_current  # the block is an input of the run too


def test_the_kept_run_is_not_an_input(case, kept):
    """The case holds no run; read back from a file that keeps one, it is the same
    case, with the same audit digest."""
    assert "uncertainty_results" not in {f.name for f in dataclasses.fields(Case)}
    back = parse_document(format_document(kept))[0].case
    assert back == case
    assert case_digest(back) == case_digest(case)
    assert inputs_digest(back) == inputs_digest(case)
    assert parse_case(format_document(kept))[0] == case  # the case alone, the run left aside


def test_the_run_stays_current_through_a_units_switch(case, kept):
    si = kept.with_case(edit.set_field(case, "units", "si"))
    assert si.case.uncertainty["vehicle.cg_height"]["sd"] != \
        case.uncertainty["vehicle.cg_height"]["sd"]
    assert si.run_is_current
    assert si.with_case(edit.set_field(si.case, "units", "us")).run_is_current


def test_a_case_file_keeps_the_run(kept, run):
    text = format_document(kept)
    back, warnings = parse_document(text)
    assert warnings == []
    assert back.run_is_current
    again = back.kept_run
    assert run_to_dict(again) == run_to_dict(run)
    assert (again.draws, again.seed, again.replaced, again.keys) == \
        (run.draws, run.seed, run.replaced, run.keys)
    np.testing.assert_array_equal(again.solution_draws, run.solution_draws)
    np.testing.assert_array_equal(again.solution_clusters, run.solution_clusters)
    np.testing.assert_allclose(again.roll_numbers, run.roll_numbers, rtol=0, atol=5e-7)
    for a, b in zip(again.clusters, run.clusters, strict=True):
        assert a == b  # the percentiles to the last bit: JSON floats are exact


def test_the_record_is_the_json_of_the_run_plus_its_solutions(kept, run):
    data = json.loads(format_document(kept))[FIELD]
    assert {k: data[k] for k in ("draws", "seed", "no_solution_share")} == \
        {k: v for k, v in uncertainty_to_json(run).items() if k != "clusters"}
    assert [{k: v for k, v in c.items() if k != "draws"} for c in data["clusters"]] == \
        uncertainty_to_json(run)["clusters"]
    assert [c["draws"] for c in data["clusters"]] == [c.draws for c in run.clusters]
    assert len(data["solutions"]["draw"]) == run.roll_numbers.size


def test_the_case_file_stays_short_lines(case):
    """Each solution array on one line, not one number per line."""
    big = run_uncertainty(case, 2000, seed=1)
    text = format_document(CaseDocument(case, big))
    added = len(text.splitlines()) - len(format_case(case).splitlines())
    assert added == 15 + len(big.clusters)


def test_a_case_without_a_run_writes_no_field(case):
    assert FIELD not in json.loads(format_case(case))


@pytest.mark.parametrize(("change", "named"), [
    (lambda r: r.update(draws=0), "draws"),
    (lambda r: r.update(seed="one"), "seed"),
    (lambda r: r.pop("inputs_sha256"), "inputs_sha256"),
    (lambda r: r.update(no_solution_share=1.5), "no_solution_share"),
    (lambda r: r["clusters"][0].pop("eject_time_s"), "clusters[0].eject_time_s"),
    (lambda r: r["clusters"][1]["roll_number"].update(p05="x"), "clusters[1].roll_number.p05"),
    (lambda r: r["solutions"]["draw"].pop(), "differ in length"),
    (lambda r: r["solutions"]["cluster"].__setitem__(0, 99), "solutions.cluster"),
    (lambda r: r["solutions"]["draw"].__setitem__(0, -1), "solutions.draw"),
])
def test_a_damaged_run_is_left_out_with_a_warning(kept, change, named):
    """The case still opens; the warning names what is wrong in the run."""
    data = json.loads(format_document(kept))
    change(data[FIELD])
    back, warnings = parse_document(json.dumps(data))
    assert back.case == kept.case
    assert back.kept_run is None
    assert len(warnings) == 1
    assert named in warnings[0]
    assert FIELD in warnings[0]
    assert "left out" in warnings[0]


def test_a_record_that_is_not_an_object_is_refused():
    with pytest.raises(ValueError, match="must be an object"):
        run_from_dict([1, 2, 3])


def test_a_workbook_keeps_the_run(tmp_path, kept, run):
    path = tmp_path / "kept.xlsx"
    save_document(kept, path)
    book = load_workbook(path, read_only=True)
    assert SHEET_RUN in book.sheetnames
    assert SHEET_RUN_SOLUTIONS in book.sheetnames
    rows = list(book[SHEET_RUN_SOLUTIONS].iter_rows(min_row=7, values_only=True))
    assert len(rows) == run.roll_numbers.size
    assert rows[0][:2] == (int(run.solution_draws[0]) + 1, int(run.solution_clusters[0]) + 1)
    book.close()

    back, notes = read_document(path)
    assert notes == []
    assert back.case == kept.case
    assert back.run_is_current
    again = back.kept_run
    assert (again.draws, again.seed, again.keys, again.inputs) == \
        (run.draws, run.seed, run.keys, run.inputs)
    assert again.no_solution_share == run.no_solution_share
    np.testing.assert_array_equal(again.solution_draws, run.solution_draws)
    np.testing.assert_allclose(again.roll_numbers, run.roll_numbers, rtol=0, atol=5e-7)
    for a, b in zip(again.clusters, run.clusters, strict=True):
        assert (a.probability, a.draws) == (b.probability, b.draws)
        for name in STATISTICS:  # shown in ft and mph, back in SI
            np.testing.assert_allclose(
                [a.percentiles[name].median, a.percentiles[name].p05, a.percentiles[name].p95],
                [b.percentiles[name].median, b.percentiles[name].p05, b.percentiles[name].p95],
                rtol=1e-13)


def test_a_workbook_with_a_damaged_run_opens_without_it(tmp_path, kept):
    """Edited in a spreadsheet program (openpyxl here), the draws made text."""
    from openpyxl import load_workbook as load

    path = tmp_path / "cut.xlsx"
    save_document(kept, path)
    book = load(path)
    assert book[SHEET_RUN]["C8"].value == "draws"
    book[SHEET_RUN]["B8"] = "many"
    book.save(path)
    back, notes = read_document(path)
    assert back.case.title == kept.case.title
    assert len(back.case.templates) == len(kept.case.templates)
    assert back.kept_run is None
    assert any(SHEET_RUN in n and "draws" in n and "left out" in n for n in notes)
