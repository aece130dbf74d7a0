"""The Case tab's field widgets, each bound to a path of the document's case.

An edit of a field is written back in SI through :meth:`Document.edit` with
a :func:`otm.core.model.edit.set_field` edit: one undo step. A spin box
edits live (the plots follow each keystroke and each click of an arrow); the
edits of one number that follow one another merge into one undo step
(``merge_key`` = the field's path). When the case changes for any reason
(undo, redo, a unit switch, a file opened) every widget is refreshed from
the case with its signals blocked, so a refresh never pushes an undo step.
A field that a problem of the case names (``Problem.where`` = its path) is
marked red, with the message as its tooltip; one that a plausibility warning
of the solved case names (:mod:`otm.gui.plausibility`) is marked amber the
same way: a value outside its usual range, which the case is solved with.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from contextlib import ExitStack, contextmanager
from dataclasses import fields

from PySide6.QtCore import QSignalBlocker
from PySide6.QtWidgets import QCheckBox, QFormLayout, QLineEdit, QWidget

from otm.core import Case, Problem
from otm.core.model.edit import get_field, set_field
from otm.core.model.units import UnitSystem, unit_system

from .case_field_widgets import ChoiceBox, QuantitySpinBox
from .case_numbers import NUMBER_SPECS
from .document import Document
from .known_speed import KnownSpeedEdit
from .plausibility import warnings_of
from .seat_form import SEAT_FIELDS


class CaseFieldBinding:
    """The fields of ``document``'s case that a panel shows, by path.

    ``widgets`` maps each field path (``"title"``, ``"units"``,
    ``"vehicle.drag_factor"``, ``"occupant.lateral"``, …) to its widget, in
    the order the fields were added. The ``add_…`` methods make a field's
    widget, connect its edits and add its row to a form.
    """

    def __init__(self, document: Document) -> None:
        self.document = document
        self.widgets: dict[str, QWidget] = {}
        self._tips: dict[str, str] = {}
        self._source: QWidget | None = None
        self._shown: tuple[object, ...] | None = None  # the case's fields last shown
        # The problems' and the warnings' messages last shown, by field.
        self._messages: tuple[dict[str, list[str]], dict[str, list[str]]] | None = None

    # Adding fields -----------------------------------------------------------
    def add(self, form: QFormLayout, path: str, label: str, widget: QWidget,
            tip: str) -> None:
        """Add ``widget`` as the field of ``path``, in a row of ``form``."""
        widget.setToolTip(tip)
        self._tips[path] = tip
        self.widgets[path] = widget
        form.addRow(label, widget)

    def add_number(self, form: QFormLayout, path: str) -> QuantitySpinBox:
        """Add the spin box of the number at ``path`` (one of :data:`NUMBER_SPECS`)."""
        spec = NUMBER_SPECS[path]
        spin = QuantitySpinBox(spec)
        spin.valueChanged.connect(lambda _value, s=spin: self._on_number_edited(s))
        self.add(form, path, spec.label, spin, spec.tip)
        return spin

    def add_choice(self, form: QFormLayout, path: str, label: str,
                   choices: tuple[tuple[str, str], ...], tip: str) -> ChoiceBox:
        """Add a combo box of (text, value) ``choices``; ``label`` names its undo step."""
        box = ChoiceBox(choices)
        box.currentIndexChanged.connect(lambda _i: self._on_choice_edited(path, label))
        self.add(form, path, label, box, tip)
        return box

    def add_title(self, form: QFormLayout, tip: str) -> QLineEdit:
        """Add the line edit of the case's title, written when editing finishes."""
        title = QLineEdit()
        title.setPlaceholderText("Untitled")
        title.editingFinished.connect(self._on_title_edited)
        self.add(form, "title", "Title", title, tip)
        return title

    def add_known_speed(self, form: QFormLayout, tip: str) -> KnownSpeedEdit:
        """Add the line edit of the known trip speed, blank when it is not known."""
        known = KnownSpeedEdit(unit_system(self.document.case.units))
        known.editingFinished.connect(self._on_known_speed_edited)
        self.add(form, "vehicle.known_trip_speed", "Known trip speed", known, tip)
        return known

    def bind_check(self, path: str, check: QCheckBox, name: str) -> None:
        """Bind ``check`` (laid out by the caller) to the flag at ``path``;
        ``name`` is its undo step's text."""
        check.toggled.connect(lambda checked: self._on_check_edited(path, checked, name))
        self._tips[path] = check.toolTip()
        self.widgets[path] = check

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
        widget = self.widgets["title"]
        assert isinstance(widget, QLineEdit)
        with self._editing(widget):
            self.document.edit(set_field(self.document.case, "title", widget.text()), "Title")

    def _on_known_speed_edited(self) -> None:
        widget = self.widgets["vehicle.known_trip_speed"]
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
        self.mark(self.document.problems)

    def _on_check_edited(self, path: str, checked: bool, name: str) -> None:
        self.document.edit(set_field(self.document.case, path, checked), name)

    def _on_choice_edited(self, path: str, text: str) -> None:
        widget = self.widgets[path]
        assert isinstance(widget, ChoiceBox)
        if widget.currentIndex() < 0:
            return
        self.document.edit(set_field(self.document.case, path, widget.value()), text)

    # Refresh from the document -----------------------------------------------
    def show_case(self, case: Case) -> None:
        """Show ``case`` in every field but the one editing it, signals blocked."""
        shown = _panel_fields(case)
        if shown == self._shown:
            return  # a template edit: nothing this panel shows changed
        self._shown = shown
        try:
            system = unit_system(case.units)
        except ValueError:
            system = unit_system("us")
        with ExitStack() as blocked:
            for widget in self.widgets.values():
                blocked.enter_context(QSignalBlocker(widget))
            self._refresh(case, system)

    def _refresh(self, case: Case, system: UnitSystem) -> None:
        for path, widget in self.widgets.items():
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

    def mark(self, problems: list[Problem]) -> None:
        """Red the fields ``problems`` name, amber those the warnings name."""
        messages: dict[str, list[str]] = {}
        for path, widget in self.widgets.items():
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
        for path, widget in self.widgets.items():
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

    def invalid(self) -> list[str]:
        """The paths of the fields now marked invalid."""
        return [path for path, widget in self.widgets.items() if widget.property("invalid")]

    def warned(self) -> list[str]:
        """The paths of the fields now marked with a plausibility warning."""
        return [path for path, widget in self.widgets.items() if widget.property("warned")]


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
