"""The scene's files: survey points read by their suffix (text or DXF)."""

from __future__ import annotations

import os
from pathlib import Path

from .dxf_points import read_dxf_points
from .survey_points import PointFile, read_point_file


def read_points(path: str | os.PathLike[str], order: str | None,
                units: str | None) -> PointFile:
    """The points of a survey file: a DXF drawing (``.dxf``, its $INSUNITS or
    ``units``; ``order`` unused) or a text point file (CSV or whitespace, in
    columns ``order`` and ``units``)."""
    if Path(path).suffix.lower() == ".dxf":
        return read_dxf_points(path, units)
    return read_point_file(path, order, units)
