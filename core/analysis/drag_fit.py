"""The single drag factor that gives a known trip speed.

A reconstruction often knows the trip speed independently (from the
pre-trip tyre marks, a crash data recorder); the paper asks that the trip
speed, at a minimum, be verified. Without drag-factor segments the trip
speed of Eq 1, ṡ0 = √(2μgΔs), gives it at once:

    μ = ṡ0² / (2 g Δs).

With segments (:mod:`otm.core.model.segments`), the case's μ applies to the
intervals without a drag factor of their own, Σ_free Δs_j, and the others keep
theirs, so ṡ0² = 2g(μ Σ_free Δs_j + Σ_own μ_j Δs_j), again linear in μ:

    μ = (ṡ0² / (2g) − Σ_own μ_j Δs_j) / Σ_free Δs_j.

Because ṡ0² is linear in μ, the model's own ṡ0
(:class:`otm.core.model.vehicle.VehicleMotion`) at the two ends of the drag
factor's range gives the same μ by interpolating ṡ0², whatever the model's
rounding; one more interpolation from there takes up what is left (no general
root finder is needed, and the program does not carry scipy for it). A known
speed the free intervals cannot reach within the drag factor's limits is an
error that says why.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from ..model.case import Case, CaseError, Problem, check
from ..model.limits import MAX_DRAG_FACTOR, MIN_DRAG_FACTOR
from ..model.units import G, unit_system
from ..model.vehicle import VehicleMotion


@dataclass(frozen=True)
class DragFit:
    """The fitted drag factor [-], the trip speed it gives and the one it was
    fitted to [m/s], the case's drag factor and trip speed before, and the
    case with the fitted drag factor (``case``)."""

    drag_factor: float
    trip_speed: float
    target: float
    before_drag_factor: float
    before_trip_speed: float
    case: Case


def _with_drag(case: Case, mu: float) -> Case:
    return dataclasses.replace(case, vehicle=dataclasses.replace(case.vehicle, drag_factor=mu))


def fit_drag_factor(case: Case, trip_speed: float | None = None) -> DragFit:
    """The case's drag factor μ that makes the model's trip speed ``trip_speed``
    [m/s] (default: the case's ``vehicle.known_trip_speed``).

    Raises CaseError if the case cannot be solved, gives no known speed, or no
    μ within the limits (0.01 to 5) gives it.
    """
    check(case)
    target = case.vehicle.known_trip_speed if trip_speed is None else trip_speed
    where = "vehicle.known_trip_speed" if trip_speed is None else "--trip-speed"
    if target is None:
        raise CaseError([Problem(where, "is not given: the case has no known trip speed "
                                 "to fit the drag factor to")])
    if not (np.isfinite(target) and target > 0):
        raise CaseError([Problem(where, f"must be a speed greater than 0 (is {target:g} m/s)")])
    free = [i for i, tp in enumerate(case.templates) if i > 0 and tp.drag_factor is None]
    if not free:
        raise CaseError([Problem("templates", "every interval has a drag factor of its own, so "
                                 "the case's drag factor changes nothing; clear one or more "
                                 "of the templates' μ")])
    before = VehicleMotion(case)

    def gap(mu: float) -> float:
        return VehicleMotion(_with_drag(case, mu)).trip_speed - target

    system = unit_system(case.units)
    low, high = gap(MIN_DRAG_FACTOR), gap(MAX_DRAG_FACTOR)
    if low > 0 or high < 0:
        bound, word = (MIN_DRAG_FACTOR, "least") if low > 0 else (MAX_DRAG_FACTOR, "largest")
        speed = (low if low > 0 else high) + target
        unit = system.label("road_speed")
        raise CaseError([Problem(where, (
            f"{system.from_si(target, 'road_speed'):.1f} {unit} cannot be reached: even the "
            f"{word} drag factor, {bound:g}, gives {system.from_si(speed, 'road_speed'):.1f} "
            f"{unit}"))])
    ds = before.ds
    own = sum(float(before.drag_factors[i] * ds[i]) for i in range(1, len(ds)) if i not in free)
    mu = (target**2 / (2.0 * G) - own) / float(np.sum(ds[free]))
    mu = min(max(mu, MIN_DRAG_FACTOR), MAX_DRAG_FACTOR)
    # ṡ0² = a + b μ: interpolate it between two evaluations, twice at most.
    lo_mu, lo_sq = MIN_DRAG_FACTOR, (low + target) ** 2
    for _ in range(2):
        miss = gap(mu)
        if abs(miss) <= 1e-12 * target:
            break
        sq = (miss + target) ** 2
        if sq == lo_sq:
            break
        mu_next = mu + (target**2 - sq) * (mu - lo_mu) / (sq - lo_sq)
        lo_mu, lo_sq = mu, sq
        mu = min(max(mu_next, MIN_DRAG_FACTOR), MAX_DRAG_FACTOR)
    fitted = _with_drag(case, mu)
    return DragFit(drag_factor=mu, trip_speed=VehicleMotion(fitted).trip_speed, target=target,
                   before_drag_factor=case.vehicle.drag_factor,
                   before_trip_speed=before.trip_speed, case=fitted)


def fit_report(fit: DragFit, units: str) -> str:
    """The fit in a sentence, in the case's units."""
    system = unit_system(units)
    unit = system.label("road_speed")

    def speed(value: float) -> str:
        return f"{system.from_si(value, 'road_speed'):.1f} {unit}"

    return (f"Drag factor {fit.drag_factor:.4f} gives the trip speed {speed(fit.target)} "
            f"(the case's {fit.before_drag_factor:g} gives {speed(fit.before_trip_speed)}).\n")


def fit_to_json(fit: DragFit) -> dict[str, float]:
    """The fit as JSON data, SI units."""
    return {"drag_factor": fit.drag_factor, "trip_speed_mps": fit.trip_speed,
            "target_trip_speed_mps": fit.target, "case_drag_factor": fit.before_drag_factor,
            "case_trip_speed_mps": fit.before_trip_speed}
