"""The main window: menus, docks and the open document.

Layout: the four linked plots in the centre, the Scene view in a tab beside
them; the template table, the case
parameters and the uncertainty as tabbed docks on the left, the trajectory
views under them; the solutions table under the plots, as tall as its rows.
Dock and window geometry are remembered between sessions (QSettings).
"""

from __future__ import annotations

from pathlib import Path

from PySide6.QtCore import QByteArray, QMimeData, QSettings, Qt, QTimer
from PySide6.QtGui import (
    QAction,
    QActionGroup,
    QCloseEvent,
    QDragEnterEvent,
    QDropEvent,
    QKeySequence,
)
from PySide6.QtWidgets import (
    QApplication,
    QDialog,
    QDialogButtonBox,
    QDockWidget,
    QFileDialog,
    QMainWindow,
    QMenu,
    QMessageBox,
    QTabWidget,
    QTextBrowser,
    QVBoxLayout,
    QWidget,
)

from otm.core import Case, CaseError, Problem, Result, save_document, solve, validate
from otm.core.analysis.plausibility import check
from otm.core.analysis.run_result import UncertaintyResult
from otm.core.files.casefile import read_document_for_editing, read_example
from otm.core.files.tables import format_number
from otm.core.files.text import known_speed_note
from otm.core.files.version import program_version
from otm.core.model.edit import new_case
from otm.core.model.scene import Scene
from otm.core.model.units import Quantity, unit_system
from otm.resources import resource

from .autosave import Autosaver, default_folder
from .busy import while_painting
from .document import Document
from .labels import SteadyLabel
from .lazy_panel import LazyPanel
from .occupant_bar import OccupantBar
from .paper import PAPERS, paper_for_units
from .parameters import ParametersPanel
from .plausibility import WARNING_COLOR, warnings_of
from .plots import PlotsPanel
from .scene_dialogs import SceneMenu
from .scene_view import ScenePanel
from .selection import Selection
from .solutions_table import SolutionsTable
from .template_editor import TemplateEditor
from .trajectory import TrajectoryPanel
from .uncertainty_panel import UncertaintyPanel

CASE_FILTER = "OTM cases (*.otm);;All files (*)"
OPEN_FILTER = "Cases and workbooks (*.otm *.xlsx);;OTM cases (*.otm);;Excel workbooks (*.xlsx)"
EXCEL_FILTER = "Excel workbooks (*.xlsx)"
OPENABLE = (".otm", ".xlsx", ".ods", ".xls")  # the last two: to say "save it as .xlsx"
RECENT_MAX = 8
SMALL_SCREEN = (1500, 900)
"""A screen narrower or lower than this [px] gets the window maximised at first start."""
MIN_WINDOW = (1280, 700)
"""The least first-start window [px] the layout is made for."""
PAPER = ("C. B. Hovey, M. L. Kaplan, R. L. Piziali: Occupant Trajectory Model using "
         "Case-Specific Accident Reconstruction Data for Vehicle Position, Roll, and Yaw")


class MainWindow(QMainWindow):
    """One window, one document."""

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
        self.templates_dock = self._dock("Templates", self.templates,
                                         Qt.DockWidgetArea.LeftDockWidgetArea)
        self.trajectory_dock = self._dock("Trajectory", self.trajectory,
                                          Qt.DockWidgetArea.LeftDockWidgetArea)
        self.parameters_dock = self._dock("Case", self._parameters,
                                          Qt.DockWidgetArea.LeftDockWidgetArea)
        self.uncertainty_dock = self._dock("Uncertainty", self._uncertainty,
                                           Qt.DockWidgetArea.LeftDockWidgetArea)
        self.tabifyDockWidget(self.templates_dock, self.parameters_dock)
        self.tabifyDockWidget(self.parameters_dock, self.uncertainty_dock)
        self.templates_dock.raise_()
        self.solutions_dock = self._dock("Solutions", self.solutions,
                                         Qt.DockWidgetArea.BottomDockWidgetArea)
        # The left column runs the window's full height; Table 2 sits under the plots.
        self.setCorner(Qt.Corner.BottomLeftCorner, Qt.DockWidgetArea.LeftDockWidgetArea)
        # A column added to Table 1 (the μ column, x, y input's Δs): the left column
        # widens to show it, once the table has refit its columns.
        self.templates.model.modelReset.connect(
            lambda: QTimer.singleShot(0, self._widen_templates_dock))

        self.status = SteadyLabel()
        self.statusBar().addWidget(self.status, 1)
        self._build_menus()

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
        self._restore_layout()

    # Layout ------------------------------------------------------------------
    def _dock(self, title: str, widget: QWidget, area: Qt.DockWidgetArea) -> QDockWidget:
        dock = QDockWidget(title, self)
        dock.setObjectName(f"{title}Dock")
        dock.setWidget(widget)
        if isinstance(widget, LazyPanel):
            widget.build_when_seen(dock)
        dock.setFeatures(QDockWidget.DockWidgetFeature.DockWidgetMovable
                         | QDockWidget.DockWidgetFeature.DockWidgetFloatable
                         | QDockWidget.DockWidgetFeature.DockWidgetClosable)
        self.addDockWidget(area, dock)
        return dock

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

    def _restore_layout(self) -> None:
        settings = QSettings()
        geometry = settings.value("window/geometry")
        state = settings.value("window/state")
        if isinstance(geometry, QByteArray) and self.restoreGeometry(geometry) \
                and isinstance(state, QByteArray) and self.restoreState(state):
            return
        self.resize_for_screen()

    def resize_for_screen(self) -> None:
        """A first layout that fits the screen: nine tenths of it, at least
        MIN_WINDOW and at most 1920×1200; on a screen smaller than SMALL_SCREEN
        (a 1366×768 laptop) but not than MIN_WINDOW, the whole screen,
        maximised, since nine tenths of it would leave Table 2 and Figs 5–6 too
        little room."""
        screen = self.screen().availableGeometry() if self.screen() else None
        if screen is None:
            self.fit_to(1360, 740)
            return
        small = screen.width() < SMALL_SCREEN[0] or screen.height() < SMALL_SCREEN[1]
        if small and screen.width() >= MIN_WINDOW[0] and screen.height() >= MIN_WINDOW[1]:
            self.fit_to(screen.width(), screen.height())
            self.move(screen.topLeft())
            self.setWindowState(self.windowState() | Qt.WindowState.WindowMaximized)
            return
        self.fit_to(min(1920, max(MIN_WINDOW[0], int(screen.width() * 0.9))),
                    min(1200, max(MIN_WINDOW[1], int(screen.height() * 0.9))))

    def fit_to(self, width: int, height: int) -> None:
        """Resize to ``width``×``height`` [px] and share the room out: the
        left column as wide as Table 1's columns need (a third of a wide
        window), the template table tall enough for its rows and Σ, the
        trajectory under it; Table 2 as tall as its rows; the plots the rest."""
        self.resize(width, height)
        left = min(max(575, int(width * 0.33), self.templates.content_width()), 760)
        self.resizeDocks([self.templates_dock], [left], Qt.Orientation.Horizontal)
        column = height - self.menuBar().sizeHint().height() - self.statusBar().sizeHint().height()
        templates = min(self.templates.content_height() + 48,  # dock title and tabs
                        int(column * 0.68))
        self.resizeDocks([self.templates_dock, self.trajectory_dock],
                         [templates, column - templates], Qt.Orientation.Vertical)
        table = min(self.solutions.content_height() + 24, int(height * 0.3))
        self.resizeDocks([self.solutions_dock], [table], Qt.Orientation.Vertical)

    def _widen_templates_dock(self) -> None:
        """As wide as every column of Table 1 needs, up to 45 % of the window;
        never narrower than the user made it."""
        need = min(self.templates.content_width(), int(self.width() * 0.45))
        if self.templates_dock.isVisible() and need > self.templates_dock.width():
            self.resizeDocks([self.templates_dock], [need], Qt.Orientation.Horizontal)

    def _save_layout(self) -> None:
        settings = QSettings()
        settings.setValue("window/geometry", self.saveGeometry())
        settings.setValue("window/state", self.saveState())

    # Menus -------------------------------------------------------------------
    def _action(self, text: str, slot: object,
                shortcut: QKeySequence | QKeySequence.StandardKey | str | None = None,
                tip: str = "") -> QAction:
        action = QAction(text, self)
        if shortcut is not None:
            action.setShortcut(QKeySequence(shortcut))
        if tip:
            action.setStatusTip(tip)
        action.triggered.connect(slot)
        return action

    def _build_menus(self) -> None:
        bar = self.menuBar()
        file = bar.addMenu("&File")
        self.new_action = self._action("&New", self.new_file, QKeySequence.StandardKey.New)
        self.open_action = self._action("&Open…", self.open_file, QKeySequence.StandardKey.Open)
        self.example_action = self._action("Open &Example", self.open_example,
                                           tip="The paper's four-roll case")
        self.example_two_action = self._action(
            "Open Example with &Two Occupants", lambda: self.open_example("two-occupants"),
            tip="The paper's rollover with two ejected occupants, 3L and 2L")
        self.save_action = self._action("&Save", self.save, QKeySequence.StandardKey.Save)
        self.save_as_action = self._action("Save &As…", self.save_as,
                                           QKeySequence.StandardKey.SaveAs)
        self.import_action = self._action("&Import Excel…", self.import_excel,
                                          tip="A case, or templates laid out like Table 1")
        self.export_action = self._action("&Export Excel…", self.export_excel,
                                          tip="Case, templates, solutions and POR curves")
        self.preview_action = self._action("Print Pre&view…", self.print_preview)
        self.print_action = self._action("&Print…", self.print_report,
                                         QKeySequence.StandardKey.Print)
        self.pdf_action = self._action("Export P&DF…", self.export_pdf)
        self.paper_menu = QMenu("Report &Paper", self)
        self.paper_actions = QActionGroup(self)
        for key, label in (("units", "By the Case's &Units (Letter for US, A4 for SI)"),
                           ("letter", "US &Letter"), ("a4", "&A4")):
            action = self.paper_menu.addAction(label)
            action.setCheckable(True)
            action.setData(key)
            self.paper_actions.addAction(action)
            action.triggered.connect(lambda _=False, k=key: self.set_paper(k))
        self.quit_action = self._action("&Quit", self.close, QKeySequence.StandardKey.Quit)
        self.scene_menu = SceneMenu(lambda: self.scene, self)
        self.recent_menu = QMenu("Open &Recent", self)
        self.recent_menu.aboutToShow.connect(self._fill_recent_menu)
        for a in (self.new_action, self.open_action, self.recent_menu, self.example_action,
                  self.example_two_action, None,
                  self.save_action, self.save_as_action, None, self.import_action,
                  self.export_action, self.scene_menu, None, self.preview_action, self.print_action,
                  self.pdf_action, self.paper_menu, None, self.quit_action):
            if a is None:
                file.addSeparator()
            elif isinstance(a, QMenu):
                file.addMenu(a)
            else:
                file.addAction(a)

        edit = bar.addMenu("&Edit")
        stack = self.document.undo_stack
        self.undo_action = stack.createUndoAction(self, "&Undo")
        self.undo_action.setShortcut(QKeySequence.StandardKey.Undo)
        self.redo_action = stack.createRedoAction(self, "&Redo")
        self.redo_action.setShortcuts([QKeySequence("Ctrl+Y"), QKeySequence("Ctrl+Shift+Z")])
        edit.addAction(self.undo_action)
        edit.addAction(self.redo_action)
        edit.addSeparator()
        for action in self.templates.edit_actions():
            edit.addAction(action)

        view = bar.addMenu("&View")
        for dock in (self.templates_dock, self.parameters_dock, self.uncertainty_dock,
                     self.solutions_dock, self.trajectory_dock):
            view.addAction(dock.toggleViewAction())
        view.addSeparator()
        view.addAction(self.plots.overlays.baseline_action)

        help_menu = bar.addMenu("&Help")
        help_menu.addAction(self._action("How the &Model Works", self.show_model_help,
                                         QKeySequence.StandardKey.HelpContents))
        help_menu.addAction(self._action("&About OTM", self.show_about))

    def _on_case_changed_for_uncertainty(self, case: Case) -> None:
        """The case's kept Monte Carlo run as bands on the plots; after an
        edit of the inputs they stay, marked out of date."""
        run = self.document.kept_run
        shown = (run, self.document.run_out_of_date)
        if shown != self._bands_shown:
            self._bands_shown = shown
            self.plots.overlays.show_uncertainty(run, out_of_date=shown[1])

    # Document state ------------------------------------------------------------
    def _update_title(self, *_: object) -> None:
        case = self.document.case
        name = self.document.path.name if self.document.path else "unsaved"
        self.setWindowTitle(f"{case.title or 'Untitled'} — {name}[*] — OTM")
        self.setWindowModified(self.document.modified)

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

    def _status_style(self, sheet: str) -> None:
        # Setting even the same sheet again re-polishes the label and lays the
        # whole window out again, which repaints every view.
        if self.status.styleSheet() != sheet:
            self.status.setStyleSheet(sheet)

    def _show_status(self) -> None:
        problems = self.document.problems
        result = self.document.result
        if problems:
            first = problems[0]
            more = f" (and {len(problems) - 1} more)" if len(problems) > 1 else ""
            # In the problem list's words ("template 3, Δs", not "ds").
            text = self.templates.model.problem_text(first)
            self.status.setText(f"⚠ {text}{more} — the plots show the last good result.")
            self._status_style("color: #a00000;")
            return
        warnings = warnings_of(self.document)
        if warnings:
            more = f" (and {len(warnings) - 1} more)" if len(warnings) > 1 else ""
            text = self.templates.model.problem_text(warnings[0])
            self.status.setText(f"⚠ {text}{more} — a warning: the case is solved as "
                                "it is; check the value.")
            self._status_style(f"color: {WARNING_COLOR};")
            return
        self._status_style("")
        if not self.document.checked:
            self.status.setText("Solving the case…")
            return
        if result is None:
            self.status.setText("")
            return
        v, units = result.vehicle, unit_system(result.case.units)
        length = units.label("length")

        def show(value: float, quantity: Quantity, decimals: int = 1) -> str:
            return format_number(units.from_si(value, quantity), decimals)

        self.status.setText(
            f"Trip speed {show(v.trip_speed, 'road_speed')} {units.label('road_speed')}"
            f"{known_speed_note(result)} · "
            f"roll time {v.roll_time:.2f} s over {show(v.roll_distance, 'length')} {length} · "
            f"κ = {v.roll_rate_scale:.4f} · the model's path ends at "
            f"({show(v.path_end_x, 'length')}, {show(v.path_end_y, 'length')}) {length}, "
            f"the last template is at ({show(v.rest_x, 'length')}, "
            f"{show(v.rest_y, 'length')}) {length}")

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
        dialog = QDialog(self)
        dialog.setWindowTitle("How the model works")
        layout = QVBoxLayout(dialog)
        text = QTextBrowser()
        text.setHtml(resource("help/model.html").read_text(encoding="utf-8"))
        text.setOpenExternalLinks(False)
        layout.addWidget(text)
        buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Close)
        buttons.rejected.connect(dialog.reject)
        layout.addWidget(buttons)
        dialog.resize(720, 640)
        dialog.open()
        self._help = dialog

    def show_about(self) -> None:
        QMessageBox.about(
            self, "About OTM",
            f"<h3>OTM — Occupant Trajectory Model</h3><p>Version {program_version()}</p>"
            "<p>When, how fast and how far an occupant was ejected in a vehicle rollover.</p>"
            f"<p>The model: {PAPER}. Piziali and Associates, Inc.</p>")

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
        self._save_layout()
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
