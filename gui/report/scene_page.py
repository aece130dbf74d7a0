"""The report's scene page, for a case kept with a scene diagram: the underlay
image (in greys) where its calibration puts it, every template's outline
numbered like Table 1, the model's path, the trip point, the vehicle at rest
and the occupant's point of rest; then where the underlay and the survey
points came from."""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from PySide6.QtGui import QImage, QPainter, QTransform

from otm.core.files.tables import format_number
from otm.core.model.scene import Scene, Underlay
from otm.core.model.scene_edit import template_positions

from .blocks import Anchor, Block, PageBreak, Paragraph, heading
from .canvas import THIN_GREY, Canvas, Ink
from .chart_data import Series
from .charts import Chart
from .table import Col, Table

if TYPE_CHECKING:
    from .document import Report

UNDERLAY_OPACITY_MAX = 0.55
"""The most an underlay's opacity on paper (the drawing over it stays legible)."""


class UnderlayChart(Chart):
    """A top view with an image under its plot area, drawn at the image's
    placement (pixels to the case frame in display units)."""

    def __init__(self, *args: object, image: QImage | None = None,
                 transform: QTransform | None = None, opacity: float = 0.5,
                 **kwargs: object) -> None:
        super().__init__(*args, **kwargs)  # type: ignore[arg-type]
        self.image = image
        self.transform = transform
        self.opacity = opacity

    def draw(self, canvas: Canvas, x: float, y: float, width: float) -> None:
        if self.image is not None and self.transform is not None:
            layout = self.layout(width)
            plot = layout.plot
            sx = plot.width() / (layout.x1 - layout.x0)
            sy = plot.height() / (layout.y1 - layout.y0)
            # data → page: (x - x0)·sx + left, (y1 - y)·sy + top
            to_page = QTransform(sx, 0.0, 0.0, -sy, x + plot.left() - layout.x0 * sx,
                                 y + plot.top() + layout.y1 * sy)
            painter = canvas.painter
            painter.save()
            painter.setClipRect(plot.translated(x, y))
            painter.setRenderHint(QPainter.RenderHint.SmoothPixmapTransform, True)
            painter.setTransform(self.transform * to_page, True)
            painter.setOpacity(self.opacity)
            painter.drawImage(0, 0, self.image)
            painter.restore()
        super().draw(canvas, x, y, width)


def _image(underlay: Underlay | None) -> tuple[QImage | None, QTransform | None, str]:
    """The underlay in greys, its pixels-to-metres transform, and what is noted."""
    if underlay is None:
        return None, None, ""
    if underlay.placement is None:
        return None, None, "The underlay image is not calibrated; it is not drawn."
    image = QImage(underlay.path)
    if image.isNull():
        return None, None, f"The underlay image {Path(underlay.path).name} is missing; " \
            "it is not drawn."
    a, b, c, d, e, f = underlay.placement
    return (image.convertToFormat(QImage.Format.Format_Grayscale8),
            QTransform(a, d, b, e, c, f), "")


def scene_chart(report: Report, scene: Scene) -> Chart:
    """The scene diagram from above at one scale on both axes."""
    case, result = report.case, report.result
    k = 1.0 / report.system.factor("length")
    length = report.unit("length")
    v = case.vehicle
    local = np.array([[0.5, 0.5], [-0.5, 0.5], [-0.5, -0.5], [0.5, -0.5], [0.5, 0.5],
                      [np.nan, np.nan], [0.0, 0.0], [0.5, 0.0], [np.nan, np.nan]]) \
        * [v.length, v.width]
    xs, ys, cx, cy = [], [], [], []
    positions = template_positions(case)
    for (px, py), tp in zip(positions, case.templates[:-1], strict=False):
        c, s = math.cos(tp.yaw), math.sin(tp.yaw)
        xs.append(k * (px + c * local[:, 0] - s * local[:, 1]))
        ys.append(k * (py + s * local[:, 0] + c * local[:, 1]))
    for px, py in positions:
        cx.append(k * px)
        cy.append(k * py)
    last = case.templates[-1]
    lx, ly = positions[-1]
    c, s = math.cos(last.yaw), math.sin(last.yaw)
    ring = np.linspace(0.0, 2.0 * np.pi, 97)
    tol = case.rest.tolerance
    series = [
        Series(result.curves.vehicle_x * k, result.curves.vehicle_y * k, "vehicle path (model)",
               THIN_GREY),
        Series(np.concatenate(xs) if xs else np.zeros(0),
               np.concatenate(ys) if ys else np.zeros(0), "templates", Ink(0.8)),
        Series(k * (lx + c * local[:, 0] - s * local[:, 1]),
               k * (ly + s * local[:, 0] + c * local[:, 1]), "vehicle at rest (last template)",
               Ink(0.8, (2.5, 1.5), grey=60)),
        Series(np.array(cx), np.array(cy), None, marker="dot", size=2.2, fill=0,
               edge=Ink(0.3), texts=[str(i) for i in range(len(cx))], legend=False),
        Series(np.array(cx[:1]), np.array(cy[:1]), "trip point", marker="circle", fill=None,
               size=6.0),
        Series((case.rest.x + tol * np.cos(ring)) * k, (case.rest.y + tol * np.sin(ring)) * k,
               "tolerance circle", Ink(0.9, (0.01, 1.8), round=True)),
        Series(np.array([case.rest.x * k]), np.array([case.rest.y * k]),
               "occupant's point of rest", marker="plus", size=8.0, edge=Ink(1.1)),
    ]
    points = [p for layer in scene.layers for p in layer.case_points()]
    if points:
        series.append(Series(np.array([p[0] * k for p in points]),
                             np.array([p[1] * k for p in points]), "survey points",
                             marker="cross", size=3.0, edge=Ink(0.5, grey=90)))
    image, transform, _ = _image(scene.underlay)
    if transform is not None:
        transform = transform * QTransform.fromScale(k, k)
    opacity = min(scene.underlay.opacity, UNDERLAY_OPACITY_MAX) if scene.underlay else 0.0
    return UnderlayChart(f"The scene from above ({length})", f"x, along the road ({length})",
                         f"y, to the left ({length})", series, equal=True, height=430.0,
                         min_height=160.0, after=8.0, image=image, transform=transform,
                         opacity=opacity)


def _sources(report: Report, scene: Scene) -> Table:
    rows: list[list[str]] = []
    u = scene.underlay
    length = report.unit("length")
    k = 1.0 / report.system.factor("length")
    if u is not None:
        rows.append(["underlay image", Path(u.path).name])
        rows.append(["its SHA-256", u.sha256 or "—"])
        if u.world_file:
            rows.append(["scale", f"world file {Path(u.world_file).name}"])
        elif u.scale_points and u.scale_distance:
            (u1, v1), (u2, v2) = u.scale_points
            rows.append(["scale", f"{format_number(u.scale_distance * k, 2)} {length} between "
                         f"pixels ({u1:.0f}, {v1:.0f}) and ({u2:.0f}, {v2:.0f})"])
        if u.axis_points:
            (ou, ov), (au, av) = u.axis_points
            rows.append(["frame", f"origin at pixel ({ou:.0f}, {ov:.0f}), x axis towards "
                         f"({au:.0f}, {av:.0f})"])
    for layer in scene.layers:
        how = f"columns {layer.order}" if layer.order else "DXF drawing"
        unit = f", {layer.units}" if layer.units else ""
        rows.append(["survey points", f"{Path(layer.path).name} ({how}{unit}; "
                     f"{len(layer.points)} points)"])
    return Table((Col(align="left"), Col(align="left", wrap=True)), rows,
                 caption="Where the scene came from", keep=True)


def scene_section(report: Report, scene: Scene | None) -> list[Block]:
    """The scene page (nothing for a case without a scene diagram)."""
    if scene is None or scene.empty:
        return []
    out: list[Block] = [PageBreak(), Anchor("scene"),
                        heading("The scene diagram", before=0.0)]
    note = _image(scene.underlay)[2]
    out.append(Paragraph("The templates as the case gives them, drawn as the vehicle's "
                         "outline with a line to the front, over the scene's underlay and "
                         "survey points; the scene is not an input of the model."
                         + (f" {note}" if note else "")))
    out.append(scene_chart(report, scene))
    out.append(_sources(report, scene))
    return out
