"""The overrun in the trajectory view and the printed report: the vehicle's
outline at the moment it reaches the occupant, and the moment named."""

from __future__ import annotations

import subprocess

import numpy as np
import pytest

import otm.gui.trajectory as trajectory
from otm.core import save_case
from otm.core.analysis.overrun import Overrun
from otm.core.model.units import FOOT
from otm.gui.report import write_pdf
from otm.gui.trajectory import TrajectoryPanel
from tests.gui.test_trajectory import data

HIT = Overrun(t=4.5, x=90.0, y=-10.0, vehicle_x=88.0, vehicle_y=-10.5, vehicle_yaw=-2.5,
              vehicle_speed=6.0, after_landing=0.3, sliding=True)


@pytest.fixture
def panel(qtbot, document, selection):
    widget = TrajectoryPanel(document, selection)
    qtbot.addWidget(widget)
    widget.resize(900, 520)
    widget.show()
    qtbot.waitExposed(widget)
    return widget


def test_the_top_view_draws_the_vehicle_at_the_overrun(qtbot, document, selection,
                                                       monkeypatch):
    monkeypatch.setattr(trajectory, "overrun_at",
                        lambda result, e: HIT if e is result.solutions[1] else None)
    widget = TrajectoryPanel(document, selection)
    qtbot.addWidget(widget)
    widget.show()
    selection.select_solution(0, document.result.solutions[0].t)
    assert data(widget.outline_items["overrun"])[0].size == 0
    assert widget.title.text() == "Solution 1 at 1.95 rolls"
    selection.select_solution(1, document.result.solutions[1].t)
    x, y = data(widget.outline_items["overrun"])
    finite = np.isfinite(x)
    centre = (x[finite][:4].mean(), y[finite][:4].mean())  # the outline's four corners
    assert centre == pytest.approx((88.0 / FOOT, -10.5 / FOOT), abs=1e-6)
    assert data(widget.contact_item)[0] == pytest.approx([90.0 / FOOT])
    assert widget.title.text() == ("Solution 2 at 3.65 rolls · the vehicle overruns the "
                                   "occupant at t = 4.500 s")


def test_the_paper_case_draws_no_overrun(panel, selection, document):
    for i, s in enumerate(document.result.solutions):
        selection.select_solution(i, s.t)
        assert data(panel.outline_items["overrun"])[0].size == 0


def test_the_report_names_each_solutions_overrun(tmp_path, example_case):
    path = tmp_path / "case.pdf"
    save_case(example_case, tmp_path / "case.otm")
    write_pdf(example_case, path)
    text = subprocess.run(["pdftotext", "-layout", str(path), "-"], capture_output=True,
                          text=True, check=True).stdout
    assert text.count("none: the vehicle does not pass over the occupant") == 2
    header = next(line for line in text.splitlines() if "v_z,land" in line and "window" in line)
    assert "overrun" in header.split()
