"""What ``otm uncertainty CASE --draws N [--seed S] [--json]`` prints
(docs/command-line.md): the run's report as text, or its JSON (SI)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from ..analysis.longitudinal_baseline import baseline_candidates
from ..analysis.run_output import uncertainty_report, uncertainty_to_json
from ..analysis.run_result import UncertaintyResult
from ..analysis.uncertainty import cli_run
from ..model.case import Case
from .jsonout import dumps


def run_cli(case: Case, draws: int, seed: int | None = None, as_json: bool = False,
            block: Mapping[str, Any] | None = None) -> str:
    """What ``otm uncertainty CASE --draws N [--seed S] [--json]`` prints.

    Raises CaseError if the case has no uncertainty block (and ``block`` is
    not given) or the block has problems; ValueError for draws < 1.
    """
    return cli_text(case, cli_run(case, draws, seed, block), as_json)


def cli_text(case: Case, result: UncertaintyResult, as_json: bool = False,
             occupant: str | None = None) -> str:
    """What ``otm uncertainty`` prints of ``result``: text, or JSON (SI).
    ``occupant`` names the occupant drawn, in a case of several (JSON: its
    ``occupant`` key)."""
    if as_json:
        data = uncertainty_to_json(result)
        return dumps(data if occupant is None else {"occupant": occupant, **data}) + "\n"
    title = case.title or "(untitled case)"
    if occupant is not None:
        title += f"\nOccupant {occupant}"
    lines = [title, "", uncertainty_report(result)]
    lines.append("Nominal case, " + baseline_candidates(case).summary + ".\n")
    return "\n".join(lines)
