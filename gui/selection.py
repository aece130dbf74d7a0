"""What the user points at: one selected solution, or a hypothetical ejection time.

Every view (the plots, the solutions table, the trajectory views) shows the
selection and changes it through this one object, so a click anywhere
selects everywhere.
"""

from __future__ import annotations

from PySide6.QtCore import QObject, Signal


class Selection(QObject):
    """The selected solution (by index into ``Result.solutions``) or a cursor time.

    ``changed`` is emitted after every change. Selecting a solution puts the
    cursor at its ejection time; dragging the cursor elsewhere leaves no
    solution selected.
    """

    changed = Signal()

    def __init__(self, parent: QObject | None = None) -> None:
        super().__init__(parent)
        self._solution: int | None = None
        self._time: float | None = None

    @property
    def solution(self) -> int | None:
        """Index of the selected solution, or None."""
        return self._solution

    @property
    def time(self) -> float | None:
        """The ejection time shown [s]: the selected solution's, or the cursor's."""
        return self._time

    def select_solution(self, index: int | None, time: float | None = None) -> None:
        """Select solution ``index`` (at ejection ``time`` [s]); None clears."""
        if index == self._solution and time == self._time:
            return
        self._solution = index
        self._time = time if index is not None else None
        self.changed.emit()

    def set_cursor(self, time: float | None) -> None:
        """Show a hypothetical ejection at ``time`` [s] (no solution selected)."""
        if self._solution is None and time == self._time:
            return
        self._solution = None
        self._time = time
        self.changed.emit()

    def clear(self) -> None:
        """Nothing selected, no cursor."""
        self.select_solution(None)
