"""Column specifications of Table 1 (templates) and Table 2 (solutions).

One :class:`Column` says for one number its key (the attribute of
:class:`~otm.core.model.result.TemplateRow` or :class:`~otm.core.model.result.Ejection`), its
symbol and name, what it measures, its decimals and whether a user types it.
The text output, the GUI's table, the workbook and the report all read these
lists, so a column is added or changed here only.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..analysis.overrun import Overrun, overruns
from ..model.result import Result, Solution, VehicleSummary
from ..model.units import Quantity, UnitSystem


@dataclass(frozen=True)
class Column:
    """One column of a table.

    key : attribute name on the row object; symbol : short header ("Δt");
    name : what it is, for tooltips and the report; quantity : decides the
    unit; decimals : digits after the point as the paper prints them;
    editable : a template input; magnitude : shown without sign (roll
    numbers and angles in Table 2, as the paper prints them); end_key : for
    a range (a solution's window), the attribute of its other end, shown
    "from–to" in one cell of text and as two numbers in a workbook.
    """

    key: str
    symbol: str
    name: str
    quantity: Quantity
    decimals: int
    editable: bool = False
    magnitude: bool = False
    end_key: str | None = None

    def header(self, system: UnitSystem) -> str:
        """Symbol and unit, e.g. ``Δs (ft)``."""
        unit = system.label(self.quantity)
        return f"{self.symbol} ({unit})" if unit else self.symbol

    def headers(self, system: UnitSystem) -> list[str]:
        """One header per number: the symbol, or "from" and "to" for a range."""
        if self.end_key is None:
            return [self.header(system)]
        unit = system.label(self.quantity)
        suffix = f" ({unit})" if unit else ""
        return [f"{self.symbol} from{suffix}", f"{self.symbol} to{suffix}"]

    def values(self, row: object, system: UnitSystem) -> list[float]:
        """The row's numbers in ``system``'s display unit: one, or a range's two."""
        if self.end_key is None:
            return [self.value(row, system)]
        return [self.value(row, system), self._shown(getattr(row, self.end_key, math.nan),
                                                     system)]

    def unit(self, system: UnitSystem) -> str:
        """The unit's label in ``system`` ("" for pure numbers)."""
        return system.label(self.quantity)

    def value(self, row: object, system: UnitSystem) -> float:
        """The row's value in ``system``'s display unit (NaN where the row has
        none: an ejection that is not a solution has no window)."""
        return self._shown(getattr(row, self.key, math.nan), system)

    def _shown(self, raw: float, system: UnitSystem) -> float:
        shown = system.from_si(float(raw), self.quantity)
        return abs(shown) if self.magnitude else shown

    def text(self, row: object, system: UnitSystem) -> str:
        """The row's value formatted to the column's decimals ("—" if undefined);
        a range as "from–to"."""
        numbers = [format_number(v, self.decimals) for v in self.values(row, system)]
        return "—" if "—" in numbers else "–".join(numbers)


def format_number(value: float, decimals: int) -> str:
    """``value`` with ``decimals`` digits, "—" for NaN, never "-0.0"."""
    if not math.isfinite(value):
        return "—"
    text = f"{value:.{decimals}f}"
    if text.lstrip("-").strip("0.") == "":
        text = text.lstrip("-")
    return text


TEMPLATE_COLUMNS: tuple[Column, ...] = (
    Column("point", "#", "template number (0 = trip)", "none", 0),
    Column("t", "t", "time from trip", "time", 3),
    Column("dt", "Δt", "time from the previous template", "time", 3),
    Column("ds", "Δs", "arc length from the previous template", "length", 1, editable=True),
    Column("x", "x", "CG position along the road (e_F1)", "length", 1, editable=True),
    Column("y", "y", "CG position to the left (e_F2)", "length", 2, editable=True),
    Column("speed", "ṡ", "vehicle speed along the path", "road_speed", 1),
    Column("path_angle", "α", "path angle", "angle", 2),
    Column("roll", "θ", "roll angle, in rolls", "roll", 2, editable=True),
    Column("roll_rate", "dθ/dt", "roll rate θ̇ (backward difference, before κ)", "rate", 1),
    Column("yaw", "ψ", "yaw angle", "angle", 1, editable=True),
    Column("yaw_rate", "dψ/dt", "yaw rate ψ̇ (backward difference)", "rate", 1),
    Column("path_x", "x model", "the model's CG position along e_F1 at t", "length", 1),
    Column("path_y", "y model", "the model's CG position along e_F2 at t", "length", 1),
    Column("drag_factor", "μ", "drag factor of the interval arriving at the template "
           "(blank: the case's drag factor)", "none", 2, editable=True),
)

TABLE1_KEYS = ("point", "dt", "ds", "y", "speed", "path_angle", "roll", "roll_rate", "yaw",
               "yaw_rate")
"""Table 1 of the paper, in its order."""

SOLUTION_COLUMNS: tuple[Column, ...] = (
    Column("roll", "θ", "roll at ejection, in rolls", "roll", 3, magnitude=True),
    Column("roll_angle", "θ", "roll angle at ejection", "angle", 0, magnitude=True),
    Column("vehicle_distance", "s", "vehicle distance from trip along its path", "length", 1),
    Column("vehicle_speed", "ṡ", "vehicle speed at ejection", "road_speed", 1),
    Column("launch_angle", "β", "occupant launch angle above horizontal", "angle", 1),
    Column("ejection_speed", "‖v‖", "occupant ejection speed", "road_speed", 1),
    Column("vertical_landing_speed", "v_z,land", "occupant vertical landing speed",
           "road_speed", 1),
    Column("max_height", "h_max", "occupant maximum height", "length", 2),
    Column("air_distance", "air", "occupant horizontal distance in the air", "length", 1),
    Column("slide_distance", "slide", "occupant slide distance at μ*", "length", 1),
    Column("total_distance", "air+slide", "occupant distance in the air and on the ground",
           "length", 1),
    Column("t", "t", "ejection time from trip", "time", 4),
    Column("mu_slide", "μ*", "occupant–ground friction that best matches the POR", "none", 3),
    Column("miss", "miss", "distance from the actual POR to the computed POR", "length", 2),
    Column("overrun_time", "overrun", "the first time from trip at which the vehicle's "
           "outline covers the occupant on the ground (— if it never does)", "time", 3),
    Column("window_start_roll", "window", "solution window: the roll numbers from and "
           "to which an ejection brings the occupant within the tolerance of the POR", "roll", 3,
           magnitude=True, end_key="window_end_roll"),
)

TABLE2_KEYS = ("roll", "roll_angle", "vehicle_distance", "vehicle_speed", "launch_angle",
               "ejection_speed", "vertical_landing_speed", "max_height", "air_distance",
               "slide_distance", "total_distance")
"""Table 2 of the paper, in its order; the rest of SOLUTION_COLUMNS follows it."""


@dataclass(frozen=True)
class SolutionRow:
    """A solution as Table 2 shows it: its numbers, and those of its overrun
    check (:mod:`otm.core.analysis.overrun`; ``overrun`` None if the vehicle
    never covers the occupant). Every attribute of the solution reads through."""

    solution: Solution
    overrun: Overrun | None

    def __getattr__(self, name: str) -> object:
        if name in ("solution", "overrun"):  # not yet set (a copy being made)
            raise AttributeError(name)
        return getattr(self.solution, name)

    @property
    def overrun_time(self) -> float:
        """The first contact's time from trip [s]; NaN without one."""
        return self.overrun.t if self.overrun is not None else math.nan


def solution_rows(result: Result) -> tuple[SolutionRow, ...]:
    """The result's solutions with their overrun checks, as Table 2's rows."""
    return tuple(SolutionRow(s, o) for s, o in zip(result.solutions, overruns(result),
                                                   strict=True))


def columns(table: tuple[Column, ...], keys: tuple[str, ...]) -> tuple[Column, ...]:
    """The columns of ``table`` named in ``keys``, in that order."""
    by_key = {c.key: c for c in table}
    return tuple(by_key[k] for k in keys)


def template_columns(path_input: str, segments: bool = False) -> tuple[Column, ...]:
    """Table 1's columns for a case that gives Δs and y, or x and y; with
    ``segments`` the drag factor μ of each interval last (after the inputs
    Δs, y, θ, ψ, so that a block of them pasted from a sheet lands as before)."""
    keys: tuple[str, ...] = TABLE1_KEYS if path_input != "xy" else (
        "point", "dt", "x", "y", "ds", "speed", "path_angle", "roll", "roll_rate", "yaw",
        "yaw_rate")
    if segments:
        keys = (*keys, "drag_factor")
    return columns(TEMPLATE_COLUMNS, keys)


def table1_sums(vehicle: VehicleSummary) -> dict[str, float]:
    """The numbers of Table 1's Σ row [SI] by column key: the roll time under
    Δt and the roll distance under Δs."""
    return {"dt": vehicle.roll_time, "ds": vehicle.roll_distance}


def table1_sum_texts(cols: tuple[Column, ...], vehicle: VehicleSummary,
                     system: UnitSystem) -> list[str]:
    """Table 1's Σ row as text in ``system``: "Σ" under the point number, the
    sums (:func:`table1_sums`) to their column's decimals, blanks elsewhere."""
    sums = table1_sums(vehicle)
    return ["Σ" if c.key == "point" else
            format_number(system.from_si(sums[c.key], c.quantity), c.decimals)
            if c.key in sums else "" for c in cols]
