"""The scene diagram kept with a case: its underlay image, its survey points and
how each is placed in the case's frame. Plain values, no I/O; not a model input.

An image is placed by an affine map from its pixels (u to the right, v down,
as a painter draws them) to the case frame [m] (x along the road, y to the
left): ``x = a·u + b·v + c``, ``y = d·u + e·v + f``. It is built in two steps,
as a reconstructionist calibrates a diagram:

1. the scale: two pixels a known distance apart (:func:`scale_map`), or the
   image's world file (.pgw/.jgw/.tfw, :func:`world_file_map`);
2. the frame: the pixel of the origin (the trip point) and one along the x axis
   (the road direction) (:func:`framed`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from .scene_points import Frame, SurveyPoint

Affine = tuple[float, float, float, float, float, float]
"""(a, b, c, d, e, f): x = a·u + b·v + c, y = d·u + e·v + f."""

Pixel = tuple[float, float]


def apply(m: Affine, u: float, v: float) -> tuple[float, float]:
    """The point (x, y) of pixel (u, v) under ``m``."""
    a, b, c, d, e, f = m
    return a * u + b * v + c, d * u + e * v + f


def invert(m: Affine) -> Affine:
    """The inverse map: (x, y) to pixel (u, v). ValueError for a singular map."""
    a, b, c, d, e, f = m
    det = a * e - b * d
    if det == 0 or not math.isfinite(det):
        raise ValueError("the image's placement is singular")
    ia, ib, id_, ie = e / det, -b / det, -d / det, a / det
    return ia, ib, -(ia * c + ib * f), id_, ie, -(id_ * c + ie * f)


def scale_map(p1: Pixel, p2: Pixel, distance: float) -> Affine:
    """Pixels to a plan in metres, y up, at the scale that puts ``p1`` and ``p2``
    ``distance`` [m] apart. ValueError for coincident pixels or a distance ≤ 0."""
    pixels = math.hypot(p2[0] - p1[0], p2[1] - p1[1])
    if pixels == 0:
        raise ValueError("the two points are the same pixel")
    if not (distance > 0 and math.isfinite(distance)):
        raise ValueError("the distance must be greater than 0")
    s = distance / pixels
    return s, 0.0, 0.0, 0.0, -s, 0.0


def world_file_map(values: tuple[float, ...], unit: float) -> Affine:
    """A world file's six lines (A, D, B, E, C, F: X = A·u + B·v + C,
    Y = D·u + E·v + F, for the pixel's centre) in ``unit`` [m] as a map to a plan
    in metres; pixel (u, v) here is the pixel's corner, hence the half pixel."""
    A, D, B, E, C, F = values
    C, F = C - 0.5 * (A + B), F - 0.5 * (D + E)
    return A * unit, B * unit, C * unit, D * unit, E * unit, F * unit


def framed(to_plan: Affine, origin: Pixel, along: Pixel) -> Affine:
    """``to_plan`` followed by the move to the case frame whose origin is pixel
    ``origin`` and whose x axis points towards pixel ``along``."""
    ox, oy = apply(to_plan, *origin)
    ax, ay = apply(to_plan, *along)
    if ax == ox and ay == oy:
        raise ValueError("the origin and the point on the x axis are the same point")
    angle = math.atan2(ay - oy, ax - ox)
    c, s = math.cos(angle), math.sin(angle)
    a, b, cc, d, e, f = to_plan
    # x = c·(X − ox) + s·(Y − oy); y = −s·(X − ox) + c·(Y − oy)
    return (c * a + s * d, c * b + s * e, c * (cc - ox) + s * (f - oy),
            -s * a + c * d, -s * b + c * e, -s * (cc - ox) + c * (f - oy))


@dataclass(frozen=True)
class Underlay:
    """A scaled diagram or aerial photo under the scene.

    path : the image file, absolute while open (a file stores it relative)
    sha256 : the image's digest when it was placed ("" if not read)
    placement : pixels to the case frame [m]; None until calibrated
    scale_points, scale_distance : step 1 by clicks: two pixels, their distance [m]
    world_file : step 1 by the image's world file (its path), with world_unit [m]
    axis_points : step 2: the origin's pixel and one on the x axis
    opacity : 0 to 1; visible : whether it is drawn
    """

    path: str
    sha256: str = ""
    placement: Affine | None = None
    scale_points: tuple[Pixel, Pixel] | None = None
    scale_distance: float | None = None
    world_file: str | None = None
    world_unit: float | None = None
    axis_points: tuple[Pixel, Pixel] | None = None
    opacity: float = 0.6
    visible: bool = True


@dataclass(frozen=True)
class PointLayer:
    """A survey point file shown on the scene.

    path : the file (absolute while open); order, units : how it was read (a
    DXF drawing has no order; its units may be its own, None); frame : the
    survey's coordinates to the case frame; points : as read (not saved: the
    file is read again on opening); sha256 : the file's digest when it was read
    """

    path: str
    order: str | None
    units: str | None
    frame: Frame
    points: tuple[SurveyPoint, ...] = field(default=(), compare=False)
    sha256: str = ""

    def case_points(self) -> list[tuple[float, float, str]]:
        """Each point's (x, y) [m] in the case frame and its description."""
        return [(*self.frame.to_case(p.east, p.north), p.description) for p in self.points]


@dataclass(frozen=True)
class Scene:
    """Everything on the scene diagram that is not the case itself."""

    underlay: Underlay | None = None
    layers: tuple[PointLayer, ...] = ()

    @property
    def empty(self) -> bool:
        """Whether there is nothing to keep."""
        return self.underlay is None and not self.layers
