"""Reading total-station point files: CSV or whitespace-separated text.

Each line is one point, its columns in one of the usual orders (:data:`ORDERS`):
P the point number, N and E (northing, easting) or X and Y, Z the elevation, D
the description (``T3``, ``T3F``, ``POR``, ``gouge 2`` …; the rest of a
whitespace line). The unit (``ft`` or ``m``) is always given by the user; a file
does not say it and OTM never guesses. Blank lines and lines starting with ``#``
or ``//`` are read past; a first line whose coordinates are not numbers is a
header. Every other line that cannot be read is an error naming its line number;
all of them are listed at once.
"""

from __future__ import annotations

import csv
import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Final

from ..model.case import CaseError, Problem
from ..model.scene_points import SurveyPoint
from ..model.units import FOOT

ORDERS: Final = ("PNEZD", "PENZD", "NEZD", "ENZD", "XYZD")
"""The column orders a point file may have."""

UNITS: Final = {"ft": FOOT, "m": 1.0}
"""A point file's length units and their size [m]."""

MAX_POINT_FILE_BYTES: Final = 20 * 1024 * 1024


@dataclass(frozen=True)
class PointFile:
    """The points read from one file and the notes about what was read past."""

    points: tuple[SurveyPoint, ...]
    notes: tuple[str, ...]


def split_line(line: str, order: str = "PNEZD") -> list[str]:
    """A line's fields: by commas (CSV, quotes allowed) if it has any, else by runs
    of white space, the description being the rest of the line."""
    if "," in line:
        fields = [f.strip() for f in next(csv.reader([line]))]
        while len(fields) > len(order) and not fields[-1]:
            fields.pop()  # a trailing comma
        return fields
    parts = line.split()
    width = len(order)
    if len(parts) > width and order.endswith("D"):
        head = parts[:width - 1]
        return [*head, " ".join(parts[width - 1:])]
    return parts


def check_choices(order: str | None, units: str | None, source: str) -> tuple[str, float]:
    """The column order and the unit's size [m]; a CaseError naming what is missing
    or not known."""
    problems = []
    if order is None or order.upper() not in ORDERS:
        problems.append(Problem("order", f"{order!r} is not one of {', '.join(ORDERS)}"
                                if order is not None else
                                f"the column order is not given; one of {', '.join(ORDERS)}"))
    if units is None:
        problems.append(Problem("units", "the point file's units are not given: ft or m "
                                "(a point file does not say, and OTM does not guess)"))
    elif units not in UNITS:
        problems.append(Problem("units", f"{units!r} is not ft or m"))
    if problems:
        raise CaseError(problems, source)
    assert order is not None
    assert units is not None
    return order.upper(), UNITS[units]


def _number(text: str) -> float | None:
    try:
        value = float(text)
    except ValueError:
        return None
    return value if math.isfinite(value) else None


def parse_points(text: str, order: str | None, units: str | None,
                 source: str = "points") -> PointFile:
    """The points of a point file's ``text`` in columns ``order``, lengths in
    ``units`` ("ft" or "m"); raises :class:`CaseError` listing every bad line."""
    order, scale = check_choices(order, units, source)
    column = {name: i for i, name in enumerate(order)}
    x_key, y_key = ("E", "N") if "E" in column else ("X", "Y")
    problems: list[Problem] = []
    notes: list[str] = []
    points: list[SurveyPoint] = []
    seen_data = False
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip().lstrip("\ufeff")
        if not line or line.startswith(("#", "//")):
            continue
        fields = split_line(line, order)
        where = f"line {number}"

        def field(name: str, fields: list[str] = fields) -> str:
            i = column.get(name)
            return fields[i] if i is not None and i < len(fields) else ""

        east, north = _number(field(x_key)), _number(field(y_key))
        if east is None or north is None:
            if not seen_data and not points and not problems and number == _first_line(text):
                notes.append(f"{where}: read as a header ({line[:60]})")
                continue
            bad = [name for name, value in ((y_key, north), (x_key, east)) if value is None]
            problems.append(Problem(where, " and ".join(
                f"{name} {field(name)!r} is not a number" if field(name) else
                f"{name} is missing" for name in bad) + f" (columns {order})"))
            continue
        seen_data = True
        z_text = field("Z")
        elevation = _number(z_text)
        if z_text and elevation is None:
            problems.append(Problem(where, f"Z {z_text!r} is not a number (columns {order})"))
            continue
        if len(fields) > len(order):
            problems.append(Problem(where, f"{len(fields)} fields; columns {order} take at "
                                    f"most {len(order)}"))
            continue
        points.append(SurveyPoint(
            number=field("P"), east=east * scale, north=north * scale,
            elevation=None if elevation is None else elevation * scale,
            description=field("D"), where=where))
    if problems:
        raise CaseError(problems, source)
    if not points:
        raise CaseError([Problem("points", "the file holds no points")], source)
    return PointFile(tuple(points), tuple(notes))


def _first_line(text: str) -> int:
    """The number of the first line that is not blank or a comment."""
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip().lstrip("\ufeff")
        if line and not line.startswith(("#", "//")):
            return number
    return 0


def read_text(path: str | os.PathLike[str]) -> str:
    """A point file's text (UTF-8, or Latin-1 when it is not), at most 20 MB;
    OSError as the system gives it, a CaseError for a file too large."""
    p = Path(path)
    with p.open("rb") as handle:
        data = handle.read(MAX_POINT_FILE_BYTES + 1)
    if len(data) > MAX_POINT_FILE_BYTES:
        raise CaseError([Problem("file", "is larger than 20 MB; a point file is far "
                                 "smaller")], str(path))
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError:
        return data.decode("latin-1")


def read_point_file(path: str | os.PathLike[str], order: str | None,
                    units: str | None) -> PointFile:
    """The points of a text point file (see :func:`parse_points`)."""
    return parse_points(read_text(path), order, units, source=str(path))


def preview(path: str | os.PathLike[str], order: str, rows: int = 8) -> list[list[str]]:
    """The first ``rows`` lines of a point file split into fields (for a dialog's
    preview of the column order)."""
    out: list[list[str]] = []
    for raw in read_text(path).splitlines():
        line = raw.strip()
        if not line or line.startswith(("#", "//")):
            continue
        out.append(split_line(line, order))
        if len(out) >= rows:
            break
    return out
