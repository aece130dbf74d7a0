"""Fuzz of the case file through the command line, in this process: any JSON
value in any field (several at once), extreme numbers, truncated files and
random bytes. Each run ends in exit 0 with a valid result (strict JSON, a
bounded number of samples) or exit 2 with a message; never a traceback."""

from __future__ import annotations

import contextlib
import copy
import io
import json
import math
import os
import tempfile
from pathlib import Path
from typing import Any

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from otm.core.analysis.uncertainty_specs import EXAMPLE_UNCERTAINTY
from otm.core.files.casefile import case_from_dict
from otm.core.model import limits
from otm.gui.cli import EXIT_USER_ERROR, main
from otm.resources import EXAMPLE, resource
from tests.core.test_validation import places

EXAMPLE_TEXT = resource(EXAMPLE).read_text(encoding="utf-8")
BASE: dict[str, Any] = json.loads(EXAMPLE_TEXT)
BASE.setdefault("uncertainty", EXAMPLE_UNCERTAINTY)

EXAMPLES = int(os.environ.get("OTM_FUZZ_EXAMPLES", "40"))
"""Examples per property; set OTM_FUZZ_EXAMPLES for a longer hunt."""

FUZZ = settings(max_examples=EXAMPLES, deadline=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])

extreme_numbers = st.sampled_from([
    0, -0.0, 1, -1, 1e-300, -1e-300, 5e-324, 1e-9, 1e6, -1e6, 1e9, 1e308, -1e308,
    10**20, 10**400, -10**400, 2**63, 0.5, 123456789.123,
]) | st.floats(allow_nan=False, allow_infinity=False) | st.integers()
json_scalars = (st.none() | st.booleans() | extreme_numbers
                | st.floats(allow_nan=True, allow_infinity=True)
                | st.text(max_size=10) | st.sampled_from(["\ud800", "x\udfff", "=1+1", "\x00"]))
json_values = st.recursive(
    json_scalars,
    lambda inner: st.lists(inner, max_size=3) | st.dictionaries(st.text(max_size=6), inner,
                                                                 max_size=3),
    max_leaves=10)


PLACES = places(BASE)


def _walk(data: Any, place: tuple[Any, ...]) -> Any:
    for key in place:
        data = data[key]
    return data


NUMBER_PLACES = [p for p in PLACES if isinstance(_walk(BASE, p), (int, float))
                 and not isinstance(_walk(BASE, p), bool)]

mutation = st.tuples(st.sampled_from(PLACES), json_values, st.booleans())
scaling = st.tuples(st.sampled_from(NUMBER_PLACES),
                    st.sampled_from([1e-300, 1e-6, -1.0, 1e3, 1e6, 1e300]))


def mutate(data: dict[str, Any], place: tuple[Any, ...], value: object, delete: bool) -> None:
    parent: Any = data
    for key in place[:-1]:
        try:
            parent = parent[key]
        except (KeyError, IndexError, TypeError):
            return  # an earlier mutation removed the way there
    if not isinstance(parent, (dict, list)):
        return
    key = place[-1]
    if isinstance(parent, list) and not (isinstance(key, int) and key < len(parent)):
        return
    if isinstance(parent, dict) and delete and key not in parent:
        return
    if delete:
        del parent[key]
    else:
        parent[key] = value


def otm(*args: str) -> tuple[int, str, str]:
    """``otm ARGS`` in this process: status, stdout, stderr. Any exception fails."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        status = main(list(args))
    return status, out.getvalue(), err.getvalue()


def strict_json(text: str) -> Any:
    def refuse(name: str) -> None:
        raise AssertionError(f"{name} in the JSON output")
    return json.loads(text, parse_constant=refuse)


def assert_clean(status: int, out: str, err: str) -> None:
    """Exit 2 with a message on stderr and nothing on stdout, or exit 0."""
    assert status in (0, EXIT_USER_ERROR), (status, err)
    if status == EXIT_USER_ERROR:
        assert err.startswith("otm: "), err
        assert "Traceback" not in err
        assert out == ""


def solve_file(path: Path) -> None:
    """``otm solve`` in text and JSON: both clean, the JSON strict and its
    samples bounded."""
    status, out, err = otm("solve", str(path), "--json")
    assert_clean(status, out, err)
    text_status, text, text_err = otm("solve", str(path))
    assert_clean(text_status, text, text_err)
    assert text_status == status
    if status == 0:
        data = strict_json(out)
        assert data["vehicle"]["roll_time_s"] <= limits.MAX_ROLL_TIME
        assert len(data["templates"]) <= limits.MAX_TEMPLATES
        text.encode("utf-8")  # printable on any UTF-8 terminal
    # The Monte Carlo over the same file: its draws vary the fuzzed case.
    mc_status, mc_out, mc_err = otm("uncertainty", str(path), "--draws", "8", "--seed", "3",
                                    "--json")
    assert_clean(mc_status, mc_out, mc_err)
    if mc_status == 0:
        assert strict_json(mc_out)["draws"] == 8
    elif status == EXIT_USER_ERROR:
        assert mc_err == err  # the same problems, however the case is used


def written(folder: str, data: object | bytes | str, name: str = "fuzz.otm") -> Path:
    path = Path(folder) / name
    if isinstance(data, bytes):
        path.write_bytes(data)
    elif isinstance(data, str):
        path.write_text(data, encoding="utf-8", errors="surrogatepass")
    else:
        path.write_text(json.dumps(data), encoding="utf-8", errors="surrogatepass")
    return path


@FUZZ
@given(st.lists(mutation, min_size=1, max_size=3))
def test_any_json_in_any_field_solves_or_is_refused(changes: list[Any]) -> None:
    data = copy.deepcopy(BASE)
    for place, value, delete in changes:
        mutate(data, place, value, delete)
    with tempfile.TemporaryDirectory() as folder:
        solve_file(written(folder, data))


@FUZZ
@given(st.lists(scaling, min_size=1, max_size=4))
def test_numbers_scaled_far_beyond_a_rollover_solve_or_are_refused(
        changes: list[tuple[tuple[Any, ...], float]]) -> None:
    data = copy.deepcopy(BASE)
    for place, factor in changes:
        mutate(data, place, _walk(data, place) * factor, False)
    with tempfile.TemporaryDirectory() as folder:
        solve_file(written(folder, data))


@FUZZ
@given(st.integers(0, EXAMPLE_TEXT.rindex("}") - 1))
def test_a_truncated_file_is_refused(length: int) -> None:
    with tempfile.TemporaryDirectory() as folder:
        status, out, err = otm("solve", str(written(folder, EXAMPLE_TEXT[:length])))
    assert status == EXIT_USER_ERROR
    assert_clean(status, out, err)


@FUZZ
@given(st.binary(max_size=300))
def test_random_bytes_are_refused(raw: bytes) -> None:
    with tempfile.TemporaryDirectory() as folder:
        path = written(folder, raw)
        status, out, err = otm("solve", str(path))
        assert_clean(status, out, err)
        xlsx = written(folder, raw, "fuzz.xlsx")
        assert_clean(*otm("solve", str(xlsx)))


@settings(max_examples=max(EXAMPLES // 2, 1), deadline=None,
          suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.tuples(st.sampled_from([p for p in PLACES if p[0] == "uncertainty"]
                                          + [("uncertainty",)]), json_values, st.booleans()),
                min_size=1, max_size=2))
def test_any_uncertainty_block_runs_or_is_refused(changes: list[Any]) -> None:
    data = copy.deepcopy(BASE)
    for place, value, delete in changes:
        mutate(data, place, value, delete)
    with tempfile.TemporaryDirectory() as folder:
        path = written(folder, data)
        status, out, err = otm("uncertainty", str(path), "--draws", "20", "--seed", "1",
                               "--json")
        assert_clean(status, out, err)
        if status == 0:
            result = strict_json(out)
            assert result["draws"] == 20
            assert all(0.0 <= c["probability"] <= 1.0 for c in result["clusters"])
        # otm solve checks the same block: a block the run refuses is refused there too.
        solve_status, _, solve_err = otm("solve", str(path))
        assert_clean(solve_status, "", solve_err)
        if status == EXIT_USER_ERROR and ": uncertainty." in err:
            assert solve_status == EXIT_USER_ERROR


def test_the_fuzz_reaches_accepted_cases() -> None:
    """The strategies are not all refusals: the example itself solves."""
    case, _ = case_from_dict(copy.deepcopy(BASE))
    assert math.isfinite(case.vehicle.drag_factor)
