"""The occupant bar beside the Plots and Scene tabs: which of a case's
occupants the window shows, their names, occupants added and removed; and,
above the plots for a case of several, a line with every occupant's solutions.

The plots, Table 2, the trajectory views, the Case tab and the uncertainty
panel show the selected occupant (:attr:`otm.gui.document.Document.case`);
choosing another is no edit. Adding, renaming and removing an occupant are
each one undoable step of the whole case.
"""

from __future__ import annotations

import contextlib
import threading

from PySide6.QtCore import QSignalBlocker, QTimer
from PySide6.QtWidgets import (
    QComboBox,
    QHBoxLayout,
    QLabel,
    QLineEdit,
    QPushButton,
    QWidget,
)

from otm.core import CaseError, Result, solve
from otm.core.model.case import Case
from otm.core.model.occupants import (
    add_occupant,
    for_occupant,
    occupant_count,
    occupant_label,
    remove_occupant,
    rename_occupant,
)

from .document import Document
from .labels import ElidedLabel
from .relay import relay

SUMMARY_DELAY_MS = 150
"""How long after an edit the other occupants are solved for the summary [ms]:
typing in a cell solves the shown occupant at once, the others once it pauses."""


def occupant_results(whole: Case, shown: tuple[int, Result] | None) -> list[Result | str]:
    """Each occupant's result, or why it has none (its first problem); ``shown``:
    the index and result of an occupant solved already."""
    out: list[Result | str] = []
    for i in range(occupant_count(whole)):
        if shown is not None and i == shown[0]:
            out.append(shown[1])
            continue
        try:
            out.append(solve(for_occupant(whole, i)))
        except CaseError as exc:
            out.append(f"{exc.problems[0].where}: {exc.problems[0].message}")
    return out


class OccupantBar(QWidget):
    """Occupant selector, name field, Add and Remove; :attr:`summary` is the line
    of every occupant's solutions, laid out by the window (shown for a case of
    several occupants only)."""

    def __init__(self, document: Document, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setObjectName("occupantBar")
        self.document = document
        self.combo = QComboBox()
        self.combo.setObjectName("occupantCombo")
        self.combo.setToolTip("The occupant the plots, Table 2, the trajectory, the Case tab "
                              "and the uncertainty panel show")
        self.combo.setSizeAdjustPolicy(QComboBox.SizeAdjustPolicy.AdjustToContents)
        self.name_edit = QLineEdit()
        self.name_edit.setObjectName("occupantName")
        self.name_edit.setPlaceholderText("name, such as 3L")
        self.name_edit.setToolTip("The occupant's name; press Enter to rename")
        self.name_edit.setMaximumWidth(110)
        self.add_button = QPushButton("Add")
        self.add_button.setToolTip("Add an occupant: a copy of the one shown, to edit")
        self.remove_button = QPushButton("Remove")
        self.remove_button.setToolTip("Remove the occupant shown (Undo brings them back)")
        self.summary = ElidedLabel()
        self.summary.setObjectName("occupantSummary")
        self.summary.setContentsMargins(6, 1, 6, 1)
        self.summary.setVisible(False)

        row = QHBoxLayout(self)
        row.setContentsMargins(4, 0, 4, 0)
        row.setSpacing(4)
        row.addWidget(QLabel("Occupant"))
        row.addWidget(self.combo)
        row.addWidget(self.name_edit)
        row.addWidget(self.add_button)
        row.addWidget(self.remove_button)

        self._timer = QTimer(self)
        self._timer.setSingleShot(True)
        self._timer.setInterval(SUMMARY_DELAY_MS)
        self._timer.timeout.connect(self.update_summary)
        self._summarised: Case | None = None
        # (bar, whole case, results) from the worker that solved the other occupants
        self._relay = relay("occupant summary")
        self._relay.done.connect(self._on_results)

        self.combo.currentIndexChanged.connect(self._on_combo_changed)
        self.name_edit.returnPressed.connect(self.rename)
        self.add_button.clicked.connect(self.add)
        self.remove_button.clicked.connect(self.remove)
        document.case_changed.connect(self._on_case_changed)
        document.result_changed.connect(lambda _: self._timer.start())
        self._on_case_changed()
        self.update_summary()

    # Reacting to the document -------------------------------------------------
    def _on_case_changed(self, *_: object) -> None:
        whole, index = self.document.whole_case, self.document.occupant
        labels = [occupant_label(whole, i) for i in range(occupant_count(whole))]
        with QSignalBlocker(self.combo):
            if [self.combo.itemText(i) for i in range(self.combo.count())] != labels:
                self.combo.clear()
                self.combo.addItems(labels)
            self.combo.setCurrentIndex(index)
        name = self.document.case.occupant_name
        if self.name_edit.text() != name and not self.name_edit.hasFocus():
            self.name_edit.setText(name)
        self.remove_button.setEnabled(len(labels) > 1)
        self._timer.start()

    def _on_combo_changed(self, index: int) -> None:
        if index >= 0:
            self.document.select_occupant(index)
            self.name_edit.setText(self.document.case.occupant_name)

    # Edits ----------------------------------------------------------------------
    def add(self) -> None:
        """Add a copy of the shown occupant and show it."""
        whole = self.document.whole_case
        after = add_occupant(whole, like=self.document.occupant)
        self.document.edit_whole(after, "Add occupant", select=occupant_count(after) - 1)

    def remove(self) -> None:
        """Remove the shown occupant (not the only one)."""
        whole, index = self.document.whole_case, self.document.occupant
        if occupant_count(whole) > 1:
            self.document.edit_whole(remove_occupant(whole, index),
                                     f"Remove occupant {occupant_label(whole, index)}",
                                     select=max(0, index - 1))

    def rename(self) -> None:
        """Give the shown occupant the name typed in the name field."""
        whole, index = self.document.whole_case, self.document.occupant
        name = self.name_edit.text().strip()
        if name != self.document.case.occupant_name:
            self.document.edit_whole(rename_occupant(whole, index, name),
                                     f"Rename occupant {occupant_label(whole, index)}")

    # The summary ------------------------------------------------------------------
    def _shown(self) -> tuple[int, Result] | None:
        """The shown occupant's index and result, if it is solved."""
        document = self.document
        result = document.result
        if result is not None and result.case is document.case:
            return document.occupant, result
        return None

    def update_summary(self) -> None:
        """One line per occupant: its solutions' roll numbers and times, or its
        problem. The other occupants are solved on a worker thread; the line
        follows when they are (a newer case's request supersedes it)."""
        whole = self.document.whole_case
        # The line is the same whichever occupant is shown: choosing another solves nothing.
        if self._summarised == whole and (self.summary.full_text() or not whole.others):
            return
        self._summarised = whole
        self.summary.setVisible(bool(whole.others))
        if not whole.others:
            self.summary.set_full_text("")
            return
        shown, summary_relay = self._shown(), self._relay

        def work() -> None:
            results = occupant_results(whole, shown)
            with contextlib.suppress(RuntimeError):  # the application is closing
                summary_relay.done.emit((self, whole, results))

        threading.Thread(target=work, name="otm-occupants", daemon=True).start()

    def _on_results(self, done: tuple[object, Case, list[Result | str]]) -> None:
        bar, whole, results = done
        if bar is self and whole is self._summarised:  # not superseded by a newer case
            self._show_summary(whole, results)

    def _show_summary(self, whole: Case, results: list[Result | str]) -> None:
        short, full = [], []
        for i, got in enumerate(results):
            name = occupant_label(whole, i)
            if isinstance(got, str):
                short.append(f"{name} has a problem")
                full.append(f"{name}: {got}")
            elif not got.solutions:
                short.append(f"{name} none")
                full.append(f"{name}: no solution")
            else:
                rolls = ", ".join(f"{abs(s.roll_number):.2f}" for s in got.solutions)
                times = ", ".join(f"{s.t:.3f}" for s in got.solutions)
                count = len(got.solutions)
                short.append(f"{name} {rolls}")
                full.append(f"{name}: {count} solution{'s' if count != 1 else ''} "
                            f"at {rolls} rolls ({times} s)")
        self.summary.set_full_text("Solutions (roll #): " + " · ".join(short))
        self.summary.setToolTip("Every occupant's solutions:\n" + "\n".join(full))
