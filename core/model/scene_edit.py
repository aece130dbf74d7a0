"""The case edits made on the scene diagram: a template placed, moved or turned,
the occupant's point of rest set. Each returns a new case; one placed or moved
on the diagram is in x/y input (the case is switched to it first, its
templates staying where they are)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .case import Case, Template
from .edit import with_path_input
from .vehicle import template_path


def template_positions(case: Case) -> list[tuple[float, float]]:
    """Each template's CG (x, y) [m] in the case frame; NaN where the table does
    not give one yet (a blank cell)."""
    try:
        path = template_path(case)
    except (TypeError, ValueError):
        return [(math.nan, math.nan)] * len(case.templates)
    return [(float(x), float(y)) for x, y in zip(path.x, path.y, strict=True)]


def _in_xy(case: Case) -> Case:
    return with_path_input(case, "xy")


def move_template(case: Case, row: int, x: float, y: float) -> Case:
    """Template ``row``'s CG at (x, y) [m] (x/y input)."""
    xy = _in_xy(case)
    rows = list(xy.templates)
    rows[row] = dataclasses.replace(rows[row], x=x, y=y)
    return dataclasses.replace(xy, templates=tuple(rows))


def add_template(case: Case, x: float, y: float) -> Case:
    """A template after the last at (x, y) [m] (x/y input) with the last one's roll
    and yaw, to be turned on the scene and its roll typed in the table."""
    xy = _in_xy(case)
    if not xy.templates:
        return dataclasses.replace(xy, templates=(Template(y=y, roll=0.0, yaw=0.0, x=x),))
    last = xy.templates[-1]
    new = Template(y=y, roll=last.roll, yaw=last.yaw, x=x)
    return dataclasses.replace(xy, templates=(*xy.templates, new))


def turn_template(case: Case, row: int, heading: float) -> Case:
    """Template ``row`` yawed to ``heading`` [rad], taken within half a turn of its
    yaw (yaws are written continuously)."""
    rows = list(case.templates)
    old = rows[row].yaw
    yaw = heading - 2 * math.pi * round((heading - old) / (2 * math.pi)) \
        if math.isfinite(old) else heading
    rows[row] = dataclasses.replace(rows[row], yaw=float(yaw))
    return dataclasses.replace(case, templates=tuple(rows))


def set_rest(case: Case, x: float, y: float) -> Case:
    """The occupant's point of rest at (x, y) [m]."""
    return dataclasses.replace(case, rest=dataclasses.replace(case.rest, x=x, y=y))


def nearest(points: list[tuple[float, float]], x: float, y: float,
            radius: float) -> int | None:
    """The index of the point nearest (x, y) within ``radius``, or None."""
    if not points:
        return None
    xy = np.asarray(points, dtype=float)
    d = np.hypot(xy[:, 0] - x, xy[:, 1] - y)
    d[~np.isfinite(d)] = np.inf
    i = int(np.argmin(d))
    return i if d[i] <= radius else None


def inside_outline(x: float, y: float, cx: float, cy: float, yaw: float, length: float,
                   width: float) -> bool:
    """Whether (x, y) lies in the ``length`` × ``width`` outline centred on (cx, cy)
    and yawed ``yaw``."""
    c, s = math.cos(yaw), math.sin(yaw)
    along = (x - cx) * c + (y - cy) * s
    across = -(x - cx) * s + (y - cy) * c
    return abs(along) <= length / 2 and abs(across) <= width / 2
