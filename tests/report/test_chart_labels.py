"""The report's chart labels: template and solution numbers never overlap one
another, a marker or a line; a solution's mark label is never under a marker."""

from __future__ import annotations

import numpy as np
import pytest
from PySide6.QtCore import QRectF

from otm.gui.report.canvas import Ink
from otm.gui.report.chart_data import Mark, Series
from otm.gui.report.chart_labels import LABEL, MARK, label_places, mark_places, marker_rects
from otm.gui.report.charts import Chart
from otm.gui.report.styles import fonts


@pytest.fixture(autouse=True)
def _app(qapp):
    return qapp


def _rects(places, style):
    f = fonts()
    return [QRectF(x, baseline - f.ascent(style), f.width(text, style), f.ascent(style))
            for x, baseline, text in places]


def test_crowded_template_numbers_are_thinned_and_kept_off_the_line():
    x = np.linspace(0.0, 300.0, 80)
    y = -0.1 * x
    path = Series(np.linspace(0, 300, 400), -0.1 * np.linspace(0, 300, 400), ink=Ink(0.6))
    points = Series(x, y, marker="dot", size=2.6, texts=[str(i) for i in range(80)])
    chart = Chart("Top view", "x", "y", [path, points], height=80.0, equal=True)
    layout = chart.layout(300.0)
    places = label_places(layout, chart.series)
    rects = _rects(places, LABEL)
    assert 0 < len(places) < 80  # 80 numbers do not fit along 300 pt
    for i, a in enumerate(rects):
        assert not any(a.intersects(b) for b in rects[i + 1:])
    px, py = layout.px(path.x), layout.py(path.y)
    for r in rects:
        inside = (px >= r.left()) & (px <= r.right()) & (py >= r.top()) & (py <= r.bottom())
        assert not inside.any()


def test_a_solution_mark_label_moves_off_a_marker():
    x = np.array([0.0, 1.0, 2.0, 3.0])
    top = Series(x, np.array([0.0, 0.0, 10.0, 0.0]), marker="triangle", size=6.0)
    chart = Chart("Fig 4", "roll", "rate", [top], height=120.0,
                  marks=[Mark(1.97, "1"), Mark(3.0, "2")])
    layout = chart.layout(400.0)
    marks = _rects(mark_places(layout, chart.marks, chart.series), MARK)
    markers = marker_rects(layout, chart.series)
    assert len(marks) == 2
    for r in marks:
        assert not any(r.intersects(m) for m in markers)
