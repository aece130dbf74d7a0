"""File › Scene: the underlay image and the survey points.

*Underlay Image…* loads a PNG, JPEG or TIFF and starts its calibration on the
Scene view (with its world file, .pgw/.jgw/.tfw, when there is one and the user
takes it). *Import Points…* reads a point file or a DXF drawing with the
column order and unit chosen in a dialog that previews the first rows; the
points become a layer of the scene and, if asked, the templates (T0, T1, …,
T1F) and the point of rest (POR) of the case, in one undoable step.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

from PySide6.QtGui import QAction, QImageReader
from PySide6.QtWidgets import (
    QCheckBox,
    QComboBox,
    QDialog,
    QDialogButtonBox,
    QFileDialog,
    QFormLayout,
    QLabel,
    QMenu,
    QMessageBox,
    QTableWidget,
    QTableWidgetItem,
    QVBoxLayout,
    QWidget,
)

from otm.core import CaseError
from otm.core.files.scene_files import file_sha256, read_points, read_world_file, world_file_for
from otm.core.files.survey_points import ORDERS, PointFile, preview
from otm.core.model.scene import PointLayer, Underlay, world_file_map
from otm.core.model.scene_points import Frame, case_from_points, default_frame, sort_points
from otm.core.model.units import FOOT

if TYPE_CHECKING:  # the Scene view is built, and its module imported, when first seen
    from .scene_view import ScenePanel


IMAGE_FILTER = "Images (*.png *.jpg *.jpeg *.tif *.tiff);;All files (*)"
POINTS_FILTER = ("Point files and drawings (*.csv *.txt *.pnt *.xyz *.dxf);;"
                 "DXF drawings (*.dxf);;All files (*)")
UNIT_CHOICES = (("choose…", None), ("feet (ft)", "ft"), ("metres (m)", "m"))
PREVIEW_ROWS = 8
"""How many of a file's first points the import dialog shows."""
ROLL_CHOICES = (("the case's template of the same number", None),
                ("template n at n/4 rolls, left side leading", "left"),
                ("template n at n/4 rolls, right side leading", "right"))


class PointsDialog(QDialog):
    """The column order and unit of a point file, with a preview of its first rows,
    and whether its T and POR points become the case's templates and point of rest."""

    def __init__(self, path: Path, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.path = path
        self.setWindowTitle(f"Import points — {path.name}")
        self.dxf = path.suffix.lower() == ".dxf"
        self.drawing_unit: str | None = None
        """The unit a DXF drawing's $INSUNITS names (None: unset, or not a DXF)."""
        self._drawing_read = False
        self._drawing_failed = False
        self.order = QComboBox()
        for order in ORDERS:
            self.order.addItem(order, order)
        self.order.setEnabled(not self.dxf)
        self.units = QComboBox()
        for label, key in UNIT_CHOICES:
            self.units.addItem(label, key)
        self.make_templates = QCheckBox("Make the templates (T0, T1, …; T1F gives a yaw) and "
                                        "the point of rest (POR) from the points")
        self.make_templates.setChecked(True)
        self.rolls = QComboBox()
        for label, key in ROLL_CHOICES:
            self.rolls.addItem(label, key)
        self.make_templates.toggled.connect(self.rolls.setEnabled)
        self.table = QTableWidget()
        self.table.setMinimumHeight(180)
        self.table.verticalHeader().setDefaultSectionSize(self.fontMetrics().height() + 6)
        self.note = QLabel()
        self.note.setWordWrap(True)
        self.note.setStyleSheet("color: #a00000;")
        form = QFormLayout()
        form.addRow("Columns", self.order)
        form.addRow("Units", self.units)
        layout = QVBoxLayout(self)
        layout.addLayout(form)
        layout.addWidget(QLabel("The first rows as the columns read them:" if not self.dxf else
                                "The drawing's first points (POINT, INSERT and TEXT), in "
                                "drawing units; a unit chosen here wins over its $INSUNITS:"))
        layout.addWidget(self.table, 1)
        layout.addWidget(self.make_templates)
        rolls = QFormLayout()
        rolls.addRow("Roll numbers", self.rolls)
        layout.addLayout(rolls)
        layout.addWidget(self.note)
        self.buttons = QDialogButtonBox(QDialogButtonBox.StandardButton.Ok
                                        | QDialogButtonBox.StandardButton.Cancel)
        self.buttons.accepted.connect(self.accept)
        self.buttons.rejected.connect(self.reject)
        layout.addWidget(self.buttons)
        self.order.currentIndexChanged.connect(self._fill_preview)
        self.units.currentIndexChanged.connect(self._check)
        self._fill_preview()
        self.resize(620, 420)

    def chosen(self) -> tuple[str | None, str | None]:
        """(column order, unit) as chosen (the unit None until one is)."""
        return (None if self.dxf else self.order.currentData()), self.units.currentData()

    def _fill_preview(self) -> None:
        order = self.order.currentData()
        self.table.clear()
        if self.dxf:
            self._fill_drawing_preview()
            self._check()
            return
        try:
            rows = preview(self.path, order)
        except (OSError, CaseError) as exc:
            self.note.setText(str(exc))
            rows = []
        names = {"P": "P (number)", "N": "N (northing)", "E": "E (easting)", "Z": "Z",
                 "D": "D (description)", "X": "X", "Y": "Y"}
        self.table.setColumnCount(len(order))
        self.table.setHorizontalHeaderLabels([names[c] for c in order])
        self.table.setRowCount(len(rows))
        for r, fields in enumerate(rows):
            for c, text in enumerate(fields[:len(order)]):
                self.table.setItem(r, c, QTableWidgetItem(text))
        self.table.resizeColumnsToContents()
        self._check()

    def _fill_drawing_preview(self) -> None:
        """The drawing's first points and its own unit, read once."""
        if self._drawing_read:
            return
        self._drawing_read = True
        # ezdxf is imported on the first drawing opened, not at the program's start.
        from otm.core.files.dxf_points import drawing_preview

        try:
            self.drawing_unit, found = drawing_preview(self.path)
            points = found.points[:PREVIEW_ROWS]
        except (OSError, CaseError) as exc:
            self._drawing_failed = True
            self.note.setText(str(exc))
            points = ()
        headers = ("entity", "D (description)", "E (x)", "N (y)", "heading (deg)")
        self.table.setColumnCount(len(headers))
        self.table.setHorizontalHeaderLabels(headers)
        self.table.setRowCount(len(points))
        for r, point in enumerate(points):
            heading = "" if point.heading is None else f"{math.degrees(point.heading):.1f}"
            texts = (point.where, point.description, f"{point.east:.3f}",
                     f"{point.north:.3f}", heading)
            for c, text in enumerate(texts):
                self.table.setItem(r, c, QTableWidgetItem(text))
        self.table.resizeColumnsToContents()
        if self.drawing_unit is not None:
            self.units.setItemText(0, f"the drawing's: {self.drawing_unit} ($INSUNITS)")

    def _check(self) -> None:
        unit_known = self.units.currentData() is not None or (
            self.dxf and self.drawing_unit is not None)
        ok = unit_known and not self._drawing_failed
        self.buttons.button(QDialogButtonBox.StandardButton.Ok).setEnabled(ok)
        if self._drawing_failed:
            return  # the note says why the drawing cannot be read
        if not unit_known:
            self.note.setText("Choose the drawing's unit: its $INSUNITS is not set." if self.dxf
                              else "Choose the file's unit: a point file does not say it.")
        elif not self.note.text().startswith("otm") and "unit" in self.note.text():
            self.note.setText("")


class SceneMenu(QMenu):
    """File › Scene, acting on a :class:`ScenePanel`."""

    def __init__(self, panel: ScenePanel | Callable[[], ScenePanel],
                 parent: QWidget | None = None) -> None:
        super().__init__("Sc&ene", parent)
        self._panel = panel
        self.last_error: QMessageBox | None = None
        self.underlay_action = self._add("&Underlay Image…", self.choose_underlay)
        self.calibrate_action = self._add("&Calibrate Underlay", self.calibrate)
        self.remove_underlay_action = self._add("&Remove Underlay", self.remove_underlay)
        self.addSeparator()
        self.points_action = self._add("Import &Points…", self.choose_points)
        self.remove_points_action = self._add("Remove Points", self.remove_points)
        self.aboutToShow.connect(self._update)

    @property
    def panel(self) -> ScenePanel:
        """The Scene view the menu acts on (``panel``, or what it returns)."""
        return self._panel() if callable(self._panel) else self._panel

    def _add(self, text: str, slot: object) -> QAction:
        action = self.addAction(text)
        action.triggered.connect(slot)
        return action

    def _update(self) -> None:
        scene = self.panel.document.scene
        self.calibrate_action.setEnabled(scene.underlay is not None)
        self.remove_underlay_action.setEnabled(scene.underlay is not None)
        self.remove_points_action.setEnabled(bool(scene.layers))

    def _error(self, headline: str, exc: Exception) -> None:
        box = QMessageBox(QMessageBox.Icon.Warning, "OTM", headline, parent=self.panel)
        box.setInformativeText(exc.describe() if isinstance(exc, CaseError) else str(exc))
        box.open()
        self.last_error = box

    # The underlay ---------------------------------------------------------------
    def choose_underlay(self) -> None:
        name, _ = QFileDialog.getOpenFileName(self.panel, "Underlay image", "", IMAGE_FILTER)
        if name:
            self.load_underlay(Path(name))

    def load_underlay(self, path: Path, world_unit: str | None = None) -> bool:
        """Load the image at ``path`` and start its calibration; with a world file
        beside it and ``world_unit`` ("ft" or "m", asked when None) from its scale."""
        reader = QImageReader(str(path))
        if not reader.canRead():
            self._error(f"“{path.name}” cannot be read as an image",
                        ValueError(reader.errorString()))
            return False
        try:
            digest = file_sha256(path)
        except OSError as exc:
            self._error(f"“{path.name}” cannot be read", exc)
            return False
        underlay = Underlay(str(path.resolve()), digest)
        world = world_file_for(path)
        to_plan = None
        if world is not None:
            unit = world_unit or self._ask_world_unit(world)
            if unit is not None:
                try:
                    values = read_world_file(world)
                except (OSError, CaseError) as exc:
                    self._error(f"The world file “{world.name}” cannot be read; calibrate "
                                "by clicks", exc)
                else:
                    size = FOOT if unit == "ft" else 1.0
                    to_plan = world_file_map(values, size)
                    underlay = dataclasses.replace(underlay, world_file=str(world),
                                                   world_unit=size)
        self.panel.show_scene_tab()
        self.panel.tools.start_calibration(underlay, to_plan)
        return True

    def _ask_world_unit(self, world: Path) -> str | None:
        box = QMessageBox(QMessageBox.Icon.Question, "World file",
                          f"“{world.name}” gives the image's scale. In what unit are its "
                          "coordinates?", parent=self.panel)
        feet = box.addButton("Feet", QMessageBox.ButtonRole.AcceptRole)
        metres = box.addButton("Metres", QMessageBox.ButtonRole.AcceptRole)
        box.addButton("Calibrate by Clicks", QMessageBox.ButtonRole.RejectRole)
        box.exec()
        return "ft" if box.clickedButton() is feet else "m" \
            if box.clickedButton() is metres else None

    def calibrate(self) -> None:
        """Calibrate the underlay again (by clicks)."""
        underlay = self.panel.document.scene.underlay
        if underlay is not None:
            self.panel.show_scene_tab()
            self.panel.tools.start_calibration(underlay)

    def remove_underlay(self) -> None:
        document = self.panel.document
        if document.scene.underlay is not None:
            document.set_scene(dataclasses.replace(document.scene, underlay=None),
                               "Remove the underlay image")

    # Points ----------------------------------------------------------------------
    def choose_points(self) -> None:
        name, _ = QFileDialog.getOpenFileName(self.panel, "Import points", "", POINTS_FILTER)
        if not name:
            return
        dialog = PointsDialog(Path(name), self.panel)
        if dialog.exec() == QDialog.DialogCode.Accepted:
            order, units = dialog.chosen()
            self.import_points(Path(name), order, units, dialog.make_templates.isChecked(),
                               dialog.rolls.currentData())

    def import_points(self, path: Path, order: str | None, units: str | None,
                      make_templates: bool, quarter_rolls: str | None = None) -> bool:
        """Read the points and add them as a layer (and, with ``make_templates``,
        make the case's templates and point of rest of them): one undoable step."""
        document = self.panel.document
        try:
            read = read_points(path, order, units)
            frame = self._frame(read)
            made = case_from_points(
                list(read.points), document.case, frame=frame, source=str(path),
                quarter_rolls="left" if quarter_rolls == "left" else
                "right" if quarter_rolls == "right" else None) if make_templates else None
        except (OSError, CaseError) as exc:
            self._error(f"The points of “{path.name}” cannot be imported", exc)
            return False
        try:
            digest = file_sha256(path)
        except OSError:
            digest = ""
        layer = PointLayer(str(path.resolve()), order, units, frame, read.points, digest)
        scene = dataclasses.replace(document.scene, layers=(*document.scene.layers, layer))
        stack = document.undo_stack
        stack.beginMacro(f"Import points from {path.name}")
        document.set_scene(scene, f"Import points from {path.name}")
        if made is not None:
            document.edit(made.case, f"Templates from {path.name}", drafts={})
        stack.endMacro()
        self.panel.show_scene_tab()
        self.panel.view.autoRange()
        notes = [f"{len(read.points)} points from {path.name}", *read.notes]
        if made is not None:
            notes += [f"took {t}" for t in made.took] + [f"skipped {s}" for s in made.skipped]
        self.panel.last_notes = notes
        return True

    def _frame(self, read: PointFile) -> Frame:
        """The case frame in the survey: the one the scene's points already have,
        else from T0 towards T1, else the survey's own axes."""
        layers = self.panel.document.scene.layers
        if layers:
            return layers[0].frame
        named = sort_points(list(read.points))[0]
        if 0 in named and 1 in named and named[0].cg is not None and named[1].cg is not None:
            return default_frame(named)
        return Frame(0.0, 0.0, 0.0)

    def remove_points(self) -> None:
        document = self.panel.document
        if document.scene.layers:
            document.set_scene(dataclasses.replace(document.scene, layers=()),
                               "Remove the survey points")
