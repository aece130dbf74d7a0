"""The case parameter panel (the Case tab): every input of a case that is not a template.

The panel lays out the groups of the case's fields (case, vehicle, occupant,
slide, point of rest) and follows the document: its fields
(:mod:`otm.gui.case_field_binding`) show the case in the case's own units
(feet or metres; degrees) and write every edit back in SI as one undo step,
red where a problem names them and amber where a plausibility warning does.
The seat is shown in one of two forms (:mod:`otm.gui.seat_form`); κ of Eq 10
from the last solve stands beside its check box.
"""

from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtWidgets import (
    QCheckBox,
    QFormLayout,
    QGroupBox,
    QHBoxLayout,
    QLabel,
    QScrollArea,
    QVBoxLayout,
    QWidget,
)

from otm.core import Case, Problem, Result

from .case_field_binding import CaseFieldBinding
from .case_field_widgets import INVALID_STYLE
from .document import Document
from .labels import SteadyLabel
from .seat_form import SeatForm

PATH_MODEL_CHOICES = (("interpolated (paper)", "interpolated"),
                      ("polyline (through every template)", "polyline"))
PORTAL_CHOICES = (("leading side", "leading"), ("trailing side", "trailing"))
UNIT_CHOICES = (("US (ft, mph)", "us"), ("SI (m, km/h)", "si"))


class ParametersPanel(QWidget):
    """Case, vehicle, occupant, slide and point-of-rest parameters of the document.

    ``fields`` maps each field path (``"title"``, ``"units"``,
    ``"vehicle.drag_factor"``, ``"occupant.lateral"``, …) to its widget.
    ``seat_form`` is ``"offsets"`` (lateral/height) or ``"polar"`` (ρ/φ);
    both edit ``occupant.rho`` and ``occupant.phi``. The panel scrolls when
    it is taller than its dock.
    """

    def __init__(self, document: Document, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.document = document
        self._binding = CaseFieldBinding(document)
        self.fields = self._binding.widgets
        self._build()
        self.setStyleSheet(INVALID_STYLE)
        # The panel, a QObject, receives the signals: they end with it.
        document.case_changed.connect(self._on_case_changed)
        document.result_changed.connect(self._on_result_changed)
        document.problems_changed.connect(self._on_problems_changed)
        self._on_case_changed(document.case)
        self._on_result_changed(document.result)
        self._on_problems_changed(document.problems)

    # Building ------------------------------------------------------------
    def _build(self) -> None:
        content = QWidget()
        column = QVBoxLayout(content)
        column.setContentsMargins(6, 6, 6, 6)
        column.setSpacing(6)
        column.addWidget(self._case_group())
        column.addWidget(self._vehicle_group())
        column.addWidget(self._occupant_group())
        column.addWidget(self._slide_group())
        column.addWidget(self._rest_group())
        column.addStretch(1)
        self._align_labels(content)

        scroll = QScrollArea()
        scroll.setWidget(content)
        scroll.setWidgetResizable(True)
        scroll.setFrameShape(QScrollArea.Shape.NoFrame)
        scroll.setHorizontalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAlwaysOff)
        self.scroll_area = scroll
        outer = QVBoxLayout(self)
        outer.setContentsMargins(0, 0, 0, 0)
        outer.addWidget(scroll)

    @staticmethod
    def _align_labels(content: QWidget) -> None:
        """Give every form's labels one width, so the fields line up across groups."""
        labels = []
        for box in content.findChildren(QGroupBox):
            form = box.layout()
            if not isinstance(form, QFormLayout):
                continue
            for row in range(form.rowCount()):
                item = form.itemAt(row, QFormLayout.ItemRole.LabelRole)
                labels.append(item.widget() if item is not None else None)
        shown = [label for label in labels if isinstance(label, QLabel)]
        width = max((label.sizeHint().width() for label in shown), default=0)
        for label in shown:
            label.setMinimumWidth(width)

    @staticmethod
    def _group(title: str) -> tuple[QGroupBox, QFormLayout]:
        box = QGroupBox(title)
        form = QFormLayout(box)
        form.setContentsMargins(6, 4, 6, 6)
        form.setHorizontalSpacing(8)
        form.setVerticalSpacing(4)
        form.setFieldGrowthPolicy(QFormLayout.FieldGrowthPolicy.AllNonFixedFieldsGrow)
        form.setLabelAlignment(Qt.AlignmentFlag.AlignLeft | Qt.AlignmentFlag.AlignVCenter)
        return box, form

    def _case_group(self) -> QGroupBox:
        box, form = self._group("Case")
        self._binding.add_title(form, "The case's title (reports and window title)")
        self._binding.add_choice(
            form, "units", "Units", UNIT_CHOICES,
            "How the case is shown and saved; the values themselves do not change")
        return box

    def _vehicle_group(self) -> QGroupBox:
        box, form = self._group("Vehicle")
        binding = self._binding
        for path in ("vehicle.drag_factor", "vehicle.cg_height",
                     "vehicle.initial_roll_rate", "vehicle.initial_yaw_rate"):
            binding.add_number(form, path)

        kappa = QCheckBox("Scale roll rate (κ, Eq 10)")
        kappa.setToolTip("Scale the roll rate by κ of Eq 10 so that its integral equals the "
                         "total roll of the templates (the roll angle and yaw rate are not "
                         "scaled)")
        binding.bind_check("vehicle.scale_roll_rate", kappa, "Scale roll rate")
        self.kappa_label = SteadyLabel("κ = —", samples=["κ = 0.00000"])
        self.kappa_label.setToolTip("κ of Eq 10 from the last solve")
        row = QHBoxLayout()
        row.setContentsMargins(0, 0, 0, 0)
        row.addWidget(kappa)
        row.addStretch(1)
        row.addWidget(self.kappa_label)
        form.addRow(row)

        binding.add_choice(
            form, "vehicle.path_model", "Path model", PATH_MODEL_CHOICES,
            "interpolated: path angle α linear in time between templates (Eqs 6–9, "
            "the paper); polyline: α constant along each line, so the path passes "
            "through every template")
        binding.add_number(form, "vehicle.length")
        binding.add_number(form, "vehicle.width")
        binding.add_known_speed(
            form, "The trip speed found by the reconstruction (mph or km/h, as the case's "
                  "units), to check the model's (Eq 1) against; blank if not known")
        return box

    def _occupant_group(self) -> QGroupBox:
        box, form = self._group("Occupant")
        binding = self._binding
        binding.add_number(form, "occupant.chi")
        self._seat = SeatForm(box, form, binding.add_number)
        self.seat_offsets_button = self._seat.offsets_button
        self.seat_polar_button = self._seat.polar_button
        binding.add_number(form, "occupant.chi_dot")
        binding.add_number(form, "occupant.gamma")
        binding.add_choice(
            form, "occupant.portal", "Portal", PORTAL_CHOICES,
            "The side the occupant leaves through: the leading side (Eq 27) or the "
            "trailing side (Eq 28) of the roll")
        self._seat.show_rows()
        return box

    def _slide_group(self) -> QGroupBox:
        box, form = self._group("Slide")
        self._binding.add_number(form, "slide.mu_min")
        self._binding.add_number(form, "slide.mu_max")
        return box

    def _rest_group(self) -> QGroupBox:
        box, form = self._group("Point of rest")
        for path in ("rest.x", "rest.y", "rest.tolerance"):
            self._binding.add_number(form, path)
        return box

    # The seat form --------------------------------------------------------
    @property
    def seat_form(self) -> str:
        """``"offsets"`` (lateral/height) or ``"polar"`` (ρ/φ)."""
        return self._seat.form

    def set_seat_form(self, form: str) -> None:
        """Show the seat as ``"offsets"`` or ``"polar"``; the case does not change."""
        self._seat.set_form(form)

    # Following the document ------------------------------------------------
    def _on_case_changed(self, case: Case) -> None:
        self._binding.show_case(case)

    def _on_result_changed(self, result: Result | None) -> None:
        text = "κ = —" if result is None else f"κ = {result.vehicle.roll_rate_scale_eq10:.5f}"
        if self.kappa_label.text() != text:  # a new text lays the form out again
            self.kappa_label.setText(text)
        if result is not None:
            self.kappa_label.setEnabled(not self.document.stale)
        self._binding.mark(self.document.problems)

    def _on_problems_changed(self, problems: list[Problem]) -> None:
        self.kappa_label.setEnabled(not problems)  # greyed: κ of the last good result
        self._binding.mark(problems)

    def invalid_fields(self) -> list[str]:
        """The paths of the fields now marked invalid."""
        return self._binding.invalid()

    def warned_fields(self) -> list[str]:
        """The paths of the fields now marked with a plausibility warning."""
        return self._binding.warned()
