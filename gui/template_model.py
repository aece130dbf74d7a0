"""The template table (the paper's Table 1) as a Qt model over the document.

:class:`TemplateTableModel` shows one row per template and a last Σ row
(roll time and roll distance). Its columns are :func:`otm.core.files.tables.template_columns`
of the case: the inputs (Δs or x, y, θ, ψ) come from the case and are
editable; the derived columns (Δt, ṡ, α, θ̇, ψ̇, and Δs when positions are
typed) come from the document's last :class:`~otm.core.model.result.Result`, on a grey
background, faded and italic while that result is older than the case.

The μ column is the drag factor of the interval arriving at each template
(:mod:`otm.core.model.segments`): blank is the case's drag factor, and
clearing a cell gives the interval the case's drag factor back.

Everything is shown in the case's unit system (:mod:`otm.core.model.units`) and stored
in SI: typed text is parsed here, in display units, and written through
:meth:`otm.gui.document.Document.edit` with :func:`otm.core.model.edit.set_template_values`.
A text that is not a number becomes a *draft* of the document (shown red,
listed as a problem, never lost), in the same undoable edit as the numbers
typed or pasted with it. An empty cell is NaN in the case, the way
:func:`otm.core.model.edit.set_template_values` leaves cells that nothing filled: it is
shown empty and red ("is empty") and counts as one undoable edit.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from typing import Any

from PySide6.QtCore import (
    QAbstractTableModel,
    QModelIndex,
    QObject,
    QPersistentModelIndex,
    Qt,
)
from PySide6.QtGui import QColor, QFont, QGuiApplication, QPalette

from otm.core import Case, Problem
from otm.core.analysis.plausibility import PlausibilityWarning
from otm.core.files.tables import Column, format_number, table1_sums, template_columns
from otm.core.model.edit import OPTIONAL_TEMPLATE_FIELDS, TEMPLATE_FIELDS, set_template_values
from otm.core.model.units import SI, US, Quantity, UnitSystem, tidy, unit_system

from .document import Document
from .plausibility import WARNING_TEXT, warnings_of

AnyIndex = QModelIndex | QPersistentModelIndex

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


def has_segments(case: Case) -> bool:
    """Whether a template of ``case`` has a drag factor of its own."""
    return any(tp.drag_factor is not None for tp in case.templates)


def input_keys(path_input: str) -> tuple[str, ...]:
    """The template fields a user types for ``path_input`` ("ds_y" or "xy"); the
    last, the interval's drag factor μ, may be left blank (the case's)."""
    lead = "x" if path_input == "xy" else "ds"
    return (lead, "y", "roll", "yaw", "drag_factor")


def full_text(value: float | None) -> str:
    """``value`` (display units) with all its meaningful digits: ``30.1``, not
    ``30.099999999999998``; "" when there is no number."""
    if value is None or not math.isfinite(value):
        return ""
    text = f"{tidy(value, 12):.12g}"
    return "0" if text == "-0" else text


def parse_value(text: str, quantity: Quantity, system: UnitSystem) -> float | None:
    """The SI value of a typed cell text, NaN for an empty text, None if it is no number.

    The number is in ``system``'s display unit; a unit suffix of either unit
    system converts from that one (``9.2 m`` in a case in feet, ``-45°``).
    A decimal comma (``-1,86``) and the typographic minus of a PDF (``−1.86``)
    are read too.
    """
    t = text.replace("\u2212", "-").replace("\u00a0", " ").strip()
    if not t:
        return math.nan
    shown_in = system
    for candidate in (system, SI if system is US else US):
        label = candidate.label(quantity)
        if label and t.endswith(label):
            t, shown_in = t[: -len(label)].strip(), candidate
            break
    else:
        if quantity in ("angle", "rate") and t.endswith("°"):
            t = t[:-1].strip()
    if "," in t and "." not in t and t.count(",") == 1:
        t = t.replace(",", ".")
    try:
        number = float(t)
    except ValueError:
        return None
    if not math.isfinite(number):
        return None
    return shown_in.to_si(number, quantity)


_READ_ONLY = Qt.ItemFlag.ItemIsEnabled | Qt.ItemFlag.ItemIsSelectable
_EDITABLE = _READ_ONLY | Qt.ItemFlag.ItemIsEditable
_PAINT_ROLES = frozenset(int(r) for r in (
    Qt.ItemDataRole.DisplayRole, Qt.ItemDataRole.TextAlignmentRole,
    Qt.ItemDataRole.BackgroundRole, Qt.ItemDataRole.ForegroundRole, Qt.ItemDataRole.FontRole))
_POINT, _TYPED, _DERIVED = range(3)
"""What a template column holds: the point's number, a typed input, a computed number."""

_DISPLAY = int(Qt.ItemDataRole.DisplayRole)
_ALIGNMENT = int(Qt.ItemDataRole.TextAlignmentRole)
_OTHER_ROLES = frozenset(int(r) for r in (Qt.ItemDataRole.EditRole, Qt.ItemDataRole.ToolTipRole))


class TemplateTableModel(QAbstractTableModel):
    """Table 1 over ``document``: templates as rows, the Σ row last.

    Rows ``0 … n−1`` are the templates (``n = len(document.case.templates)``),
    row ``n`` the Σ row. Columns follow ``otm.core.files.tables.template_columns`` of the
    case's ``path_input``. The model refreshes itself on the document's
    ``case_changed``, ``result_changed`` and ``problems_changed``.
    """

    def __init__(self, document: Document, parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.document = document
        self._case = document.case
        self._mu_wanted = False
        """Whether the user asked for the μ column (a case with segments always has it)."""
        self._columns = self._columns_of(self._case)
        self._system = self._system_of(self._case)
        self._problems: dict[tuple[int, str], list[str]] = {}
        self._warned: dict[tuple[int, str], list[str]] = {}
        """Plausibility warnings by (row, field), once the case is solved."""
        self._grid: dict[int, list[list[Any]]] | None = None
        self._shown: dict[int, list[list[Any]]] | None = None
        """The grid the views were last told about (None: unknown, all changed)."""
        self._typed_texts: dict[tuple[object, ...], dict[str, str]] = {}
        """Each row's typed cells' texts, by (row, template, units, entry form, drafts)."""
        self._sums: tuple[object, tuple[object, ...], dict[int, list[Any]]] | None = None
        """The Σ row's cells: (the result, what else they depend on, the cells)."""
        self._collect_problems()
        self._shown = self._grid = self._build_grid()  # a new view reads them all
        document.case_changed.connect(self._on_case_changed)
        document.result_changed.connect(self._on_result_changed)
        document.problems_changed.connect(self._on_problems_changed)
        document.refreshed.connect(self._flush)

    # The column specification ------------------------------------------
    @property
    def columns(self) -> tuple[Column, ...]:
        """The shown columns, from ``otm.core.files.tables``."""
        return self._columns

    @property
    def system(self) -> UnitSystem:
        """The case's display units."""
        return self._system

    @property
    def template_count(self) -> int:
        """Number of template rows (the Σ row comes after them)."""
        return len(self._case.templates)

    @property
    def sum_row(self) -> int:
        """Index of the Σ row."""
        return self.template_count

    def column_of(self, key: str) -> int | None:
        """The column showing the template field or result key ``key``."""
        for i, col in enumerate(self._columns):
            if col.key == key:
                return i
        return None

    def is_input_column(self, column: int) -> bool:
        """True where the user types the column's numbers."""
        return (0 <= column < len(self._columns)
                and self._columns[column].key in input_keys(self._case.path_input))

    def input_columns(self) -> list[int]:
        """The editable columns, left to right."""
        return [i for i in range(len(self._columns)) if self.is_input_column(i)]

    def is_input(self, index: AnyIndex) -> bool:
        """True for a template cell that the user types."""
        return (index.isValid() and index.row() < self.template_count
                and self.is_input_column(index.column()))

    def symbol_of(self, field: str) -> str:
        """The header symbol of a template field ("ds" → "Δs")."""
        col = self.column_of(field)
        return self._columns[col].symbol if col is not None else field

    # Qt's model interface ------------------------------------------------
    def rowCount(self, parent: AnyIndex = QModelIndex()) -> int:  # noqa: B008, N802
        return 0 if parent.isValid() else self.template_count + 1

    def columnCount(self, parent: AnyIndex = QModelIndex()) -> int:  # noqa: B008, N802
        return 0 if parent.isValid() else len(self._columns)

    def headerData(self, section: int, orientation: Qt.Orientation,  # noqa: N802
                   role: int = Qt.ItemDataRole.DisplayRole) -> Any:
        if orientation == Qt.Orientation.Vertical:
            if role == Qt.ItemDataRole.DisplayRole:
                return "Σ" if section == self.template_count else str(section)
            return None
        if not 0 <= section < len(self._columns):
            return None
        col = self._columns[section]
        if role == Qt.ItemDataRole.DisplayRole:  # symbol above unit keeps columns narrow
            unit = col.unit(self._system)
            return f"{col.symbol}\n({unit})" if unit else col.symbol
        if role == Qt.ItemDataRole.ToolTipRole:
            kind = "typed" if self.is_input_column(section) else "computed (read-only)"
            unit = col.unit(self._system)
            return f"{col.name}{f' [{unit}]' if unit else ''}; {kind}"
        return None

    def flags(self, index: AnyIndex) -> Qt.ItemFlag:
        if not index.isValid():
            return Qt.ItemFlag.NoItemFlags
        if index.row() >= self.template_count:
            return _READ_ONLY
        return _EDITABLE if self.is_input_column(index.column()) else _READ_ONLY

    def data(self, index: AnyIndex, role: int = Qt.ItemDataRole.DisplayRole) -> Any:
        # A repaint asks for every visible cell in several roles; the answers
        # change only when the case, the result or the problems do, so the
        # roles a repaint needs are computed for the whole table at once.
        if not index.isValid():
            return None
        role = int(role)
        if role in _PAINT_ROLES:
            if self._grid is None:
                self._grid = self._build_grid()
            return self._grid[role][index.row()][index.column()]
        if role in _OTHER_ROLES:
            return self._data(index, role)
        return None

    def column_text_lengths(self) -> list[int]:
        """The most characters any cell of each column shows (headers left out:
        they change only with a reset, which refits the columns anyway)."""
        if self._grid is None:
            self._grid = self._build_grid()
        lengths = [0] * self.columnCount()
        for row in self._grid[int(Qt.ItemDataRole.DisplayRole)]:
            for c, text in enumerate(row):
                if text is not None and len(str(text)) > lengths[c]:
                    lengths[c] = len(str(text))
        return lengths

    def _build_grid(self) -> dict[int, list[list[Any]]]:
        """Text, alignment, colours and font of every cell, in one pass.

        The same answers as :meth:`_data` gives one cell at a time (the tests
        compare the two), without a Python call per cell and role.
        """
        columns = self._columns
        count = self.template_count
        inputs = set(input_keys(self._case.path_input))
        drafts = self.document.drafts
        result = self.document.result
        derived = result.templates if result is not None and \
            len(result.templates) == count else None
        faded = result is not None and (self.document.stale or result.case is not self._case)
        palette = QGuiApplication.palette()
        window = palette.color(QPalette.ColorRole.Window)
        disabled = palette.color(QPalette.ColorGroup.Disabled, QPalette.ColorRole.Text)
        right = Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter
        italic = QFont(QGuiApplication.font())
        italic.setItalic(True)
        grid: dict[int, list[list[Any]]] = {role: [] for role in _PAINT_ROLES}
        display, align, back, fore, font = (grid[int(r)] for r in (
            Qt.ItemDataRole.DisplayRole, Qt.ItemDataRole.TextAlignmentRole,
            Qt.ItemDataRole.BackgroundRole, Qt.ItemDataRole.ForegroundRole,
            Qt.ItemDataRole.FontRole))
        system = self._system
        row_drafts: dict[int, dict[str, str]] = {}
        for (r, k), text in drafts.items():
            row_drafts.setdefault(r, {})[k] = text
        typed_cache = self._typed_texts
        self._typed_texts = {}
        kinds = [(col, _POINT if col.key == "point" else _TYPED if col.key in inputs
                  else _DERIVED) for col in columns]
        # A computed number from an older result is shaded (grey, italic).
        plain_backs = [None if kind == _TYPED else window for _, kind in kinds]
        plain_fores = [disabled if faded and kind == _DERIVED else None for _, kind in kinds]
        plain_fonts = [italic if faded and kind == _DERIVED else None for _, kind in kinds]
        for row in range(count):
            template = self._case.templates[row]
            # An edit changes one template: the others' typed texts are reused.
            here = row_drafts.get(row, {})
            typed_key = (row, template, system.name, self._case.path_input, self._mu_wanted,
                         tuple(sorted(here.items())))
            typed_texts = typed_cache.get(typed_key)
            if typed_texts is None:
                typed_texts = {}
                for col in columns:
                    if col.key in inputs:
                        draft = here.get(col.key)
                        value = getattr(template, col.key)
                        typed_texts[col.key] = draft if draft is not None else "" \
                            if value is None or not math.isfinite(value) else \
                            format_number(system.from_si(value, col.quantity), col.decimals)
            self._typed_texts[typed_key] = typed_texts
            shown = derived[row] if derived is not None else None
            display.append([
                str(row) if kind == _POINT else typed_texts[col.key] if kind == _TYPED
                else "—" if shown is None else format_number(col.value(shown, system),
                                                             col.decimals)
                for col, kind in kinds])
            if not any(self._problems.get((row, col.key)) or self._warned.get((row, col.key))
                       for col in columns):
                back.append(plain_backs)  # rows without problems share their looks
                fore.append(plain_fores)
                font.append(plain_fonts)
                continue
            bad = [bool(self._problems.get((row, col.key))) for col in columns]
            odd = [bool(self._warned.get((row, col.key))) for col in columns]
            back.append([PROBLEM_BACKGROUND if b else WARNING_BACKGROUND if w else v
                         for b, w, v in zip(bad, odd, plain_backs, strict=True)])
            fore.append([PROBLEM_TEXT if b else WARNING_TEXT if w else v
                         for b, w, v in zip(bad, odd, plain_fores, strict=True)])
            font.append(list(plain_fonts))
        for role, cells in self._sum_row_cells(count).items():
            grid[role].append(cells)
        align.extend([[Qt.AlignmentFlag.AlignCenter if c.key == "point" else right
                       for c in columns]] * (count + 1))
        return grid

    def _sum_row_cells(self, count: int) -> dict[int, list[Any]]:
        """The Σ row's cells in the roles a repaint asks for (kept while the
        result, the units, the columns and the staleness stay the same)."""
        result = self.document.result
        key = (self._system.name, self._columns, self.document.stale,
               result is not None and result.case is self._case)
        if self._sums is None or self._sums[0] is not result or self._sums[1] != key:
            indexes = [self.index(count, c) for c in range(len(self._columns))]
            self._sums = (result, key, {role: [self._data(index, role) for index in indexes]
                                        for role in _PAINT_ROLES if role != _ALIGNMENT})
        return self._sums[2]

    def _data(self, index: AnyIndex, role: int) -> Any:
        row, column = index.row(), index.column()
        col = self._columns[column]
        if role == Qt.ItemDataRole.DisplayRole:
            return self._display(row, column)
        if role == Qt.ItemDataRole.EditRole:
            return self.cell_text(row, column)
        if role == Qt.ItemDataRole.TextAlignmentRole:
            if col.key == "point":
                return Qt.AlignmentFlag.AlignCenter
            return Qt.AlignmentFlag.AlignRight | Qt.AlignmentFlag.AlignVCenter
        if role == Qt.ItemDataRole.ToolTipRole:
            return self._tooltip(row, column)
        if role == Qt.ItemDataRole.BackgroundRole:
            if self._cell_problems(row, col):
                return PROBLEM_BACKGROUND
            if self._cell_warnings(row, col):
                return WARNING_BACKGROUND
            if not self.is_input(index):
                return QGuiApplication.palette().color(QPalette.ColorRole.Window)
            return None
        if role == Qt.ItemDataRole.ForegroundRole:
            if self._cell_problems(row, col):
                return PROBLEM_TEXT
            if self._cell_warnings(row, col):
                return WARNING_TEXT
            if self._faded(row, col):
                return QGuiApplication.palette().color(
                    QPalette.ColorGroup.Disabled, QPalette.ColorRole.Text)
            return None
        if role == Qt.ItemDataRole.FontRole:
            bold, italic = row == self.sum_row, self._faded(row, col)
            if not (bold or italic):
                return None
            font = QFont(QGuiApplication.font())
            font.setBold(bold)
            font.setItalic(italic)
            return font
        return None

    def setData(self, index: AnyIndex, value: Any,  # noqa: N802
                role: int = Qt.ItemDataRole.EditRole) -> bool:
        if role != Qt.ItemDataRole.EditRole or not self.is_input(index):
            return False
        col = self._columns[index.column()]
        self.set_texts([(index.row(), index.column(), str(value))],
                       f"Edit {col.symbol} of template {index.row()}")
        return True

    # Reading cells -------------------------------------------------------
    def input_value(self, row: int, key: str) -> float | None:
        """The case's value of template ``row``'s field ``key`` [SI], None if absent."""
        if not 0 <= row < self.template_count:
            return None
        value = getattr(self._case.templates[row], key)
        return None if value is None else float(value)

    def shown_value(self, row: int, column: int) -> float | None:
        """The number in a cell, in display units (None where there is none)."""
        col = self._columns[column]
        if row == self.sum_row:
            summary = self._summary_si(col.key)
            return None if summary is None else self._system.from_si(summary, col.quantity)
        if col.key == "point":
            return float(row)
        if self.is_input_column(column):
            value = self.input_value(row, col.key)
            return None if value is None else self._system.from_si(value, col.quantity)
        derived = self._derived_row(row)
        return None if derived is None else col.value(derived, self._system)

    def cell_text(self, row: int, column: int) -> str:
        """The cell at full precision in display units, as an editor or a copy
        shows it; a draft's text as typed; "" for no number."""
        col = self._columns[column]
        if row < self.template_count and self.is_input_column(column):
            draft = self.document.drafts.get((row, col.key))
            if draft is not None:
                return draft
        if col.key == "point" and row < self.template_count:
            return str(row)
        return full_text(self.shown_value(row, column))

    def _display(self, row: int, column: int) -> str:
        col = self._columns[column]
        if col.key == "point":
            return "Σ" if row == self.sum_row else str(row)
        if row < self.template_count and self.is_input_column(column):
            draft = self.document.drafts.get((row, col.key))
            if draft is not None:
                return draft
            value = self.shown_value(row, column)
            return "" if value is None or not math.isfinite(value) else \
                format_number(value, col.decimals)
        if row == self.sum_row and self._summary_si(col.key) is None:
            return ""
        value = self.shown_value(row, column)
        return "—" if value is None else format_number(value, col.decimals)

    def _derived_row(self, row: int) -> object | None:
        result = self.document.result
        if result is None or len(result.templates) != self.template_count:
            return None
        return result.templates[row]

    def _summary_si(self, key: str) -> float | None:
        """The Σ row's number for column ``key`` [SI], None if it has none there."""
        result = self.document.result
        if result is None:
            return math.nan if key in ("dt", "ds") else None
        return table1_sums(result.vehicle).get(key)

    def _faded(self, row: int, col: Column) -> bool:
        """A derived number from a result older than the case."""
        if col.key == "point" or (row < self.template_count and col.key in
                                  input_keys(self._case.path_input)):
            return False
        result = self.document.result
        return result is not None and (self.document.stale or result.case is not self._case)

    def _tooltip(self, row: int, column: int) -> str:
        col = self._columns[column]
        messages = self._cell_problems(row, col) or [
            f"Warning: {m}" for m in self._cell_warnings(row, col)]
        if messages:
            return "\n".join(messages)
        if col.key == "point":
            return "the sums over all templates" if row == self.sum_row else col.name
        text = self.cell_text(row, column)
        unit = col.unit(self._system)
        tip = f"{col.name}: {text} {unit}".rstrip() if text else col.name
        if self._faded(row, col):
            tip += "\n(from the last result that solved; the case has changed since)"
        return tip

    # Problems ------------------------------------------------------------
    def _cell_problems(self, row: int, col: Column) -> list[str]:
        return self._problems.get((row, col.key), []) if row < self.template_count else []

    def _cell_warnings(self, row: int, col: Column) -> list[str]:
        return self._warned.get((row, col.key), []) if row < self.template_count else []

    def problem_text(self, problem: Problem | PlausibilityWarning) -> str:
        """How a problem (or a warning) reads in a list: ``template 3, Δs: must be
        greater than 0``."""
        if problem.row is not None and problem.field in TEMPLATE_FIELDS:
            return (f"template {problem.row}, {self.symbol_of(problem.field)}: "
                    f"{self.problem_message(problem)}")
        return str(problem)

    def problem_message(self, problem: Problem | PlausibilityWarning) -> str:
        """The problem's message; "is empty" for a template cell without a number."""
        if problem.row is not None and problem.field in TEMPLATE_FIELDS:
            value = self.input_value(problem.row, problem.field)
            draft = self.document.drafts.get((problem.row, problem.field))
            if draft is None and value is not None and math.isnan(value) \
                    and problem.message == _NAN_MESSAGE:
                return EMPTY_MESSAGE
        return problem.message

    def _collect_problems(self) -> None:
        self._problems = {}
        for p in self.document.problems:
            if p.row is not None and p.field is not None:
                self._problems.setdefault((p.row, p.field), []).append(self.problem_message(p))
        self._warned = {}
        for w in warnings_of(self.document):
            if w.row is not None and w.field is not None:
                self._warned.setdefault((w.row, w.field), []).append(w.message)

    # Writing cells -------------------------------------------------------
    def parse(self, text: str, column: int) -> float | None:
        """The SI value of ``text`` typed in ``column`` (NaN: empty; None: not a number)."""
        return parse_value(text, self._columns[column].quantity, self._system)

    def set_texts(self, cells: Iterable[tuple[int, int, str]], text: str) -> bool:
        """Write typed texts ``(row, column, text)`` as ONE undoable edit called ``text``.

        Cells outside the input columns are skipped; rows past the end are
        added. A text that is not a number is kept as a draft of its cell;
        a number equal to what the cell shows at full precision leaves the
        exact stored value alone, so copy and paste never drift. Returns
        True if anything changed.
        """
        case = self._case
        values: list[tuple[int, str, float]] = []
        good: list[tuple[int, str]] = []
        bad: list[tuple[int, str, str]] = []
        for row, column, typed in cells:
            if row < 0 or not self.is_input_column(column):
                continue
            key = self._columns[column].key
            value = self.parse(typed, column)
            if value is None:
                bad.append((row, key, typed))
                if row >= len(case.templates):
                    values.append((row, key, math.nan))  # the row must exist for the draft
                continue
            good.append((row, key))
            if not self._same(row, column, value):
                values.append((row, key, value))
        drafts = self.document.drafts
        changes = bool(values) or any(k in drafts for k in good) or \
            any(drafts.get((r, k)) != t for r, k, t in bad)
        if changes:  # the numbers and the texts that are none, one step
            after = set_template_values(case, values) if values else case
            for row, key in good:
                drafts.pop((row, key), None)
            drafts.update(((row, key), typed) for row, key, typed in bad)
            self.document.edit(after, text, drafts=drafts)
        return changes

    def _same(self, row: int, column: int, value: float) -> bool:
        """Whether SI ``value`` is what the cell holds, to the digits it shows in full."""
        if row >= self.template_count:
            return False
        key = self._columns[column].key
        old = self.input_value(row, key)
        if old is None:  # a blank μ typed blank again
            return key in OPTIONAL_TEMPLATE_FIELDS and math.isnan(value)
        if math.isnan(old) or math.isnan(value):
            return math.isnan(old) and math.isnan(value)
        quantity = self._columns[column].quantity
        return full_text(self._system.from_si(old, quantity)) == \
            full_text(self._system.from_si(value, quantity))

    # The μ column -----------------------------------------------------------
    def _columns_of(self, case: Case) -> tuple[Column, ...]:
        if has_segments(case):
            self._mu_wanted = True  # clearing the last μ keeps the column
        return template_columns(case.path_input, self._mu_wanted)

    @property
    def drag_factor_column(self) -> bool:
        """Whether the μ column (each interval's drag factor) is shown."""
        return self.column_of("drag_factor") is not None

    def show_drag_factor_column(self, wanted: bool) -> None:
        """Show the μ column, or hide it (it stays while a template has a μ)."""
        self._mu_wanted = wanted
        columns = self._columns_of(self._case)
        if columns == self._columns:
            return
        self.beginResetModel()
        self._columns = columns
        self._grid = None
        self.endResetModel()
        self._shown = None

    # Keeping up with the document ----------------------------------------
    @staticmethod
    def _system_of(case: Case) -> UnitSystem:
        try:
            return unit_system(case.units)
        except ValueError:
            return US

    def _on_case_changed(self, case: Case) -> None:
        self._grid = None
        old = self._case
        reshape = (len(case.templates) != len(old.templates)
                   or case.path_input != old.path_input
                   or self._columns != self._columns_of(case))
        if reshape:
            self.beginResetModel()
        self._case = case
        self._columns = self._columns_of(case)
        self._system = self._system_of(case)
        self._collect_problems()
        if reshape:
            self.endResetModel()
            self._shown = None
            return
        if case.units != old.units:
            self.headerDataChanged.emit(Qt.Orientation.Horizontal, 0, len(self._columns) - 1)

    def _on_result_changed(self, _result: object) -> None:
        self._grid = None
        self._collect_problems()  # the solved case's warnings
        self._flush()

    def _on_problems_changed(self, _problems: Sequence[Problem]) -> None:
        self._grid = None
        self._collect_problems()

    def _flush(self) -> None:
        """Tell the views which cells changed since they were last told.

        An edit brings a new case, its problems and (solved at once) its
        result one after the other; looking once, when the document is
        refreshed, at what differs repaints only those cells (a Δs edit
        changes a few dozen of the table's 180), not the table three times
        over. A slow case's result comes later and is looked at then.
        """
        rows, columns = self.rowCount(), self.columnCount()
        if not rows or not columns or (self._grid is not None and self._grid is self._shown):
            return  # nothing new since the views were last told
        if self._grid is None:
            self._grid = self._build_grid()
        new, old = self._grid, self._shown
        self._shown = new
        if old is None or len(old[_DISPLAY]) != rows or len(old[_DISPLAY][0]) != columns:
            self.dataChanged.emit(self.index(0, 0), self.index(rows - 1, columns - 1))
            return
        changed = [[False] * columns for _ in range(rows)]
        for role, cells in new.items():
            before = old[role]
            for row in range(rows):
                if cells[row] != before[row]:  # one C-level comparison per unchanged row
                    flags = changed[row]
                    for column, (a, b) in enumerate(zip(cells[row], before[row], strict=True)):
                        if a != b:
                            flags[column] = True
        for column in range(columns):
            start = None  # first row of a run of changed cells in this column
            for row in range(rows + 1):
                hit = row < rows and changed[row][column]
                if hit and start is None:
                    start = row
                elif not hit and start is not None:
                    self.dataChanged.emit(self.index(start, column), self.index(row - 1, column))
                    start = None
