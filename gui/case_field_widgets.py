"""The field widgets of the Case tab: a spin box of one case number in the
case's units, a combo box of choices, and the red or amber mark they share.

A field is marked by two dynamic properties: ``invalid`` (a problem of the
case names it; red) and ``warned`` (a plausibility warning names it; amber).
:data:`INVALID_STYLE` tints its background and :func:`_paint_invalid_border`
frames it; the mouse wheel turns a field only while it has focus, so that
scrolling the panel never changes a value.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from PySide6.QtCore import Qt
from PySide6.QtGui import QColor, QPainter, QPaintEvent, QPen, QWheelEvent
from PySide6.QtWidgets import QComboBox, QDoubleSpinBox, QWidget

from otm.core.model.units import UnitSystem, unit_system

from .case_numbers import NumberSpec
from .plausibility import WARNING_COLOR

INVALID_STYLE = """
*[invalid="true"] { background-color: #ffebee; }
*[warned="true"] { background-color: #fff3e0; }
"""
"""Tints a widget whose ``invalid`` dynamic property is true.

Only the background: a style-sheet border would replace the platform's
spin-box arrows, so the red border is painted over the native frame instead
(:func:`_paint_invalid_border`).
"""

INVALID_COLOR = "#c62828"


def _paint_invalid_border(widget: QWidget) -> None:
    """Draw a red frame over ``widget`` while its ``invalid`` property is true
    (an amber one while its ``warned`` property is)."""
    if widget.property("invalid"):
        color = INVALID_COLOR
    elif widget.property("warned"):
        color = WARNING_COLOR
    else:
        return
    painter = QPainter(widget)
    painter.setRenderHint(QPainter.RenderHint.Antialiasing)
    painter.setPen(QPen(QColor(color), 1.5))
    painter.drawRoundedRect(widget.rect().adjusted(1, 1, -1, -1), 2.0, 2.0)
    painter.end()


if TYPE_CHECKING:  # for the type checker the mixin is a widget
    _WidgetBase = QWidget
else:  # at run time a plain class before the Qt base, so super() reaches that base
    _WidgetBase = object


class _FieldBehaviour(_WidgetBase):
    """What every field widget of the panel shares: a red border while its value
    has a problem, and the mouse wheel only when focused (so that scrolling the
    panel never changes a value)."""

    def paintEvent(self, event: QPaintEvent) -> None:  # noqa: N802 (Qt's name)
        super().paintEvent(event)
        _paint_invalid_border(self)

    def wheelEvent(self, event: QWheelEvent) -> None:  # noqa: N802 (Qt's name)
        if self.hasFocus():
            super().wheelEvent(event)
        else:
            event.ignore()


NO_NUMBER = "—"
"""What a number field shows while the case holds no number there."""


class QuantitySpinBox(_FieldBehaviour, QDoubleSpinBox):
    """A spin box for one :class:`NumberSpec`, showing SI values in a unit system.

    The wheel turns it only while it has focus, so scrolling the panel never
    changes a number by accident.
    """

    def __init__(self, spec: NumberSpec, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.spec = spec
        self.system = unit_system("us")
        self.setKeyboardTracking(True)
        self.setFocusPolicy(Qt.FocusPolicy.StrongFocus)
        self.setAccelerated(True)
        self.setDecimals(spec.decimals)
        self.setSingleStep(spec.step)
        self.setAlignment(Qt.AlignmentFlag.AlignRight)
        self.set_system(self.system)
        self.valueChanged.connect(self._leave_no_number)

    def _leave_no_number(self, value: float) -> None:
        """A number typed or stepped to over "—": the range is the field's again."""
        if self.specialValueText() and value != self.minimum():
            self.setSpecialValueText("")
            self._set_range(self.spec.minimum, self.spec.maximum)

    def set_system(self, system: UnitSystem) -> None:
        """Show values in ``system``: suffix and range (signals should be blocked)."""
        self.system = system
        label = system.label(self.spec.quantity)
        self.setSuffix(f" {label}" if label else "")
        self._set_range(self.spec.minimum, self.spec.maximum)

    def _set_range(self, low_si: float, high_si: float) -> None:
        low = self.system.from_si(low_si, self.spec.quantity)
        high = self.system.from_si(high_si, self.spec.quantity)
        self.setRange(min(low, high), max(low, high))

    def show_si(self, value: float) -> None:
        """Show ``value`` [SI] unless the box already shows it to its decimals.

        A box being typed into keeps its text (``"3."`` stays ``"3."``).
        The range widens to hold a value outside it (a file may have one).
        A value that is no number (a file's ``"abc"``) shows as "—": the
        box's special value, one step below its range, so that any number
        typed or stepped to is an edit.
        """
        if not math.isfinite(value):
            self._set_range(self.spec.minimum, self.spec.maximum)
            self.setMinimum(self.minimum() - self.singleStep())
            self.setSpecialValueText(NO_NUMBER)
            self.setValue(self.minimum())
            return
        if self.specialValueText():
            self.setSpecialValueText("")
            self._set_range(self.spec.minimum, self.spec.maximum)
        shown = self.system.from_si(value, self.spec.quantity)
        if shown < self.minimum() or shown > self.maximum():
            self._set_range(min(self.spec.minimum, value), max(self.spec.maximum, value))
        if round(shown, self.decimals()) != round(self.value(), self.decimals()):
            self.setValue(shown)

    def si_value(self) -> float:
        """The shown value in SI (radians for angles)."""
        return self.system.to_si(self.value(), self.spec.quantity)


class ChoiceBox(_FieldBehaviour, QComboBox):
    """A combo box of (text, value) choices that turns with the wheel only when focused."""

    def __init__(self, choices: tuple[tuple[str, str], ...],
                 parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setFocusPolicy(Qt.FocusPolicy.StrongFocus)
        for text, value in choices:
            self.addItem(text, value)
            self.setItemData(self.count() - 1, text, Qt.ItemDataRole.ToolTipRole)
        # Long choices are elided in a narrow dock; the popup shows them whole.
        self.setSizeAdjustPolicy(QComboBox.SizeAdjustPolicy.AdjustToMinimumContentsLengthWithIcon)
        self.setMinimumContentsLength(10)
        view = self.view()
        view.setMinimumWidth(view.sizeHintForColumn(0) + 2 * view.frameWidth() + 8)

    def value(self) -> str:
        """The current choice's value (e.g. ``"leading"``)."""
        return str(self.currentData())

    def show_value(self, value: str) -> None:
        """Select the choice ``value`` (none if it is not one of them)."""
        self.setCurrentIndex(self.findData(value))
