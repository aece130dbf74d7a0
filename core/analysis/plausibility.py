"""Plausibility: values a real rollover rarely has, as warnings (the case still solves).

:func:`check` looks at a solved case and lists every input or derived value
outside the range that rollover reconstructions usually see. Each
:class:`PlausibilityWarning` names the field or the template row, the value
and the usual range, in the case's units (US: ft, mph; SI: m, km/h). A
warning is not an error: an unusual surface or vehicle can be right, and the
case is solved as it is. The errors, values the model cannot take at all,
are :func:`otm.core.model.case.validate`'s; this is the softer layer below them, and
it is meant for a case that validates.

The ranges and where they come from (docs/plausibility.md explains them to
users):

* **Trip speed ṡ0 (Eq 1), 10–120 mph (16–193 km/h).** An engineering
  judgement, wide on purpose. The FMVSS 208 dolly rollover test trips at
  30 mph (48 km/h), the dolly rollovers of Orlowski et al. (1985, SAE 851734)
  at 32 mph; the staged dolly rollovers on soil that Rose and
  Beauchamp (2009, SAE 2009-01-0093) analyse were launched at about 43 mph;
  reconstructed highway rollovers are mostly 40–80 mph. A trip speed below
  10 mph or above 120 mph nearly always comes from a drag factor or Δs typed
  in the wrong unit (metres read as feet give the paper's 68 mph case
  38 mph).
* **Drag factor μ (Eqs 1–5), 0.25–0.9.** Rollover drag factors are
  typically 0.4–0.5 (the staged rollovers the paper cites, Orlowski et al.
  1985 and Cooperrider et al. 1998; the paper's own reconstruction uses 0.5);
  Luepke's 2007 dolly rollovers on desert soil averaged 0.52–0.53 g, and a
  filmed real-world rollover decelerated at between 0.2 and 0.6 g over its
  course (both as summarised by Rose and Beauchamp 2009). The band 0.25–0.9
  around them is an engineering judgement: it flags a tyre–road friction
  (0.7–1.0, not a rollover's) or a factor of ten, not an unusual surface.
* **Occupant slide friction μ_slide (Eq 38), 0.3–1.3.** Funk and Luepke
  (2007, SAE 2007-01-0742), cited by the paper, found 0.56–1.24 for an articulated dummy
  sliding on the ground (modified average 0.66); the paper uses 0.6–0.9.
  The margins below 0.56 and above 1.24 are an engineering judgement that
  leaves room for slippery ground (the paper's ice plant, ice, wet grass).
* **Roll rate after κ, at most 1,000 °/s at any template.** Peak roll rates
  of staged rollovers are a few hundred degrees per second (the paper's
  case peaks at 530 °/s); 1,000 °/s is an engineering bound above them. A
  higher one comes from two templates too close in time for their roll.
* **Roll-rate scale κ (Eq 10), 0.7–1.4.** An engineering judgement: κ
  corrects the integral of the templates' backward-difference roll rates to
  the roll between the first and the last template (the paper's case needs
  0.907). A κ far from 1 means the rates and the roll angles disagree,
  usually because of a mistyped roll or Δs, or very uneven template spacing.
* **Template steps: at most half a roll (180°) of roll and 90° of yaw
  between neighbouring templates.** An engineering judgement from how
  templates are drawn: the model interpolates roll and yaw linearly between
  templates, and reconstruction diagrams place them every quarter roll or
  so (the paper's Table 1 steps a quarter roll and at most 33° of yaw).
  A bigger step hides the motion between the templates, or is a typing
  error: a yaw written as 170° after −170° (a 340° step) where the vehicle
  turned 20°.
* **A roll lasting at most 15 s and 600 ft (183 m).** An engineering
  judgement: staged four-roll tests cover about 115–120 ft in a few
  seconds (Rose and Beauchamp 2009) and the paper's case 310 ft in 6.2 s; a
  longer one usually has a drag factor too low or a Δs in the wrong unit.
* **The occupant's point of rest within 150 ft (46 m) of some computed
  landing point.** An engineering judgement: with slide friction 0.6–0.9 an
  occupant ejected at highway speed slides tens of feet, rarely 100 (the
  paper's longest slide is 141 ft). A point of rest farther than 150 ft from
  every admissible landing point is most often given in another frame (the
  frame's origin is the trip point, e_F1 along the road, e_F2 to the left)
  or in the other unit.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from typing import Final

import numpy as np

from ..model.result import Result
from ..model.units import FOOT, MPH, Quantity, UnitSystem, unit_system


@dataclass(frozen=True)
class PlausibilityWarning:
    """One value outside its usual range.

    ``where`` names the place as a user sees it, as :class:`otm.core.model.case.Problem`
    does (``"vehicle.drag_factor"``, ``"template 3, roll"``, ``"trip speed"``);
    ``row`` and ``field`` let the template table find the cell; ``paths`` are
    the case-file fields the warning is about (for a form to mark them), none
    for a derived value; ``rule`` is the rule's name (:data:`RULES`).
    """

    where: str
    message: str
    rule: str
    row: int | None = None
    field: str | None = None
    paths: tuple[str, ...] = ()

    def __str__(self) -> str:
        return f"{self.where}: {self.message}"


@dataclass(frozen=True)
class Range:
    """A usual range [SI, radians] of a quantity (the module's docstring says
    what each rests on)."""

    low: float
    high: float
    quantity: Quantity


TRIP_SPEED: Final = Range(10.0 * MPH, 120.0 * MPH, "road_speed")
DRAG_FACTOR: Final = Range(0.25, 0.9, "none")
SLIDE_MU: Final = Range(0.3, 1.3, "none")
ROLL_RATE: Final = Range(0.0, math.radians(1000.0), "rate")
KAPPA: Final = Range(0.7, 1.4, "none")
ROLL_STEP: Final = Range(0.0, math.pi, "roll")
YAW_STEP: Final = Range(0.0, math.radians(90.0), "angle")
ROLL_TIME: Final = Range(0.0, 15.0, "time")
ROLL_DISTANCE: Final = Range(0.0, 600.0 * FOOT, "length")
REST_TO_LANDING: Final = Range(0.0, 150.0 * FOOT, "length")

SLACK: Final = 1.0 + 1e-9
"""A limit is inclusive: a step typed as exactly 90° (−188° after −98°) is not
above it because of the degrees' conversion to radians."""

RULES: Final = ("trip_speed", "drag_factor", "slide_mu", "roll_rate", "kappa", "roll_step",
                "yaw_step", "roll_time", "roll_distance", "rest_distance")
"""Every rule's name, in the order :func:`check` lists their warnings."""


def check(result: Result) -> list[PlausibilityWarning]:
    """Every value of ``result.case`` and ``result`` outside its usual range, in
    the order of :data:`RULES` (templates in order within a rule)."""
    case = result.case
    system = unit_system(case.units)
    show = _Shower(system)
    warnings: list[PlausibilityWarning] = []
    v = result.vehicle

    if not TRIP_SPEED.low <= v.trip_speed <= TRIP_SPEED.high:
        warnings.append(PlausibilityWarning(
            "trip speed", f"{show.value(v.trip_speed, 'road_speed')} is outside the usual "
            f"{show.range(TRIP_SPEED)} of a rollover; check the drag factor and the "
            "templates' distances and their unit", "trip_speed"))
    drag = case.vehicle.drag_factor
    if not DRAG_FACTOR.low <= drag <= DRAG_FACTOR.high:
        warnings.append(PlausibilityWarning(
            "vehicle.drag_factor", f"{drag:.3g} is outside the usual {show.range(DRAG_FACTOR)} "
            "of a rolling vehicle (0.4–0.5 is typical)", "drag_factor",
            paths=("vehicle.drag_factor",)))
    for i, tp in enumerate(case.templates):
        own = tp.drag_factor
        if own is not None and not DRAG_FACTOR.low <= own <= DRAG_FACTOR.high:
            warnings.append(PlausibilityWarning(
                f"template {i}, drag_factor", f"{own:.3g} is outside the usual "
                f"{show.range(DRAG_FACTOR)} of a rolling vehicle (0.4–0.5 is typical on the "
                "road, more on soft ground)", "drag_factor", row=i, field="drag_factor"))
    for name, mu in (("slide.mu_min", case.slide.mu_min), ("slide.mu_max", case.slide.mu_max)):
        if not SLIDE_MU.low <= mu <= SLIDE_MU.high:
            warnings.append(PlausibilityWarning(
                name, f"{mu:.3g} is outside the usual {show.range(SLIDE_MU)} of an occupant "
                "sliding on the ground (0.56–1.24 measured, Funk & Luepke 2007)", "slide_mu",
                paths=(name,)))

    kappa = v.roll_rate_scale
    for row in result.templates:
        rate = abs(row.roll_rate * kappa)
        if rate > ROLL_RATE.high:
            where = "vehicle.initial_roll_rate" if row.point == 0 else f"template {row.point}, roll"
            warnings.append(PlausibilityWarning(
                where, f"the roll rate{' after κ' if kappa != 1.0 else ''} is "
                f"{show.value(rate, 'rate', 0)}, above the usual {show.limit(ROLL_RATE, 0)}",
                "roll_rate", row=None if row.point == 0 else row.point,
                field=None if row.point == 0 else "roll",
                paths=("vehicle.initial_roll_rate",) if row.point == 0 else ()))
    kappa_eq10 = v.roll_rate_scale_eq10
    if not KAPPA.low <= kappa_eq10 <= KAPPA.high:
        applied = "applied" if case.vehicle.scale_roll_rate else "not applied"
        warnings.append(PlausibilityWarning(
            "roll-rate scale κ", f"κ = {kappa_eq10:.3g} (Eq 10, {applied}) is outside the "
            f"usual {show.range(KAPPA)}: the templates' roll rates and roll angles disagree; "
            "check the rolls and the distances", "kappa", paths=("vehicle.scale_roll_rate",)))

    rows = result.templates
    for before, row in itertools.pairwise(rows):
        step = abs(row.roll - before.roll)
        if step > ROLL_STEP.high * SLACK:
            warnings.append(PlausibilityWarning(
                f"template {row.point}, roll", f"rolls {show.value(step, 'roll', 2)} from "
                f"template {before.point}, more than the usual {show.limit(ROLL_STEP, 1)} "
                "between templates", "roll_step", row=row.point, field="roll"))
    for before, row in itertools.pairwise(rows):
        step = abs(row.yaw - before.yaw)
        if step > YAW_STEP.high * SLACK:
            warnings.append(PlausibilityWarning(
                f"template {row.point}, yaw", f"yaws {show.value(step, 'angle', 0)} from "
                f"template {before.point}, more than the usual {show.limit(YAW_STEP, 0)} "
                "between templates (write yaw continuously: −190° rather than 170°)",
                "yaw_step", row=row.point, field="yaw"))

    if v.roll_time > ROLL_TIME.high:
        warnings.append(PlausibilityWarning(
            "roll time", f"{show.value(v.roll_time, 'time', 1)} is longer than the usual "
            f"{show.limit(ROLL_TIME, 0)} of a rollover; check the drag factor", "roll_time"))
    if v.roll_distance > ROLL_DISTANCE.high:
        warnings.append(PlausibilityWarning(
            "roll distance", f"{show.value(v.roll_distance, 'length', 0)} is longer than the "
            f"usual {show.limit(ROLL_DISTANCE, 0)} of a rollover; check the templates' "
            "distances and their unit", "roll_distance"))

    nearest = _nearest_landing(result)
    if nearest is not None and nearest > REST_TO_LANDING.high:
        rest = case.rest
        warnings.append(PlausibilityWarning(
            "rest", f"the point of rest ({show.value(rest.x, 'length', 1, unit=False)}, "
            f"{show.value(rest.y, 'length', 1, unit=False)}) {system.label('length')} is "
            f"{show.value(nearest, 'length', 0)} from "
            f"the nearest computed landing point, more than the usual "
            f"{show.limit(REST_TO_LANDING, 0)} an occupant slides; check its frame (origin "
            "at the trip point, x along the road, y to the left) and its unit",
            "rest_distance", paths=("rest.x", "rest.y")))
    return warnings


def _nearest_landing(result: Result) -> float | None:
    """Distance [m] from the point of rest to the nearest admissible landing
    point, or None where no ejection is admissible."""
    c = result.curves
    x, y = np.asarray(c.land_x, dtype=float), np.asarray(c.land_y, dtype=float)
    ok = np.isfinite(x) & np.isfinite(y)
    if not ok.any():
        return None
    rest = result.case.rest
    return float(np.min(np.hypot(x[ok] - rest.x, y[ok] - rest.y)))


@dataclass(frozen=True)
class _Shower:
    """Values and ranges as the case's units show them."""

    system: UnitSystem

    def value(self, si: float, quantity: Quantity, decimals: int = 1,
              unit: bool = True) -> str:
        shown = self.system.from_si(si, quantity)
        text = f"{shown:,.{decimals}f}".replace("-", "−")
        label = self.system.label(quantity)
        if quantity == "roll":
            label = "roll" if abs(shown) == 1.0 else "rolls"
        return f"{text} {label}" if unit and label else text

    def _number(self, si: float, quantity: Quantity) -> str:
        shown = self.system.from_si(si, quantity)
        return f"{shown:,.3g}" if abs(shown) < 1000 else f"{shown:,.0f}"

    def range(self, r: Range) -> str:
        label = self.system.label(r.quantity)
        text = f"{self._number(r.low, r.quantity)}–{self._number(r.high, r.quantity)}"
        return f"{text} {label}" if label else text

    def limit(self, r: Range, decimals: int) -> str:
        """The upper limit alone, e.g. "1,000 deg/s" or "half a roll"."""
        if r.quantity == "roll" and r.high == math.pi:
            return "half a roll"
        return self.value(r.high, r.quantity, decimals)
