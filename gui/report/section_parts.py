"""Small pieces the report's sections share: counted words, the near misses in
order, two lists side by side, the report's Monte Carlo settings."""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import TYPE_CHECKING, Final

from otm.core.model.result import Minimum

from .table import Col, Table

if TYPE_CHECKING:
    from .sections import Report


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
