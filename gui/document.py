"""The open case: its value, the Monte Carlo run kept with it, its file, its
undo history and its last result.

Every change of the case goes through :meth:`Document.edit`, which pushes an
undoable :class:`CaseChange` on the undo stack; undo and redo put the earlier
or later case back. Text that cannot be a number (a user typing "abc" into a
cell) is kept as a *draft* beside the case, shown red and listed as a
problem, and never lost. Drafts are part of what an edit changes: undo and
redo take them back with the case, and an edit that inserts, deletes or
moves templates moves their drafts with them. While the case has problems
the views keep showing the last good result, marked stale.

A case opened from a file that holds problems shows the file's own problems
(``"abc" is not a number``) until it is edited; a field the file got wrong
keeps the file's message until it is changed.

A case may hold several occupants. The document keeps the whole case
(:attr:`Document.whole_case`, what is saved) and the selected occupant; what
the views see as :attr:`Document.case` is that occupant's single-occupant
case (:func:`otm.core.model.occupants.for_occupant`), and an edit of it is put
back into the whole case as one undoable step.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping
from pathlib import Path

from PySide6.QtCore import QObject, Signal
from PySide6.QtGui import QUndoCommand, QUndoStack

from otm.core import Case, CaseDocument, Problem, Result, validate
from otm.core.analysis.run_result import UncertaintyResult
from otm.core.files.saved_run import is_current
from otm.core.model.edit import get_field, set_field
from otm.core.model.occupants import (
    for_occupant,
    occupant_count,
    occupant_label,
    with_occupant,
)
from otm.core.model.scene import Scene

from .solver import Solver

DraftKey = tuple[int, str]
"""(template row, field) of a cell whose text is not a number."""

Drafts = Mapping[DraftKey, str]


def moved_drafts(drafts: Drafts, new_row: Callable[[int], int | None]) -> dict[DraftKey, str]:
    """``drafts`` after an edit of the rows: each on the row ``new_row(row)``
    its template went to (None: the template was deleted, and its draft with it)."""
    moved = {}
    for (row, field), text in drafts.items():
        to = new_row(row)
        if to is not None:
            moved[(to, field)] = text
    return moved


class CaseChange(QUndoCommand):
    """Replace the document's case (or the run kept with it) by another; undo
    puts the old one back.

    Successive edits of the same field merge into one step when ``merge_key``
    is given and they follow each other within ``MERGE_WINDOW`` seconds (a spin
    box turned by the mouse wheel is one step, not twenty; coming back to the
    field later is a new step).
    """

    _ID = 1
    MERGE_WINDOW = 2.0
    clock: Callable[[], float] = staticmethod(time.monotonic)
    """The clock [s] the merge window is measured by (the tests give a fake one)."""

    def __init__(self, document: Document, before: CaseDocument, after: CaseDocument,
                 text: str, merge_key: str | None = None, before_drafts: Drafts | None = None,
                 after_drafts: Drafts | None = None, occupants: tuple[int, int] | None = None
                 ) -> None:
        super().__init__(text)
        self.document = document
        self.before = before
        self.after = after
        # The occupant selected before and after: undo and redo show the one edited.
        index = document.occupant
        self.before_index, self.after_index = occupants or (index, index)
        self.before_drafts = dict(before_drafts or {})
        self.after_drafts = dict(after_drafts or {})
        self.merge_key = merge_key
        self.stamp = self.clock()

    def id(self) -> int:
        return self._ID if self.merge_key else -1

    def mergeWith(self, other: QUndoCommand) -> bool:  # noqa: N802 (Qt's name)
        if not isinstance(other, CaseChange) or other.merge_key != self.merge_key:
            return False
        if other.stamp - self.stamp > self.MERGE_WINDOW or other.before_index != self.after_index:
            return False
        self.after = other.after
        self.after_index = other.after_index
        self.after_drafts = other.after_drafts
        self.stamp = other.stamp
        return True

    def redo(self) -> None:
        self.document._set_record(self.after, self.after_drafts, self.after_index)

    def undo(self) -> None:
        self.document._set_record(self.before, self.before_drafts, self.before_index)


class Document(QObject):
    """One open case and everything that follows from it.

    Signals: ``case_changed(Case)`` after every change of the case, its
    drafts or the run kept with it; ``scene_changed(Scene)`` after a change of
    the scene diagram kept with it (its underlay, its points);
    ``result_changed(Result)`` when a new result is ready;
    ``problems_changed`` when the list of problems (drafts and validation)
    changes; ``path_changed`` when the file name changes; ``busy_changed(bool)``
    when a solve starts to take longer than the edit waits for it, and when it
    ends; ``refreshed`` once an edit's problems are known and its solve is done
    (or, for a slow case, started): a view that needs the case, its problems
    and its result together can update on it once per edit. ``stale`` is true
    while the shown result is older than the case (the case has problems).
    """

    case_changed = Signal(object)
    occupant_changed = Signal(int)
    scene_changed = Signal(object)
    result_changed = Signal(object)
    problems_changed = Signal(list)
    path_changed = Signal(object)
    busy_changed = Signal(bool)
    refreshed = Signal()

    def __init__(self, case: Case, path: Path | None = None,
                 parent: QObject | None = None, problems: list[Problem] | None = None,
                 kept_run: UncertaintyResult | None = None, scene: Scene | None = None) -> None:
        super().__init__(parent)
        self._whole = case
        self._index = 0
        self._case = for_occupant(case, 0) if case.others else case
        self._kept_run = kept_run
        self._currency: tuple[Case | None, UncertaintyResult | None, bool] = (None, None, True)
        self._scene = scene or Scene()
        self._saved = CaseDocument(case, kept_run, self._scene)  # as last read or written
        self._path = path
        self._drafts: dict[DraftKey, str] = {}
        self._read: tuple[Case, list[Problem]] | None = (case, list(problems)) \
            if problems else None
        self._problems: list[Problem] = []
        self._result: Result | None = None
        self._stale = False
        self.undo_stack = QUndoStack(self)
        self.solver = Solver(self)
        self.solver.finished.connect(self._on_solved)
        self.solver.failed.connect(self._on_solve_failed)
        self.solver.busy_changed.connect(self.busy_changed)
        self._refresh()

    # The case ------------------------------------------------------------
    @property
    def case(self) -> Case:
        """The selected occupant's case as edited (it may have problems): for a case
        of one occupant, the whole case."""
        return self._case

    @property
    def whole_case(self) -> Case:
        """The whole case, every occupant (what is saved)."""
        return self._whole

    @property
    def occupant(self) -> int:
        """The index of the selected occupant (0 for the first)."""
        return self._index

    def select_occupant(self, index: int) -> None:
        """Show occupant ``index`` (no edit: the case is not marked modified)."""
        index = max(0, min(index, occupant_count(self._whole) - 1))
        if index != self._index:
            self._show(self._whole, index)
            self.case_changed.emit(self._case)
            self._refresh()

    def edit_whole(self, after: Case, text: str, select: int | None = None) -> None:
        """Make ``after`` the whole case (an occupant added, renamed, removed) as one
        undoable step called ``text``, then show occupant ``select`` (default: the
        one shown, or the last if it is gone)."""
        index = self._index if select is None else select
        index = max(0, min(index, occupant_count(after) - 1))
        if after == self._whole and index == self._index:
            return
        self.undo_stack.push(CaseChange(self, self.record, self.record.with_case(after), text,
                                        before_drafts=self._drafts, after_drafts=self._drafts,
                                        occupants=(self._index, index)))

    def _show(self, whole: Case, index: int) -> None:
        """Hold ``whole`` with occupant ``index`` shown (its view made once)."""
        index = max(0, min(index, occupant_count(whole) - 1))
        if whole is not self._whole or index != self._index or self._case is None:
            self._case = for_occupant(whole, index) if whole.others else whole
        self._whole = whole
        if index != self._index:
            self._index = index
            self.occupant_changed.emit(index)

    @property
    def kept_run(self) -> UncertaintyResult | None:
        """The Monte Carlo run kept with the case (None: none), maybe out of date."""
        return self._kept_run

    @property
    def run_out_of_date(self) -> bool:
        """True when the kept run was made on other inputs than the shown
        occupant's case has now (False with no run)."""
        case, run = self.case, self._kept_run
        if run is None:
            return False
        if self._currency[0] is not case or self._currency[1] is not run:
            # one digest per case and run, however many views ask
            self._currency = (case, run, is_current(run, case))
        return not self._currency[2]

    @property
    def scene(self) -> Scene:
        """The scene diagram kept with the case (underlay, point layers)."""
        return self._scene

    @property
    def record(self) -> CaseDocument:
        """The whole case, its kept run and its scene, as a file holds them."""
        return CaseDocument(self._whole, self._kept_run, self._scene)

    @property
    def result(self) -> Result | None:
        """The last good result (None until a first case solves)."""
        return self._result

    @property
    def stale(self) -> bool:
        """True while the result is older than the case."""
        return self._stale

    @property
    def busy(self) -> bool:
        """True while the case is solved on the worker thread, its result to come."""
        return self.solver.busy

    @property
    def checked(self) -> bool:
        """True once the case is known to solve (its result is shown) or to have problems."""
        return bool(self._problems) or (self._result is not None
                                        and self._result.case is self._case)

    @property
    def problems(self) -> list[Problem]:
        """Drafts that are not numbers, then the case's own problems."""
        return list(self._problems)

    @property
    def drafts(self) -> dict[DraftKey, str]:
        """Cell texts that could not be read as numbers, by (row, field)."""
        return dict(self._drafts)

    def edit(self, after: Case, text: str, merge_key: str | None = None,
             drafts: Drafts | None = None) -> None:
        """Make ``after`` the case, with ``drafts`` (default: the drafts of the rows
        it still has), as one undoable step called ``text``."""
        if drafts is None:
            drafts = {k: v for k, v in self._drafts.items() if k[0] < len(after.templates)}
        if after == self._case and dict(drafts) == self._drafts:
            return
        whole = after
        if self._whole.others:  # the step names the occupant it changes
            whole = with_occupant(self._whole, self._index, after)
            text = f"{text} ({occupant_label(self._whole, self._index)})"
        self.undo_stack.push(CaseChange(self, self.record, self.record.with_case(whole), text,
                                        merge_key, self._drafts, drafts))

    def keep_run(self, run: UncertaintyResult) -> None:
        """Keep a finished Monte Carlo run with the case, as one undoable step.

        The run is not an input (the case stays as it is), but it is saved
        with the case, so keeping it marks the document modified.
        """
        self.undo_stack.push(CaseChange(self, self.record, self.record.with_run(run),
                                        "Monte Carlo run", before_drafts=self._drafts,
                                        after_drafts=self._drafts))

    def set_scene(self, scene: Scene, text: str) -> None:
        """Make ``scene`` the case's scene diagram, as one undoable step called ``text``
        (the case is not touched)."""
        if scene != self._scene:
            self.undo_stack.push(CaseChange(self, self.record, self.record.with_scene(scene),
                                            text, before_drafts=self._drafts,
                                            after_drafts=self._drafts))

    def replace_case(self, case: Case, path: Path | None,
                     problems: list[Problem] | None = None,
                     kept_run: UncertaintyResult | None = None,
                     scene: Scene | None = None) -> None:
        """Load another case (File › Open/New), with the run and the scene its file
        keeps: a fresh history, clean.

        ``problems``: those of a file that holds some, listed as the file has
        them (see :func:`otm.core.files.casefile.read_document_for_editing`).
        """
        self.undo_stack.clear()
        self._path = path
        self._read = (case, list(problems)) if problems else None
        self._saved = CaseDocument(case, kept_run, scene or Scene())
        self._set_record(self._saved, {}, 0)
        self.undo_stack.setClean()
        self.path_changed.emit(path)

    def _set_record(self, record: CaseDocument, drafts: Drafts, index: int | None = None
                    ) -> None:
        index = self._index if index is None else index
        same_case = record.case is self._whole and dict(drafts) == self._drafts \
            and index == self._index
        new_scene = record.scene != self._scene
        self._scene = record.scene
        if new_scene:
            self.scene_changed.emit(record.scene)
        if same_case and record.kept_run is self._kept_run and new_scene:
            return  # the scene alone changed
        self._drafts = dict(drafts)
        self._kept_run = record.kept_run
        self._show(record.case, index)
        self.case_changed.emit(self._case)
        if not same_case:  # the same case and drafts have the same problems and result
            self._refresh()

    # Drafts --------------------------------------------------------------
    def set_draft(self, row: int, field: str, text: str) -> None:
        """Keep ``text`` for a template cell that is not a number (one undoable step)."""
        self.edit(self._case, f"Edit template {row}", drafts={**self._drafts, (row, field): text})

    def clear_draft(self, row: int, field: str) -> None:
        """Forget the draft of a cell (one undoable step)."""
        if (row, field) in self._drafts:
            drafts = {k: v for k, v in self._drafts.items() if k != (row, field)}
            self.edit(self._case, f"Edit template {row}", drafts=drafts)

    def clear_drafts(self) -> None:
        """Forget every draft (one undoable step)."""
        if self._drafts:
            self.edit(self._case, "Clear texts", drafts={})

    # The file ------------------------------------------------------------
    @property
    def path(self) -> Path | None:
        """Where the case was read from or last saved (None: never saved)."""
        return self._path

    def set_path(self, path: Path) -> None:
        """Record a save under a new name and mark the history clean."""
        self._path = path
        self._saved = self.record
        self.undo_stack.setClean()
        self.path_changed.emit(path)

    @property
    def modified(self) -> bool:
        """True when the case differs from the file (or was never saved). The
        units it is shown in do not count: switching them changes no value."""
        stack = self.undo_stack
        if stack.isClean():
            return False
        if self._drafts:  # typed text that is no number: closing would lose it
            return True
        record = self._saved
        if stack.cleanIndex() < 0 or record.kept_run is not self._kept_run \
                or record.scene != self._scene:
            return True
        saved = record.case
        if self._whole.units == saved.units:
            return self._whole != saved
        try:  # the uncertainty block is kept in the case's units: shown in the file's
            return set_field(self._whole, "units", saved.units) != saved
        except (KeyError, ValueError):
            return True

    # Solving -------------------------------------------------------------
    def _refresh(self) -> None:
        problems = [Problem(f"template {row}, {field}",
                            "is empty" if not text.strip() else f"{text!r} is not a number",
                            row, field)
                    for (row, field), text in sorted(self._drafts.items())]
        problems += [p for p in self._case_problems() if (p.row, p.field) not in self._drafts]
        self._problems = problems
        if problems:
            self._stale = True
            self.solver.cancel()  # an older case's solve: its result would not be shown
            self.problems_changed.emit(self.problems)
        else:
            self.problems_changed.emit(self.problems)
            self.solver.request(self._case)  # a quick solve's result_changed comes first
        self.refreshed.emit()

    def _case_problems(self) -> list[Problem]:
        """Validation's problems; the file's own for the case as read from it,
        and the file's message for a field that still holds what the file gave."""
        if self._read is None:
            return validate(self._case)
        read, from_file = self._read
        if read.others:  # the shown occupant's problems, named as in a one-occupant case
            from_file = _occupant_problems(from_file, self._index)
            if self._whole is read:
                return from_file
            read = for_occupant(read, min(self._index, occupant_count(read) - 1))
        elif self._case is read:
            return list(from_file)
        by_place = {p.where: p for p in from_file if p.row is None}
        return [p if p.where not in by_place or not _same_field(read, self._case, p.where)
                else by_place[p.where] for p in validate(self._case)]

    def _on_solved(self, case: Case, result: Result) -> None:
        if case is not self._case:
            return  # an older edit; the latest one wins
        self._result = result
        self._stale = False
        self.result_changed.emit(result)

    def _on_solve_failed(self, case: Case, problems: list[Problem]) -> None:
        if case is not self._case:
            return
        self._problems = problems
        self._stale = True
        self.problems_changed.emit(self.problems)
        self.refreshed.emit()


def _occupant_problems(problems: list[Problem], index: int) -> list[Problem]:
    """The problems of a file of several occupants that concern occupant ``index``
    or what every occupant shares, named without the ``occupants[i].`` prefix."""
    prefix = f"occupants[{index}]."
    out = []
    for p in problems:
        if p.where.startswith(prefix):
            out.append(Problem(p.where.removeprefix(prefix), p.message, p.row, p.field))
        elif not p.where.startswith("occupants["):
            out.append(p)
    return out


def _same_field(a: Case, b: Case, where: str) -> bool:
    """Whether ``a`` and ``b`` hold the same value at the case-file path ``where``."""
    try:
        x, y = get_field(a, where), get_field(b, where)
    except (KeyError, AttributeError):
        return False
    if isinstance(x, float) and isinstance(y, float) and math.isnan(x) and math.isnan(y):
        return True
    return bool(x == y)
