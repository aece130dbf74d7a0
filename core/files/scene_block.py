"""The scene kept with a case: the ``scene`` block of a ``.otm`` file.

The scene (an underlay image and survey point files, :mod:`otm.core.model.scene`)
is not a model input: it changes neither the solve nor the case's SHA-256. Its
files are named relative to the case file's folder, so that a case moved with
its diagram still finds it; lengths are in the case's units, angles in degrees.

```json
"scene": {
  "underlay": {"path": "diagram.png", "sha256": "…",
               "placement": [0.1, 0.0, -15.0, 0.0, -0.1, 42.0],
               "scale_points": [[100, 560], [500, 560]], "scale_distance": 40.0,
               "axis_points": [[150, 420], [932.5, 254.7]],
               "opacity": 0.6, "visible": true},
  "points": [{"path": "survey.csv", "order": "PNEZD", "units": "ft", "sha256": "…",
              "frame": {"east": 5000.0, "north": 2000.0, "angle": 30.0}}]
}
```

Reading never fails a case: a damaged block is left out with a warning, a
missing image or point file opens with a note (and stays named in the block,
so that saving keeps it), a file changed since it was placed is noted.
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
from pathlib import Path
from typing import Any, Final

from ..model.case import CaseError
from ..model.scene import PointLayer, Scene, Underlay
from ..model.scene_points import Frame, SurveyPoint
from ..model.units import UnitSystem
from .scene_files import file_sha256, read_points
from .survey_points import ORDERS, UNITS

FIELD: Final = "scene"
"""The case file's key of the block."""


class SceneBlockError(ValueError):
    """A block that cannot be read; the message names the field."""


def _relative(path: str, folder: Path | None) -> str:
    """``path`` relative to ``folder`` with / separators (absolute when it cannot be:
    another drive, or no folder)."""
    if folder is None:
        return Path(path).as_posix()
    try:
        return Path(os.path.relpath(path, folder)).as_posix()
    except ValueError:
        return Path(path).as_posix()


def _absolute(text: str, folder: Path | None) -> str:
    p = Path(text)
    if not p.is_absolute() and folder is not None:
        p = folder / p
    return os.path.normpath(p)


def _round(value: float) -> float:
    """``value`` to 15 significant digits (what a reader sees is what is kept)."""
    return float(f"{value:.15g}")


def scene_to_dict(scene: Scene, folder: Path | None, system: UnitSystem) -> dict[str, Any]:
    """The block for ``scene`` of a case file in ``folder``, lengths in ``system``."""
    k = 1.0 / system.factor("length")
    out: dict[str, Any] = {}
    u = scene.underlay
    if u is not None:
        block: dict[str, Any] = {"path": _relative(u.path, folder), "sha256": u.sha256}
        if u.placement is not None:
            block["placement"] = [_round(v * k) for v in u.placement]
        if u.scale_points is not None and u.scale_distance is not None:
            block["scale_points"] = [[_round(c) for c in p] for p in u.scale_points]
            block["scale_distance"] = _round(u.scale_distance * k)
        if u.world_file is not None and u.world_unit is not None:
            block["world_file"] = _relative(u.world_file, folder)
            block["world_unit"] = "ft" if abs(u.world_unit - UNITS["ft"]) < 1e-12 else "m"
        if u.axis_points is not None:
            block["axis_points"] = [[_round(c) for c in p] for p in u.axis_points]
        block["opacity"] = _round(u.opacity)
        block["visible"] = u.visible
        out["underlay"] = block
    if scene.layers:
        out["points"] = [{
            "path": _relative(layer.path, folder), "order": layer.order, "units": layer.units,
            "sha256": layer.sha256,
            "frame": {"east": _round(layer.frame.east * k), "north": _round(layer.frame.north * k),
                      "angle": _round(math.degrees(layer.frame.angle))}}
            for layer in scene.layers]
    return out


def _number(data: dict[str, Any], key: str, where: str) -> float:
    value = data.get(key)
    if isinstance(value, bool) or not isinstance(value, (int, float)) or \
            not math.isfinite(value):
        raise SceneBlockError(f"{where}.{key}: {value!r} is not a finite number")
    return float(value)


def _numbers(value: object, count: int, where: str) -> list[float]:
    if not isinstance(value, list) or len(value) != count:
        raise SceneBlockError(f"{where}: must be a list of {count} numbers")
    return [_number({"v": v}, "v", where) for v in value]


def _pixels(value: object, where: str) -> tuple[tuple[float, float], tuple[float, float]]:
    if not isinstance(value, list) or len(value) != 2:
        raise SceneBlockError(f"{where}: must be two [u, v] pixels")
    a, b = (_numbers(p, 2, where) for p in value)
    return (a[0], a[1]), (b[0], b[1])


def _text(data: dict[str, Any], key: str, where: str) -> str:
    value = data.get(key)
    if not isinstance(value, str) or not value:
        raise SceneBlockError(f"{where}.{key}: must be a file name")
    return value


def scene_from_dict(data: object, folder: Path | None,
                    system: UnitSystem) -> tuple[Scene, list[str]]:
    """The scene of a case file's block (the case file in ``folder``) and the notes
    about it; raises :class:`SceneBlockError` naming the field that cannot be read."""
    if not isinstance(data, dict):
        raise SceneBlockError("must be an object")
    unknown = set(data) - {"underlay", "points"}
    if unknown:
        raise SceneBlockError(f"{sorted(unknown)[0]}: is not a field of the block")
    f = system.factor("length")
    notes: list[str] = []
    underlay = None
    if data.get("underlay") is not None:
        underlay = _underlay(data["underlay"], folder, f, notes)
    layers: list[PointLayer] = []
    points = data.get("points", [])
    if not isinstance(points, list):
        raise SceneBlockError("points: must be a list")
    for i, item in enumerate(points):
        layers.append(_layer(item, f"points.{i}", folder, f, notes))
    return Scene(underlay, tuple(layers)), notes


def _underlay(block: object, folder: Path | None, f: float, notes: list[str]) -> Underlay:
    where = "underlay"
    if not isinstance(block, dict):
        raise SceneBlockError(f"{where}: must be an object")
    path = _absolute(_text(block, "path", where), folder)
    placement = None
    if "placement" in block:
        a, b, c, d, e, g = _numbers(block["placement"], 6, f"{where}.placement")
        placement = (a * f, b * f, c * f, d * f, e * f, g * f)
    scale_points = _pixels(block["scale_points"], f"{where}.scale_points") \
        if "scale_points" in block else None
    distance = _number(block, "scale_distance", where) * f if "scale_distance" in block \
        else None
    world = _absolute(_text(block, "world_file", where), folder) if "world_file" in block \
        else None
    unit = block.get("world_unit")
    if world is not None and unit not in UNITS:
        raise SceneBlockError(f"{where}.world_unit: {unit!r} is not ft or m")
    axis = _pixels(block["axis_points"], f"{where}.axis_points") if "axis_points" in block \
        else None
    opacity = _number(block, "opacity", where) if "opacity" in block else 0.6
    visible = block.get("visible", True)
    if not isinstance(visible, bool):
        raise SceneBlockError(f"{where}.visible: must be true or false")
    digest = block.get("sha256", "")
    if not isinstance(digest, str):
        raise SceneBlockError(f"{where}.sha256: must be text")
    _check_file(path, digest, "the underlay image", notes)
    return Underlay(path, digest, placement, scale_points, distance, world,
                    UNITS[unit] if world is not None and isinstance(unit, str) else None,
                    axis, min(max(opacity, 0.0), 1.0), visible)


def _check_file(path: str, digest: str, what: str, notes: list[str]) -> bool:
    """Note a missing file, or one whose SHA-256 is not the one kept; whether it is there."""
    try:
        now = file_sha256(path)
    except OSError:
        notes.append(f"{what} {path} is missing; the scene opens without it")
        return False
    if digest and now != digest:
        notes.append(f"{what} {path} has changed since it was placed (its SHA-256 is not "
                     "the one kept): check where it lies")
    return True


def _layer(item: object, where: str, folder: Path | None, f: float,
           notes: list[str]) -> PointLayer:
    if not isinstance(item, dict):
        raise SceneBlockError(f"{where}: must be an object")
    path = _absolute(_text(item, "path", where), folder)
    order, units = item.get("order"), item.get("units")
    if order is not None and order not in ORDERS:
        raise SceneBlockError(f"{where}.order: {order!r} is not one of {', '.join(ORDERS)}")
    if units is not None and units not in UNITS:
        raise SceneBlockError(f"{where}.units: {units!r} is not ft or m")
    frame_data = item.get("frame")
    if not isinstance(frame_data, dict):
        raise SceneBlockError(f"{where}.frame: must be an object")
    frame = Frame(_number(frame_data, "east", f"{where}.frame") * f,
                  _number(frame_data, "north", f"{where}.frame") * f,
                  math.radians(_number(frame_data, "angle", f"{where}.frame")))
    digest = item.get("sha256", "")
    if not isinstance(digest, str):
        raise SceneBlockError(f"{where}.sha256: must be text")
    points: tuple[SurveyPoint, ...] = ()
    if _check_file(path, digest, "the point file", notes):
        try:
            points = read_points(path, order, units).points
        except (OSError, CaseError) as exc:
            notes.append(f"the point file {path} cannot be read ({exc}); its points are "
                         "not shown")
    return PointLayer(path, order, units, frame, points, digest)


def read_field(data: dict[str, Any], folder: Path | None, system: UnitSystem,
               warnings: list[str]) -> Scene:
    """The scene of a case file's parsed JSON (an empty one if it has none); a
    damaged block is left out, and every note is added to ``warnings``."""
    block = data.get(FIELD)
    if block is None:
        return Scene()
    try:
        scene, notes = scene_from_dict(block, folder, system)
    except SceneBlockError as exc:
        warnings.append(f"{FIELD}.{exc}; the scene (underlay and points) is left out")
        return Scene()
    warnings.extend(notes)
    return scene


def format_field(scene: Scene, folder: Path | None, system: UnitSystem) -> str:
    """The block as the last field of a case file's text ("" for an empty scene)."""
    if scene.empty:
        return ""
    body = json.dumps(scene_to_dict(scene, folder, system), indent=2, ensure_ascii=False)
    return f'"{FIELD}": ' + body.replace("\n", "\n  ")


def relative_to(scene: Scene, folder: Path) -> Scene:
    """``scene`` with its files named relative to ``folder`` (where the case file is
    written), as the block keeps them."""
    underlay = scene.underlay
    if underlay is not None:
        world = _relative(underlay.world_file, folder) if underlay.world_file else None
        underlay = dataclasses.replace(underlay, path=_relative(underlay.path, folder),
                                       world_file=world)
    layers = tuple(dataclasses.replace(layer, path=_relative(layer.path, folder))
                   for layer in scene.layers)
    return Scene(underlay, layers)
