"""The main window's menu bar: File, Edit, View and Help.

Every command is one of the window's own methods; :class:`WindowMenus` only
makes the actions (texts, shortcuts, status tips) and lays the menus out.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

from PySide6.QtGui import QAction, QActionGroup, QKeySequence
from PySide6.QtWidgets import QMenu

from .file_commands import fill_recent_menu
from .scene_dialogs import SceneMenu

if TYPE_CHECKING:
    from .main_window import MainWindow

Shortcut = QKeySequence | QKeySequence.StandardKey | str

PAPER_CHOICES = (("units", "By the Case's &Units (Letter for US, A4 for SI)"),
                 ("letter", "US &Letter"), ("a4", "&A4"))
"""File › Report Paper: each choice's key (:meth:`MainWindow.set_paper`) and text."""


class WindowMenus:
    """The window's menus and the actions in them (``new_action``, …,
    ``recent_menu``, ``paper_actions``: the Report Paper choices, each with its
    key as data)."""

    def __init__(self, window: MainWindow) -> None:
        self._window = window
        self._file_menu(window)
        self._edit_menu(window)
        self._view_menu(window)
        self._help_menu(window)

    def _action(self, text: str, slot: Callable[[], object],
                shortcut: Shortcut | None = None, tip: str = "") -> QAction:
        action = QAction(text, self._window)
        if shortcut is not None:
            action.setShortcut(QKeySequence(shortcut))
        if tip:
            action.setStatusTip(tip)
        action.triggered.connect(slot)
        return action

    def _file_menu(self, window: MainWindow) -> None:
        file = window.menuBar().addMenu("&File")
        self.new_action = self._action("&New", window.new_file, QKeySequence.StandardKey.New)
        self.open_action = self._action("&Open…", window.open_file,
                                        QKeySequence.StandardKey.Open)
        self.example_action = self._action("Open &Example", window.open_example,
                                           tip="The paper's four-roll case")
        self.example_two_action = self._action(
            "Open Example with &Two Occupants", lambda: window.open_example("two-occupants"),
            tip="The paper's rollover with two ejected occupants, 3L and 2L")
        self.save_action = self._action("&Save", window.save, QKeySequence.StandardKey.Save)
        self.save_as_action = self._action("Save &As…", window.save_as,
                                           QKeySequence.StandardKey.SaveAs)
        self.import_action = self._action("&Import Excel…", window.import_excel,
                                          tip="A case, or templates laid out like Table 1")
        self.export_action = self._action("&Export Excel…", window.export_excel,
                                          tip="Case, templates, solutions and POR curves")
        self.preview_action = self._action("Print Pre&view…", window.print_preview)
        self.print_action = self._action("&Print…", window.print_report,
                                         QKeySequence.StandardKey.Print)
        self.pdf_action = self._action("Export P&DF…", window.export_pdf)
        self.paper_menu = QMenu("Report &Paper", window)
        self.paper_actions = QActionGroup(window)
        for key, label in PAPER_CHOICES:
            action = self.paper_menu.addAction(label)
            action.setCheckable(True)
            action.setData(key)
            self.paper_actions.addAction(action)
            action.triggered.connect(lambda _=False, k=key: window.set_paper(k))
        self.quit_action = self._action("&Quit", window.close, QKeySequence.StandardKey.Quit)
        self.scene_menu = SceneMenu(lambda: window.scene, window)
        self.recent_menu = QMenu("Open &Recent", window)
        self.recent_menu.aboutToShow.connect(lambda: fill_recent_menu(window))
        for a in (self.new_action, self.open_action, self.recent_menu, self.example_action,
                  self.example_two_action, None,
                  self.save_action, self.save_as_action, None, self.import_action,
                  self.export_action, self.scene_menu, None, self.preview_action,
                  self.print_action, self.pdf_action, self.paper_menu, None, self.quit_action):
            if a is None:
                file.addSeparator()
            elif isinstance(a, QMenu):
                file.addMenu(a)
            else:
                file.addAction(a)

    def _edit_menu(self, window: MainWindow) -> None:
        edit = window.menuBar().addMenu("&Edit")
        stack = window.document.undo_stack
        self.undo_action = stack.createUndoAction(window, "&Undo")
        self.undo_action.setShortcut(QKeySequence.StandardKey.Undo)
        self.redo_action = stack.createRedoAction(window, "&Redo")
        self.redo_action.setShortcuts([QKeySequence("Ctrl+Y"), QKeySequence("Ctrl+Shift+Z")])
        edit.addAction(self.undo_action)
        edit.addAction(self.redo_action)
        edit.addSeparator()
        for action in window.templates.edit_actions():
            edit.addAction(action)

    @staticmethod
    def _view_menu(window: MainWindow) -> None:
        view = window.menuBar().addMenu("&View")
        for dock in (window.templates_dock, window.parameters_dock, window.uncertainty_dock,
                     window.solutions_dock, window.trajectory_dock):
            view.addAction(dock.toggleViewAction())
        view.addSeparator()
        view.addAction(window.plots.overlays.baseline_action)

    def _help_menu(self, window: MainWindow) -> None:
        help_menu = window.menuBar().addMenu("&Help")
        help_menu.addAction(self._action("How the &Model Works", window.show_model_help,
                                         QKeySequence.StandardKey.HelpContents))
        help_menu.addAction(self._action("&About OTM", window.show_about))
