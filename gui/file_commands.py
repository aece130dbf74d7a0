"""The main window's file commands: new, open, save, import and export of
workbooks, the recent files, a file dropped on the window, and the recovery
of an autosave.

A workbook opens as a new, unsaved case; a case file or workbook that holds
problems opens with them listed, to be fixed in the window. Every write is
atomic: a failed save or export leaves the old file as it was. The workbook
module (openpyxl) is imported when first needed, not at start-up.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from PySide6.QtCore import QMimeData, QSettings
from PySide6.QtWidgets import QFileDialog, QMessageBox

from otm.core import CaseError, Problem, save_document, solve
from otm.core.analysis.plausibility import check
from otm.core.files.casefile import read_document_for_editing, read_example
from otm.core.model.edit import new_case

from .autosave import Autosaver
from .busy import while_painting
from .report_commands import can_report, whole_result
from .window_messages import show_error, show_notes
from .window_status import show_title

if TYPE_CHECKING:
    from .main_window import MainWindow

CASE_FILTER = "OTM cases (*.otm);;All files (*)"
OPEN_FILTER = "Cases and workbooks (*.otm *.xlsx);;OTM cases (*.otm);;Excel workbooks (*.xlsx)"
EXCEL_FILTER = "Excel workbooks (*.xlsx)"
OPENABLE = (".otm", ".xlsx", ".ods", ".xls")  # the last two: to say "save it as .xlsx"
RECENT_MAX = 8


def confirm_discard(window: MainWindow) -> bool:
    """True if there are no unsaved changes or the user lets them go (or saved)."""
    document = window.document
    if not document.modified:
        return True
    answer = QMessageBox.question(
        window, "Unsaved changes",
        f"Save the changes to “{document.case.title or 'Untitled'}” first?",
        QMessageBox.StandardButton.Save | QMessageBox.StandardButton.Discard
        | QMessageBox.StandardButton.Cancel, QMessageBox.StandardButton.Save)
    if answer == QMessageBox.StandardButton.Save:
        return window.save()
    return answer == QMessageBox.StandardButton.Discard


# Open --------------------------------------------------------------------------
def new_file(window: MainWindow) -> None:
    """An empty case in the units of the one shown."""
    if confirm_discard(window):
        window.load(new_case(window.document.case.units), None)


def open_example(window: MainWindow, name: str) -> None:
    """Open the bundled example ``name``, unsaved."""
    if confirm_discard(window):
        window.load(read_example(name)[0], None)


def open_file(window: MainWindow) -> None:
    """Ask for a case or workbook and open it."""
    if not confirm_discard(window):
        return
    start = str(window.document.path.parent) if window.document.path else ""
    name, _ = QFileDialog.getOpenFileName(window, "Open case", start, OPEN_FILTER)
    if name:
        window.open_path(Path(name))


def open_path(window: MainWindow, path: Path) -> bool:
    """Read ``path`` (.otm or .xlsx) and show it; on failure say why and keep the case.

    A workbook opens as a new, unsaved case (Save writes a .otm). A case
    file or workbook that holds problems opens with them listed and their
    cells and fields marked, to be fixed here; only a file that cannot be
    read as a case is refused.
    """
    from otm.core.files.workbook import WORKBOOK_SUFFIXES

    problems: list[Problem] = []
    try:
        if path.suffix.lower() in WORKBOOK_SUFFIXES:  # .ods, .xls: "save it as .xlsx"
            from otm.core.files.workbook import read_workbook_for_editing

            record, notes, problems = while_painting(
                window, f"Reading “{path.name}”…", lambda: read_workbook_for_editing(path))
        else:
            record, notes, problems = read_document_for_editing(path)
    except CaseError as exc:
        show_error(window, f"“{path.name}” cannot be opened", exc)
        return False
    except OSError as exc:
        show_error(window, f"“{path.name}” cannot be opened", exc)
        return False
    window.load(record.case, path if path.suffix.lower() == ".otm" else None, problems,
                record.kept_run, record.scene)
    add_recent(path)
    if path.suffix.lower() == ".xlsx":
        notes = [*notes, *warning_notes(window)]
    if notes:
        show_notes(window, "Opened with notes", notes)
    return True


def warning_notes(window: MainWindow) -> list[str]:
    """The plausibility warnings of the case just read, as import notes (solved
    here if the document's solve of it runs on the worker thread)."""
    document = window.document
    result = document.result
    if document.problems:
        return []
    if result is None or (result.case is not document.case
                          and result.case != document.case):
        result = solve(document.case)
    return [f"Warning: {w}" for w in check(result)]


def dropped_path(mime: QMimeData) -> Path | None:
    """The first local file among dropped ``mime`` data that OTM opens, if any."""
    for url in mime.urls():
        if url.isLocalFile():
            path = Path(url.toLocalFile())
            if path.suffix.lower() in OPENABLE:
                return path
    return None


# Recent files --------------------------------------------------------------------
def recent_files() -> list[Path]:
    """The files opened or saved last, newest first."""
    value = QSettings().value("recent/files", [])
    names = [value] if isinstance(value, str) else value if isinstance(value, list) else []
    return [Path(n) for n in names if isinstance(n, str)]


def add_recent(path: Path) -> None:
    """Put ``path`` first in the recent files."""
    name = str(path.resolve())
    names = [name] + [str(p) for p in recent_files() if str(p) != name]
    QSettings().setValue("recent/files", names[:RECENT_MAX])


def fill_recent_menu(window: MainWindow) -> None:
    """File › Open Recent: one numbered entry a file, or "(none)"."""
    menu = window.recent_menu
    menu.clear()
    files = recent_files()
    if not files:
        menu.addAction("(none)").setEnabled(False)
        return
    for i, path in enumerate(files):
        action = menu.addAction(f"&{i + 1} {path.name}")
        action.setToolTip(str(path))
        action.setStatusTip(str(path))
        action.triggered.connect(lambda _=False, p=path: _open_recent(window, p))


def _open_recent(window: MainWindow, path: Path) -> None:
    if confirm_discard(window):
        window.open_path(path)


# Excel ---------------------------------------------------------------------------
def import_excel(window: MainWindow) -> None:
    """Ask for a workbook and import it."""
    start = str(window.document.path.parent) if window.document.path else ""
    name, _ = QFileDialog.getOpenFileName(window, "Import Excel", start, EXCEL_FILTER)
    if name:
        window.import_path(Path(name))


def import_path(window: MainWindow, path: Path) -> bool:
    """Import a workbook: OTM's own opens as a case; a sheet laid out like
    Table 1 fills the current case's templates (one undoable step)."""
    from otm.core.files.workbook import import_templates, read_workbook

    document = window.document
    try:
        case, notes = while_painting(window, f"Reading “{path.name}”…",
                                     lambda: read_workbook(path))
    except CaseError as whole:
        try:
            after, notes = import_templates(path, document.case)
        except CaseError as sheet:
            # A workbook of OTM's own names its bad cells in ``whole``; any
            # other sheet in ``sheet``.
            own = any(p.where.startswith("Case!") for p in whole.problems)
            show_error(window, f"“{path.name}” cannot be imported", whole if own else sheet)
            return False
        # New templates: no text typed into the old ones stays behind.
        document.edit(after, f"Import templates from {path.name}", drafts={})
        show_notes(window, "Templates imported", [
            f"{len(after.templates)} templates from {path.name}", *notes,
            "The vehicle, occupant, slide and point of rest of the case were kept.",
            *warning_notes(window)])
        return True
    if not confirm_discard(window):
        return False
    window.load(case, None)
    add_recent(path)
    notes = [*notes, *warning_notes(window)]
    if notes:
        show_notes(window, "Imported with notes", notes)
    return True


def export_excel(window: MainWindow) -> None:
    """Ask where, then write the case and its results as a workbook."""
    if not can_report(window, "export"):
        return
    path = window.document.path
    start = path.with_suffix(".xlsx") if path else Path.home() / "case.xlsx"
    name, _ = QFileDialog.getSaveFileName(window, "Export Excel", str(start), EXCEL_FILTER)
    if name:
        window.export_path(Path(name).with_suffix(".xlsx"))


def export_path(window: MainWindow, path: Path) -> bool:
    """Write the case and its results as a workbook (atomically)."""
    from otm.core.files.workbook import write_workbook

    case, result = whole_result(window.document)
    try:
        # A kept Monte Carlo run makes a workbook take seconds to write.
        while_painting(window, f"Writing “{path.name}”…",
                       lambda: write_workbook(case, result, path))
    except (OSError, CaseError, ValueError) as exc:
        show_error(window, f"“{path.name}” could not be written; the old file is unchanged",
                   exc)
        return False
    window.statusBar().showMessage(f"Exported {path}", 4000)
    return True


# Save ----------------------------------------------------------------------------
def save(window: MainWindow) -> bool:
    """Save to the current file (asks for one if there is none)."""
    if window.document.path is None:
        return window.save_as()
    return write(window, window.document.path)


def save_as(window: MainWindow) -> bool:
    """Ask for a file (.otm unless named otherwise) and save to it."""
    start = str(window.document.path or Path.home() / "case.otm")
    name, _ = QFileDialog.getSaveFileName(window, "Save case", start, CASE_FILTER)
    if not name:
        return False
    path = Path(name)
    if not path.suffix:
        path = path.with_suffix(".otm")
    return write(window, path)


def write(window: MainWindow, path: Path) -> bool:
    """Save the case (and its kept run and scene) to ``path``; it becomes the
    document's file, its autosave goes and it heads the recent files."""
    try:
        save_document(window.document.record, path)
    except (OSError, CaseError) as exc:
        show_error(window, f"“{path.name}” could not be saved; the old file is unchanged", exc)
        return False
    window.document.set_path(path)
    window.autosaver.discard()
    add_recent(path)
    window.statusBar().showMessage(f"Saved {path}", 4000)
    return True


# Recovery ------------------------------------------------------------------------
def offer_recovery(window: MainWindow) -> bool:
    """If a previous session left an autosave, offer to recover it."""
    recovery = Autosaver.pending(window.autosave_folder)
    if recovery is None:
        return False
    answer = QMessageBox.question(
        window, "Recover unsaved work?",
        f"OTM did not close normally last time. Recover the {recovery.describe()}?",
        QMessageBox.StandardButton.Yes | QMessageBox.StandardButton.No,
        QMessageBox.StandardButton.Yes)
    loaded = Autosaver.load(recovery) if answer == QMessageBox.StandardButton.Yes else None
    if loaded is None:
        window.autosaver.discard()
        return False
    record, _ = loaded
    window.load(record.case, recovery.source, kept_run=record.kept_run, scene=record.scene)
    window.document.undo_stack.resetClean()  # recovered work is not saved yet
    show_title(window)
    return True
