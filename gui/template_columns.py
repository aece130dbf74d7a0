"""The template table's columns: which the user types, which are computed, their headers.

The columns themselves are :func:`otm.core.files.tables.template_columns` of
the case's ``path_input``; the typed ones are :func:`input_keys` (Δs or x, y,
θ, ψ and the interval's drag factor μ), the rest come from the result.
"""

from __future__ import annotations

from otm.core import Case
from otm.core.files.tables import Column
from otm.core.model.units import UnitSystem

POINT, TYPED, DERIVED = range(3)
"""What a template column holds: the point's number, a typed input, a computed number."""


def has_segments(case: Case) -> bool:
    """Whether a template of ``case`` has a drag factor of its own."""
    return any(tp.drag_factor is not None for tp in case.templates)


def input_keys(path_input: str) -> tuple[str, ...]:
    """The template fields a user types for ``path_input`` ("ds_y" or "xy"); the
    last, the interval's drag factor μ, may be left blank (the case's)."""
    lead = "x" if path_input == "xy" else "ds"
    return (lead, "y", "roll", "yaw", "drag_factor")


def column_kind(col: Column, inputs: set[str] | tuple[str, ...]) -> int:
    """:data:`POINT`, :data:`TYPED` or :data:`DERIVED` for ``col`` given the typed ``inputs``."""
    return POINT if col.key == "point" else TYPED if col.key in inputs else DERIVED


def header_text(col: Column, system: UnitSystem) -> str:
    """The column's header: its symbol above its unit, which keeps columns narrow."""
    unit = col.unit(system)
    return f"{col.symbol}\n({unit})" if unit else col.symbol


def header_tip(col: Column, system: UnitSystem, typed: bool) -> str:
    """The header's tooltip: the column's name, unit and whether it is typed."""
    kind = "typed" if typed else "computed (read-only)"
    unit = col.unit(system)
    return f"{col.name}{f' [{unit}]' if unit else ''}; {kind}"
