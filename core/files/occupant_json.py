"""Reading a case file's occupants: today's one ``occupant``, ``slide`` and
``rest``, or the ``occupants`` list of several (docs/case-file.md).

Each entry of ``occupants`` holds a ``name``, the three objects of one
occupant and, optionally, its own ``uncertainty`` block (the keys that name
``occupant.*``, ``slide.*`` and ``rest.*``). A problem in an entry names its
place: ``occupants[1].occupant.portal``. Used by :mod:`otm.core.files.case_json`,
whose reader (:class:`~otm.core.files.json_reader.Reader`) collects the problems.
"""

from __future__ import annotations

import math
from typing import Any

from ..model.case import PORTALS, Ejectee, Occupant, Problem, Rest, Slide, seat_from_offsets
from ..model.uncertainty_block import is_own_key
from ..model.units import FOOT
from .json_reader import Reader, kind

DEFAULT_GAMMA = 2.0 * FOOT  # [m], the paper's nominal γ
DEFAULT_TOLERANCE = 2.0 * FOOT  # [m]
DEFAULT_TOLERANCE_SI = 0.6  # [m]

OCCUPANT_FIELDS = {"chi", "rho", "phi", "lateral", "height", "chi_dot", "gamma", "portal"}
ENTRY_FIELDS = {"name", "occupant", "slide", "rest", "uncertainty"}
MAX_OCCUPANTS = 50
"""The most occupants one case may hold."""


def read_blocks(r: Reader, holder: dict[str, Any], prefix: str,
                units: str) -> tuple[Occupant, Slide, Rest, bool]:
    """One occupant's ``occupant``, ``slide`` and ``rest`` objects of ``holder``
    (the file's top level, prefix "", or an entry of ``occupants``, prefix
    "occupants[i]."), and whether the seat is given as lateral and height."""
    occ = r.section(holder, "occupant", prefix + "occupant")
    r.unknown(occ, OCCUPANT_FIELDS, prefix + "occupant.")
    occupant = _occupant(r, occ, prefix + "occupant")
    sl = r.section(holder, "slide", prefix + "slide")
    r.unknown(sl, {"mu_min", "mu_max"}, prefix + "slide.")
    slide = Slide(mu_min=r.number(sl, "mu_min", prefix + "slide.mu_min", "none"),
                  mu_max=r.number(sl, "mu_max", prefix + "slide.mu_max", "none"))
    rs = r.section(holder, "rest", prefix + "rest")
    r.unknown(rs, {"x", "y", "tolerance"}, prefix + "rest.")
    tol_default = DEFAULT_TOLERANCE if units == "us" else DEFAULT_TOLERANCE_SI
    rest = Rest(x=r.number(rs, "x", prefix + "rest.x", "length"),
                y=r.number(rs, "y", prefix + "rest.y", "length"),
                tolerance=r.number(rs, "tolerance", prefix + "rest.tolerance", "length",
                                   tol_default))
    return occupant, slide, rest, "lateral" in occ or "height" in occ


def read_entries(r: Reader, data: dict[str, Any], units: str,
                 block: dict[str, Any] | None) -> tuple[list[Ejectee], set[str]]:
    """The occupants of a file's ``occupants`` list (at least one entry, a
    stand-in where the list is unusable) and the prefixes of the entries whose
    seat is given as lateral and height. ``block`` is the file's top-level
    uncertainty block, in which no occupant's own key may stand."""
    rows = data["occupants"]
    if any(key in data for key in ("occupant", "slide", "rest")):
        r.problem("occupants", "give either the list occupants or one occupant, slide "
                  "and rest, not both")
    if not isinstance(rows, list) or not rows:
        r.problem("occupants", "must be a list of at least one occupant [{...}, ...]" +
                  ("" if isinstance(rows, list) else f", not {kind(rows)}"))
        rows = [{}]
        r.absent.add("occupants[0]")
    if len(rows) > MAX_OCCUPANTS:
        r.problem("occupants", f"holds {len(rows)} occupants; a case may hold at most "
                  f"{MAX_OCCUPANTS}")
        rows = rows[:MAX_OCCUPANTS]
    for key in (block or {}):
        if is_own_key(key):
            r.problem(f"uncertainty.{key}", "names one occupant's input; in a case with the "
                      "occupants list it goes in that occupant's own uncertainty block "
                      "(occupants[i].uncertainty)")
    entries: list[Ejectee] = []
    offsets: set[str] = set()
    for i, row in enumerate(rows):
        prefix = f"occupants[{i}]."
        if not isinstance(row, dict):
            r.problem(f"occupants[{i}]", f"must be an object {{...}}, not {kind(row)}")
            r.absent.add(f"occupants[{i}]")
            row = {}
        r.unknown(row, ENTRY_FIELDS, prefix)
        name = row.get("name", "")
        if not isinstance(name, str):
            r.problem(prefix + "name", f"{kind(name)} must be text")
            name = ""
        occupant, slide, rest, by_offsets = read_blocks(r, row, prefix, units)
        if by_offsets:
            offsets.add(prefix)
        own = row.get("uncertainty")
        if own is not None and not isinstance(own, dict):
            r.problem(prefix + "uncertainty", f"must be an object {{...}}, not {kind(own)}")
            own = None
        for key in (own or {}):
            if not is_own_key(key):
                r.problem(f"{prefix}uncertainty.{key}", "is not an occupant's own input "
                          "(occupant.*, slide.*, rest.*); the vehicle's and the templates' "
                          "keys go in the case's uncertainty block")
        entries.append(Ejectee(name, occupant, slide, rest, own or None))
    return entries, offsets


def as_given(problem: Problem, offsets: bool | set[str]) -> Problem:
    """A problem of ρ named by the fields the file gives when it gives the seat
    as lateral and height offsets (ρ = √(lateral² + height²)); ``offsets`` the
    prefixes of the occupants whose seat is so given (True: every one)."""
    if not problem.where.endswith("occupant.rho"):
        return problem
    prefix = problem.where.removesuffix("occupant.rho")
    if offsets is True or (not isinstance(offsets, bool) and prefix in offsets):
        return Problem(prefix + "occupant.lateral",
                       f"with {prefix}occupant.height, the seat's distance from "
                       f"the CG (ρ) {problem.message}")
    return problem


def _occupant(r: Reader, occ: dict[str, Any], where: str) -> Occupant:
    chi = r.number(occ, "chi", f"{where}.chi", "length")
    polar = "rho" in occ or "phi" in occ
    offsets = "lateral" in occ or "height" in occ
    if polar and offsets:
        r.problem(where, "give the seat either as rho and phi or as lateral and height, "
                  "not both")
    if offsets and not polar:
        lateral = r.number(occ, "lateral", f"{where}.lateral", "length")
        height = r.number(occ, "height", f"{where}.height", "length")
        rho, phi = seat_from_offsets(lateral, height)
        given: tuple[float, float] | None = (lateral, height)
        if not (math.isfinite(lateral) and math.isfinite(height)):
            r.cover(f"{where}.rho", f"{where}.phi")
    elif polar:
        rho = r.number(occ, "rho", f"{where}.rho", "length")
        phi = r.number(occ, "phi", f"{where}.phi", "angle")
        given = None
    else:
        r.problem(f"{where}.rho", "is missing (give rho and phi, or lateral and height)")
        r.cover(f"{where}.phi")
        rho = phi = math.nan
        given = None
    return Occupant(
        chi=chi, rho=rho, phi=phi, offsets=given,
        chi_dot=r.number(occ, "chi_dot", f"{where}.chi_dot", "speed", 0.0),
        gamma=r.number(occ, "gamma", f"{where}.gamma", "length", DEFAULT_GAMMA),
        portal=r.choice(occ, "portal", f"{where}.portal", PORTALS, "leading"),
    )
