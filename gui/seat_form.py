"""The seat of the Case tab's occupant form, shown in one of two forms.

The seat is ρ and φ of Eq 11 in the case; the form shows it either as the
lateral/height offsets from the CG (ρ cos φ, ρ sin φ) or as ρ and φ
themselves. A "Seat as" row of two radio buttons picks the form; the other
form's rows are hidden. Either form edits ``occupant.rho`` and
``occupant.phi``; switching forms does not change the case.
"""

from __future__ import annotations

from collections.abc import Callable

from PySide6.QtWidgets import (
    QButtonGroup,
    QFormLayout,
    QGroupBox,
    QHBoxLayout,
    QLabel,
    QRadioButton,
    QWidget,
)

SEAT_FORMS = ("offsets", "polar")
"""How the seat is shown: lateral/height offsets from the CG, or ρ and φ."""

SEAT_FIELDS = ("occupant.lateral", "occupant.height", "occupant.rho", "occupant.phi")

_OFFSET_FIELDS = ("occupant.lateral", "occupant.height")


class SeatForm:
    """The "Seat as" row of ``form`` (in ``box``) and the rows of the seat.

    ``add_number(form, path)`` adds the row of one of :data:`SEAT_FIELDS` and
    returns its widget; the rows are added below the "Seat as" row, and those
    of the form not chosen are hidden. The form starts as ``"offsets"``.
    """

    def __init__(self, box: QGroupBox, form: QFormLayout,
                 add_number: Callable[[QFormLayout, str], QWidget]) -> None:
        self._form = "offsets"
        self._layout = form
        self.offsets_button = QRadioButton("lateral, height")
        self.polar_button = QRadioButton("ρ, φ")
        self.offsets_button.setChecked(True)
        self.offsets_button.setToolTip("Seat as offsets from the CG: left +, up +")
        self.polar_button.setToolTip("Seat as ρ and φ of Eq 11")
        group = QButtonGroup(box)
        group.addButton(self.offsets_button)
        group.addButton(self.polar_button)
        self.offsets_button.toggled.connect(self._on_toggled)
        row = QHBoxLayout()
        row.setContentsMargins(0, 0, 0, 0)
        row.addWidget(QLabel("Seat as"))
        row.addStretch(1)
        row.addWidget(self.offsets_button)
        row.addWidget(self.polar_button)
        form.addRow(row)  # spans the form: the narrow dock has no room for a label column
        self._rows = {path: add_number(form, path) for path in SEAT_FIELDS}

    @property
    def form(self) -> str:
        """``"offsets"`` (lateral/height) or ``"polar"`` (ρ/φ)."""
        return self._form

    def set_form(self, form: str) -> None:
        """Show the seat as ``"offsets"`` or ``"polar"``; the case does not change."""
        if form not in SEAT_FORMS:
            raise ValueError(f"seat form {form!r} is not one of {', '.join(SEAT_FORMS)}")
        button = self.offsets_button if form == "offsets" else self.polar_button
        button.setChecked(True)

    def _on_toggled(self, offsets_checked: bool) -> None:
        self._form = "offsets" if offsets_checked else "polar"
        self.show_rows()

    def show_rows(self) -> None:
        """Show the rows of the form chosen, hide the other form's."""
        offsets = self._form == "offsets"
        for path, widget in self._rows.items():
            self._layout.setRowVisible(widget, (path in _OFFSET_FIELDS) == offsets)
