"""A batch of variants of one case: every number the model reads as an array over
draws (and templates), and which draws break which rule or limit of a case.

:class:`CaseBatch` is what :mod:`otm.core.analysis.case_draws` draws and
:mod:`otm.core.analysis.batch` solves; :meth:`CaseBatch.problems` and
:func:`draw_problems` are :func:`otm.core.model.case.validate` and the hard
limits (:mod:`otm.core.model.limits`) for every draw at once.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Final

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..model.case import Case, Rest, Slide, Template
from ..model.limits import (
    FIELD_LIMITS,
    MAX_ROLL_DISTANCE,
    MAX_ROLL_TIME,
    MIN_TEMPLATE_SPACING,
    TEMPLATE_LIMITS,
    outside,
    template_figures,
)
from ..model.segments import own_drag_factors

FloatArray = NDArray[np.float64]
BoolArray = NDArray[np.bool_]

DRAW_FIELDS = ("drag_factor", "cg_height", "initial_roll_rate", "initial_yaw_rate", "chi",
               "rho", "phi", "chi_dot", "gamma", "mu_min", "mu_max", "rest_x", "rest_y",
               "tolerance")
"""The per-draw numbers of a :class:`CaseBatch`, each of shape (size,)."""

TEMPLATE_FIELDS = ("lead", "y", "roll", "yaw", "segment_mu")
"""The per-draw template numbers, each of shape (size, templates); ``segment_mu``
is NaN where a template has no drag factor of its own."""


@dataclass(frozen=True, eq=False)
class CaseBatch:
    """``size`` variants of one case, every number the model reads an array [SI, rad].

    Per draw, shape (size,): vehicle ``drag_factor`` [-], ``cg_height`` [m],
    ``initial_roll_rate``, ``initial_yaw_rate`` [rad/s]; occupant ``chi``,
    ``rho`` [m], ``phi`` [rad], ``chi_dot`` [m/s], ``gamma`` [m]; slide
    ``mu_min``, ``mu_max`` [-]; point of rest ``rest_x``, ``rest_y`` and
    ``tolerance`` [m]. Per draw and template, shape (size, templates): ``lead``
    (Δs for ``path_input`` "ds_y", x for "xy") [m], ``y`` [m], ``roll`` and
    ``yaw`` [rad], ``segment_mu`` the template's own drag factor [-] (NaN: the
    draw's ``drag_factor``; :mod:`otm.core.model.segments`). ``base`` gives
    everything shared: path input and model, whether κ is applied, the portal,
    title, units, vehicle outline.
    """

    base: Case
    drag_factor: FloatArray
    cg_height: FloatArray
    initial_roll_rate: FloatArray
    initial_yaw_rate: FloatArray
    chi: FloatArray
    rho: FloatArray
    phi: FloatArray
    chi_dot: FloatArray
    gamma: FloatArray
    mu_min: FloatArray
    mu_max: FloatArray
    rest_x: FloatArray
    rest_y: FloatArray
    tolerance: FloatArray
    lead: FloatArray
    y: FloatArray
    roll: FloatArray
    yaw: FloatArray
    segment_mu: FloatArray

    @property
    def size(self) -> int:
        """Number of draws."""
        return int(self.drag_factor.shape[0])

    @staticmethod
    def case_values(case: Case) -> dict[str, FloatArray | float]:
        """The numbers of ``case`` by field name (templates as 1-D arrays)."""
        v, o = case.vehicle, case.occupant
        lead = [tp.x if case.path_input == "xy" else tp.ds for tp in case.templates]
        return {
            "drag_factor": v.drag_factor, "cg_height": v.cg_height,
            "initial_roll_rate": v.initial_roll_rate, "initial_yaw_rate": v.initial_yaw_rate,
            "chi": o.chi, "rho": o.rho, "phi": o.phi, "chi_dot": o.chi_dot, "gamma": o.gamma,
            "mu_min": case.slide.mu_min, "mu_max": case.slide.mu_max,
            "rest_x": case.rest.x, "rest_y": case.rest.y, "tolerance": case.rest.tolerance,
            "lead": np.array([np.nan if x is None else x for x in lead], dtype=float),
            "y": np.array([tp.y for tp in case.templates], dtype=float),
            "roll": np.array([tp.roll for tp in case.templates], dtype=float),
            "yaw": np.array([tp.yaw for tp in case.templates], dtype=float),
            "segment_mu": own_drag_factors([tp.drag_factor for tp in case.templates]),
        }

    @classmethod
    def repeat(cls, case: Case, size: int) -> CaseBatch:
        """``size`` identical copies of ``case``."""
        values = cls.case_values(case)
        arrays = {name: np.array(np.broadcast_to(value, (size, *np.shape(value))), dtype=float)
                  for name, value in values.items()}
        return cls(base=case, **arrays)

    @classmethod
    def stack(cls, cases: Sequence[Case]) -> CaseBatch:
        """The batch of ``cases``, which must share path input and model, κ
        switch, portal and number of templates (the first gives ``base``)."""
        first = cases[0]
        for c in cases[1:]:
            if (c.path_input, c.vehicle.path_model, c.vehicle.scale_roll_rate,
                    c.occupant.portal, len(c.templates)) != (
                    first.path_input, first.vehicle.path_model, first.vehicle.scale_roll_rate,
                    first.occupant.portal, len(first.templates)):
                raise ValueError("the cases of a batch must share path input, path model, "
                                 "roll-rate scaling, portal and template count")
        rows = [cls.case_values(c) for c in cases]
        arrays = {name: np.array([r[name] for r in rows], dtype=float) for name in rows[0]}
        return cls(base=first, **arrays)

    def replace(self, **arrays: FloatArray) -> CaseBatch:
        """A copy with some arrays replaced."""
        return dataclasses.replace(self, **arrays)  # type: ignore[arg-type]

    def take(self, index: ArrayLike | slice) -> CaseBatch:
        """The draws at ``index`` (an index array or a slice of draws)."""
        idx = index if isinstance(index, slice) else np.asarray(index)
        fields = {name: getattr(self, name)[idx] for name in (*DRAW_FIELDS, *TEMPLATE_FIELDS)}
        return dataclasses.replace(self, **fields)

    def case(self, i: int) -> Case:
        """Draw ``i`` as a :class:`~otm.core.model.case.Case` (with no uncertainty block)."""
        b = self.base
        xy = b.path_input == "xy"

        def f(name: str) -> float:
            return float(getattr(self, name)[i])

        def own(j: int) -> float | None:
            mu = float(self.segment_mu[i, j])
            return mu if np.isfinite(mu) else None

        templates = tuple(
            Template(y=float(self.y[i, j]), roll=float(self.roll[i, j]),
                     yaw=float(self.yaw[i, j]),
                     ds=None if xy else float(self.lead[i, j]),
                     x=float(self.lead[i, j]) if xy else None, drag_factor=own(j))
            for j in range(self.lead.shape[1]))
        vehicle = dataclasses.replace(
            b.vehicle, drag_factor=f("drag_factor"), cg_height=f("cg_height"),
            initial_roll_rate=f("initial_roll_rate"), initial_yaw_rate=f("initial_yaw_rate"))
        occupant = dataclasses.replace(b.occupant, chi=f("chi"), rho=f("rho"), phi=f("phi"),
                                       chi_dot=f("chi_dot"), gamma=f("gamma"))
        return dataclasses.replace(
            b, vehicle=vehicle, templates=templates, occupant=occupant,
            slide=Slide(mu_min=f("mu_min"), mu_max=f("mu_max")),
            rest=Rest(x=f("rest_x"), y=f("rest_y"), tolerance=f("tolerance")), uncertainty=None)

    def problems(self) -> dict[str, BoolArray]:
        """Which draws break which rule of :func:`otm.core.model.case.validate`.

        Keys name the field ("vehicle.drag_factor", "template 3, y", ...);
        values mark the draws that break it. Only the rules a draw can break
        by its numbers are checked.
        """
        out: dict[str, BoolArray] = {}

        def rule(where: str, bad: BoolArray) -> None:
            if bad.any():
                out[where] = out[where] | bad if where in out else bad

        for name in (*DRAW_FIELDS, *TEMPLATE_FIELDS):
            if name == "segment_mu":
                continue
            value = getattr(self, name)
            finite = np.isfinite(value) if value.ndim == 1 else np.isfinite(value).all(axis=1)
            where = _where(name)
            if name == "lead":
                where = "templates.x" if self.base.path_input == "xy" else "templates.ds"
            rule(where, ~finite)
        rule("vehicle.drag_factor", ~(self.drag_factor > 0))
        rule("vehicle.cg_height", ~(self.cg_height > 0))
        rule("occupant.rho", ~(self.rho >= 0))
        rule("occupant.gamma", ~(self.gamma > 0))
        rule("slide.mu_min", ~(self.mu_min > 0) | ~(self.mu_min <= self.mu_max))
        rule("slide.mu_max", ~(self.mu_max > 0))
        rule("rest.tolerance", ~(self.tolerance > 0))
        with np.errstate(invalid="ignore"):
            rule("templates.drag_factor", np.asarray((self.segment_mu <= 0).any(axis=1)
                                                      | np.isinf(self.segment_mu).any(axis=1)))
        dy = np.abs(np.diff(self.y, axis=1))
        for j in range(1, self.lead.shape[1]):
            if self.base.path_input == "xy":
                apart = np.hypot(self.lead[:, j] - self.lead[:, j - 1], dy[:, j - 1]) > 0.0
                rule(f"template {j}, x", ~apart)
            else:
                rule(f"template {j}, ds", ~(self.lead[:, j] > 0))
                rule(f"template {j}, y", ~(dy[:, j - 1] <= self.lead[:, j] * (1 + 1e-12)))
        if self.base.path_input == "ds_y":
            rule("template 0, ds", ~(self.lead[:, 0] == 0))
        return out


def _where(name: str) -> str:
    section = {"drag_factor": "vehicle", "cg_height": "vehicle", "initial_roll_rate": "vehicle",
               "initial_yaw_rate": "vehicle", "mu_min": "slide", "mu_max": "slide"}
    if name in ("rest_x", "rest_y", "tolerance"):
        return f"rest.{name.removeprefix('rest_')}"
    if name in TEMPLATE_FIELDS:
        return f"templates.{name}"
    return f"{section.get(name, 'occupant')}.{name}"



_DRAW_PATHS: Final = {
    "drag_factor": "vehicle.drag_factor", "cg_height": "vehicle.cg_height",
    "initial_roll_rate": "vehicle.initial_roll_rate",
    "initial_yaw_rate": "vehicle.initial_yaw_rate", "chi": "occupant.chi",
    "rho": "occupant.rho", "phi": "occupant.phi", "chi_dot": "occupant.chi_dot",
    "gamma": "occupant.gamma", "mu_min": "slide.mu_min", "mu_max": "slide.mu_max",
    "rest_x": "rest.x", "rest_y": "rest.y", "tolerance": "rest.tolerance",
}


def draw_problems(batch: CaseBatch) -> dict[str, NDArray[np.bool_]]:
    """Which Monte Carlo draws break which limit, as
    :meth:`CaseBatch.problems` reports the model's rules: keys name
    the field ("vehicle.drag_factor", "templates.roll", "roll time"), values
    mark the draws."""
    out: dict[str, NDArray[np.bool_]] = {}

    def rule(where: str, bad: ArrayLike) -> None:
        bad = np.asarray(bad, dtype=bool)
        if bad.any():
            out[where] = out[where] | bad if where in out else bad

    for name, path in _DRAW_PATHS.items():
        rule(path, outside(FIELD_LIMITS[path], getattr(batch, name)))
    xy = batch.base.path_input == "xy"
    lead = "x" if xy else "ds"
    for name, fld in (("lead", lead), ("y", "y"), ("roll", "roll"), ("yaw", "yaw")):
        rule(f"templates.{fld}", outside(TEMPLATE_LIMITS[fld], getattr(batch, name)).any(axis=1))
    own = batch.segment_mu
    rule("templates.drag_factor", (np.isfinite(own) & outside(TEMPLATE_LIMITS["drag_factor"],
                                                             own)).any(axis=1))
    fig = template_figures(batch.lead, batch.y, batch.drag_factor, xy, own)
    with np.errstate(invalid="ignore"):
        rule(f"templates.{lead}", ~(fig.spacing[:, 1:] >= MIN_TEMPLATE_SPACING).all(axis=1))
        rule("roll distance", ~(fig.roll_distance <= MAX_ROLL_DISTANCE))
        rule("roll time", ~(fig.roll_time <= MAX_ROLL_TIME))
    return out
