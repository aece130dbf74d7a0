"""The JSON object that ``otm solve --json`` prints (docs/command-line.md): SI,
with the unit in every key's name, whatever the case's units."""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np

from ..analysis.overrun import Overrun
from ..model.result import Band, Candidate, Result
from .tables import solution_rows


def _num(value: float) -> float | None:
    """JSON has no NaN: an undefined number is null."""
    return float(value) if math.isfinite(value) else None


def finite_json(value: Any) -> Any:
    """``value`` (parsed-JSON-like data) with every NaN or infinity made null.

    JSON has neither; a value that does not exist (μ* where the occupant does
    not slide, say) is null, so that any strict JSON parser reads the output.
    """
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, np.floating):
        return _num(float(value))
    if isinstance(value, dict):
        return {key: finite_json(item) for key, item in value.items()}
    if isinstance(value, (list, tuple)):
        return [finite_json(item) for item in value]
    return value


def dumps(value: Any) -> str:
    """Strict JSON text of ``value`` (indented; NaN and infinities as null)."""
    return json.dumps(finite_json(value), indent=2, allow_nan=False)


def _candidate(c: Candidate) -> dict[str, Any]:
    return {"eject_time_s": c.t, "roll_number": c.roll_number, "mu_slide": c.mu_slide}


def _band(b: Band) -> dict[str, Any]:
    return {"start_s": b.start, "end_s": b.end, "start_roll_number": b.start_roll_number,
            "end_roll_number": b.end_roll_number}


def _overrun(o: Overrun | None) -> dict[str, Any]:
    """A solution's overrun check (otm.core.analysis.overrun): null without one."""
    return {"overrun_time_s": None if o is None else o.t,
            "overrun_x_m": None if o is None else o.x,
            "overrun_y_m": None if o is None else o.y,
            "overrun_vehicle_speed_mps": None if o is None else o.vehicle_speed}


def result_to_json(result: Result) -> dict[str, Any]:
    """The solved case as plain JSON data (null for a number that does not exist)."""
    v = result.vehicle
    segmented = any(tp.drag_factor is not None for tp in result.case.templates)
    templates = [{
        "t_s": r.t, "dt_s": r.dt, "ds_m": r.ds, "x_m": r.x, "y_m": r.y, "speed_mps": r.speed,
        "path_angle_deg": float(np.degrees(r.path_angle)), "roll_deg": float(np.degrees(r.roll)),
        "roll_rate_dps": float(np.degrees(r.roll_rate)), "yaw_deg": float(np.degrees(r.yaw)),
        "yaw_rate_dps": float(np.degrees(r.yaw_rate)), "path_x_m": r.path_x, "path_y_m": r.path_y,
        **({"drag_factor": _num(r.drag_factor)} if segmented else {}),
    } for r in result.templates]
    known = result.case.vehicle.known_trip_speed
    check = {} if known is None else {"known_trip_speed_mps": known,
                                      "trip_speed_difference_mps": v.trip_speed - known}
    solutions = [{
        "eject_time_s": s.t, "roll_number": s.roll_number,
        "roll_angle_deg": float(np.degrees(s.roll)), "vehicle_distance_m": s.vehicle_distance,
        "vehicle_speed_mps": s.vehicle_speed,
        "launch_angle_deg": float(np.degrees(s.launch_angle)),
        "ejection_speed_mps": s.ejection_speed,
        "vertical_landing_speed_mps": s.vertical_landing_speed, "max_height_m": s.max_height,
        "air_distance_m": s.air_distance, "slide_distance_m": s.slide_distance,
        "total_distance_m": s.total_distance, "mu_slide": _num(s.mu_slide), "miss_m": s.miss,
        "landing_x_m": s.land_x, "landing_y_m": s.land_y, "rest_x_m": s.rest_x,
        "rest_y_m": s.rest_y, "eject_x_m": s.eject_x, "eject_y_m": s.eject_y,
        "eject_z_m": s.eject_z, "air_time_s": s.air_time,
        "window_start_s": s.window_start, "window_end_s": s.window_end,
        "window_start_roll_number": s.window_start_roll_number,
        "window_end_roll_number": s.window_end_roll_number,
        **_overrun(row.overrun),
    } for row in solution_rows(result) for s in (row.solution,)]
    return finite_json({
        "vehicle": {
            "trip_speed_mps": v.trip_speed, "roll_time_s": v.roll_time,
            "roll_distance_m": v.roll_distance, "roll_rate_scale": v.roll_rate_scale,
            "path_end_x_m": v.path_end_x, "path_end_y_m": v.path_end_y, **check,
        },
        "templates": templates,
        "solutions": solutions,
        "near_misses": [{"eject_time_s": m.t, "roll_number": m.roll_number, "miss_m": m.miss,
                         "mu_slide": _num(m.mu_slide)} for m in result.near_misses],
        "longitudinal_candidates": [_candidate(c) for c in result.longitudinal_candidates],
        "lateral_candidates": [_candidate(c) for c in result.lateral_candidates],
        "longitudinal_bands": [_band(b) for b in result.longitudinal_bands],
        "lateral_bands": [_band(b) for b in result.lateral_bands],
    })
