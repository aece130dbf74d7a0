"""Reading survey points from a DXF drawing (ezdxf).

From the drawing's model space: POINT entities; INSERT entities (block
references) at their insertion point, their rotation giving the heading of the
vehicle's front (the block drawn facing its +x axis) and an attribute ``ID`` (or
``DESC``, ``NAME``, ``LABEL``) giving their description, such as ``T3``; TEXT and
MTEXT labels, each naming the nearest unnamed POINT within five text heights of
its insertion point (a label with no POINT near it is a point of its own, at its
insertion point). Lengths are in the drawing's ``$INSUNITS``; a drawing that
does not set them needs the unit given (``ft`` or ``m``), and one given
explicitly wins over the drawing's.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from typing import Any, Final

import ezdxf
import numpy as np
from ezdxf.document import Drawing
from ezdxf.entities import MText

from ..model.case import CaseError, Problem
from ..model.scene_points import SurveyPoint
from .survey_points import UNITS, PointFile

INSUNITS: Final = {1: ("in", 0.0254), 2: ("ft", 0.3048), 3: ("mi", 1609.344),
                   4: ("mm", 0.001), 5: ("cm", 0.01), 6: ("m", 1.0), 7: ("km", 1000.0),
                   10: ("yd", 0.9144)}
"""The $INSUNITS codes OTM reads: (name, size [m])."""

ID_TAGS: Final = ("ID", "DESC", "NAME", "LABEL")
"""The INSERT attributes that name a point, the first found wins."""


@dataclass
class _Label:
    text: str
    x: float
    y: float
    height: float
    where: str


def drawing_scale(doc: Drawing, units: str | None, source: str) -> tuple[float, str | None]:
    """The size [m] of one drawing unit, and a note when the given unit overrides
    the drawing's; a CaseError naming $INSUNITS when neither says."""
    code = int(doc.header.get("$INSUNITS", 0) or 0)
    own = INSUNITS.get(code)
    if units is not None:
        if units not in UNITS:
            raise CaseError([Problem("units", f"{units!r} is not ft or m")], source)
        note = None
        if own is not None and abs(own[1] - UNITS[units]) > 1e-12:
            note = (f"the drawing's $INSUNITS says {own[0]}; read in {units} as asked")
        return UNITS[units], note
    if own is None:
        what = "not set" if code == 0 else f"{code}, a unit OTM does not read"
        raise CaseError([Problem("$INSUNITS", f"the drawing's units are {what}: give them "
                                 "(ft or m)")], source)
    return own[1], None


def read_dxf_points(path: str | os.PathLike[str], units: str | None) -> PointFile:
    """The named points of a DXF file (see the module's docstring)."""
    source = str(path)
    doc = _read_drawing(path, source)
    scale, note = drawing_scale(doc, units, source)
    return points_of(doc, scale, [note] if note else [])


def drawing_preview(path: str | os.PathLike[str]) -> tuple[str | None, PointFile]:
    """What an import dialog shows of a DXF file before its unit is chosen: the
    unit its ``$INSUNITS`` names (None when unset or one OTM does not read) and its
    points with lengths in drawing units (not converted). CaseError or OSError as
    :func:`read_dxf_points` gives them."""
    doc = _read_drawing(path, str(path))
    own = INSUNITS.get(int(doc.header.get("$INSUNITS", 0) or 0))
    return (own[0] if own else None), points_of(doc, 1.0, [])


def _read_drawing(path: str | os.PathLike[str], source: str) -> Drawing:
    with open(path, "rb"):
        pass  # a missing or unreadable file is the system's OSError, as given
    try:
        doc = ezdxf.readfile(path)
    except OSError as exc:
        if exc.errno is not None:
            raise
        raise CaseError([Problem("file", "is not a DXF drawing")], source) from None
    except ezdxf.DXFError as exc:
        raise CaseError([Problem("file", f"is not a DXF drawing OTM can read ({exc})")],
                        source) from None
    return doc


def _attribute(insert: Any) -> str:
    tags = {a.dxf.tag.upper(): a.dxf.text for a in insert.attribs}
    for tag in ID_TAGS:
        if tags.get(tag):
            return str(tags[tag]).strip()
    return ""


def points_of(doc: Drawing, scale: float, notes: list[str]) -> PointFile:
    """The points of ``doc``'s model space, lengths × ``scale`` [m]."""
    points: list[SurveyPoint] = []
    plain: list[tuple[float, float, float, str]] = []
    labels: list[_Label] = []
    counts: dict[str, int] = {}
    for entity in doc.modelspace():
        kind = entity.dxftype()
        counts[kind] = counts.get(kind, 0) + 1
        where = f"{kind} #{counts[kind]}"
        if kind == "POINT":
            x, y, z = entity.dxf.location
            plain.append((x, y, z, where))
        elif kind == "INSERT":
            x, y, z = entity.dxf.insert
            name = _attribute(entity)
            if not name:
                notes.append(f"{where} (block {entity.dxf.name}) has no ID attribute: "
                             "read past")
                continue
            points.append(SurveyPoint("", x * scale, y * scale, z * scale, name,
                                      f"{where} (block {entity.dxf.name})",
                                      heading=math.radians(entity.dxf.rotation)))
        elif kind in ("TEXT", "MTEXT"):
            if isinstance(entity, MText):
                text, height = str(entity.plain_text()), entity.dxf.char_height
            else:
                text, height = str(entity.dxf.text), entity.dxf.height
            x, y, _ = entity.dxf.insert
            if text.strip():
                labels.append(_Label(text.strip(), x, y, float(height or 1.0), where))
    names = _attach(plain, labels)
    for i, (x, y, z, where) in enumerate(plain):
        label = names.get(i)
        points.append(SurveyPoint("", x * scale, y * scale, z * scale,
                                  label.text if label else "",
                                  f"{where} (labelled by {label.where})" if label else where))
    for label in labels:
        if all(label is not other for other in names.values()):
            points.append(SurveyPoint("", label.x * scale, label.y * scale, None, label.text,
                                      f"{label.where} (no POINT near it: its insertion "
                                      "point)"))
    if not points:
        raise CaseError([Problem("file", "the drawing holds no POINT, INSERT with an ID "
                                 "attribute, or TEXT label")])
    return PointFile(tuple(points), tuple(notes))


def _attach(plain: list[tuple[float, float, float, str]],
            labels: list[_Label]) -> dict[int, _Label]:
    """Each label to the nearest free POINT within five text heights, nearest pairs
    first; POINT index → label. Each label's distances to every POINT are worked
    out at once (numpy), so a survey drawing of thousands of both reads quickly."""
    if not plain or not labels:
        return {}
    px = np.array([p[0] for p in plain], dtype=float)
    py = np.array([p[1] for p in plain], dtype=float)
    pairs = []
    for j, lb in enumerate(labels):
        d = np.hypot(px - lb.x, py - lb.y)
        near = np.flatnonzero(d <= 5 * lb.height)
        pairs += [(float(d[i]), int(i), j) for i in near]
    pairs.sort()
    out: dict[int, _Label] = {}
    used: set[int] = set()
    for _, i, j in pairs:
        if i in out or j in used:
            continue
        out[i] = labels[j]
        used.add(j)
    return out
