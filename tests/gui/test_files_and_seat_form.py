"""Files from the window: a spreadsheet OTM cannot read (.ods, .xls) opened or
dropped gets the message to save it as .xlsx, and the open case stays; a seat
typed on the Case panel is saved in the form it was typed in."""

from __future__ import annotations

import zipfile

import pytest
from PySide6.QtCore import QSettings

from otm.gui.file_commands import OPENABLE
from otm.gui.main_window import MainWindow


@pytest.fixture(autouse=True)
def _fresh_settings(tmp_path):
    QSettings.setDefaultFormat(QSettings.Format.IniFormat)
    QSettings.setPath(QSettings.Format.IniFormat, QSettings.Scope.UserScope, str(tmp_path))


def test_ods_and_xls_are_told_to_be_saved_as_xlsx(qtbot, tmp_path):
    window = MainWindow(autosave_folder=tmp_path / "autosave")
    qtbot.addWidget(window)
    ods = tmp_path / "scene.ods"
    with zipfile.ZipFile(ods, "w") as archive:
        archive.writestr("mimetype", "application/vnd.oasis.opendocument.spreadsheet")
    xls = tmp_path / "scene.xls"
    xls.write_bytes(b"\xd0\xcf\x11\xe0\xa1\xb1\x1a\xe1" + bytes(1024))
    before = window.document.case
    for path, suffix in ((ods, ".ods"), (xls, ".xls")):
        assert suffix in OPENABLE  # a dropped file is opened, and so refused with the message
        assert not window.open_path(path)
        assert window.document.case is before
        text = window.last_error.informativeText()
        assert f"({suffix})" in text
        assert "save it as an Excel workbook (.xlsx)" in text
        assert "UTF-8" not in text


def test_a_seat_typed_as_offsets_is_saved_as_offsets_and_as_polar_as_polar(qtbot, tmp_path,
                                                                          document):
    import json

    from openpyxl import load_workbook

    from otm.core import save_case
    from otm.gui.parameters import ParametersPanel

    panel = ParametersPanel(document)
    qtbot.addWidget(panel)
    panel.set_seat_form("offsets")
    panel.fields["occupant.lateral"].setValue(3.1)
    path = tmp_path / "typed.otm"
    save_case(document.case, path)
    seat = json.loads(path.read_text(encoding="utf-8"))["occupant"]
    assert (seat["lateral"], seat["height"]) == (3.1, 2.5)  # as typed, not ρ/φ of 16 digits
    assert "rho" not in seat
    book_path = tmp_path / "typed.xlsx"
    save_case(document.case, book_path)
    ws = load_workbook(book_path)["Case"]
    values = {ws.cell(r, 4).value: ws.cell(r, 2).value for r in range(7, ws.max_row + 1)}
    assert (values["occupant.lateral"], values["occupant.height"]) == (3.1, 2.5)
    panel.set_seat_form("polar")
    panel.fields["occupant.phi"].setValue(40.0)
    save_case(document.case, path)
    seat = json.loads(path.read_text(encoding="utf-8"))["occupant"]
    assert seat["phi"] == 40.0
    assert "lateral" not in seat
