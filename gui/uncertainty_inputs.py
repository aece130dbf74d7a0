"""The uncertain inputs the Monte Carlo panel edits: which inputs a case's
uncertainty block may name, their values in the case's units, the entries
of the block, their defaults and conversions, and the block's table."""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Final

from PySide6.QtCore import QSize, Qt
from PySide6.QtGui import QWheelEvent
from PySide6.QtWidgets import (
    QComboBox,
    QTableWidget,
    QWidget,
)

from otm.core import Case, CaseError, Problem
from otm.core.analysis.uncertainty_specs import specs_of
from otm.core.files.casefile import read_example
from otm.core.model.edit import get_field
from otm.core.model.uncertainty_block import key_quantity
from otm.core.model.units import Quantity, UnitSystem

from .case_numbers import NUMBERS


@dataclass(frozen=True)
class InputSpec:
    """One input the block may vary.

    key : its path in the case file (the block's key); label : what the
    table shows; quantity : decides its unit; group : a whole-block key
    (``templates.position`` ...) that jitters many values around their own,
    normal only; nominal_text : what the "case value" column says for a group.
    """

    key: str
    label: str
    quantity: Quantity
    group: bool = False
    nominal_text: str = ""


GROUP_INPUTS: Final = (
    InputSpec("templates.position", "Template positions", "length", True, "each x, y"),
    InputSpec("templates.roll", "Template rolls", "roll", True, "each roll"),
    InputSpec("templates.yaw", "Template yaws", "angle", True, "each yaw"),
    InputSpec("rest.position", "Rest position", "length", True, "x and y"),
)


INPUTS: Final[tuple[InputSpec, ...]] = (
    *(InputSpec(n.path, n.name, n.quantity) for n in NUMBERS
      if n.path not in ("vehicle.length", "vehicle.width")),  # they change no solution
    *GROUP_INPUTS,
)
"""The inputs the input column offers, in its order."""


INPUT_BY_KEY: Final = {s.key: s for s in INPUTS}


PARAMETERS: Final = ("min", "mode", "max", "sd")
"""The parameter columns, each used by some distributions (core DISTRIBUTIONS)."""


COLUMNS: Final = ("Input", "Distribution", *PARAMETERS, "Unit", "Case value")


INPUT_COLUMN, DIST_COLUMN, UNIT_COLUMN, NOMINAL_COLUMN = 0, 1, 6, 7


DEFAULT_SD_SI: Final[dict[Quantity, float]] = {
    "length": 0.3048, "angle": math.radians(5.0), "roll": 0.02 * 2 * math.pi,
    "rate": math.radians(5.0), "speed": 0.3048, "road_speed": 0.44704, "time": 0.01,
    "none": 0.05}
"""A new row's standard deviation [SI] for each quantity (at most 10 % of the
case's value when that is not 0)."""


def input_spec(case: Case, key: str) -> InputSpec | None:
    """The :class:`InputSpec` of ``key``, also for ``templates.<i>.<field>``;
    None for a key the panel does not know (it is still shown, and red)."""
    if key in INPUT_BY_KEY:
        return INPUT_BY_KEY[key]
    parts = key.split(".")
    quantity = key_quantity(key)
    if len(parts) == 3 and parts[0] == "templates" and parts[1].isdigit() \
            and quantity is not None:
        name = "drag factor μ" if parts[2] == "drag_factor" else parts[2]
        return InputSpec(key, f"Template {parts[1]} {name}", quantity)
    return None


def offered_inputs(case: Case) -> tuple[InputSpec, ...]:
    """What the input column offers for ``case``: :data:`INPUTS`, then the drag
    factor of each template interval that has one of its own (a segment's μ)."""
    segments = [input_spec(case, f"templates.{i}.drag_factor")
                for i, t in enumerate(case.templates) if t.drag_factor is not None]
    return (*INPUTS, *(s for s in segments if s is not None))


def nominal_value(case: Case, key: str, system: UnitSystem) -> float | None:
    """The case's own value of input ``key`` in ``system``'s units (None for a
    group key or a key without one)."""
    spec = input_spec(case, key)
    if spec is None or spec.group:
        return None
    try:
        parts = key.split(".")
        if parts[0] == "templates":
            raw = getattr(case.templates[int(parts[1])], parts[2])
            if raw is None and parts[2] == "drag_factor":  # the interval has the case's
                raw = case.vehicle.drag_factor
        else:
            raw = get_field(case, key)
    except (AttributeError, IndexError, KeyError, ValueError):
        return None
    if raw is None or not isinstance(raw, (int, float)):
        return None
    return system.from_si(float(raw), spec.quantity)


def rounded(value: float, digits: int = 3) -> float:
    """``value`` to ``digits`` significant digits (a tidy number to show)."""
    return float(f"{value:.{digits}g}") if math.isfinite(value) and value else value


def default_sd(case: Case, key: str, system: UnitSystem) -> float:
    """A new row's sd in ``system``'s units: the quantity's default, at most
    10 % of the case's value."""
    spec = input_spec(case, key)
    quantity: Quantity = spec.quantity if spec is not None else "none"
    sd = system.from_si(DEFAULT_SD_SI[quantity], quantity)
    nominal = nominal_value(case, key, system)
    if nominal:
        sd = min(sd, 0.1 * abs(nominal)) if quantity != "none" else 0.1 * abs(nominal)
    return rounded(sd, 2)


def as_number(value: object) -> float | None:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return None
    return float(value) if math.isfinite(value) else None


def convert_entry(case: Case, key: str, entry: object, dist: str,
                  system: UnitSystem) -> dict[str, Any]:
    """``entry`` as a ``dist`` distribution of about the same spread.

    normal → uniform or triangular: the case's value ± 2 sd (mode at the
    case's value); uniform or triangular → normal: sd = (max − min) / 4;
    uniform ↔ triangular keeps the bounds (mode at the case's value, kept
    inside them). Missing or invalid numbers start from the defaults.
    """
    old = dict(entry) if isinstance(entry, Mapping) else {}
    nominal = nominal_value(case, key, system) or 0.0
    lo, hi = as_number(old.get("min")), as_number(old.get("max"))
    sd = as_number(old.get("sd"))
    if old.get("dist") in ("uniform", "triangular") and lo is not None and hi is not None:
        low, high = min(lo, hi), max(lo, hi)
        spread = (high - low) / 4.0
    else:
        spread = sd if sd is not None and sd > 0 else default_sd(case, key, system)
        low, high = rounded(nominal - 2 * spread, 4), rounded(nominal + 2 * spread, 4)
    if dist == "normal":
        return {"dist": "normal", "sd": rounded(spread, 3)}
    if dist == "uniform":
        return {"dist": "uniform", "min": low, "max": high}
    mode = as_number(old.get("mode"))
    if mode is None or not low <= mode <= high:
        mode = nominal if low <= nominal <= high else rounded(0.5 * (low + high), 4)
    return {"dist": "triangular", "min": low, "mode": mode, "max": high}


def new_entry(case: Case, key: str, system: UnitSystem) -> dict[str, Any]:
    """The entry of a newly added input: normal with :func:`default_sd`."""
    return {"dist": "normal", "sd": default_sd(case, key, system)}


def block_problems(case: Case) -> list[Problem]:
    """What :func:`otm.core.analysis.uncertainty_specs.specs_of` finds wrong with the
    case's block."""
    try:
        specs_of(case)
    except CaseError as error:
        return list(error.problems)
    return []


@functools.cache
def _example_scene() -> tuple[Any, ...]:
    case = read_example()[0]
    return case.templates, case.units, case.path_input


def is_example_scene(case: Case) -> bool:
    """Whether ``case`` is the bundled paper case's scene (its templates and
    units), so that :data:`otm.core.analysis.uncertainty_specs.EXAMPLE_UNCERTAINTY` fits it."""
    return (case.templates, case.units, case.path_input) == _example_scene()


class TableComboBox(QComboBox):
    """A combo box in a table cell: the wheel turns it only while it has focus,
    so scrolling the table never changes an input by accident."""

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setFocusPolicy(Qt.FocusPolicy.StrongFocus)

    def wheelEvent(self, event: QWheelEvent) -> None:  # noqa: N802 (Qt's name)
        if self.hasFocus():
            super().wheelEvent(event)
        else:
            event.ignore()


class BlockTable(QTableWidget):
    """The block's table: it asks for the height of its rows (at least 4, at most 9)."""

    def height_for(self, rows: int) -> int:
        """Pixels for the header, ``rows`` rows and the horizontal scroll bar."""
        return (self.horizontalHeader().sizeHint().height()
                + rows * self.verticalHeader().defaultSectionSize()
                + self.horizontalScrollBar().sizeHint().height() + 2 * self.frameWidth())

    def sizeHint(self) -> QSize:  # noqa: N802 (Qt's name)
        hint = super().sizeHint()
        hint.setHeight(self.height_for(min(max(self.rowCount(), 4), 9)))
        return hint
