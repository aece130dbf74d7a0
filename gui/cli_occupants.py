"""What the ``otm`` commands do for a case of several occupants: check each
occupant's uncertainty keys, choose the occupant ``--occupant NAME`` names,
warn about each occupant's unusual values, and print ``otm solve``'s text or
JSON (:mod:`otm.core.files.occupants_out`). No Qt is imported."""

from __future__ import annotations

import sys
from collections.abc import Sequence

from otm.core import Case, CaseError, Problem, Result
from otm.core.analysis.plausibility import check
from otm.core.model.occupants import (
    for_occupant,
    occupant_count,
    occupant_index,
    occupant_label,
    solve_occupants,
)
from otm.core.model.uncertainty_block import is_own_key


def check_blocks(case: Case, source: str) -> None:
    """Raise CaseError (naming ``source``) if any occupant's uncertainty block,
    its own keys with the shared ones, cannot be drawn from. A problem of an
    occupant's own key is named by its place in the file (``occupants[1].uncertainty.…``)."""
    from otm.core.analysis.uncertainty_specs import specs_of

    for i in range(occupant_count(case)):
        view = for_occupant(case, i)
        if view.uncertainty is None:
            continue
        try:
            specs_of(view)
        except CaseError as exc:
            raise CaseError([_named(p, i) if case.others else p for p in exc.problems],
                            source) from None


def _named(problem: Problem, index: int) -> Problem:
    """A problem of an occupant's own uncertainty key, named by its place in the file."""
    key = problem.where.removeprefix("uncertainty.")
    if problem.where.startswith("uncertainty.") and is_own_key(key):
        return Problem(f"occupants[{index}].{problem.where}", problem.message, problem.row,
                       problem.field)
    return problem


def chosen_occupant(case: Case, name: str | None) -> int:
    """The index of the occupant ``--occupant NAME`` names (the first without one);
    ValueError, in the user's words, for a name the case has not."""
    if name is None:
        return 0
    try:
        return occupant_index(case, name)
    except KeyError:
        names = ", ".join(occupant_label(case, i) for i in range(occupant_count(case)))
        raise ValueError(f"--occupant {name}: the case has no occupant of that name; its "
                         f"occupants are {names}") from None


def warn_occupants(case: Case, results: Sequence[Result], source: str) -> None:
    """Each occupant's plausibility warnings on stderr, named by the occupant in a
    case of several."""
    for i, result in enumerate(results):
        named = f"{source} (occupant {occupant_label(case, i)})" if case.others else source
        for warning in check(result):
            print(f"otm: warning: {named}: {warning}", file=sys.stderr)


def print_solve(case: Case, as_json: bool, source: str) -> None:
    """``otm solve`` of a case of several occupants: Table 1 once, each occupant's
    Table 2 under its name (or the JSON with ``occupants``)."""
    from otm.core.files.jsonout import dumps
    from otm.core.files.occupants_out import occupants_report, occupants_to_json

    results = solve_occupants(case)
    warn_occupants(case, results, source)
    sys.stdout.write(dumps(occupants_to_json(case, results)) + "\n" if as_json
                     else occupants_report(case, results))
