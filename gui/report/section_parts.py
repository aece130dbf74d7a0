"""Small pieces the report's sections share: counted words, the near misses in
order and their table, a column's header lines, two lists side by side, the
report's Monte Carlo settings."""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import TYPE_CHECKING, Final

from otm.core.files.tables import Column, format_number
from otm.core.model.result import Minimum
from otm.core.model.units import UnitSystem

from .table import Col, Table

if TYPE_CHECKING:
    from .document import Report


MC_DRAWS: Final = 2000
MC_SEED: Final = 1
"""The report's Monte Carlo: a fixed seed, so the same case gives the same report."""


def plural(n: int, word: str, many: str | None = None) -> str:
    return f"{n} {word}" if n == 1 else f"{n} {many or word + 's'}"


def near_misses(report: Report, limit: int | None = None) -> list[Minimum]:
    ranked = sorted(report.result.near_misses, key=lambda m: m.miss)
    return ranked[:limit] if limit is not None else ranked


def side_by_side(cols: Sequence[Col], left: Sequence[Sequence[str]],
                  right: Sequence[Sequence[str]], right_label: str, caption: str) -> Table:
    """One table holding two lists side by side (``cols`` twice), split as one."""
    second = [dataclasses.replace(cols[0], header=(right_label, *cols[0].header[1:])),
              *cols[1:]]
    blank = [""] * len(cols)
    rows = [[*(left[k] if k < len(left) else blank), *(right[k] if k < len(right) else blank)]
            for k in range(max(len(left), len(right)))]
    return Table([*cols, *second], rows, caption=caption, stretch=False)


def column_header(col: Column, system: UnitSystem, word: str | None = None) -> tuple[str, ...]:
    """A column's header lines: an optional word, the symbol, the unit in brackets."""
    unit = col.unit(system)
    return ((word,) if word else ()) + (col.symbol,) + ((f"({unit})",) if unit else ())


def near_miss_table(report: Report, misses: Sequence[Minimum], caption: str) -> Table:
    """Local minima of the miss that are not solutions."""
    length = report.unit("length")
    cols = (Col(("#",)), Col(("θ", "(roll #)")), Col(("t", "(s)")),
            Col(("miss", f"({length})")), Col(("μ*",)),
            Col(("computed POR", f"x ({length})")), Col(("", f"y ({length})")))
    rows = [[str(i), format_number(abs(m.roll_number), 3), format_number(m.t, 4),
             report.show(m.miss, "length", 1), format_number(m.mu_slide, 3),
             report.show(m.rest_x, "length", 1), report.show(m.rest_y, "length", 1)]
            for i, m in enumerate(misses, 1)]
    return Table(cols, rows, caption=caption, stretch=False)
