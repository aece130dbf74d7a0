"""The main window: one window, one document.

Layout: the four linked plots in the centre, the Scene view in a tab beside
them; the template table, the case parameters and the uncertainty as tabbed
docks on the left, the trajectory views under them; the solutions table under
the plots, as tall as its rows. :class:`MainWindow` builds the panels and
links them to the document; the rest is done by the modules it calls:
window_layout.py the docks, their sizes and the remembered geometry;
window_menus.py the menus; file_commands.py opening, saving, importing and
exporting, the recent files, dropped files and autosave recovery;
report_commands.py the report (preview, print, PDF, paper); window_status.py
the title and the status bar; window_messages.py the message boxes;
help_dialogs.py the Help menu's dialogs.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from PySide6.QtCore import QMimeData, Qt, QTimer
from PySide6.QtGui import QCloseEvent, QDragEnterEvent, QDropEvent
from PySide6.QtWidgets import QMainWindow, QMessageBox, QTabWidget, QVBoxLayout, QWidget

from otm.core import Case, Problem, Result
from otm.core.analysis.run_result import UncertaintyResult
from otm.core.files.casefile import read_example
from otm.core.model.scene import Scene

from . import file_commands, help_dialogs, report_commands, window_layout
from .autosave import Autosaver, default_folder
from .document import Document
from .labels import SteadyLabel
from .lazy_panel import LazyPanel
from .occupant_bar import OccupantBar
from .plots import PlotsPanel
from .selection import Selection
from .solutions_table import SolutionsTable
from .template_editor import TemplateEditor
from .trajectory import TrajectoryPanel
from .window_layout import add_dock
from .window_menus import WindowMenus
from .window_status import show_status, show_title

if TYPE_CHECKING:  # imported where first built (the functions at the end)
    from .parameters import ParametersPanel
    from .scene_view import ScenePanel
    from .uncertainty_panel import UncertaintyPanel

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
        self._parameters = LazyPanel(lambda: _parameters_panel(self))
        self._uncertainty = LazyPanel(lambda: _uncertainty_panel(self))
        self._scene = LazyPanel(lambda: _scene_panel(self), on_built=self._link_scene)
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
        self.set_paper(report_commands.paper_choice())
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

    # Files (file_commands.py) --------------------------------------------------
    def _confirm_discard(self) -> bool:
        return file_commands.confirm_discard(self)

    def new_file(self) -> None:
        file_commands.new_file(self)

    def open_example(self, name: str = "paper") -> None:
        """Open a bundled example (by default the paper's case), unsaved."""
        file_commands.open_example(self, name)

    def open_file(self) -> None:
        file_commands.open_file(self)

    def open_path(self, path: Path) -> bool:
        """Read ``path`` (.otm or .xlsx) and show it; on failure say why and keep the case."""
        return file_commands.open_path(self, path)

    def recent_files(self) -> list[Path]:
        """The files opened or saved last, newest first."""
        return file_commands.recent_files()

    def add_recent(self, path: Path) -> None:
        """Put ``path`` first in the recent files."""
        file_commands.add_recent(path)

    def _fill_recent_menu(self) -> None:
        file_commands.fill_recent_menu(self)

    def import_excel(self) -> None:
        file_commands.import_excel(self)

    def import_path(self, path: Path) -> bool:
        """Import a workbook: OTM's own opens as a case; a sheet laid out like
        Table 1 fills the current case's templates (one undoable step)."""
        return file_commands.import_path(self, path)

    def export_excel(self) -> None:
        file_commands.export_excel(self)

    def export_path(self, path: Path) -> bool:
        """Write the case and its results as a workbook (atomically)."""
        return file_commands.export_path(self, path)

    def save(self) -> bool:
        """Save to the current file (asks for one if there is none)."""
        return file_commands.save(self)

    def save_as(self) -> bool:
        return file_commands.save_as(self)

    def _write(self, path: Path) -> bool:
        return file_commands.write(self, path)

    def offer_recovery(self) -> bool:
        """If a previous session left an autosave, offer to recover it."""
        return file_commands.offer_recovery(self)

    # Report (report_commands.py) -----------------------------------------------
    def _can_report(self, what: str) -> bool:
        return report_commands.can_report(self, what)

    def print_preview(self) -> None:
        """Open the report's print preview once the menu has closed (the
        window repaints first), with the busy cursor while it lays the pages out."""
        if not self._can_report("print"):
            return
        QTimer.singleShot(0, self.open_preview)

    def open_preview(self) -> None:
        """The print preview, opened now: as tall as the window, a page wide."""
        self._preview = report_commands.open_preview(self)

    def print_report(self) -> None:
        report_commands.print_report(self)

    def export_pdf(self) -> None:
        report_commands.export_pdf(self)

    def export_pdf_to(self, path: Path, paper: str | None = None) -> bool:
        """Write the report as a PDF on the chosen paper (Letter or A4)."""
        return report_commands.export_pdf_to(self, path, paper)

    def paper(self) -> str:
        """The report's paper, "letter" or "a4": the user's choice, else by
        the case's units (Letter for US, A4 for SI)."""
        return report_commands.paper(self.document)

    def set_paper(self, paper: str) -> None:
        """Remember the report's paper: "letter", "a4", or "units" (by the case's units)."""
        report_commands.set_paper(self, paper)

    # Help ----------------------------------------------------------------------
    def show_model_help(self) -> None:
        self._help = help_dialogs.open_model_help(self)

    def show_about(self) -> None:
        help_dialogs.show_about(self)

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
        return file_commands.dropped_path(mime)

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


def show_soon(window: MainWindow, path: Path | None) -> None:
    """Once the event loop runs (so that messages show over the window): offer
    to recover an autosave, then open ``path``."""
    def start() -> None:
        recovered = window.offer_recovery()
        if path is not None and (not recovered or window._confirm_discard()):
            window.open_path(path)

    QTimer.singleShot(0, start)


# The hidden panels' modules are imported when the panel is first shown or asked
# for: at start-up, where none of them is seen, they cost about 40 ms.
def _parameters_panel(window: MainWindow) -> ParametersPanel:
    from .parameters import ParametersPanel

    return ParametersPanel(window.document)


def _uncertainty_panel(window: MainWindow) -> UncertaintyPanel:
    from .uncertainty_panel import UncertaintyPanel

    return UncertaintyPanel(window.document, window.selection)


def _scene_panel(window: MainWindow) -> ScenePanel:
    from .scene_view import ScenePanel

    return ScenePanel(window.document)
