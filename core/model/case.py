"""A case: one rollover and its ejected occupants; frozen values in SI and radians.

A :class:`Case` is the whole document. Its ``occupant``, ``slide`` and
``rest`` are its first occupant's, so that everything that solves a case
solves that one; ``others`` holds the other occupants
(:mod:`otm.core.model.occupants` gives each as a single-occupant case).
It is built by the file readers, by the GUI's undo commands
(``dataclasses.replace``) or by a script, and never changed in place.
:func:`validate` lists every problem it has, each naming the template point
or the field and what is wrong; :func:`check` raises :class:`CaseError` with
that list.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from . import limits
from .segments import own_drag_factors
from .units import UNIT_NAMES, US, Quantity, UnitSystem, tidy, unit_system

PathModel = Literal["interpolated", "polyline"]
PathInput = Literal["ds_y", "xy"]
Portal = Literal["leading", "trailing"]

PATH_MODELS = ("interpolated", "polyline")
PATH_INPUTS = ("ds_y", "xy")
PORTALS = ("leading", "trailing")


@dataclass(frozen=True)
class Problem:
    """One thing wrong with a case.

    ``where`` names the place as a user sees it: ``"vehicle.drag_factor"``,
    ``"template 3, ds"`` (templates are numbered from 0 like Table 1's
    points), a workbook's cell (``"Case!B12"``) or ``"file"``. ``row`` and
    ``field`` let a table find the cell; with no ``row``, ``field`` may name the
    case's field a workbook cell holds (``"vehicle.cg_height"``).
    """

    where: str
    message: str
    row: int | None = None
    field: str | None = None

    def __str__(self) -> str:
        return f"{self.where}: {self.message}"


class CaseError(Exception):
    """A case that cannot be read or solved; ``problems`` lists every reason."""

    def __init__(self, problems: list[Problem], source: str | None = None) -> None:
        self.problems = list(problems)
        self.source = source
        super().__init__(self.describe())

    def describe(self) -> str:
        """All problems, one per line, prefixed with the file if known."""
        prefix = f"{self.source}: " if self.source else ""
        return "\n".join(prefix + str(p) for p in self.problems)


@dataclass(frozen=True)
class Vehicle:
    """The vehicle's parameters (Eqs 1–10).

    drag_factor : μ of Eqs 1–5 [-], > 0
    cg_height : height of the centre of mass above the ground, z0 [m]
    initial_roll_rate, initial_yaw_rate : θ̇ and ψ̇ at the first template [rad/s]
    scale_roll_rate : apply κ of Eq 10
    path_model : "interpolated" (α piecewise linear in time, Eqs 6–9) or
        "polyline" (α constant along each path line)
    length, width : the vehicle's outline for the trajectory views and the
        overrun check [m]; the path model does not use them
    known_trip_speed : the trip speed found by the reconstruction [m/s], to
        check the model's (Eq 1) against; None if not known. Not a model input.
    """

    drag_factor: float
    cg_height: float
    initial_roll_rate: float = 0.0
    initial_yaw_rate: float = 0.0
    scale_roll_rate: bool = True
    path_model: str = "interpolated"
    length: float = 4.9
    width: float = 1.9
    known_trip_speed: float | None = None


@dataclass(frozen=True)
class Template:
    """One vehicle template on the scene diagram.

    ds : arc length from the previous template [m] (``path_input`` "ds_y";
        0 for the first); None where the case gives positions
    x : CG position along e_F1 [m] (``path_input`` "xy"); None for "ds_y"
    y : CG position along e_F2 (left) [m]
    roll : roll angle θ [rad], negative for a left-side-leading roll
    yaw : yaw angle ψ [rad], counter-clockwise from above
    drag_factor : μ_i [-] of the interval arriving at this template
        (:mod:`otm.core.model.segments`); None: the case's drag factor
    """

    y: float
    roll: float
    yaw: float
    ds: float | None = None
    x: float | None = None
    drag_factor: float | None = None


@dataclass(frozen=True)
class Occupant:
    """The occupant in the vehicle frame (Eq 11) and how they leave it.

    chi : χ, fore–aft position from the CG, forward + [m]
    rho, phi : ρ [m] and φ [rad] in the e_V2–e_V3 plane, φ from e_V2 (left)
        towards e_V3 (roof)
    chi_dot : χ̇, fore–aft speed relative to the vehicle (Eq 16) [m/s]
    gamma : γ, distance travelled inside the vehicle to the portal (Eq 30) [m]
    portal : "leading" (Eq 27) or "trailing" (Eq 28)
    offsets : the seat as it was entered, as (lateral, height) offsets [m]
        (:func:`seat_from_offsets` gave ρ and φ), or None for a seat entered
        as ρ and φ; files and workbooks write the seat in the form it was
        entered in. Offsets that no longer give ρ and φ (a ``replace`` of ρ
        or φ) are ignored.
    """

    chi: float
    rho: float
    phi: float
    chi_dot: float = 0.0
    gamma: float = 0.6096
    portal: str = "leading"
    offsets: tuple[float, float] | None = None

    @property
    def entered_offsets(self) -> tuple[float, float] | None:
        """The (lateral, height) offsets [m] the seat was entered as, if it was and
        they still give this ρ and φ; else None."""
        if self.offsets is None:
            return None
        rho, phi = seat_from_offsets(*self.offsets)
        same = (rho == self.rho or (math.isnan(rho) and math.isnan(self.rho))) and \
            (phi == self.phi or (math.isnan(phi) and math.isnan(self.phi)))
        return self.offsets if same else None

    @property
    def lateral(self) -> float:
        """Seat offset to the left of the CG [m] (ρ cos φ, or as entered)."""
        given = self.entered_offsets
        return given[0] if given is not None else self.rho * math.cos(self.phi)

    @property
    def height(self) -> float:
        """Seat offset above the CG [m] (ρ sin φ, or as entered)."""
        given = self.entered_offsets
        return given[1] if given is not None else self.rho * math.sin(self.phi)


def seat_from_offsets(lateral: float, height: float) -> tuple[float, float]:
    """ρ [m] and φ [rad] of a seat given left [m] and up [m] offsets from the CG."""
    return math.hypot(lateral, height), math.atan2(height, lateral)


@dataclass(frozen=True)
class Slide:
    """The occupant–ground friction range of Eq 38 [-]."""

    mu_min: float
    mu_max: float


@dataclass(frozen=True)
class Rest:
    """The occupant's point of rest [m] and the match radius [m]."""

    x: float
    y: float
    tolerance: float = 0.6096


@dataclass(frozen=True)
class Ejectee:
    """One more ejected occupant of a case: their name, seat and portal, slide
    friction range and point of rest. ``uncertainty`` holds the keys of the
    uncertainty block that name this occupant's own inputs (``occupant.*``,
    ``slide.*``, ``rest.*``), in the case's units; None if there are none."""

    name: str
    occupant: Occupant
    slide: Slide
    rest: Rest
    uncertainty: dict[str, Any] | None = None


@dataclass(frozen=True)
class Case:
    """One rollover and its ejected occupants, in SI and radians.

    ``occupant``, ``slide`` and ``rest`` are the first occupant's, called
    ``occupant_name`` ("" for a case of one unnamed occupant); ``others``
    the other occupants, in order.

    ``units`` is how the case is shown and written ("us" or "si"); it does
    not change any value. ``uncertainty`` is the case file's optional block,
    kept as read (in the case's units). A Monte Carlo run kept with the case
    is no input and not part of it: a case file holds both in a
    :class:`otm.core.files.document.CaseDocument`.
    """

    vehicle: Vehicle
    templates: tuple[Template, ...]
    occupant: Occupant
    slide: Slide
    rest: Rest
    title: str = ""
    units: str = "us"
    path_input: str = "ds_y"
    uncertainty: dict[str, Any] | None = field(default=None, compare=True)
    occupant_name: str = ""
    others: tuple[Ejectee, ...] = ()


def _show(system: UnitSystem, value: float, quantity: Quantity) -> str:
    """``value`` [SI] as the user typed it, with its unit."""
    label = system.label(quantity)
    shown = f"{tidy(system.from_si(value, quantity), 6):g}"
    return f"{shown} {label}" if label else shown


def _finite(value: object) -> bool:
    """Whether ``value`` is a real number within the float range (not bool, NaN or ±inf)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return False
    try:
        return math.isfinite(value)
    except OverflowError:  # an int beyond the float range
        return False


def _is_text(text: str) -> bool:
    """Whether ``text`` can be written as UTF-8 (holds no lone surrogate)."""
    try:
        text.encode("utf-8")
    except UnicodeEncodeError:
        return False
    return True


def validate(case: Case) -> list[Problem]:
    """Every problem of ``case`` that keeps it from being solved, in order."""
    problems: list[Problem] = []
    shown = unit_system(case.units) if case.units in UNIT_NAMES else US

    def need(where: str, value: object, positive: bool = False, nonneg: bool = False,
             row: int | None = None, fld: str | None = None,
             quantity: Quantity = "none", key: str | None = None) -> bool:
        if not _finite(value):
            problems.append(Problem(where, f"{value!r} is not a finite number", row, fld))
            return False
        assert isinstance(value, (int, float))
        if positive and value <= 0:
            problems.append(Problem(
                where, f"must be greater than 0 (is {_show(shown, value, quantity)})", row, fld))
            return False
        if nonneg and value < 0:
            problems.append(Problem(
                where, f"must not be negative (is {_show(shown, value, quantity)})", row, fld))
            return False
        limit = limits.FIELD_LIMITS.get(key or where) if row is None else \
            limits.TEMPLATE_LIMITS.get(fld or "")
        if limit is not None and limits.beyond(limit, float(value)):
            problems.append(Problem(where, _beyond(shown, limit, value, quantity), row, fld))
            return False
        return True

    if not isinstance(case.title, str):
        problems.append(Problem("title", "must be text"))
    elif not _is_text(case.title):
        problems.append(Problem("title", "holds a lone surrogate escape (such as \\ud800), "
                                "which is not a character; remove it"))
    v = case.vehicle
    need("vehicle.drag_factor", v.drag_factor, positive=True)
    need("vehicle.cg_height", v.cg_height, positive=True, quantity="length")
    need("vehicle.initial_roll_rate", v.initial_roll_rate, quantity="rate")
    need("vehicle.initial_yaw_rate", v.initial_yaw_rate, quantity="rate")
    need("vehicle.length", v.length, positive=True, quantity="length")
    need("vehicle.width", v.width, positive=True, quantity="length")
    if v.known_trip_speed is not None:
        need("vehicle.known_trip_speed", v.known_trip_speed, positive=True,
             quantity="road_speed")
    if not isinstance(v.scale_roll_rate, bool):
        problems.append(Problem("vehicle.scale_roll_rate", "must be true or false"))
    if v.path_model not in PATH_MODELS:
        problems.append(Problem("vehicle.path_model",
                                f"{v.path_model!r} is not one of {', '.join(PATH_MODELS)}"))
    if case.units not in ("us", "si"):
        problems.append(Problem("units", f"{case.units!r} is not 'us' or 'si'"))
    if case.path_input not in PATH_INPUTS:
        problems.append(Problem("path_input",
                                f"{case.path_input!r} is not one of {', '.join(PATH_INPUTS)}"))
    _validate_templates(case, problems, need, shown)

    entries = [(case.occupant_name, case.occupant, case.slide, case.rest)]
    entries += [(e.name, e.occupant, e.slide, e.rest) for e in case.others]
    for i, (name, occupant, slide, rest) in enumerate(entries):
        # A case of several occupants names each one's fields by its place in the list.
        prefix = f"occupants[{i}]." if case.others else ""
        _validate_occupant(prefix, occupant, slide, rest, problems, need)
        if case.others or name:
            _validate_name(prefix, name, [e[0] for e in entries[:i]], problems)
    return problems


def _validate_occupant(prefix: str, o: Occupant, s: Slide, rest: Rest,
                       problems: list[Problem], need: Any) -> None:
    """The problems of one occupant's seat, portal, slide and point of rest;
    ``prefix`` ("" or "occupants[i].") starts every field's name."""
    def here(name: str) -> dict[str, str]:
        return {"where": prefix + name, "key": name}

    need(**here("occupant.chi"), value=o.chi, quantity="length")
    need(**here("occupant.rho"), value=o.rho, nonneg=True, quantity="length")
    need(**here("occupant.phi"), value=o.phi, quantity="angle")
    need(**here("occupant.chi_dot"), value=o.chi_dot, quantity="speed")
    need(**here("occupant.gamma"), value=o.gamma, positive=True, quantity="length")
    if o.portal not in PORTALS:
        problems.append(Problem(prefix + "occupant.portal",
                                f"{o.portal!r} is not one of {', '.join(PORTALS)}"))
    ok_min = need(**here("slide.mu_min"), value=s.mu_min, positive=True)
    ok_max = need(**here("slide.mu_max"), value=s.mu_max, positive=True)
    if ok_min and ok_max and s.mu_min > s.mu_max:
        problems.append(Problem(prefix + "slide.mu_min",
                                f"must not exceed slide.mu_max ({s.mu_min:g} > {s.mu_max:g})"))
    need(**here("rest.x"), value=rest.x, quantity="length")
    need(**here("rest.y"), value=rest.y, quantity="length")
    need(**here("rest.tolerance"), value=rest.tolerance, positive=True, quantity="length")


def _validate_name(prefix: str, name: object, earlier: list[str],
                   problems: list[Problem]) -> None:
    """An occupant's name: text, not blank, not another occupant's."""
    where = prefix + "name"
    if not isinstance(name, str) or not _is_text(name):
        problems.append(Problem(where, "must be text"))
    elif not name.strip():
        problems.append(Problem(where, "is blank; give each occupant a name (such as 3L)"))
    elif name.strip() in [n.strip() for n in earlier if isinstance(n, str)]:
        problems.append(Problem(where, f"{name!r} is the name of another occupant; "
                                "each occupant needs a name of their own"))


def _validate_templates(case: Case, problems: list[Problem], need: Any,
                        shown: UnitSystem) -> None:
    temps = case.templates
    if len(temps) < 2:
        problems.append(Problem("templates", "at least two templates are needed "
                                f"(trip and rest); has {len(temps)}"))
    if len(temps) > limits.MAX_TEMPLATES:
        problems.append(Problem("templates", f"has {len(temps)} templates; a case may have "
                                f"at most {limits.MAX_TEMPLATES}"))
        return
    xy = case.path_input == "xy"
    all_ok = True
    for i, tp in enumerate(temps):
        here = f"template {i}"
        ok_y = need(f"{here}, y", tp.y, row=i, fld="y", quantity="length")
        ok_roll = need(f"{here}, roll", tp.roll, row=i, fld="roll", quantity="roll")
        ok_yaw = need(f"{here}, yaw", tp.yaw, row=i, fld="yaw", quantity="angle")
        all_ok = all_ok and ok_y and ok_roll and ok_yaw
        if tp.drag_factor is not None:
            if i == 0:
                problems.append(Problem(f"{here}, drag_factor", "the first template is the "
                                        "trip point: no interval arrives at it, so it has no "
                                        "drag factor (leave it blank)", 0, "drag_factor"))
                all_ok = False
            elif not need(f"{here}, drag_factor", tp.drag_factor, positive=True, row=i,
                          fld="drag_factor"):
                all_ok = False
        if xy:
            if tp.x is None:
                problems.append(Problem(f"{here}, x", "is missing", i, "x"))
                all_ok = False
                continue
            ok_x = need(f"{here}, x", tp.x, row=i, fld="x", quantity="length")
            all_ok = all_ok and ok_x
            if i > 0 and ok_x and ok_y:
                prev = temps[i - 1]
                if (prev.x is not None and _finite(prev.x) and _finite(prev.y)
                        and math.hypot(tp.x - prev.x, tp.y - prev.y) <= 0.0):
                    problems.append(Problem(f"{here}, x",
                                            f"same position as template {i - 1}; "
                                            "templates must be apart", i, "x"))
                    all_ok = False
            continue
        ok_ds = _valid_ds(temps, i, problems, need, shown, ok_y)
        all_ok = all_ok and ok_ds
    if all_ok and len(temps) >= 2:
        _validate_roll(case, problems, shown)


def _valid_ds(temps: tuple[Template, ...], i: int, problems: list[Problem], need: Any,
              shown: UnitSystem, ok_y: bool) -> bool:
    """Check template ``i``'s Δs (and its |Δy| ≤ Δs); whether both are fine."""
    tp, here = temps[i], f"template {i}"
    if tp.ds is None:
        problems.append(Problem(f"{here}, ds", "is missing", i, "ds"))
        return False
    if not need(f"{here}, ds", tp.ds, row=i, fld="ds", quantity="length"):
        return False
    if i == 0:
        if tp.ds != 0:
            problems.append(Problem(f"{here}, ds",
                                    "the first template is the trip point: ds must be 0 "
                                    f"(is {_show(shown, tp.ds, 'length')})", 0, "ds"))
            return False
        return True
    if tp.ds <= 0:
        problems.append(Problem(f"{here}, ds",
                                f"must be greater than 0 (is {_show(shown, tp.ds, 'length')})",
                                i, "ds"))
        return False
    prev_y = temps[i - 1].y
    if ok_y and _finite(prev_y) and abs(tp.y - prev_y) > tp.ds * (1 + 1e-12):
        problems.append(Problem(
            f"{here}, y",
            f"moves {_show(shown, abs(tp.y - prev_y), 'length')} sideways from template "
            f"{i - 1} in only {_show(shown, tp.ds, 'length')} of path "
            "(|Δy| must not exceed Δs)", i, "y"))
        return False
    return True


def _validate_roll(case: Case, problems: list[Problem], shown: UnitSystem) -> None:
    """The limits on what the templates imply together (:mod:`otm.core.model.limits`):
    their spacing, the roll distance and the roll time."""
    if limits.beyond(limits.FIELD_LIMITS["vehicle.drag_factor"], case.vehicle.drag_factor):
        return
    xy = case.path_input == "xy"
    lead_name = "x" if xy else "ds"
    lead = [tp.x if xy else tp.ds for tp in case.templates]
    fig = limits.template_figures(
        np.array(lead, dtype=float), np.array([tp.y for tp in case.templates], dtype=float),
        case.vehicle.drag_factor, xy, own_drag_factors([tp.drag_factor for tp in case.templates]))
    close = np.flatnonzero(fig.spacing[1:] < limits.MIN_TEMPLATE_SPACING) + 1
    for i in close.tolist():
        problems.append(Problem(
            f"template {i}, {lead_name}",
            f"is only {_show(shown, float(fig.spacing[i]), 'length')} from template {i - 1}; "
            f"templates must be at least "
            f"{_show_limit(shown, limits.MIN_TEMPLATE_SPACING, 'length', up=True)} "
            "apart", i, lead_name))
    if close.size:
        return
    distance, duration = float(fig.roll_distance), float(fig.roll_time)
    if distance > limits.MAX_ROLL_DISTANCE:
        problems.append(Problem(
            "templates", "the roll distance (the sum of Δs) is "
            f"{_show(shown, distance, 'length')}; it must be at most "
            f"{_show_limit(shown, limits.MAX_ROLL_DISTANCE, 'length', up=False)}"))
        return
    if duration > limits.MAX_ROLL_TIME:
        source = "Eq 3, from the drag factor and the " if all(
            tp.drag_factor is None for tp in case.templates) else \
            "from the intervals' drag factors and the "
        problems.append(Problem(
            "templates", f"the roll takes {duration:.4g} s ({source}"
            f"roll distance); it must take at most {limits.MAX_ROLL_TIME:g} s"))


def _beyond(shown: UnitSystem, limit: limits.Limit, value: float, quantity: Quantity) -> str:
    """The message for a value beyond its hard limit, in the case's units."""
    is_ = _show(shown, value, quantity)
    if limit.least is not None and value < limit.least:
        return (f"must be at least {_show_limit(shown, limit.least, quantity, up=True)} "
                f"(is {is_}); that is beyond any rollover")
    largest = _show_limit(shown, limit.largest, quantity, up=False)
    if not limit.signed:
        return f"must be at most {largest} (is {is_}); that is beyond any rollover"
    return f"must lie between -{largest} and {largest} (is {is_}); that is beyond any rollover"


def _show_limit(system: UnitSystem, value: float, quantity: Quantity, up: bool) -> str:
    """A hard limit ``value`` [SI] in the case's units to 3 significant figures,
    rounded into the allowed range (``up`` for a least value), so that the
    number shown is itself accepted (2 km shows as 6,560 ft, not 6561.68 ft)."""
    label = system.label(quantity)
    number = system.from_si(value, quantity)
    if number != 0.0:
        step = 10.0 ** (math.floor(math.log10(abs(number))) - 2)
        rounded = (math.ceil if up else math.floor)(round(number / step, 9)) * step
        number = float(f"{rounded:.3g}")
    return f"{number:,g} {label}".rstrip()


def check(case: Case) -> Case:
    """Return ``case`` if it can be solved, else raise :class:`CaseError`."""
    problems = validate(case)
    if problems:
        raise CaseError(problems)
    return case
