"""The scene's files: survey points read by their suffix (text or DXF), an
underlay image's world file and digest."""

from __future__ import annotations

import hashlib
import math
import os
from pathlib import Path

from ..model.case import CaseError, Problem
from .survey_points import PointFile, read_point_file


def read_points(path: str | os.PathLike[str], order: str | None,
                units: str | None) -> PointFile:
    """The points of a survey file: a DXF drawing (``.dxf``, its $INSUNITS or
    ``units``; ``order`` unused) or a text point file (CSV or whitespace, in
    columns ``order`` and ``units``)."""
    if Path(path).suffix.lower() == ".dxf":
        from .dxf_points import read_dxf_points  # ezdxf: only a drawing needs it

        return read_dxf_points(path, units)
    return read_point_file(path, order, units)


WORLD_SUFFIXES = {".png": (".pgw", ".pngw"), ".jpg": (".jgw", ".jpgw"),
                  ".jpeg": (".jgw", ".jpegw"), ".tif": (".tfw", ".tifw"),
                  ".tiff": (".tfw", ".tiffw")}
"""An image's suffix and its world file's usual suffixes (``.wld`` fits any)."""


def world_file_for(image: str | os.PathLike[str]) -> Path | None:
    """The world file beside ``image`` (same name, .pgw/.jgw/.tfw or .wld), or None."""
    p = Path(image)
    for suffix in (*WORLD_SUFFIXES.get(p.suffix.lower(), ()), ".wld"):
        for candidate in (p.with_suffix(suffix), p.with_suffix(suffix.upper())):
            if candidate.is_file():
                return candidate
    return None


def read_world_file(path: str | os.PathLike[str]) -> tuple[float, ...]:
    """A world file's six numbers (A, D, B, E, C, F), one a line; a CaseError
    naming the line that is not a number."""
    text = Path(path).read_text(encoding="utf-8", errors="replace")
    lines = [line.strip() for line in text.splitlines() if line.strip()]
    problems = []
    values: list[float] = []
    for i, line in enumerate(lines[:6], start=1):
        try:
            value = float(line)
        except ValueError:
            problems.append(Problem(f"line {i}", f"{line[:40]!r} is not a number"))
            continue
        if not math.isfinite(value):
            problems.append(Problem(f"line {i}", f"{line!r} is not a finite number"))
        values.append(value)
    if len(lines) < 6:
        problems.append(Problem("file", f"a world file has six lines; this one has "
                                f"{len(lines)}"))
    if problems:
        raise CaseError(problems, str(path))
    return tuple(values)


def file_sha256(path: str | os.PathLike[str]) -> str:
    """The SHA-256 of a file's bytes, in hex."""
    digest = hashlib.sha256()
    with open(path, "rb") as handle:
        for block in iter(lambda: handle.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()
