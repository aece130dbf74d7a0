"""A case's several occupants, each seen as a case of its own.

A :class:`~otm.core.model.case.Case` holds its first occupant in
``occupant``, ``slide``, ``rest`` and ``occupant_name``, and the others in
``others`` (:class:`~otm.core.model.case.Ejectee`). Everything that solves,
edits or draws one occupant works on a single-occupant case:
:func:`for_occupant` gives occupant ``i`` as one (the vehicle, templates and
the shared keys of the uncertainty block with that occupant's seat, portal,
slide, point of rest and own keys), :func:`with_occupant` puts an edited one
back in its place. Pure functions; no I/O.

The uncertainty block's keys that name an occupant's own inputs
(``occupant.*``, ``slide.*``, ``rest.*``) belong to that occupant; the
others (``vehicle.*``, ``templates.*``) are shared by every occupant.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import Any

from .case import Case, Ejectee, check
from .ejection import EjectionModel
from .result import Result
from .solutions import solve_model, vehicle_table
from .uncertainty_block import convert_block, merged_block, own_block, shared_block
from .vehicle import VehicleMotion


def occupant_count(case: Case) -> int:
    """How many ejected occupants the case holds (at least 1)."""
    return 1 + len(case.others)


def occupants(case: Case) -> tuple[Ejectee, ...]:
    """Every occupant of the case, the first included, in order."""
    first = Ejectee(case.occupant_name, case.occupant, case.slide, case.rest,
                    own_block(case.uncertainty))
    return (first, *case.others)


def occupant_label(case: Case, index: int) -> str:
    """How occupant ``index`` is shown: their name, or "occupant N" (from 1)."""
    name = occupants(case)[index].name
    return name.strip() if isinstance(name, str) and name.strip() else f"occupant {index + 1}"


def occupant_index(case: Case, name: str) -> int:
    """The index of the occupant called ``name`` (or "occupant N"); KeyError if none."""
    for i in range(occupant_count(case)):
        if occupant_label(case, i) == name.strip() or occupants(case)[i].name == name:
            return i
    raise KeyError(name)


def _check_index(case: Case, index: int) -> None:
    if not 0 <= index < occupant_count(case):
        raise IndexError(f"occupant {index} of a case of {occupant_count(case)}")


def for_occupant(case: Case, index: int) -> Case:
    """Occupant ``index`` as a single-occupant case: the vehicle, the templates
    and the shared uncertainty keys with that occupant's inputs and own keys."""
    _check_index(case, index)
    if index == 0:
        return dataclasses.replace(case, others=())
    e = case.others[index - 1]
    return dataclasses.replace(
        case, occupant=e.occupant, slide=e.slide, rest=e.rest, occupant_name=e.name,
        uncertainty=merged_block(shared_block(case.uncertainty), e.uncertainty), others=())


def with_occupant(case: Case, index: int, view: Case) -> Case:
    """``case`` with occupant ``index`` and everything shared taken from ``view``
    (a single-occupant case, such as :func:`for_occupant` gave and an edit
    changed); the other occupants are kept, their uncertainty keys converted
    if ``view`` is in other units."""
    _check_index(case, index)

    def converted(block: dict[str, Any] | None) -> dict[str, Any] | None:
        if block is None or view.units == case.units:
            return block
        return convert_block(block, case.units, view.units)

    others = [dataclasses.replace(e, uncertainty=converted(e.uncertainty))
              for e in case.others]
    if index == 0:
        return dataclasses.replace(view, others=tuple(others))
    others[index - 1] = Ejectee(view.occupant_name, view.occupant, view.slide, view.rest,
                                own_block(view.uncertainty))
    shared = shared_block(view.uncertainty)
    block = converted(case.uncertainty)
    if shared != shared_block(block):
        block = merged_block(shared, own_block(block))
    return dataclasses.replace(
        view, occupant=case.occupant, slide=case.slide, rest=case.rest,
        occupant_name=case.occupant_name, uncertainty=block, others=tuple(others))


def with_occupants(case: Case, entries: Sequence[Ejectee]) -> Case:
    """``case`` (its vehicle, templates and shared keys) with ``entries`` as its
    occupants, the first becoming ``occupant``, ``slide``, ``rest`` (at least one)."""
    if not entries:
        raise ValueError("a case holds at least one occupant")
    first = entries[0]
    return dataclasses.replace(
        case, occupant=first.occupant, slide=first.slide, rest=first.rest,
        occupant_name=first.name,
        uncertainty=merged_block(shared_block(case.uncertainty), first.uncertainty),
        others=tuple(entries[1:]))


def _unused_name(case: Case) -> str:
    taken = {occupant_label(case, i) for i in range(occupant_count(case))}
    n = occupant_count(case) + 1
    while f"Occupant {n}" in taken:
        n += 1
    return f"Occupant {n}"


def add_occupant(case: Case, like: int = 0, name: str | None = None) -> Case:
    """``case`` with one more occupant at the end, a copy of occupant ``like``
    (seat, portal, slide, point of rest, own keys) called ``name`` (default
    "Occupant N"). An unnamed first occupant is named "Occupant 1", since every
    occupant of a case of several has a name."""
    _check_index(case, like)
    entries = list(occupants(case))
    if not entries[0].name.strip():
        entries[0] = dataclasses.replace(entries[0], name="Occupant 1")
    new_name = name if name is not None else _unused_name(with_occupants(case, entries))
    entries.append(dataclasses.replace(entries[like], name=new_name))
    return with_occupants(case, entries)


def remove_occupant(case: Case, index: int) -> Case:
    """``case`` without occupant ``index``; ValueError for its only occupant."""
    _check_index(case, index)
    if occupant_count(case) == 1:
        raise ValueError("a case holds at least one occupant")
    entries = list(occupants(case))
    del entries[index]
    return with_occupants(case, entries)


def rename_occupant(case: Case, index: int, name: str) -> Case:
    """``case`` with occupant ``index`` called ``name``."""
    _check_index(case, index)
    entries = list(occupants(case))
    entries[index] = dataclasses.replace(entries[index], name=name)
    return with_occupants(case, entries)


def solve_occupants(case: Case) -> tuple[Result, ...]:
    """One :class:`Result` per occupant, in order (each from :func:`for_occupant`).

    The case is checked once and the vehicle's motion (Eqs 1–10, the same for
    every occupant) made once. Raises CaseError if the case has problems
    (every occupant's, named by its place)."""
    check(case)
    motion = VehicleMotion(case)
    views = [for_occupant(case, i) for i in range(occupant_count(case))]
    models = [EjectionModel(view, motion) for view in views]
    table1 = vehicle_table(models[0])
    return tuple(solve_model(view, model, table1=table1)
                 for view, model in zip(views, models, strict=True))
