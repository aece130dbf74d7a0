"""What one cell of a workbook says, for every reader of its sheets: its number
(or the problem with it, naming its cell), its value as a message quotes it, its
text as headers and keys are compared, and the unit a header, a units row or a
Case row's Unit cell gives (SI per unit: metres, radians, m/s, rad/s).
"""

from __future__ import annotations

import datetime as dt
import json
import math
import re

from ..model.case import Problem
from ..model.units import FOOT, Quantity
from .workbook_open import _Cell

_NUMBER_TEXT = re.compile(r"[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?")


# -- numbers and text ------------------------------------------------------------------


def _quote(value: object) -> str:
    """A cell's value as a message shows it: "abc", 12.5, TRUE, 2024-01-31."""
    if isinstance(value, str):
        text = json.dumps(value, ensure_ascii=False)
    elif isinstance(value, bool):
        text = "TRUE" if value else "FALSE"
    elif isinstance(value, (dt.date, dt.time)):
        text = value.isoformat()
    else:
        text = repr(value)
    return text if len(text) <= 40 else text[:37] + "..."


def _no_saved_value(cell: _Cell) -> str:
    return (f"holds the formula ={cell.formula} but no saved result; open the workbook in "
            "Excel or LibreOffice and save it (so the result is stored), or type the number")


def _number(cell: _Cell, where: str) -> float | Problem | None:
    """A cell's number, None if blank, or the Problem with it."""
    if cell.formula is not None and cell.value is None:
        return Problem(where, _no_saved_value(cell))
    value = cell.value
    if cell.blank:
        return None
    if cell.error:
        return Problem(where, f"{_quote(value)} is an Excel error, not a number")
    if isinstance(value, bool):
        return Problem(where, f"{_quote(value)} is not a number")
    if isinstance(value, (int, float)):
        try:
            number = float(value)
        except OverflowError:
            number = math.inf
        if not math.isfinite(number):
            return Problem(where, f"{_quote(value)} is not a finite number")
        return number
    if isinstance(value, str):
        text = value.strip().replace("\u2212", "-")
        if _NUMBER_TEXT.fullmatch(text):
            return float(text)
        return Problem(where, f"{_quote(value)} is not a number")
    if isinstance(value, (dt.date, dt.time, dt.timedelta)):
        return Problem(where, f"{_quote(value)} is a date or a time, not a number")
    return Problem(where, f"{_quote(value)} is not a number")


def _norm(text: str) -> str:
    """Header text compared: lower case, single spaces, no trailing colon or dot;
    the increment sign ∆ (U+2206, what many keyboards and fonts give) is Δ."""
    return " ".join(text.replace("\u2206", "Δ").lower().split()).strip(" :.,;")


# -- units: in headers, in a row under them, in a Case row's Unit cell -----------------

_LENGTH_UNITS = {"ft": FOOT, "feet": FOOT, "foot": FOOT, "'": FOOT, "m": 1.0, "meter": 1.0,
                 "meters": 1.0, "metre": 1.0, "metres": 1.0, "cm": 0.01, "mm": 0.001,
                 "in": 0.0254, "inch": 0.0254, "inches": 0.0254}
_ANGLE_UNITS = {"deg": math.pi / 180.0, "degree": math.pi / 180.0, "degrees": math.pi / 180.0,
                "°": math.pi / 180.0, "rad": 1.0, "radian": 1.0, "radians": 1.0}
_ROLL_UNITS = {"roll #": 2.0 * math.pi, "roll#": 2.0 * math.pi, "rolls": 2.0 * math.pi,
               "roll": 2.0 * math.pi, "roll number": 2.0 * math.pi,
               "roll numbers": 2.0 * math.pi, "rev": 2.0 * math.pi, "revs": 2.0 * math.pi,
               "revolutions": 2.0 * math.pi, "turns": 2.0 * math.pi, **_ANGLE_UNITS}
_SPEED_UNITS = {"ft/s": FOOT, "fps": FOOT, "m/s": 1.0}
_RATE_UNITS = {"deg/s": math.pi / 180.0, "°/s": math.pi / 180.0, "rad/s": 1.0}
_UNITS_OF: dict[str, dict[str, float]] = {
    "length": _LENGTH_UNITS, "roll": _ROLL_UNITS, "angle": _ANGLE_UNITS,
    "speed": _SPEED_UNITS, "rate": _RATE_UNITS, "none": {"-": 1.0, "–": 1.0, "g": 1.0}}
_ALL_UNITS = {u for table in _UNITS_OF.values() for u in table}
_UNIT_NAMES_SHOWN = {"length": "ft, m, cm, mm or in", "roll": "roll #, rolls, deg or rad",
                     "angle": "deg or rad", "speed": "ft/s or m/s", "rate": "deg/s or rad/s",
                     "none": "none (a drag factor is a number, or in g)"}


def _unit_factor(quantity: Quantity, unit: str) -> float | None:
    """SI per unit for a header's or a Case row's unit text, None if not one of ``quantity``."""
    return _UNITS_OF.get(quantity, {}).get(_norm(unit).replace("°s", "°/s"))


def _split_header(text: str) -> tuple[str, str | None]:
    """A header's name and unit: ``"Δs (ft)"`` -> (``"δs"``, ``"ft"``)."""
    raw = " ".join(text.split())
    found = re.fullmatch(r"(.*?)\s*[(\[]\s*([^)\]]*?)\s*[)\]]\s*", raw)
    if found and found.group(1):
        return _norm(found.group(1)), found.group(2)
    parts = raw.rsplit(None, 1)
    if len(parts) == 2 and _norm(parts[1]) in _ALL_UNITS:
        return _norm(parts[0]), parts[1]
    parts = raw.rsplit(",", 1)
    if len(parts) == 2 and _norm(parts[1]) in _ALL_UNITS:
        return _norm(parts[0]), parts[1].strip()
    return _norm(raw), None


def _unit_text(cell: _Cell) -> str | None:
    """The unit a cell of a units row gives ("(ft)", "[m]", "deg"), or None."""
    if not isinstance(cell.value, str) or not cell.value.strip():
        return None
    found = re.fullmatch(r"\s*[(\[]?\s*([^()\[\]]*?)\s*[)\]]?\s*", cell.value)
    return found.group(1) if found and found.group(1) else None
