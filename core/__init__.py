"""OTM core: the occupant trajectory model of Hovey, Kaplan and Piziali, pure
Python with numpy and scipy. No Qt, no I/O in the model modules.

    from otm.core import load_case, solve
    result = solve(load_case("case.otm"))
    for s in result.solutions:
        print(s.roll_number, s.ejection_speed)
"""

from .files.casefile import (
    CaseWarning,
    load_case,
    read_case,
    read_document,
    save_case,
    save_document,
)
from .files.document import CaseDocument
from .model.case import Case, CaseError, Occupant, Problem, Rest, Slide, Template, Vehicle, validate
from .model.result import Band, Candidate, Ejection, Minimum, Result, Solution, TemplateRow
from .model.solutions import solve

__all__ = [
    "Band", "Candidate", "Case", "CaseDocument", "CaseError", "CaseWarning", "Ejection",
    "Minimum", "Occupant", "Problem", "Rest", "Result", "Slide", "Solution", "Template",
    "TemplateRow", "Vehicle", "load_case", "read_case", "read_document", "save_case",
    "save_document", "solve", "validate",
]
