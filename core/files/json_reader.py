"""Reading typed values out of a case file's parsed JSON, every problem noted.

:class:`Reader` is shared by the readers of the case file's parts
(:mod:`otm.core.files.case_json`, :mod:`otm.core.files.occupant_json`): each
value it pulls out is converted to SI, and each problem is kept with its place
(``"vehicle.drag_factor"``, ``"occupants[1].occupant.portal"``), so that a file
is read whole and every problem reported at once.
"""

from __future__ import annotations

import json
import math
from typing import Any

from ..model.case import Problem
from ..model.units import Quantity, UnitSystem


class Reader:
    """Pulls typed values out of parsed JSON, noting every problem and warning."""

    def __init__(self, system: UnitSystem) -> None:
        self.system = system
        self.problems: list[Problem] = []
        self.warnings: list[str] = []
        self.absent: set[str] = set()
        self.covered: set[str] = set()

    def problem(self, where: str, message: str, row: int | None = None,
                field: str | None = None) -> None:
        self.covered.add(where)
        # A missing section was reported once; its fields are not reported again.
        if self._under_absent(where):
            return
        self.problems.append(Problem(where, message, row, field))

    def cover(self, *wheres: str) -> None:
        """Note places whose values stand in for a problem already reported."""
        self.covered.update(wheres)

    def covers(self, where: str) -> bool:
        """Whether a problem at ``where`` was reported, or stems from one that was.

        ``"template 3, y"`` is covered by ``"template 3"`` (a row that is not an
        object) and ``"rest.x"`` by a missing ``rest`` section.
        """
        return (where in self.covered or where.split(",")[0] in self.covered
                or where in self.absent or self._under_absent(where))

    def _under_absent(self, where: str) -> bool:
        """Whether ``where`` is a field of a section that is missing."""
        return any(where.startswith(name + ".") for name in self.absent)

    def section(self, data: dict[str, Any], name: str, where: str | None = None
                ) -> dict[str, Any]:
        """The object ``data[name]`` (``where`` names it, by default ``name``)."""
        where = where or name
        value = data.get(name)
        if value is None or not isinstance(value, dict):
            self.problem(where, "is missing" if value is None
                         else f"must be an object {{...}}, not {kind(value)}")
            self.absent.add(where)
            return {}
        return value

    def unknown(self, data: dict[str, Any], known: set[str], where: str) -> None:
        for key in data:
            if key not in known:
                self.warnings.append(f"{where}{key}: unknown field, ignored")

    def number(self, data: dict[str, Any], key: str, where: str, quantity: Quantity,
               default: float | None = None, row: int | None = None) -> float:
        """The SI value of ``data[key]``; NaN (and a problem) if it is unusable."""
        if key not in data or data[key] is None:
            if default is not None:
                return default
            self.problem(where, "is missing", row, key)
            return math.nan
        value = data[key]
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            self.problem(where, f"{show(value)} is not a number", row, key)
            return math.nan
        try:
            number = float(value)
        except OverflowError:  # an integer beyond the float range
            number = math.inf
        if not math.isfinite(number):
            self.problem(where, f"{show(value)} is not a finite number", row, key)
            return math.nan
        return self.system.to_si(number, quantity)

    def optional(self, data: dict[str, Any], key: str, where: str, quantity: Quantity,
                 row: int | None = None) -> float | None:
        """The SI value of an optional ``data[key]``; None if it is absent or null."""
        if data.get(key) is None:
            return None
        return self.number(data, key, where, quantity, row=row)

    def choice(self, data: dict[str, Any], key: str, where: str, options: tuple[str, ...],
               default: str) -> str:
        value = data.get(key, default)
        if value not in options:
            self.problem(where, f"{show(value)} is not one of {', '.join(options)}")
            return default
        return str(value)

    def flag(self, data: dict[str, Any], key: str, where: str, default: bool) -> bool:
        value = data.get(key, default)
        if not isinstance(value, bool):
            self.problem(where, f"{show(value)} must be true or false")
            return default
        return value


def kind(value: object) -> str:
    if isinstance(value, list):
        return "a list"
    if isinstance(value, str):
        return "a string"
    if isinstance(value, dict):
        return "an object"
    return show(value)


def show(value: object) -> str:
    text = json.dumps(value, ensure_ascii=False) if jsonable(value) else repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


def jsonable(value: object) -> bool:
    try:
        json.dumps(value)
    except (TypeError, ValueError):
        return False
    return True
