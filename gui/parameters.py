"""The case parameter panel: every number of a case that is not a template.

The panel shows the case in the case's own units (feet or metres; degrees)
and writes every edit back in SI through :meth:`Document.edit` with a
:func:`otm.core.model.edit.set_field` edit. A spin box edits live (the plots follow
each keystroke and each click of an arrow); the edits of one field that
follow one another merge into one undo step (``merge_key`` = the field's
path). When the case changes for any reason (undo, redo, a unit switch, a
file opened) every widget is refreshed from the case with its signals
blocked, so a refresh never pushes an undo step. A field that a problem of
the case names (``Problem.where`` = its path) is marked red, with the
message as its tooltip; one that a plausibility warning of the solved case
names (:mod:`otm.gui.plausibility`) is marked amber the same way: a value outside
its usual range, which the case is solved with. The numbers it shows are
:mod:`otm.gui.case_numbers`; its widgets, :mod:`otm.gui.case_field_widgets`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from contextlib import ExitStack, contextmanager
from dataclasses import fields

from PySide6.QtCore import QSignalBlocker, Qt
from PySide6.QtWidgets import (
    QButtonGroup,
    QCheckBox,
    QFormLayout,
    QGroupBox,
    QHBoxLayout,
    QLabel,
    QLineEdit,
    QRadioButton,
    QScrollArea,
    QVBoxLayout,
    QWidget,
)

from otm.core import Case, Problem, Result
from otm.core.model.edit import get_field, set_field
from otm.core.model.units import UnitSystem, unit_system

from .case_field_widgets import INVALID_STYLE, ChoiceBox, QuantitySpinBox
from .case_numbers import NUMBER_SPECS
from .document import Document
from .known_speed import KnownSpeedEdit
from .labels import SteadyLabel
from .plausibility import warnings_of

SEAT_FORMS = ("offsets", "polar")
"""How the seat is shown: lateral/height offsets from the CG, or ρ and φ."""

SEAT_FIELDS = ("occupant.lateral", "occupant.height", "occupant.rho", "occupant.phi")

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
        self.fields: dict[str, QWidget] = {}
        self._tips: dict[str, str] = {}
        self._source: QWidget | None = None
        self._shown: tuple[object, ...] | None = None  # the case's fields last shown
        # The problems' and the warnings' messages last shown, by field.
        self._messages: tuple[dict[str, list[str]], dict[str, list[str]]] | None = None
        self._seat_form = "offsets"
        self._build()
        self.setStyleSheet(INVALID_STYLE)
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

    def _group(self, title: str) -> tuple[QGroupBox, QFormLayout]:
        box = QGroupBox(title)
        form = QFormLayout(box)
        form.setContentsMargins(6, 4, 6, 6)
        form.setHorizontalSpacing(8)
        form.setVerticalSpacing(4)
        form.setFieldGrowthPolicy(QFormLayout.FieldGrowthPolicy.AllNonFixedFieldsGrow)
        form.setLabelAlignment(Qt.AlignmentFlag.AlignLeft | Qt.AlignmentFlag.AlignVCenter)
        return box, form

    def _add(self, form: QFormLayout, path: str, label: str, widget: QWidget,
             tip: str) -> None:
        widget.setToolTip(tip)
        self._tips[path] = tip
        self.fields[path] = widget
        form.addRow(label, widget)

    def _add_number(self, form: QFormLayout, path: str) -> QuantitySpinBox:
        spec = NUMBER_SPECS[path]
        spin = QuantitySpinBox(spec)
        spin.valueChanged.connect(lambda _value, s=spin: self._on_number_edited(s))
        self._add(form, path, spec.label, spin, spec.tip)
        return spin

    def _case_group(self) -> QGroupBox:
        box, form = self._group("Case")
        title = QLineEdit()
        title.setPlaceholderText("Untitled")
        title.editingFinished.connect(self._on_title_edited)
        self._add(form, "title", "Title", title, "The case's title (reports and window title)")
        units = ChoiceBox(UNIT_CHOICES)
        units.currentIndexChanged.connect(lambda _i: self._on_choice_edited("units", "Units"))
        self._add(form, "units", "Units", units,
                  "How the case is shown and saved; the values themselves do not change")
        return box

    def _vehicle_group(self) -> QGroupBox:
        box, form = self._group("Vehicle")
        for path in ("vehicle.drag_factor", "vehicle.cg_height",
                     "vehicle.initial_roll_rate", "vehicle.initial_yaw_rate"):
            self._add_number(form, path)

        kappa = QCheckBox("Scale roll rate (κ, Eq 10)")
        kappa.toggled.connect(self._on_kappa_edited)
        kappa.setToolTip("Scale the roll rate by κ of Eq 10 so that its integral equals the "
                         "total roll of the templates (the roll angle and yaw rate are not "
                         "scaled)")
        self._tips["vehicle.scale_roll_rate"] = kappa.toolTip()
        self.fields["vehicle.scale_roll_rate"] = kappa
        self.kappa_label = SteadyLabel("κ = —", samples=["κ = 0.00000"])
        self.kappa_label.setToolTip("κ of Eq 10 from the last solve")
        row = QHBoxLayout()
        row.setContentsMargins(0, 0, 0, 0)
        row.addWidget(kappa)
        row.addStretch(1)
        row.addWidget(self.kappa_label)
        form.addRow(row)

        path_model = ChoiceBox(PATH_MODEL_CHOICES)
        path_model.currentIndexChanged.connect(
            lambda _i: self._on_choice_edited("vehicle.path_model", "Path model"))
        self._add(form, "vehicle.path_model", "Path model", path_model,
                  "interpolated: path angle α linear in time between templates (Eqs 6–9, "
                  "the paper); polyline: α constant along each line, so the path passes "
                  "through every template")
        self._add_number(form, "vehicle.length")
        self._add_number(form, "vehicle.width")
        known = KnownSpeedEdit(unit_system(self.document.case.units))
        known.editingFinished.connect(self._on_known_speed_edited)
        self._add(form, "vehicle.known_trip_speed", "Known trip speed", known,
                  "The trip speed found by the reconstruction (mph or km/h, as the case's "
                  "units), to check the model's (Eq 1) against; blank if not known")
        return box

    def _occupant_group(self) -> QGroupBox:
        box, form = self._group("Occupant")
        self._add_number(form, "occupant.chi")

        self.seat_offsets_button = QRadioButton("lateral, height")
        self.seat_polar_button = QRadioButton("ρ, φ")
        self.seat_offsets_button.setChecked(True)
        self.seat_offsets_button.setToolTip("Seat as offsets from the CG: left +, up +")
        self.seat_polar_button.setToolTip("Seat as ρ and φ of Eq 11")
        group = QButtonGroup(box)
        group.addButton(self.seat_offsets_button)
        group.addButton(self.seat_polar_button)
        self.seat_offsets_button.toggled.connect(self._on_seat_form_toggled)
        row = QHBoxLayout()
        row.setContentsMargins(0, 0, 0, 0)
        row.addWidget(QLabel("Seat as"))
        row.addStretch(1)
        row.addWidget(self.seat_offsets_button)
        row.addWidget(self.seat_polar_button)
        form.addRow(row)  # spans the form: the narrow dock has no room for a label column
        self._seat_form_layout = form
        for path in SEAT_FIELDS:
            self._add_number(form, path)

        self._add_number(form, "occupant.chi_dot")
        self._add_number(form, "occupant.gamma")
        portal = ChoiceBox(PORTAL_CHOICES)
        portal.currentIndexChanged.connect(
            lambda _i: self._on_choice_edited("occupant.portal", "Portal"))
        self._add(form, "occupant.portal", "Portal", portal,
                  "The side the occupant leaves through: the leading side (Eq 27) or the "
                  "trailing side (Eq 28) of the roll")
        self._show_seat_form()
        return box

    def _slide_group(self) -> QGroupBox:
        box, form = self._group("Slide")
        self._add_number(form, "slide.mu_min")
        self._add_number(form, "slide.mu_max")
        return box

    def _rest_group(self) -> QGroupBox:
        box, form = self._group("Point of rest")
        for path in ("rest.x", "rest.y", "rest.tolerance"):
            self._add_number(form, path)
        return box

    # The seat form --------------------------------------------------------
    @property
    def seat_form(self) -> str:
        """``"offsets"`` (lateral/height) or ``"polar"`` (ρ/φ)."""
        return self._seat_form

    def set_seat_form(self, form: str) -> None:
        """Show the seat as ``"offsets"`` or ``"polar"``; the case does not change."""
        if form not in SEAT_FORMS:
            raise ValueError(f"seat form {form!r} is not one of {', '.join(SEAT_FORMS)}")
        button = self.seat_offsets_button if form == "offsets" else self.seat_polar_button
        button.setChecked(True)

    def _on_seat_form_toggled(self, offsets_checked: bool) -> None:
        self._seat_form = "offsets" if offsets_checked else "polar"
        self._show_seat_form()

    def _show_seat_form(self) -> None:
        offsets = self._seat_form == "offsets"
        for path in SEAT_FIELDS:
            shown = (path in ("occupant.lateral", "occupant.height")) == offsets
            self._seat_form_layout.setRowVisible(self.fields[path], shown)

    # Edits from the widgets -------------------------------------------------
    @contextmanager
    def _editing(self, widget: QWidget) -> Iterator[None]:
        """While ``widget`` edits the case, the refresh leaves it alone."""
        self._source = widget
        try:
            yield
        finally:
            self._source = None

    def _on_number_edited(self, spin: QuantitySpinBox) -> None:
        path = spin.spec.path
        case = self.document.case
        value = spin.si_value()
        after = set_field(case, path, value)  # a seat offset gives the seat as offsets
        with self._editing(spin):
            self.document.edit(after, spin.spec.name, merge_key=path)

    def _on_title_edited(self) -> None:
        widget = self.fields["title"]
        assert isinstance(widget, QLineEdit)
        with self._editing(widget):
            self.document.edit(set_field(self.document.case, "title", widget.text()), "Title")

    def _on_known_speed_edited(self) -> None:
        widget = self.fields["vehicle.known_trip_speed"]
        assert isinstance(widget, KnownSpeedEdit)
        if not widget.isModified():  # focus left a text shown, not typed: it stays exact
            return
        widget.setModified(False)
        usable, value = widget.typed()
        if usable:
            with self._editing(widget):
                self.document.edit(set_field(self.document.case, "vehicle.known_trip_speed",
                                             value), "Known trip speed")
        self._messages = None  # the mark of the text typed, shown now
        self._mark_fields(self.document.problems)

    def _on_kappa_edited(self, checked: bool) -> None:
        self.document.edit(set_field(self.document.case, "vehicle.scale_roll_rate", checked),
                           "Scale roll rate")

    def _on_choice_edited(self, path: str, text: str) -> None:
        widget = self.fields[path]
        assert isinstance(widget, ChoiceBox)
        if widget.currentIndex() < 0:
            return
        self.document.edit(set_field(self.document.case, path, widget.value()), text)

    # Refresh from the document -----------------------------------------------
    def _on_case_changed(self, case: Case) -> None:
        shown = _panel_fields(case)
        if shown == self._shown:
            return  # a template edit: nothing this panel shows changed
        self._shown = shown
        try:
            system = unit_system(case.units)
        except ValueError:
            system = unit_system("us")
        with ExitStack() as blocked:
            for widget in self.fields.values():
                blocked.enter_context(QSignalBlocker(widget))
            self._refresh(case, system)

    def _refresh(self, case: Case, system: UnitSystem) -> None:
        for path, widget in self.fields.items():
            if widget is self._source:
                continue
            if isinstance(widget, QuantitySpinBox):
                if widget.system != system:
                    widget.set_system(system)
                widget.show_si(_number(case, path))
            elif isinstance(widget, ChoiceBox):
                widget.show_value(str(get_field(case, path)))
            elif isinstance(widget, QCheckBox):
                widget.setChecked(bool(get_field(case, path)))
            elif isinstance(widget, KnownSpeedEdit):
                widget.set_system(system)
                if not widget.mistake:  # a text that is no speed stays until it is fixed
                    widget.show_si(case.vehicle.known_trip_speed)
            elif isinstance(widget, QLineEdit) and widget.text() != case.title:
                widget.setText(case.title)
                widget.setCursorPosition(0)  # a long title shows its beginning

    def _on_result_changed(self, result: Result | None) -> None:
        text = "κ = —" if result is None else f"κ = {result.vehicle.roll_rate_scale_eq10:.5f}"
        if self.kappa_label.text() != text:  # a new text lays the form out again
            self.kappa_label.setText(text)
        if result is not None:
            self.kappa_label.setEnabled(not self.document.stale)
        self._mark_fields(self.document.problems)

    def _on_problems_changed(self, problems: list[Problem]) -> None:
        self.kappa_label.setEnabled(not problems)  # greyed: κ of the last good result
        self._mark_fields(problems)

    def _mark_fields(self, problems: list[Problem]) -> None:
        """Red the fields ``problems`` name, amber those the warnings name."""
        messages: dict[str, list[str]] = {}
        for path, widget in self.fields.items():
            if isinstance(widget, KnownSpeedEdit) and widget.mistake:
                messages[path] = [widget.mistake]
        for problem in problems:
            # A workbook's problem is at its cell; its field names the case's field.
            named = problem.where
            if problem.row is None and problem.field and "!" in problem.where:
                named = problem.field
            for path in _paths_of(named):
                messages.setdefault(path, []).append(problem.message)
        warned: dict[str, list[str]] = {}
        for warning in warnings_of(self.document):
            for path in warning.paths:
                for shown in _paths_of(path):
                    warned.setdefault(shown, []).append(f"Warning: {warning.message}")
        if (messages, warned) == self._messages:
            return
        self._messages = (messages, warned)
        for path, widget in self.fields.items():
            found = messages.get(path) or warned.get(path)
            tip = self._tips.get(path, "")
            widget.setToolTip("\n".join([*found, "", tip]) if found else tip)
            marks = {"invalid": bool(messages.get(path)),
                     "warned": bool(warned.get(path)) and not messages.get(path)}
            if any(bool(widget.property(k)) != v for k, v in marks.items()):
                for key, value in marks.items():
                    widget.setProperty(key, value)
                widget.style().unpolish(widget)
                widget.style().polish(widget)
                widget.update()

    def invalid_fields(self) -> list[str]:
        """The paths of the fields now marked invalid."""
        return [path for path, widget in self.fields.items() if widget.property("invalid")]

    def warned_fields(self) -> list[str]:
        """The paths of the fields now marked with a plausibility warning."""
        return [path for path, widget in self.fields.items() if widget.property("warned")]


_SHOWN_ELSEWHERE = ("templates", "uncertainty")
"""The case's fields the template table and the Uncertainty tab show."""


def _panel_fields(case: Case) -> tuple[object, ...]:
    """What of ``case`` the panel shows: every field but :data:`_SHOWN_ELSEWHERE`."""
    return tuple(getattr(case, f.name) for f in fields(case) if f.name not in _SHOWN_ELSEWHERE)


_DERIVED: dict[str, Callable[[Case], float]] = {
    "occupant.lateral": lambda case: case.occupant.lateral,
    "occupant.height": lambda case: case.occupant.height,
}


def _number(case: Case, path: str) -> float:
    """The case's value at ``path`` [SI], NaN where it is not a number."""
    derived = _DERIVED.get(path)
    try:
        value = derived(case) if derived else get_field(case, path)
        return float(value)
    except (TypeError, ValueError):
        return math.nan


def _paths_of(where: str) -> tuple[str, ...]:
    """The panel fields a problem's ``where`` names (the seat's ρ/φ name all four)."""
    if where in ("occupant.rho", "occupant.phi"):
        return SEAT_FIELDS
    return (where,)
