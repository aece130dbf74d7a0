"""Named survey points turned into a case's templates (x/y input); no I/O.

A scene's survey (a total station's point file, a DXF drawing) gives points in
its own plan coordinates: ``east`` and ``north`` [m] (or X and Y), right-handed,
angles counter-clockwise from east. Points whose description is ``T0``, ``T1``,
… are the templates' CG positions; ``T1F`` (optional) is a point ahead of
template 1's CG on the vehicle's axis and gives its yaw; ``POR`` is the
occupant's point of rest. A DXF block reference (INSERT) with an ID attribute
``T3`` gives template 3's position and, from its rotation, its yaw (the block
drawn with the vehicle's front along its +x axis).

The case's frame (docs/case-file.md, *The frame*): origin at T0, x axis from T0
towards T1 unless a :class:`Frame` is given; y to the left of x; yaw ψ from x,
counter-clockwise. Roll numbers come from the base case's template of the same
number, or from ``quarter_rolls``: template n at n/4 rolls, negative for a
left-side-leading roll, as diagrams are usually drawn.
"""

from __future__ import annotations

import dataclasses
import math
import re
from dataclasses import dataclass
from typing import Literal

from .case import Case, CaseError, Problem, Rest, Template

QuarterRolls = Literal["left", "right"]

_TEMPLATE = re.compile(r"^T(\d+)(F?)$", re.IGNORECASE)


@dataclass(frozen=True)
class SurveyPoint:
    """One surveyed point in the survey's plan coordinates [m].

    number : the point number (P) as written, or "" when the file has none
    east, north : plan position [m] (N/E or X/Y of the file, converted to metres)
    elevation : Z [m], or None
    description : D, such as ``T3``, ``T3F``, ``POR`` or ``gouge``
    where : where the point was read, for messages ("line 7", "INSERT #3")
    heading : direction of the vehicle's front [rad, counter-clockwise from east],
        from a DXF INSERT's rotation; None for a plain point
    """

    number: str
    east: float
    north: float
    elevation: float | None
    description: str
    where: str
    heading: float | None = None


@dataclass(frozen=True)
class Frame:
    """The case frame in survey coordinates: its origin [m] and the direction of
    its x axis [rad, counter-clockwise from east]."""

    east: float
    north: float
    angle: float

    def to_case(self, east: float, north: float) -> tuple[float, float]:
        """A survey point's (x, y) [m] in the case frame."""
        de, dn = east - self.east, north - self.north
        c, s = math.cos(self.angle), math.sin(self.angle)
        return de * c + dn * s, -de * s + dn * c

    def to_survey(self, x: float, y: float) -> tuple[float, float]:
        """A case-frame point (x, y) [m] in survey coordinates."""
        c, s = math.cos(self.angle), math.sin(self.angle)
        return self.east + x * c - y * s, self.north + x * s + y * c


@dataclass(frozen=True)
class SceneImport:
    """What :func:`case_from_points` made: the case, and what it took and skipped,
    one line each, for the user to read."""

    case: Case
    frame: Frame
    took: tuple[str, ...]
    skipped: tuple[str, ...]


@dataclass
class _Named:
    """The points of one template number: its CG, its front point."""

    cg: SurveyPoint | None = None
    front: SurveyPoint | None = None


def sort_points(points: list[SurveyPoint]) -> tuple[dict[int, _Named], SurveyPoint | None,
                                                    list[SurveyPoint], list[Problem]]:
    """The points by role: templates by number, the POR, the others; and the
    problems (a name given twice)."""
    named: dict[int, _Named] = {}
    por: SurveyPoint | None = None
    others: list[SurveyPoint] = []
    problems: list[Problem] = []
    for p in points:
        label = p.description.strip()
        match = _TEMPLATE.match(label)
        if label.upper() == "POR":
            if por is not None:
                problems.append(Problem(p.where, f"a second POR point (the first is at "
                                        f"{por.where})"))
            por = p
        elif match:
            n, front = int(match.group(1)), bool(match.group(2))
            slot = named.setdefault(n, _Named())
            old = slot.front if front else slot.cg
            if old is not None:
                problems.append(Problem(p.where, f"a second {label.upper()} point (the first "
                                        f"is at {old.where})"))
            elif front:
                slot.front = p
            else:
                slot.cg = p
        else:
            others.append(p)
    return named, por, others, problems


def default_frame(named: dict[int, _Named]) -> Frame:
    """Origin at T0, x axis from T0 towards T1 (the next template)."""
    t0 = named[0].cg
    t1 = named[1].cg if 1 in named else None
    assert t0 is not None
    assert t1 is not None
    return Frame(t0.east, t0.north, math.atan2(t1.north - t0.north, t1.east - t0.east))


def _near(angle: float, reference: float) -> float:
    """``angle`` [rad] moved by whole turns to lie within half a turn of ``reference``."""
    return angle - 2 * math.pi * round((angle - reference) / (2 * math.pi))


def case_from_points(points: list[SurveyPoint], base: Case, *,
                     base_templates: bool = True,
                     quarter_rolls: QuarterRolls | None = None,
                     frame: Frame | None = None, source: str | None = None) -> SceneImport:
    """``base`` with its templates replaced by the named points' positions and yaws
    (x/y input) and its point of rest by the POR point, in ``frame`` (or the default).

    ``base_templates``: whether the base's templates may give a roll (and a yaw
    where no front point or rotation does); False for a base that only lends its
    parameters (the bundled example). Raises :class:`CaseError` naming every
    template left without a position, a roll or a yaw.
    """
    named, por, others, problems = sort_points(points)
    numbers = sorted(n for n, slot in named.items() if slot.cg is not None)
    for n, slot in sorted(named.items()):
        if slot.cg is None and slot.front is not None:
            problems.append(Problem(slot.front.where,
                                    f"T{n}F has no T{n} (the CG point it gives the yaw of)"))
    if len(numbers) < 2:
        problems.append(Problem("points", f"at least two template points (T0, T1, …) are "
                                f"needed; found {len(numbers)}"))
    else:
        missing = [n for n in range(numbers[-1] + 1) if n not in numbers]
        if missing:
            problems.append(Problem("points", "the templates must be numbered from T0 without "
                                    "a gap; missing " + ", ".join(f"T{n}" for n in missing)))
    if problems:
        raise CaseError(problems, source)
    if frame is None:
        frame = default_frame(named)
    templates: list[Template] = []
    took: list[str] = []
    previous_yaw: float | None = None
    for n in numbers:
        slot = named[n]
        assert slot.cg is not None
        x, y = frame.to_case(slot.cg.east, slot.cg.north)
        base_tp = base.templates[n] if base_templates and n < len(base.templates) else None
        yaw, yaw_from = _yaw(slot, frame, base_tp)
        if yaw is None:
            problems.append(Problem(f"template {n}, yaw", f"no yaw: give a T{n}F point ahead "
                                    "of the CG on the vehicle's axis, a rotated block, or a "
                                    f"base case with a template {n}", n, "yaw"))
            yaw = 0.0
        reference = base_tp.yaw if base_tp is not None else previous_yaw
        if reference is not None and yaw_from != "base":
            yaw = _near(yaw, reference)
        previous_yaw = yaw
        if quarter_rolls is not None:
            roll = (-1.0 if quarter_rolls == "left" else 1.0) * n / 4 * 2 * math.pi
        elif base_tp is not None:
            roll = base_tp.roll
        else:
            problems.append(Problem(f"template {n}, roll", "no roll number: give a base case "
                                    f"with a template {n}, or take quarter rolls (template n "
                                    "at n/4 rolls, left or right)", n, "roll"))
            roll = 0.0
        templates.append(Template(y=y, roll=roll, yaw=yaw, x=x))
        took.append(f"template {n}: {slot.cg.description.strip()} at {slot.cg.where}, "
                    f"yaw from {yaw_from}")
    if problems:
        raise CaseError(problems, source)
    rest = base.rest
    if por is not None:
        rx, ry = frame.to_case(por.east, por.north)
        rest = Rest(rx, ry, base.rest.tolerance)
        took.append(f"the occupant's point of rest: POR at {por.where}")
    skipped = [f"{p.where}: {p.description.strip() or '(no description)'}" for p in others]
    if por is None:
        skipped.append("no POR point: the occupant's point of rest is the base case's")
    case = dataclasses.replace(base, templates=tuple(templates), rest=rest, path_input="xy")
    return SceneImport(case, frame, tuple(took), tuple(skipped))


def _yaw(slot: _Named, frame: Frame, base_tp: Template | None) -> tuple[float | None, str]:
    """Template's yaw [rad] in the case frame and what gave it."""
    cg = slot.cg
    assert cg is not None
    if slot.front is not None:
        de, dn = slot.front.east - cg.east, slot.front.north - cg.north
        if math.hypot(de, dn) > 0:
            return math.atan2(dn, de) - frame.angle, f"{slot.front.description.strip()} at " \
                f"{slot.front.where}"
    if cg.heading is not None:
        return cg.heading - frame.angle, "the block's rotation"
    if base_tp is not None:
        return base_tp.yaw, "the base case"
    return None, ""
