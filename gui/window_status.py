"""What the main window's title and status bar say of the open case.

The title: the case's title, its file's name and whether it has unsaved
changes. The status bar: the case's first problem (red; the plots then show
the last good result), else its first plausibility warning (orange), else
the result's headline figures in the case's units.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

from otm.core import Problem, Result
from otm.core.analysis.plausibility import PlausibilityWarning
from otm.core.files.tables import format_number
from otm.core.files.text import known_speed_note
from otm.core.model.units import Quantity, unit_system

from .document import Document
from .labels import SteadyLabel
from .plausibility import WARNING_COLOR, warnings_of

if TYPE_CHECKING:
    from .main_window import MainWindow

PROBLEM_STYLE = "color: #a00000;"

ProblemText = Callable[[Problem | PlausibilityWarning], str]
"""How a problem or warning reads in the problem list ("template 3, Δs", not "ds")."""


def show_title(window: MainWindow) -> None:
    """“Title — file[*] — OTM”, the [*] shown while the case has unsaved changes."""
    document = window.document
    name = document.path.name if document.path else "unsaved"
    window.setWindowTitle(f"{document.case.title or 'Untitled'} — {name}[*] — OTM")
    window.setWindowModified(document.modified)


def show_status(label: SteadyLabel, document: Document,
                problem_text: ProblemText) -> None:
    """Put the document's status on ``label``; ``problem_text`` words a
    problem as the problem list does ("template 3, Δs", not "ds")."""
    text, sheet = status_of(document, problem_text)
    # Setting even the same sheet again re-polishes the label and lays the
    # whole window out again, which repaints every view.
    if label.styleSheet() != sheet:
        label.setStyleSheet(sheet)
    label.setText(text)


def status_of(document: Document,
              problem_text: ProblemText) -> tuple[str, str]:
    """The status bar's text and style sheet."""
    problems = document.problems
    if problems:
        more = f" (and {len(problems) - 1} more)" if len(problems) > 1 else ""
        return (f"⚠ {problem_text(problems[0])}{more} — the plots show the last good result.",
                PROBLEM_STYLE)
    warnings = warnings_of(document)
    if warnings:
        more = f" (and {len(warnings) - 1} more)" if len(warnings) > 1 else ""
        return (f"⚠ {problem_text(warnings[0])}{more} — a warning: the case is solved as "
                "it is; check the value.", f"color: {WARNING_COLOR};")
    if not document.checked:
        return "Solving the case…", ""
    if document.result is None:
        return "", ""
    return result_summary(document.result), ""


def result_summary(result: Result) -> str:
    """Trip speed, roll time and distance, κ, and where the model's path and
    the last template end, in the case's units."""
    v, units = result.vehicle, unit_system(result.case.units)
    length = units.label("length")

    def show(value: float, quantity: Quantity, decimals: int = 1) -> str:
        return format_number(units.from_si(value, quantity), decimals)

    return (f"Trip speed {show(v.trip_speed, 'road_speed')} {units.label('road_speed')}"
            f"{known_speed_note(result)} · "
            f"roll time {v.roll_time:.2f} s over {show(v.roll_distance, 'length')} {length} · "
            f"κ = {v.roll_rate_scale:.4f} · the model's path ends at "
            f"({show(v.path_end_x, 'length')}, {show(v.path_end_y, 'length')}) {length}, "
            f"the last template is at ({show(v.rest_x, 'length')}, "
            f"{show(v.rest_y, 'length')}) {length}")
