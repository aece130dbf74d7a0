"""The main window: one window, one document.

Layout: the four linked plots in the centre, the Scene view in a tab beside
them; the template table, the case parameters and the uncertainty as tabbed
docks on the left, the trajectory views under them; the solutions table under
the plots, as tall as its rows. :class:`MainWindow` builds the panels and
links them to the document; the rest is done by the modules it calls:
window_layout.py the docks, their sizes and the remembered geometry;
window_menus.py the menus; window_status.py the title and the status bar;
help_dialogs.py the Help menu's dialogs.
"""

from __future__ import annotations

from pathlib import Path

from PySide6.QtCore import QMimeData, QSettings, Qt, QTimer
from PySide6.QtGui import QCloseEvent, QDragEnterEvent, QDropEvent
from PySide6.QtWidgets import (
    QApplication,
    QDialog,
    QFileDialog,
    QMainWindow,
    QMessageBox,
    QTabWidget,
    QVBoxLayout,
    QWidget,
)

from otm.core import Case, CaseError, Problem, Result, save_document, solve, validate
from otm.core.analysis.plausibility import check
from otm.core.analysis.run_result import UncertaintyResult
from otm.core.files.casefile import read_document_for_editing, read_example
from otm.core.model.edit import new_case
from otm.core.model.scene import Scene

from . import help_dialogs, window_layout
from .autosave import Autosaver, default_folder
from .busy import while_painting
from .document import Document
from .labels import SteadyLabel
from .lazy_panel import LazyPanel
from .occupant_bar import OccupantBar
from .paper import PAPERS, paper_for_units
from .parameters import ParametersPanel
from .plots import PlotsPanel
from .scene_view import ScenePanel
from .selection import Selection
from .solutions_table import SolutionsTable
from .template_editor import TemplateEditor
from .trajectory import TrajectoryPanel
from .uncertainty_panel import UncertaintyPanel
from .window_layout import add_dock
from .window_menus import WindowMenus
from .window_status import show_status, show_title

CASE_FILTER = "OTM cases (*.otm);;All files (*)"
OPEN_FILTER = "Cases and workbooks (*.otm *.xlsx);;OTM cases (*.otm);;Excel workbooks (*.xlsx)"
EXCEL_FILTER = "Excel workbooks (*.xlsx)"
OPENABLE = (".otm", ".xlsx", ".ods", ".xls")  # the last two: to say "save it as .xlsx"
RECENT_MAX = 8
LEFT = Qt.DockWidgetArea.LeftDockWidgetArea


class MainWindow(QMainWindow):
    """One window, one document.

    ``menus`` (:class:`~otm.gui.window_menus.WindowMenus`) holds the menus'
    actions; the window keeps those that panels and scripts reach for
    (``undo_action``, ``redo_action``, ``example_two_action``, ``scene_menu``,
    ``recent_menu``, ``paper_actions``). ``last_error`` and ``last_info``: the
    message box shown last of each kind.
    """

    def __init__(self, case: Case | None = None, path: Path | None = None,
                 autosave_folder: Path | None = None) -> None:
        super().__init__()
        self.setObjectName("MainWindow")
        self.last_error: QMessageBox | None = None
        self.last_info: QMessageBox | None = None
        self.document = Document(case if case is not None else read_example()[0], path, self)
        self.selection = Selection(self)

        self.plots = PlotsPanel(self.document, self.selection)
        self.templates = TemplateEditor(self.document)
        self.solutions = SolutionsTable(self.document, self.selection)
        self.trajectory = TrajectoryPanel(self.document, self.selection)
        # Out of sight at start-up: built when first shown or asked for.
        self._parameters = LazyPanel(lambda: ParametersPanel(self.document))
        self._uncertainty = LazyPanel(lambda: UncertaintyPanel(self.document, self.selection))
        self._scene = LazyPanel(lambda: ScenePanel(self.document), on_built=self._link_scene)
        self.centre = QTabWidget()
        self.centre.setObjectName("centreTabs")
        self.centre.setDocumentMode(True)
        self.centre.addTab(self.plots, "Plots")
        self.centre.addTab(self._scene, "Scene")
        self.occupants = OccupantBar(self.document)
        self.centre.setCornerWidget(self.occupants, Qt.Corner.TopRightCorner)
        centre = QWidget()
        column = QVBoxLayout(centre)
        column.setContentsMargins(0, 0, 0, 0)
        column.setSpacing(0)
        column.addWidget(self.occupants.summary)
        column.addWidget(self.centre, 1)
        self.setCentralWidget(centre)
        selection = self.templates.view.selectionModel()
        selection.selectionChanged.connect(self._show_selected_in_scene)
        selection.currentChanged.connect(self._show_selected_in_scene)
        self.setDockOptions(QMainWindow.DockOption.AnimatedDocks
                            | QMainWindow.DockOption.AllowTabbedDocks)
        self.templates_dock = add_dock(self, "Templates", self.templates, LEFT)
        self.trajectory_dock = add_dock(self, "Trajectory", self.trajectory, LEFT)
        self.parameters_dock = add_dock(self, "Case", self._parameters, LEFT)
        self.uncertainty_dock = add_dock(self, "Uncertainty", self._uncertainty, LEFT)
        self.tabifyDockWidget(self.templates_dock, self.parameters_dock)
        self.tabifyDockWidget(self.parameters_dock, self.uncertainty_dock)
        self.templates_dock.raise_()
        self.solutions_dock = add_dock(self, "Solutions", self.solutions,
                                       Qt.DockWidgetArea.BottomDockWidgetArea)
        # The left column runs the window's full height; Table 2 sits under the plots.
        self.setCorner(Qt.Corner.BottomLeftCorner, LEFT)
        # A column added to Table 1 (the μ column, x, y input's Δs): the left column
        # widens to show it, once the table has refit its columns.
        self.templates.model.modelReset.connect(
            lambda: QTimer.singleShot(0, self._widen_templates_dock))

        self.status = SteadyLabel()
        self.statusBar().addWidget(self.status, 1)
        self.menus = WindowMenus(self)
        self.undo_action, self.redo_action = self.menus.undo_action, self.menus.redo_action
        self.example_two_action = self.menus.example_two_action
        self.scene_menu, self.recent_menu = self.menus.scene_menu, self.menus.recent_menu
        self.paper_actions = self.menus.paper_actions

        self._bands_shown: tuple[object, bool] = (None, False)
        self.document.case_changed.connect(self._on_case_changed_for_uncertainty)
        self._on_case_changed_for_uncertainty(self.document.case)
        self._select_on_result = False
        self.document.occupant_changed.connect(self._on_occupant_changed)
        self.document.result_changed.connect(self._on_result_changed)
        self.document.problems_changed.connect(self._on_problems_changed)
        self.document.path_changed.connect(self._update_title)
        self.document.case_changed.connect(self._update_title)
        self.document.undo_stack.cleanChanged.connect(self._update_title)
        self._update_title()
        self._on_problems_changed(self.document.problems)
        if self.document.result is not None:
            self._on_result_changed(self.document.result)
        self._select_first_solution_when_solved()
        self.autosave_folder = autosave_folder or default_folder()
        self.autosaver = Autosaver(self.document, self.autosave_folder, parent=self)
        self.setAcceptDrops(True)
        self.set_paper(self._paper_choice())
        window_layout.restore_layout(self)

    # Panels ------------------------------------------------------------------
    @property
    def parameters(self) -> ParametersPanel:
        """The Case dock's panel (built if it was not yet)."""
        return self._parameters.panel()

    @property
    def uncertainty(self) -> UncertaintyPanel:
        """The Uncertainty dock's panel (built if it was not yet)."""
        return self._uncertainty.panel()

    @property
    def scene(self) -> ScenePanel:
        """The Scene tab's view (built if it was not yet)."""
        return self._scene.panel()

    def _link_scene(self, scene: ScenePanel) -> None:
        """The template table and the Scene view select the same templates."""
        view = self.templates.view
        scene.template_clicked.connect(lambda row: view.select_rows([row]))
        scene.wanted.connect(self.show_scene_view)
        self._show_selected_in_scene()

    def show_scene_view(self) -> None:
        """Bring the Scene tab to the front."""
        self.centre.setCurrentWidget(self._scene)

    def _show_selected_in_scene(self, *_: object) -> None:
        scene = self._scene.built()
        if scene is None:
            return  # it shows the selection once it is built
        view = self.templates.view
        rows = view.selected_rows()
        if not rows and view.currentIndex().isValid():
            rows = [view.currentIndex().row()]
        scene.show_rows([r for r in rows if r < self.templates.model.template_count])

    # Size ----------------------------------------------------------------------
    def resize_for_screen(self) -> None:
        """A first layout that fits the screen (see window_layout.py)."""
        window_layout.resize_for_screen(self)

    def fit_to(self, width: int, height: int) -> None:
        """Resize to ``width``×``height`` [px] and share the room out among
        the docks and the plots (see window_layout.py)."""
        window_layout.fit_to(self, width, height)

    def _widen_templates_dock(self) -> None:
        window_layout.widen_templates_dock(self)

    # Document state ------------------------------------------------------------
    def _on_case_changed_for_uncertainty(self, case: Case) -> None:
        """The case's kept Monte Carlo run as bands on the plots; after an
        edit of the inputs they stay, marked out of date."""
        run = self.document.kept_run
        shown = (run, self.document.run_out_of_date)
        if shown != self._bands_shown:
            self._bands_shown = shown
            self.plots.overlays.show_uncertainty(run, out_of_date=shown[1])

    def _update_title(self, *_: object) -> None:
        show_title(self)

    def _on_occupant_changed(self, _index: int) -> None:
        """Another occupant shown: its first solution is selected once it is solved."""
        self.selection.clear()
        self._select_on_result = True

    def _on_result_changed(self, result: Result) -> None:
        n = len(result.solutions)
        if self.selection.solution is not None and self.selection.solution >= n:
            self.selection.clear()
        if self._select_on_result and result.case is self.document.case:
            self._select_on_result = False
            self._select_first_solution()
        self._show_status()

    def _on_problems_changed(self, problems: list) -> None:
        self._show_status()

    def _show_status(self) -> None:
        show_status(self.status, self.document, self.templates.model.problem_text)

    def _select_first_solution_when_solved(self) -> None:
        """Select the first solution of the case just opened now, or when its
        solve (on the worker thread) brings it."""
        result = self.document.result
        if result is not None and result.case is self.document.case:
            self._select_first_solution()
        else:
            self._select_on_result = True

    def _select_first_solution(self) -> None:
        """Select the first solution (its row, star and cursor), as the
        trajectory shows it, when a case is opened and nothing is selected."""
        result = self.document.result
        if result is not None and result.case is self.document.case and result.solutions \
                and self.selection.solution is None:
            self.selection.select_solution(0, result.solutions[0].t)

    def load(self, case: Case, path: Path | None,
             problems: list[Problem] | None = None,
             kept_run: UncertaintyResult | None = None, scene: Scene | None = None) -> None:
        """Show another case (a fresh undo history); ``problems``: a file's own;
        ``kept_run``: the Monte Carlo run its file keeps; ``scene``: its scene diagram."""
        self.selection.clear()
        view = self._scene.built()
        if view is not None:
            view.tools.stop_calibration()
        self.document.replace_case(case, path, problems, kept_run, scene)
        self._select_first_solution_when_solved()

    # Files ---------------------------------------------------------------------
    def _confirm_discard(self) -> bool:
        """True if there are no unsaved changes or the user lets them go (or saved)."""
        if not self.document.modified:
            return True
        answer = QMessageBox.question(
            self, "Unsaved changes",
            f"Save the changes to “{self.document.case.title or 'Untitled'}” first?",
            QMessageBox.StandardButton.Save | QMessageBox.StandardButton.Discard
            | QMessageBox.StandardButton.Cancel, QMessageBox.StandardButton.Save)
        if answer == QMessageBox.StandardButton.Save:
            return self.save()
        return answer == QMessageBox.StandardButton.Discard

    def new_file(self) -> None:
        if self._confirm_discard():
            self.load(new_case(self.document.case.units), None)

    def open_example(self, name: str = "paper") -> None:
        """Open a bundled example (by default the paper's case), unsaved."""
        if self._confirm_discard():
            self.load(read_example(name)[0], None)

    def open_file(self) -> None:
        if not self._confirm_discard():
            return
        start = str(self.document.path.parent) if self.document.path else ""
        name, _ = QFileDialog.getOpenFileName(self, "Open case", start, OPEN_FILTER)
        if name:
            self.open_path(Path(name))

    def open_path(self, path: Path) -> bool:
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
                    self, f"Reading “{path.name}”…", lambda: read_workbook_for_editing(path))
            else:
                record, notes, problems = read_document_for_editing(path)
        except CaseError as exc:
            self._error(f"“{path.name}” cannot be opened", exc)
            return False
        except OSError as exc:
            self._error(f"“{path.name}” cannot be opened", exc)
            return False
        self.load(record.case, path if path.suffix.lower() == ".otm" else None, problems,
                  record.kept_run, record.scene)
        self.add_recent(path)
        if path.suffix.lower() == ".xlsx":
            notes = [*notes, *self._warning_notes()]
        if notes:
            self._inform("Opened with notes", notes)
        return True

    def _warning_notes(self) -> list[str]:
        """The plausibility warnings of the case just read, as import notes (solved
        here if the document's solve of it runs on the worker thread)."""
        document = self.document
        result = document.result
        if document.problems:
            return []
        if result is None or (result.case is not document.case
                              and result.case != document.case):
            result = solve(document.case)
        return [f"Warning: {w}" for w in check(result)]

    def _inform(self, title: str, notes: list[str]) -> None:
        box = QMessageBox(QMessageBox.Icon.Information, title,
                          "\n".join(f"• {n}" for n in notes), parent=self)
        box.open()
        self.last_info = box

    # Recent files ----------------------------------------------------------------
    def recent_files(self) -> list[Path]:
        """The files opened or saved last, newest first."""
        value = QSettings().value("recent/files", [])
        names = [value] if isinstance(value, str) else value if isinstance(value, list) else []
        return [Path(n) for n in names if isinstance(n, str)]

    def add_recent(self, path: Path) -> None:
        """Put ``path`` first in the recent files."""
        name = str(path.resolve())
        names = [name] + [str(p) for p in self.recent_files() if str(p) != name]
        QSettings().setValue("recent/files", names[:RECENT_MAX])

    def _fill_recent_menu(self) -> None:
        self.recent_menu.clear()
        files = self.recent_files()
        if not files:
            self.recent_menu.addAction("(none)").setEnabled(False)
            return
        for i, path in enumerate(files):
            action = self.recent_menu.addAction(f"&{i + 1} {path.name}")
            action.setToolTip(str(path))
            action.setStatusTip(str(path))
            action.triggered.connect(lambda _=False, p=path: self._open_recent(p))

    def _open_recent(self, path: Path) -> None:
        if self._confirm_discard():
            self.open_path(path)

    # Excel -----------------------------------------------------------------------
    def import_excel(self) -> None:
        start = str(self.document.path.parent) if self.document.path else ""
        name, _ = QFileDialog.getOpenFileName(self, "Import Excel", start, EXCEL_FILTER)
        if name:
            self.import_path(Path(name))

    def import_path(self, path: Path) -> bool:
        """Import a workbook: OTM's own opens as a case; a sheet laid out like
        Table 1 fills the current case's templates (one undoable step)."""
        from otm.core.files.workbook import import_templates, read_workbook

        try:
            case, notes = while_painting(self, f"Reading “{path.name}”…",
                                         lambda: read_workbook(path))
        except CaseError as whole:
            try:
                after, notes = import_templates(path, self.document.case)
            except CaseError as sheet:
                # A workbook of OTM's own names its bad cells in ``whole``; any
                # other sheet in ``sheet``.
                own = any(p.where.startswith("Case!") for p in whole.problems)
                self._error(f"“{path.name}” cannot be imported", whole if own else sheet)
                return False
            # New templates: no text typed into the old ones stays behind.
            self.document.edit(after, f"Import templates from {path.name}", drafts={})
            self._inform("Templates imported", [
                f"{len(after.templates)} templates from {path.name}", *notes,
                "The vehicle, occupant, slide and point of rest of the case were kept.",
                *self._warning_notes()])
            return True
        if not self._confirm_discard():
            return False
        self.load(case, None)
        self.add_recent(path)
        notes = [*notes, *self._warning_notes()]
        if notes:
            self._inform("Imported with notes", notes)
        return True

    def export_excel(self) -> None:
        if not self._can_report("export"):
            return
        start = (self.document.path.with_suffix(".xlsx") if self.document.path
                 else Path.home() / "case.xlsx")
        name, _ = QFileDialog.getSaveFileName(self, "Export Excel", str(start), EXCEL_FILTER)
        if name:
            self.export_path(Path(name).with_suffix(".xlsx"))

    def export_path(self, path: Path) -> bool:
        """Write the case and its results as a workbook (atomically)."""
        from otm.core.files.workbook import write_workbook

        case, result = self._whole_result()
        try:
            # A kept Monte Carlo run makes a workbook take seconds to write.
            while_painting(self, f"Writing “{path.name}”…",
                           lambda: write_workbook(case, result, path))
        except (OSError, CaseError, ValueError) as exc:
            self._error(f"“{path.name}” could not be written; the old file is unchanged", exc)
            return False
        self.statusBar().showMessage(f"Exported {path}", 4000)
        return True

    def _whole_result(self) -> tuple[Case, Result]:
        """The whole case (every occupant) and its result, which workbooks and
        reports are made of: the shown result for a case of one occupant."""
        document = self.document
        result = document.result
        assert result is not None
        if not document.whole_case.others:
            return document.case, result
        return document.whole_case, solve(document.whole_case)

    def _can_report(self, what: str) -> bool:
        """A workbook or report needs a solved, current case (every occupant's)."""
        others = validate(self.document.whole_case) if self.document.whole_case.others else []
        if self.document.result is not None and not self.document.stale and not others:
            return True
        box = QMessageBox(QMessageBox.Icon.Warning, "OTM",
                          f"The case has problems; fix them before you {what}.",
                          parent=self)
        box.setInformativeText("\n".join(str(p) for p in
                                         (self.document.problems or others)[:8]))
        box.open()
        self.last_error = box
        return False

    # Report ----------------------------------------------------------------------
    def print_preview(self) -> None:
        """Open the report's print preview once the menu has closed (the
        window repaints first), with the busy cursor while it lays the pages out."""
        if not self._can_report("print"):
            return
        QTimer.singleShot(0, self.open_preview)

    def open_preview(self) -> None:
        """The print preview, opened now: as tall as the window, a page wide."""
        from .report import preview_dialog

        QApplication.setOverrideCursor(Qt.CursorShape.WaitCursor)
        try:
            case, result = self._whole_result()
            dialog = preview_dialog(case, self, paper=self.paper(), result=result,
                                    kept_run=self.document.kept_run,
                                    scene=self.document.scene)
            height = max(600, self.height() - 40)
            dialog.resize(max(760, min(self.width() - 40, int(height * 0.9))), height)
            dialog.open()
        finally:
            QApplication.restoreOverrideCursor()
        self._preview = dialog

    def print_report(self) -> None:
        if not self._can_report("print"):
            return
        from PySide6.QtPrintSupport import QPrintDialog

        from .report import Report, make_printer, print_report

        printer = make_printer(self.paper())
        dialog = QPrintDialog(printer, self)
        if dialog.exec() == QDialog.DialogCode.Accepted:
            case, result = self._whole_result()
            print_report(Report(case, result=result, kept_run=self.document.kept_run,
                                scene=self.document.scene), printer)

    def export_pdf(self) -> None:
        if not self._can_report("export a report"):
            return
        start = (self.document.path.with_suffix(".pdf") if self.document.path
                 else Path.home() / "report.pdf")
        name, _ = QFileDialog.getSaveFileName(self, "Export PDF", str(start),
                                              "PDF documents (*.pdf)")
        if name:
            self.export_pdf_to(Path(name).with_suffix(".pdf"))

    def export_pdf_to(self, path: Path, paper: str | None = None) -> bool:
        """Write the report as a PDF on the chosen paper (Letter or A4)."""
        from .report import write_pdf

        try:
            case, result = self._whole_result()
            write_pdf(case, path, paper=paper or self.paper(), result=result,
                      kept_run=self.document.kept_run, scene=self.document.scene)
        except (OSError, ValueError) as exc:
            self._error(f"“{path.name}” could not be written", exc)
            return False
        self.statusBar().showMessage(f"Wrote {path}", 4000)
        return True

    def paper(self) -> str:
        """The report's paper, "letter" or "a4": the user's choice, else by
        the case's units (Letter for US, A4 for SI)."""
        chosen = QSettings().value("report/paper", "units")
        if isinstance(chosen, str) and chosen in PAPERS:
            return chosen
        return paper_for_units(self.document.case.units)

    def set_paper(self, paper: str) -> None:
        """Remember the report's paper: "letter", "a4", or "units" (by the case's units)."""
        QSettings().setValue("report/paper", paper)
        for action in self.paper_actions.actions():
            action.setChecked(action.data() == paper)

    def _paper_choice(self) -> str:
        chosen = QSettings().value("report/paper", "units")
        return chosen if isinstance(chosen, str) and chosen in PAPERS else "units"

    # Drag and drop -------------------------------------------------------------
    def dragEnterEvent(self, event: QDragEnterEvent) -> None:  # noqa: N802 (Qt's name)
        if self._dropped_path(event.mimeData()) is not None:
            event.acceptProposedAction()
        else:
            event.ignore()

    def dropEvent(self, event: QDropEvent) -> None:  # noqa: N802 (Qt's name)
        path = self._dropped_path(event.mimeData())
        if path is None:
            event.ignore()
            return
        event.acceptProposedAction()
        if self._confirm_discard():
            self.open_path(path)

    @staticmethod
    def _dropped_path(mime: QMimeData) -> Path | None:
        for url in mime.urls():
            if url.isLocalFile():
                path = Path(url.toLocalFile())
                if path.suffix.lower() in OPENABLE:
                    return path
        return None

    def save(self) -> bool:
        """Save to the current file (asks for one if there is none)."""
        if self.document.path is None:
            return self.save_as()
        return self._write(self.document.path)

    def save_as(self) -> bool:
        start = str(self.document.path or Path.home() / "case.otm")
        name, _ = QFileDialog.getSaveFileName(self, "Save case", start, CASE_FILTER)
        if not name:
            return False
        path = Path(name)
        if not path.suffix:
            path = path.with_suffix(".otm")
        return self._write(path)

    def _write(self, path: Path) -> bool:
        try:
            save_document(self.document.record, path)
        except (OSError, CaseError) as exc:
            self._error(f"“{path.name}” could not be saved; the old file is unchanged", exc)
            return False
        self.document.set_path(path)
        self.autosaver.discard()
        self.add_recent(path)
        self.statusBar().showMessage(f"Saved {path}", 4000)
        return True

    def _error(self, headline: str, exc: Exception) -> None:
        detail = exc.describe() if isinstance(exc, CaseError) else str(exc)
        box = QMessageBox(QMessageBox.Icon.Warning, "OTM", headline, parent=self)
        box.setInformativeText(detail)
        box.open()
        self.last_error = box

    # Help ----------------------------------------------------------------------
    def show_model_help(self) -> None:
        self._help = help_dialogs.open_model_help(self)

    def show_about(self) -> None:
        help_dialogs.show_about(self)

    # Closing -------------------------------------------------------------------
    def closeEvent(self, event: QCloseEvent) -> None:  # noqa: N802 (Qt's name)
        if not self._confirm_discard():
            event.ignore()
            return
        uncertainty = self._uncertainty.built()
        if uncertainty is not None:
            uncertainty.cancel()
            uncertainty.wait(5)
        self.document.solver.cancel()
        window_layout.save_layout(self)
        self.autosaver.discard()
        event.accept()


    # Recovery ------------------------------------------------------------------
    def offer_recovery(self) -> bool:
        """If a previous session left an autosave, offer to recover it."""
        recovery = Autosaver.pending(self.autosave_folder)
        if recovery is None:
            return False
        answer = QMessageBox.question(
            self, "Recover unsaved work?",
            f"OTM did not close normally last time. Recover the {recovery.describe()}?",
            QMessageBox.StandardButton.Yes | QMessageBox.StandardButton.No,
            QMessageBox.StandardButton.Yes)
        loaded = Autosaver.load(recovery) if answer == QMessageBox.StandardButton.Yes else None
        if loaded is None:
            self.autosaver.discard()
            return False
        record, _ = loaded
        self.load(record.case, recovery.source, kept_run=record.kept_run, scene=record.scene)
        self.document.undo_stack.resetClean()  # recovered work is not saved yet
        self._update_title()
        return True


def show_soon(window: MainWindow, path: Path | None) -> None:
    """Once the event loop runs (so that messages show over the window): offer
    to recover an autosave, then open ``path``."""
    def start() -> None:
        recovered = window.offer_recovery()
        if path is not None and (not recovered or window._confirm_discard()):
            window.open_path(path)

    QTimer.singleShot(0, start)
