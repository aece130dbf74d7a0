"""A number typed into a cell, read and written back in the case's display units.

:func:`parse_value` reads a typed text (with a unit suffix of either unit
system, a decimal comma or a PDF's typographic minus) into SI;
:func:`full_text` writes a display-unit number with all its meaningful digits,
as an editor or a copy shows it; :func:`same_number` tells whether a typed
number is the one a cell already holds to those digits, so that copy and
paste never drift.
"""

from __future__ import annotations

import math

from otm.core.model.units import SI, US, Quantity, UnitSystem, tidy


def full_text(value: float | None) -> str:
    """``value`` (display units) with all its meaningful digits: ``30.1``, not
    ``30.099999999999998``; "" when there is no number."""
    if value is None or not math.isfinite(value):
        return ""
    text = f"{tidy(value, 12):.12g}"
    return "0" if text == "-0" else text


def parse_value(text: str, quantity: Quantity, system: UnitSystem) -> float | None:
    """The SI value of a typed cell text, NaN for an empty text, None if it is no number.

    The number is in ``system``'s display unit; a unit suffix of either unit
    system converts from that one (``9.2 m`` in a case in feet, ``-45°``).
    A decimal comma (``-1,86``) and the typographic minus of a PDF (``−1.86``)
    are read too.
    """
    t = text.replace("\u2212", "-").replace("\u00a0", " ").strip()
    if not t:
        return math.nan
    shown_in = system
    for candidate in (system, SI if system is US else US):
        label = candidate.label(quantity)
        if label and t.endswith(label):
            t, shown_in = t[: -len(label)].strip(), candidate
            break
    else:
        if quantity in ("angle", "rate") and t.endswith("°"):
            t = t[:-1].strip()
    if "," in t and "." not in t and t.count(",") == 1:
        t = t.replace(",", ".")
    try:
        number = float(t)
    except ValueError:
        return None
    if not math.isfinite(number):
        return None
    return shown_in.to_si(number, quantity)


def same_number(old: float | None, value: float, quantity: Quantity, system: UnitSystem,
                optional: bool) -> bool:
    """Whether SI ``value`` is what a cell holding SI ``old`` (None: blank) holds,
    to the digits it shows in full; ``optional``: a blank cell may stay blank."""
    if old is None:  # a blank μ typed blank again
        return optional and math.isnan(value)
    if math.isnan(old) or math.isnan(value):
        return math.isnan(old) and math.isnan(value)
    return full_text(system.from_si(old, quantity)) == full_text(system.from_si(value, quantity))
