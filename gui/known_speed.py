"""The Case tab's field for the known trip speed (``vehicle.known_trip_speed``).

An optional number: blank means the reconstruction gives no trip speed. The
speed is typed in mph or km/h, as the case's units say (a unit typed after
the number converts from it). A text that is not a speed is kept in the field,
marked red and named in its tooltip; the case is not changed until the text
is a speed or blank.
"""

from __future__ import annotations

import math

from PySide6.QtCore import Qt
from PySide6.QtWidgets import QLineEdit, QWidget

from otm.core.files.tables import format_number
from otm.core.model.units import UnitSystem

from .typed_value import parse_value


class KnownSpeedEdit(QLineEdit):
    """A line edit for an optional speed [m/s], shown in the system's road-speed unit.

    ``mistake`` is the message about the text typed, if it is not a speed.
    """

    def __init__(self, system: UnitSystem, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.system = system
        self.mistake: str | None = None
        self.setPlaceholderText("not known")
        self.setAlignment(Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter)

    def set_system(self, system: UnitSystem) -> None:
        """Show speeds in ``system``'s road-speed unit."""
        self.system = system

    def show_si(self, value: float | None) -> None:
        """Show ``value`` [m/s] (blank for None) and forget a mistake."""
        self.mistake = None
        text = "" if value is None or not math.isfinite(value) else \
            f"{format_number(self.system.from_si(value, 'road_speed'), 1)} " \
            f"{self.system.label('road_speed')}"
        if text != self.text():
            self.setText(text)

    def typed(self) -> tuple[bool, float | None]:
        """(whether the text is usable, the speed [m/s] or None for blank); sets
        :attr:`mistake` when the text is not a speed."""
        value = parse_value(self.text(), "road_speed", self.system)
        if value is None:
            self.mistake = f"{self.text().strip()!r} is not a speed"
            return False, None
        self.mistake = None
        return True, None if math.isnan(value) else value
