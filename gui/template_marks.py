"""The template cells' looks: problem and warning marks, colours, fonts and tooltips.

A cell that validation flags, or whose text is not a number, is red; one that
a plausibility warning (:mod:`otm.gui.plausibility`) names is amber; a
computed cell is on the window's grey, and faded and italic while the result
it comes from is older than the case. :class:`CellMarks` keeps the problems
and warnings of the open case by (row, field); the functions here give one
cell's colours, font and tooltip, as the template model answers one cell at
a time (:mod:`otm.gui.template_grid` gives the same for the whole table).
"""

from __future__ import annotations

import math
from collections.abc import Callable

from PySide6.QtGui import QColor, QFont, QGuiApplication, QPalette

from otm.core import Problem
from otm.core.analysis.plausibility import PlausibilityWarning
from otm.core.files.tables import Column
from otm.core.model.units import UnitSystem

from .document import Document
from .plausibility import WARNING_TEXT, warnings_of

PROBLEM_BACKGROUND = QColor(255, 218, 218)
"""Background of a cell that validation flags or whose text is not a number."""

PROBLEM_TEXT = QColor(176, 0, 0)
"""Text colour of such a cell."""

WARNING_BACKGROUND = QColor(255, 236, 204)
"""Background of a cell that a plausibility warning names (amber, not red)."""

EMPTY_MESSAGE = "is empty"
"""What a problem says about a template cell that holds no number (NaN)."""

_NAN_MESSAGE = f"{math.nan!r} is not a finite number"
"""What validation says of a NaN (a file's own message, such as ``"abc" is not
a number``, is shown as it is)."""

Cell = tuple[int, str]
"""A template cell: (row, template field)."""


class CellMarks:
    """The document's problems and plausibility warnings that name a template cell."""

    def __init__(self) -> None:
        self.problems: dict[Cell, list[str]] = {}
        """Problem messages by (row, field)."""
        self.warnings: dict[Cell, list[str]] = {}
        """Plausibility warnings by (row, field), once the case is solved."""

    def collect(self, document: Document, message: Callable[[Problem], str]) -> None:
        """Take ``document``'s problems (worded by ``message``) and warnings anew."""
        self.problems = {}
        for p in document.problems:
            if p.row is not None and p.field is not None:
                self.problems.setdefault((p.row, p.field), []).append(message(p))
        self.warnings = {}
        for w in warnings_of(document):
            if w.row is not None and w.field is not None:
                self.warnings.setdefault((w.row, w.field), []).append(w.message)


def problem_message(problem: Problem | PlausibilityWarning, value: float | None,
                    draft: str | None) -> str:
    """The problem's message; "is empty" for a template cell without a number
    (``value`` the cell's number [SI], ``draft`` its text that is none)."""
    if draft is None and value is not None and math.isnan(value) \
            and problem.message == _NAN_MESSAGE:
        return EMPTY_MESSAGE
    return problem.message


def background(problems: bool, warned: bool, typed: bool) -> QColor | None:
    """A cell's background: red, amber, or the window's grey unless it is typed."""
    if problems:
        return PROBLEM_BACKGROUND
    if warned:
        return WARNING_BACKGROUND
    if not typed:
        return QGuiApplication.palette().color(QPalette.ColorRole.Window)
    return None


def foreground(problems: bool, warned: bool, faded: bool) -> QColor | None:
    """A cell's text colour: red, amber, or the disabled text's for an old result."""
    if problems:
        return PROBLEM_TEXT
    if warned:
        return WARNING_TEXT
    if faded:
        return QGuiApplication.palette().color(QPalette.ColorGroup.Disabled,
                                               QPalette.ColorRole.Text)
    return None


def font(bold: bool, italic: bool) -> QFont | None:
    """The application's font, bold (the Σ row) or italic (an old result), or None."""
    if not (bold or italic):
        return None
    shown = QFont(QGuiApplication.font())
    shown.setBold(bold)
    shown.setItalic(italic)
    return shown


def tooltip(col: Column, system: UnitSystem, text: str, *, problems: list[str],
            warnings: list[str], sums: bool, faded: bool) -> str:
    """A cell's tooltip: its problems, else its warnings, else its column's name
    and the number ``text`` in full with its unit (``sums``: the Σ row)."""
    messages = problems or [f"Warning: {m}" for m in warnings]
    if messages:
        return "\n".join(messages)
    if col.key == "point":
        return "the sums over all templates" if sums else col.name
    unit = col.unit(system)
    tip = f"{col.name}: {text} {unit}".rstrip() if text else col.name
    if faded:
        tip += "\n(from the last result that solved; the case has changed since)"
    return tip
