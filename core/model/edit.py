"""Edits of a case: each takes a case and returns a new one (cases are frozen).

The application's undo commands, scripts and tests all change cases through
these, so an edit means the same everywhere. Values are SI and radians.
Fields are named by their path in the case file: ``"vehicle.drag_factor"``,
``"occupant.gamma"``, ``"rest.x"``; template fields by ``ds``, ``x``, ``y``,
``roll``, ``yaw`` and ``drag_factor`` (the interval's own μ; None or NaN: the
case's).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

from .case import Case, Occupant, Rest, Slide, Template, Vehicle, seat_from_offsets
from .uncertainty_block import convert_block
from .vehicle import template_path

TEMPLATE_FIELDS = ("ds", "x", "y", "roll", "yaw", "drag_factor")
OPTIONAL_TEMPLATE_FIELDS = ("drag_factor",)
"""Template fields that may be left blank (None): the interval's drag factor."""
SECTIONS = ("vehicle", "occupant", "slide", "rest")


def get_field(case: Case, path: str) -> Any:
    """The value at ``path`` ("title", "units", "path_input" or "section.name")."""
    if "." not in path:
        return getattr(case, path)
    section, name = path.split(".", 1)
    if section not in SECTIONS:
        raise KeyError(path)
    return getattr(getattr(case, section), name)


def set_field(case: Case, path: str, value: Any) -> Case:
    """A copy of ``case`` with the field at ``path`` set to ``value``."""
    if "." not in path:
        if path == "path_input":
            return with_path_input(case, value)
        if path == "units" and value != case.units and (
                case.uncertainty or any(e.uncertainty for e in case.others)):
            others = tuple(dataclasses.replace(e, uncertainty=convert_block(
                e.uncertainty, case.units, value) if e.uncertainty else e.uncertainty)
                for e in case.others)
            return dataclasses.replace(case, units=value, others=others, uncertainty=convert_block(
                case.uncertainty, case.units, value) if case.uncertainty else case.uncertainty)
        return dataclasses.replace(case, **{path: value})
    section, name = path.split(".", 1)
    if section not in SECTIONS:
        raise KeyError(path)
    if section == "occupant" and name in ("lateral", "height"):
        return dataclasses.replace(case, occupant=_seat_offset(case.occupant, name, value))
    changes = {name: value}
    if section == "occupant" and name in ("rho", "phi"):
        changes["offsets"] = None  # the seat is now given as ρ and φ
    part = dataclasses.replace(getattr(case, section), **changes)
    return dataclasses.replace(case, **{section: part})


def _seat_offset(occupant: Occupant, name: str, value: float) -> Occupant:
    """The occupant with one seat offset set [m]: the seat is now given as offsets."""
    lateral = value if name == "lateral" else occupant.lateral
    height = value if name == "height" else occupant.height
    rho, phi = seat_from_offsets(lateral, height)
    return dataclasses.replace(occupant, rho=rho, phi=phi, offsets=(lateral, height))


def set_template_values(case: Case,
                        values: Iterable[tuple[int, str, float | None]]) -> Case:
    """A copy with template fields set: ``(row, field, value)`` triples.

    Rows past the end are added (the new rows copy the last row's angles and
    position and have NaN where nothing was given), so that a pasted block
    longer than the table extends it. A ``drag_factor`` of None or NaN is
    cleared (the interval has the case's drag factor).
    """
    rows = list(case.templates)
    for row, name, value in values:
        if name not in TEMPLATE_FIELDS:
            raise KeyError(name)
        while row >= len(rows):
            rows.append(_blank_template(case.path_input))
        if name in OPTIONAL_TEMPLATE_FIELDS:
            given = None if value is None or math.isnan(value) else float(value)
            rows[row] = dataclasses.replace(rows[row], drag_factor=given)
            continue
        rows[row] = dataclasses.replace(rows[row], **{name: float(math.nan if value is None
                                                                 else value)})
    return dataclasses.replace(case, templates=tuple(rows))


def _blank_template(path_input: str) -> Template:
    nan = math.nan
    return Template(y=nan, roll=nan, yaw=nan, ds=None if path_input == "xy" else nan,
                    x=nan if path_input == "xy" else None)


def insert_templates(case: Case, row: int, count: int = 1) -> Case:
    """A copy with ``count`` templates inserted before ``row``.

    A new row between two templates takes their mean position and angles (half
    the arc length of the row it splits); a row added at the end repeats the
    last template's angles a little further on. Either way the case stays
    solvable when it was.
    """
    rows = list(case.templates)
    row = max(0, min(row, len(rows)))
    for _ in range(count):
        rows.insert(row, _between(case, rows, row))
        if case.path_input != "xy" and row + 1 < len(rows) and row > 0:
            nxt, new = rows[row + 1], rows[row]
            if nxt.ds is not None and new.ds is not None:
                rows[row + 1] = dataclasses.replace(nxt, ds=nxt.ds - new.ds)
    return dataclasses.replace(case, templates=tuple(rows))


def _between(case: Case, rows: Sequence[Template], row: int) -> Template:
    if not rows:
        return Template(y=0.0, roll=0.0, yaw=0.0, ds=None if case.path_input == "xy" else 0.0,
                        x=0.0 if case.path_input == "xy" else None)
    if row == 0:
        first = rows[0]
        return dataclasses.replace(first, ds=0.0 if first.ds is not None else None)
    prev = rows[row - 1]
    if row >= len(rows):
        step = 3.0  # m along the road past the last template
        if case.path_input == "xy":
            return dataclasses.replace(prev, x=(prev.x or 0.0) + step)
        return dataclasses.replace(prev, ds=step)
    nxt = rows[row]

    def mid(a: float | None, b: float | None) -> float | None:
        return None if a is None or b is None else 0.5 * (a + b)

    return Template(y=0.5 * (prev.y + nxt.y), roll=0.5 * (prev.roll + nxt.roll),
                    yaw=0.5 * (prev.yaw + nxt.yaw),
                    ds=None if nxt.ds is None else 0.5 * nxt.ds, x=mid(prev.x, nxt.x),
                    drag_factor=nxt.drag_factor)  # both halves of the interval keep its μ


def delete_templates(case: Case, rows: Iterable[int]) -> Case:
    """A copy without the templates numbered in ``rows``.

    With Δs entry, a deleted template's Δs is added to the next one's, so the
    templates after it keep their places along the path; the first template
    is always the trip point (Δs = 0).
    """
    gone = set(rows)
    kept: list[Template] = []
    carry = 0.0
    for i, tp in enumerate(case.templates):
        if i in gone:
            if tp.ds is not None and i > 0:
                carry += tp.ds
            continue
        if tp.ds is not None:
            ds = 0.0 if not kept else tp.ds + carry
            tp = dataclasses.replace(tp, ds=ds)
        if not kept:  # the new trip point: no interval arrives at it
            tp = dataclasses.replace(tp, drag_factor=None)
        carry = 0.0
        kept.append(tp)
    return dataclasses.replace(case, templates=tuple(kept))


def move_template(case: Case, row: int, offset: int) -> Case:
    """A copy with template ``row`` moved ``offset`` places (−1 up, +1 down).

    The row's values travel with it as typed; the caller shows the result.
    """
    rows = list(case.templates)
    target = row + offset
    if not (0 <= row < len(rows) and 0 <= target < len(rows)):
        return case
    rows.insert(target, rows.pop(row))
    return dataclasses.replace(case, templates=tuple(rows))


def with_path_input(case: Case, path_input: str) -> Case:
    """The same case with templates given as ``"ds_y"`` or ``"xy"``.

    The positions do not move: Δs is the distance between consecutive
    positions, and x advances by √(Δs² − Δy²) along the road.
    """
    if path_input == case.path_input:
        return case
    try:
        path = template_path(case)
    except (TypeError, ValueError):
        path = None
    rows = []
    for i, tp in enumerate(case.templates):
        if path_input == "xy":
            x = float(path.x[i]) if path is not None else math.nan
            rows.append(dataclasses.replace(tp, x=x, ds=None))
        else:
            ds = float(path.ds[i]) if path is not None else math.nan
            rows.append(dataclasses.replace(tp, ds=ds, x=None))
    moved = dataclasses.replace(case, templates=tuple(rows), path_input=path_input)
    if path is not None and path_input == "ds_y" and len(rows):
        # The ds_y frame starts at x = 0: keep the first template where it was
        # by shifting the point of rest with it.
        x0 = float(path.x[0])
        if x0 != 0.0 and np.isfinite(x0):
            moved = dataclasses.replace(moved, rest=dataclasses.replace(
                case.rest, x=case.rest.x - x0))
    return moved


def new_case(units: str = "us") -> Case:
    """A small solvable case to start from: trip, one roll over 30 m, rest."""
    rho, phi = seat_from_offsets(0.5, 0.3)
    templates = (
        Template(y=0.0, roll=0.0, yaw=0.0, ds=0.0),
        Template(y=0.0, roll=-math.pi, yaw=0.0, ds=15.0),
        Template(y=0.0, roll=-2 * math.pi, yaw=0.0, ds=15.0),
    )
    return Case(vehicle=Vehicle(drag_factor=0.5, cg_height=0.8), templates=templates,
                occupant=Occupant(chi=0.0, rho=rho, phi=phi, offsets=(0.5, 0.3)),
                slide=Slide(0.6, 0.9),
                rest=Rest(x=45.0, y=0.0, tolerance=0.6096 if units == "us" else 0.6),
                title="New case", units=units, path_input="ds_y")
