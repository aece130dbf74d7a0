"""What the point-of-rest plots (Figs 5–6) show over the result's curves:
each solution's window, the Monte Carlo clusters' bands, and the
longitudinal-only baseline.

The bands are vertical regions over the whole height of a plot, kept and
reused from one drawing to the next (an edit moves them; it makes none).
"""

from __future__ import annotations

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import QObject, QSignalBlocker
from PySide6.QtGui import QAction
from PySide6.QtWidgets import QCheckBox, QHBoxLayout, QSizePolicy

from otm.core import Result
from otm.core.analysis.longitudinal_baseline import baseline_candidates
from otm.core.analysis.run_result import UncertaintyResult
from otm.core.model.units import UnitSystem

from .labels import ElidedLabel
from .legend import Legend
from .plot_items import Band, Markers
from .plot_look import BLUE

BAND_PLOTS = ("longitudinal", "lateral")
"""The plots that show the Monte Carlo clusters' bands."""

BAND_RGB = (0, 114, 178)
"""The clusters' bands: translucent blue, more opaque the more probable the cluster."""

UNCERTAINTY_LABEL = "MC 5–95 %"
"""The legend entry of the clusters' bands."""

WINDOW_BRUSH = (230, 159, 0, 45)
"""The solutions' windows on Figs 5–6: the solution stars' orange, translucent."""

BASELINE_GREY = "#6E6E6E"
BASELINE_BAND_BRUSH = (120, 120, 120, 38)
BASELINE_LABEL = "longitudinal-only"
"""The legend entry of the longitudinal-only baseline (Funk and Luepke's kind of model)."""


def baseline_summary(result: Result) -> str:
    """'longitudinal-only: 14 candidates in 7 bands; with lateral matching: 2 solutions'."""
    return baseline_candidates(result).summary


def _region(brush: tuple[int, int, int, int], z: float) -> Band:
    """A fixed vertical band over the whole height of a plot."""
    region = Band(pg.mkBrush(*brush))
    region.setZValue(z)
    return region


def _keep_count(bands: list[Band], count: int, item: pg.PlotItem,
                brush: tuple[int, int, int, int], z: float) -> None:
    """Take bands off ``item`` or add new ones until there are ``count``."""
    while len(bands) > count:
        item.removeItem(bands.pop())
    while len(bands) < count:
        band = _region(brush, z)
        item.addItem(band, ignoreBounds=True)
        bands.append(band)


class RestOverlays(QObject):
    """The bands and the baseline on the plots ``plots["longitudinal"]`` and
    ``plots["lateral"]``, listed in ``legends``.

    ``window_bands[plot]``: one orange band per solution, its window of roll
    numbers (:meth:`draw_windows`). :meth:`show_uncertainty` draws a Monte Carlo
    result's clusters as bands (``uncertainty_bands[plot]``, one per cluster,
    with ``uncertainty_labels``); ``uncertainty_result`` is the one shown.
    :meth:`set_baseline_visible` (the ``baseline_toggle`` check box of
    :meth:`header`'s row, or the checkable ``baseline_action`` for a menu)
    overlays on the longitudinal plot what a longitudinal-only model reports:
    ``baseline_markers`` (grey triangles at the POR line, one per longitudinal
    candidate), ``baseline_bands`` (light grey, one per longitudinal band) and
    ``baseline_label`` (the one-line comparison).
    """

    def __init__(self, plots: dict[str, pg.PlotWidget], legends: dict[str, Legend],
                 parent: QObject | None = None) -> None:
        super().__init__(parent)
        self._plots = plots
        self._legends = legends
        self._result: Result | None = None
        self._system: UnitSystem | None = None
        self.window_bands: dict[str, list[Band]] = {
            name: [] for name in BAND_PLOTS}
        self.uncertainty_bands: dict[str, list[Band]] = {
            name: [] for name in BAND_PLOTS}
        self.uncertainty_labels: dict[str, list[pg.TextItem]] = {name: [] for name in BAND_PLOTS}
        self.uncertainty_result: UncertaintyResult | None = None
        # What the legends show for the bands (a sample, never drawn in a plot).
        self.uncertainty_legend_samples = {
            name: pg.BarGraphItem(x=[0.0], height=[1.0], width=1.0,
                                  brush=pg.mkBrush(*BAND_RGB, 80), pen=pg.mkPen(None))
            for name in BAND_PLOTS}
        self.baseline_bands: list[Band] = []
        self._baseline_visible = False
        for name in BAND_PLOTS:
            plots[name].getPlotItem().vb.sigRangeChanged.connect(
                lambda *_: self._place_uncertainty_labels())
        self._build_baseline()

    def _build_baseline(self) -> None:
        self.baseline_action = QAction("Longitudinal-only baseline", self)
        self.baseline_action.setCheckable(True)
        self.baseline_action.setStatusTip(
            "Show on the longitudinal plot what a longitudinal-only model (no yaw, no "
            "lateral match; Funk and Luepke's kind) would report")
        self.baseline_action.toggled.connect(self.set_baseline_visible)
        self.baseline_toggle = QCheckBox("Longitudinal-only baseline")
        self.baseline_toggle.setToolTip(self.baseline_action.statusTip())
        self.baseline_toggle.toggled.connect(self.set_baseline_visible)
        self.baseline_toggle.setSizePolicy(QSizePolicy.Policy.Fixed, QSizePolicy.Policy.Fixed)
        self.baseline_label = ElidedLabel()
        self.baseline_label.setStyleSheet(f"QLabel {{ color: {BASELINE_GREY}; }}")
        self.baseline_label.hide()
        item = self._plots["longitudinal"].getPlotItem()
        self.baseline_markers = Markers(
            symbol="t", size=11, pen=pg.mkPen(BASELINE_GREY, width=1.0),
            brush=pg.mkBrush(170, 170, 170, 230), name=BASELINE_LABEL, antialias=True)
        self.baseline_markers.setZValue(15)  # over the candidates' circles, under the stars
        self.baseline_markers.setVisible(False)
        item.addItem(self.baseline_markers, ignoreBounds=True)
        self._legends["longitudinal"].removeItem(self.baseline_markers)  # listed while shown

    def header(self) -> QHBoxLayout:
        """One slim row over the plots: the baseline toggle and what it says."""
        row = QHBoxLayout()
        row.setContentsMargins(4, 0, 4, 0)
        row.setSpacing(10)
        row.addWidget(self.baseline_toggle)
        row.addWidget(self.baseline_label, 1)
        return row

    # The solutions' windows --------------------------------------------------
    def draw_windows(self, result: Result) -> None:
        """Shade each solution's window (its roll numbers from and to) on Figs 5–6."""
        self._result = result
        spans = [tuple(sorted((abs(s.window_start_roll_number), abs(s.window_end_roll_number))))
                 for s in result.solutions]
        for name in BAND_PLOTS:
            bands = self.window_bands[name]
            _keep_count(bands, len(spans), self._plots[name].getPlotItem(), WINDOW_BRUSH, -18.0)
            for band, region in zip(bands, spans, strict=True):
                if tuple(band.getRegion()) != region:
                    band.setRegion(region)

    # The Monte Carlo bands -----------------------------------------------------
    def show_uncertainty(self, result: UncertaintyResult | None,
                         out_of_date: bool = False) -> None:
        """Draw each cluster's 5–95 % range of |roll number| as a translucent
        band on the longitudinal and lateral plots, with its probability over
        it; None removes them. ``out_of_date`` says so in the legends' entry."""
        self.uncertainty_result = result
        clusters = result.clusters if result is not None else ()
        for name in BAND_PLOTS:
            item = self._plots[name].getPlotItem()
            bands, labels = self.uncertainty_bands[name], self.uncertainty_labels[name]
            while len(bands) > len(clusters):
                item.removeItem(bands.pop())
                item.removeItem(labels.pop())
            while len(bands) < len(clusters):
                band = _region((*BAND_RGB, 40), -15.0)
                item.addItem(band, ignoreBounds=True)
                bands.append(band)
                label = pg.TextItem(color=BLUE, anchor=(0.5, 0.0), fill=(255, 255, 255, 170))
                label.setZValue(25)
                item.addItem(label, ignoreBounds=True)
                labels.append(label)
            for band, label, cluster in zip(bands, labels, clusters, strict=True):
                p = cluster.percentiles["roll_number"]
                low, high = sorted((abs(p.p05), abs(p.p95)))
                band.setRegion((low, high))
                band.setBrush(pg.mkBrush(*BAND_RGB, int(25 + 70 * cluster.probability)))
                percent = 100.0 * cluster.probability
                label.setText(f"{percent:.0f}%" if percent >= 1.0 else "<1%")
                label.setToolTip(f"{percent:.1f} % of draws eject between {low:.3f} and "
                                 f"{high:.3f} rolls (5–95 %)")
        self._place_uncertainty_labels()
        text = UNCERTAINTY_LABEL + (" (out of date)" if out_of_date else "")
        for name in BAND_PLOTS:
            legend, sample = self._legends[name], self.uncertainty_legend_samples[name]
            entry = legend.getLabel(sample)
            if result is None and entry is not None:
                legend.removeItem(sample)
            elif result is not None and entry is None:
                legend.addItem(sample, text)
            elif entry is not None:
                entry.setText(text)

    def _place_uncertainty_labels(self) -> None:
        """Keep the clusters' labels at the top of their plots (staggered in
        two rows so neighbours do not overlap)."""
        for name in BAND_PLOTS:
            labels = self.uncertainty_labels[name]
            if not labels:
                continue
            (_, _), (y0, y1) = self._plots[name].getPlotItem().vb.viewRange()
            order = np.argsort([band.getRegion()[0] for band in self.uncertainty_bands[name]])
            for rank, i in enumerate(order):
                band = self.uncertainty_bands[name][int(i)]
                low, high = band.getRegion()
                labels[int(i)].setPos(0.5 * (low + high), y1 - (0.09 if rank % 2 else 0.0)
                                      * (y1 - y0))

    # The longitudinal-only baseline ----------------------------------------------
    @property
    def baseline_visible(self) -> bool:
        """Whether the longitudinal-only baseline is shown."""
        return self._baseline_visible

    def set_baseline_visible(self, visible: bool) -> None:
        """Show or hide the longitudinal-only baseline on the longitudinal plot."""
        visible = bool(visible)
        for control in (self.baseline_toggle, self.baseline_action):
            if control.isChecked() != visible:
                with QSignalBlocker(control):
                    control.setChecked(visible)
        if visible == self._baseline_visible:
            return
        self._baseline_visible = visible
        legend = self._legends["longitudinal"]
        if visible:
            legend.addItem(self.baseline_markers, BASELINE_LABEL)
        else:
            legend.removeItem(self.baseline_markers)
        self.baseline_markers.setVisible(visible)
        self.baseline_label.setVisible(visible)
        for band in self.baseline_bands:
            band.setVisible(visible)
        self._draw_baseline()

    def draw_baseline(self, result: Result, system: UnitSystem) -> None:
        """Keep ``result`` (its lengths shown in ``system``) for the baseline, and
        draw it while it is shown."""
        self._result, self._system = result, system
        self._draw_baseline()

    def _draw_baseline(self) -> None:
        """Put the result's longitudinal candidates and bands into the
        baseline's items (only while it is shown; bands are reused)."""
        result, system = self._result, self._system
        if not self._baseline_visible or result is None or system is None:
            return
        bands = result.longitudinal_bands
        _keep_count(self.baseline_bands, len(bands), self._plots["longitudinal"].getPlotItem(),
                    BASELINE_BAND_BRUSH, -20.0)
        for band, b in zip(self.baseline_bands, bands, strict=True):
            band.setRegion(sorted((abs(b.start_roll_number), abs(b.end_roll_number))))
            band.setVisible(True)
        por = result.case.rest.x / system.factor("length")
        candidates = result.longitudinal_candidates
        self.baseline_markers.setData([abs(c.roll_number) for c in candidates],
                                      [por] * len(candidates))
        self.baseline_label.set_full_text(baseline_summary(result))
