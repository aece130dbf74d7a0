"""Drawing in points: the inks of lines and a canvas over QPainter with the
text and line helpers the blocks and charts use."""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Final

from PySide6.QtCore import QPointF, QRectF, Qt
from PySide6.QtGui import QColor, QPainter, QPen

from .styles import TEXT_SCALE, Align, Style, fonts
from .text import TextLine

COMBINING_DOT: Final = "\u0307"
"""The dot above of θ̇, ψ̇ and χ̇: drawn by the report itself (see :meth:`Canvas.text`)."""


@dataclass(frozen=True)
class Ink:
    """A line: width [pt], dash pattern (on, off, … [pt]), grey (0 black), round caps."""

    width: float = 0.8
    dash: tuple[float, ...] | None = None
    grey: int = 0
    round: bool = False

    def pen(self) -> QPen:
        """The QPen (painter units are points)."""
        pen = QPen(QColor(self.grey, self.grey, self.grey))
        pen.setWidthF(self.width)
        pen.setCapStyle(Qt.PenCapStyle.RoundCap if self.round else Qt.PenCapStyle.FlatCap)
        pen.setJoinStyle(Qt.PenJoinStyle.RoundJoin)
        if self.dash:
            pen.setDashPattern([d / self.width for d in self.dash])
        return pen


SOLID: Final = Ink(1.2)
DASH: Final = Ink(1.1, (4.5, 2.2))
DOT: Final = Ink(1.3, (0.01, 2.3), round=True)
DASH_DOT: Final = Ink(1.0, (5.0, 1.8, 0.01, 1.8), round=True)
THIN_GREY: Final = Ink(0.7, grey=120)
RULE: Final = Ink(0.5)
GRID: Final = Ink(0.35, grey=215)


class Canvas:
    """A QPainter whose units are points, with the text and line helpers the blocks use.

    ``anchors`` maps a section's name to its page number (for the contents).
    """

    def __init__(self, painter: QPainter, anchors: dict[str, int]) -> None:
        self.painter = painter
        self.anchors = anchors
        self.fonts = fonts()

    def text(self, x: float, baseline: float, text: str, style: Style,
             align: Align = "left") -> None:
        """``text`` with its baseline at ``baseline``; ``x`` is its left, right or centre."""
        if not text:
            return
        if align != "left":
            w = self.fonts.width(text, style)
            x -= w if align == "right" else w / 2.0
        if COMBINING_DOT in text:
            self._dotted(x, baseline, text, style)
            return
        p = self.painter
        p.save()
        p.translate(x, baseline)
        p.scale(1.0 / TEXT_SCALE, 1.0 / TEXT_SCALE)
        p.setFont(self.fonts.font(style))
        p.setPen(QColor(style.grey, style.grey, style.grey))
        p.drawText(QPointF(0.0, 0.0), text)
        p.restore()

    def _dotted(self, x: float, baseline: float, text: str, style: Style) -> None:
        """Text with combining dots above (θ̇): the letters as text, each dot drawn as a
        small disc over its letter (Qt's PDF output misplaces the combining mark)."""
        f = self.fonts
        for part in re.split(f"(.{COMBINING_DOT})", text):
            if not part:
                continue
            base = part.replace(COMBINING_DOT, "")
            self.text(x, baseline, base, style)
            if part.endswith(COMBINING_DOT) and base:
                top, centre = f.glyph_top(base, style)
                r = style.size * (0.062 if style.bold else 0.052)
                grey = QColor(style.grey, style.grey, style.grey)
                self.painter.save()
                self.painter.setPen(Qt.PenStyle.NoPen)
                self.painter.setBrush(grey)
                self.painter.drawEllipse(QPointF(x + centre, baseline + top - 0.16 * style.size
                                                 - r), r, r)
                self.painter.restore()
            x += f.width(base, style)

    def text_up(self, x: float, y: float, text: str, style: Style) -> None:
        """``text`` turned to read upwards, centred on ``y``, baseline at ``x``."""
        p = self.painter
        p.save()
        p.translate(x, y)
        p.rotate(-90.0)
        self.text(0.0, 0.0, text, style, "center")
        p.restore()

    def line(self, x1: float, y1: float, x2: float, y2: float, ink: Ink = RULE) -> None:
        """A straight line."""
        self.painter.setPen(ink.pen())
        self.painter.drawLine(QPointF(x1, y1), QPointF(x2, y2))

    def fill(self, x: float, y: float, w: float, h: float, grey: int) -> None:
        """A filled rectangle without outline."""
        self.painter.fillRect(QRectF(x, y, w, h), QColor(grey, grey, grey))

    def lines(self, lines: Sequence[TextLine], x: float, y: float, width: float = 0.0,
              align: Align = "left") -> float:
        """Set lines from the top ``y``; returns the y below them."""
        for ln in lines:
            dx = 0.0
            if align == "right":
                dx = width - ln.width
            elif align == "center":
                dx = (width - ln.width) / 2.0
            for px, text, style in ln.pieces:
                self.text(x + dx + px, y + ln.ascent, text, style)
            y += ln.height
        return y
