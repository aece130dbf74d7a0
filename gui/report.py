"""The printed report: one builder for print preview, print and PDF.

A :class:`Report` solves a case and describes its pages once, as a flow of
blocks (paragraphs, tables, charts) measured in points. The flow is cut into
pages for the page size of the device it is painted on, tables split between
rows with their header repeated, and :meth:`Report.paint` paints the pages
with QPainter onto any paged device: a QPdfWriter (:func:`write_pdf`), a
QPrinter (:func:`print_report`) or the printer of a print preview
(:func:`preview_dialog`). Every output therefore shows the same pages.

Everything is drawn as vectors in black and greys: text in an installed font
(DejaVu Sans where there is one), the plots as painter paths whose lines
differ by dash pattern and marker, not by colour, so a black-and-white copy
reads like the original.

The report computes no physics. Its numbers come from the
:class:`~core.result.Result` and are shown with the column specifications of
:mod:`core.tables` (headers, units, decimals) in the case's units.
"""

from __future__ import annotations

import dataclasses
import math
import os
import platform
import re
import sys
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from datetime import datetime
from functools import lru_cache
from importlib.metadata import PackageNotFoundError, version
from typing import IO, Any, Final, Literal

import numpy as np
from numpy.typing import NDArray
from PySide6 import __version__ as pyside_version
from PySide6.QtCore import QBuffer, QByteArray, QIODevice, QMarginsF, QPointF, QRectF, Qt
from PySide6.QtGui import (
    QColor,
    QFont,
    QFontDatabase,
    QFontMetricsF,
    QGuiApplication,
    QPagedPaintDevice,
    QPageLayout,
    QPageSize,
    QPainter,
    QPainterPath,
    QPdfWriter,
    QPen,
)
from PySide6.QtPrintSupport import QPrinter, QPrintPreviewDialog
from PySide6.QtWidgets import QApplication, QWidget

from core import Case, Result, solve
from core.casefile import case_digest, case_to_dict, write_atomic
from core.result import Ejection, Minimum
from core.tables import (
    SOLUTION_COLUMNS,
    TEMPLATE_COLUMNS,
    Column,
    format_number,
    table1_sum_texts,
    template_columns,
)
from core.text import direction_name
from core.units import Quantity, UnitSystem, tidy, unit_system

from .paper import PAPERS, default_paper

FloatArray = NDArray[np.float64]
Align = Literal["left", "right", "center"]

PAGE_SIZES: Final = {"letter": QPageSize.PageSizeId.Letter, "a4": QPageSize.PageSizeId.A4}

MARGIN: Final = 43.2
"""Page margin on every side [pt] (0.6 in): inside what every printer can print."""

PROGRAM: Final = "OTM — Occupant Trajectory Model"
AUTHORS: Final = "C. B. Hovey, M. L. Kaplan, R. L. Piziali"
PAPER_TITLE: Final = ("Occupant Trajectory Model using Case-Specific Accident Reconstruction "
                      "Data for Vehicle Position, Roll, and Yaw")

TEXT_SCALE: Final = 10.0
"""Font pixels per point: text is set at ten times its size under a 1/10 scale,
so that sizes such as 9.5 pt are exact (QFont pixel sizes are integers)."""

SANS_FAMILIES: Final = ("DejaVu Sans", "Liberation Sans", "Arial", "Helvetica", "Noto Sans")
MONO_FAMILIES: Final = ("DejaVu Sans Mono", "Liberation Mono", "Consolas", "Courier New",
                        "Noto Sans Mono")

COMBINING_DOT: Final = "\u0307"
"""The dot above of θ̇, ψ̇ and χ̇: drawn by the report itself (see :meth:`Canvas.text`)."""

SHORT_TABLE_ROWS: Final = 20
"""A table of at most this many rows moves to the next page rather than split."""


# Program and application ------------------------------------------------------
def program_version() -> str:
    """The installed ``otm`` package's version, or "development"."""
    try:
        return version("otm")
    except PackageNotFoundError:
        return "development"


_APP: list[QApplication] = []


def ensure_app() -> QGuiApplication:
    """The running Qt application, or a new one without a window (fonts need one).

    On a Linux machine without a display the new application uses Qt's
    ``offscreen`` platform unless ``QT_QPA_PLATFORM`` says otherwise.
    """
    app = QGuiApplication.instance()
    if isinstance(app, QGuiApplication):
        return app
    if sys.platform.startswith("linux") and not (
            os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
    created = QApplication([sys.argv[0] if sys.argv else "otm"])
    _APP.append(created)
    return created


def page_layout(paper: str | QPageSize) -> QPageLayout:
    """A portrait page layout of ``paper`` with the report's margins."""
    if isinstance(paper, str):
        if paper not in PAGE_SIZES:
            raise ValueError(f"unknown paper {paper!r}; use one of {', '.join(PAPERS)}")
        size = QPageSize(PAGE_SIZES[paper])
    else:
        size = paper
    return QPageLayout(size, QPageLayout.Orientation.Portrait,
                       QMarginsF(MARGIN, MARGIN, MARGIN, MARGIN), QPageLayout.Unit.Point)


# Type ------------------------------------------------------------------------
@dataclass(frozen=True)
class Style:
    """How a piece of text is set: size [pt], weight, slant, family, grey (0 black)."""

    size: float = 9.5
    bold: bool = False
    italic: bool = False
    mono: bool = False
    grey: int = 0

    def but(self, **changes: Any) -> Style:
        """This style with some fields changed."""
        return dataclasses.replace(self, **changes)


BODY: Final = Style(9.5)
SMALL: Final = Style(8.0)
TABLE: Final = Style(8.0)
CAPTION: Final = Style(8.5, bold=True)
H1: Final = Style(13.0, bold=True)
H2: Final = Style(10.5, bold=True)
TITLE: Final = Style(16.0, bold=True)
FRAME: Final = Style(8.0, grey=40)
TICK: Final = Style(7.5)
LEGEND: Final = Style(8.0)
MONO: Final = Style(8.0, mono=True)


def _pick_family(preferred: Sequence[str], fixed: bool) -> str:
    available = set(QFontDatabase.families())
    for name in preferred:
        if name in available:
            return name
    kind = QFontDatabase.SystemFont.FixedFont if fixed else QFontDatabase.SystemFont.GeneralFont
    return QFontDatabase.systemFont(kind).family()


class Fonts:
    """Installed fonts at print sizes, and text measurement in points."""

    def __init__(self) -> None:
        ensure_app()
        self.sans = _pick_family(SANS_FAMILIES, fixed=False)
        self.mono = _pick_family(MONO_FAMILIES, fixed=True)
        self._cache: dict[Style, tuple[QFont, QFontMetricsF]] = {}
        self._widths: dict[tuple[str, Style], float] = {}

    def _entry(self, style: Style) -> tuple[QFont, QFontMetricsF]:
        entry = self._cache.get(style)
        if entry is None:
            font = QFont(self.mono if style.mono else self.sans)
            font.setPixelSize(round(style.size * TEXT_SCALE))
            font.setBold(style.bold)
            font.setItalic(style.italic)
            font.setHintingPreference(QFont.HintingPreference.PreferNoHinting)
            font.setKerning(True)
            entry = (font, QFontMetricsF(font))
            self._cache[style] = entry
        return entry

    def font(self, style: Style) -> QFont:
        """The QFont of ``style`` (pixel size = ``TEXT_SCALE`` × points)."""
        return self._entry(style)[0]

    def width(self, text: str, style: Style) -> float:
        """Advance width of ``text`` [pt]."""
        key = (text, style)
        w = self._widths.get(key)
        if w is None:
            w = self._entry(style)[1].horizontalAdvance(text) / TEXT_SCALE
            self._widths[key] = w
        return w

    def line(self, style: Style) -> float:
        """Distance between baselines [pt]."""
        return self._entry(style)[1].lineSpacing() / TEXT_SCALE

    def ascent(self, style: Style) -> float:
        """Height above the baseline [pt]."""
        return self._entry(style)[1].ascent() / TEXT_SCALE

    def glyph_top(self, char: str, style: Style) -> tuple[float, float]:
        """Top of ``char``'s ink above the baseline (negative) and its centre [pt]."""
        rect = self._entry(style)[1].tightBoundingRect(char)
        return rect.top() / TEXT_SCALE, rect.center().x() / TEXT_SCALE

    def elide(self, text: str, style: Style, width: float) -> str:
        """``text`` cut with "…" to fit ``width`` [pt]."""
        return self._entry(style)[1].elidedText(text, Qt.TextElideMode.ElideRight,
                                                width * TEXT_SCALE)


@lru_cache(maxsize=1)
def fonts() -> Fonts:
    """The report's fonts (one set per process)."""
    return Fonts()


def parse_runs(text: str, style: Style) -> list[tuple[str, Style]]:
    """Runs of ``text``: ``**bold**`` and ``__italic__`` switch the style."""
    runs: list[tuple[str, Style]] = []
    bold, italic = style.bold, style.italic
    for part in re.split(r"(\*\*|__)", text):
        if part == "**":
            bold = not bold
        elif part == "__":
            italic = not italic
        elif part:
            runs.append((part, style.but(bold=bold, italic=italic)))
    return runs


@dataclass(frozen=True)
class TextLine:
    """One set line: pieces (x offset [pt], text, style), ascent and height [pt]."""

    pieces: tuple[tuple[float, str, Style], ...]
    ascent: float
    height: float
    width: float


def _break_word(word: str, style: Style, width: float) -> list[str]:
    """A word too long for a line, cut into pieces that fit."""
    f = fonts()
    parts, current = [], ""
    for ch in word:
        if current and f.width(current + ch, style) > width:
            parts.append(current)
            current = ch
        else:
            current += ch
    if current:
        parts.append(current)
    return parts


def wrap(runs: Sequence[tuple[str, Style]], width: float) -> list[TextLine]:
    """Set ``runs`` in lines no wider than ``width`` [pt]; "\\n" forces a break."""
    f = fonts()
    tokens: list[tuple[str, Style]] = []
    for text, style in runs:
        for m in re.finditer(r"\n|[^\S\n]+|\S+[^\S\n]*", text):
            tokens.append((m.group(), style))
    lines: list[list[tuple[str, Style]]] = []
    current: list[tuple[str, Style]] = []
    x = 0.0

    def flush() -> None:
        nonlocal current, x
        lines.append(current)
        current, x = [], 0.0

    for tok, style in tokens:
        if tok == "\n":
            flush()
            continue
        word = tok.rstrip()
        if not word:
            if current:
                current.append((tok, style))
                x += f.width(tok, style)
            continue
        w_word = f.width(word, style)
        if current and x + w_word > width + 1e-6:
            flush()
        if not current and w_word > width:
            pieces = _break_word(word, style, width)
            for piece in pieces[:-1]:
                current.append((piece, style))
                flush()
            tok = pieces[-1] + tok[len(word):]
        current.append((tok, style))
        x += f.width(tok, style)
    if current or not lines:
        flush()

    out = []
    base_style = runs[0][1] if runs else BODY
    for items in lines:
        merged: list[tuple[str, Style]] = []
        for tok, style in items:
            if merged and merged[-1][1] == style:
                merged[-1] = (merged[-1][0] + tok, style)
            else:
                merged.append((tok, style))
        if merged:
            merged[-1] = (merged[-1][0].rstrip(), merged[-1][1])
        pieces_out, px = [], 0.0
        for tok, style in merged:
            pieces_out.append((px, tok, style))
            px += f.width(tok, style)
        styles = [s for _, s in merged] or [base_style]
        out.append(TextLine(tuple(pieces_out), max(f.ascent(s) for s in styles),
                            max(f.line(s) for s in styles), px))
    return out


# Drawing ---------------------------------------------------------------------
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


# Blocks ----------------------------------------------------------------------
class Block:
    """Something that flows onto pages: measured, split, drawn (points)."""

    keep_with_next = False
    after = 0.0
    """Space below the block [pt]; it may hang past the bottom of a page."""

    def height(self, width: float) -> float:
        """Height [pt] at ``width`` [pt], with the space after it."""
        raise NotImplementedError

    def lead_height(self, width: float) -> float:
        """The least height that may start a page part (for keep-with-next)."""
        return self.height(width)

    def split(self, width: float, available: float,
              at_top: bool) -> tuple[Block | None, Block | None]:
        """A first part that fits ``available`` [pt] and the rest; (None, self) if none."""
        return None, self

    def draw(self, canvas: Canvas, x: float, y: float, width: float) -> None:
        """Paint with the top left corner at (x, y)."""
        raise NotImplementedError


class PageBreak(Block):
    """Start a new page (unless the current one is empty)."""

    def height(self, width: float) -> float:
        return 0.0

    def draw(self, canvas: Canvas, x: float, y: float, width: float) -> None:
        return None


class Anchor(Block):
    """Marks where a section starts, for the contents."""

    def __init__(self, name: str) -> None:
        self.name = name

    def height(self, width: float) -> float:
        return 0.0

    def draw(self, canvas: Canvas, x: float, y: float, width: float) -> None:
        return None


class Paragraph(Block):
    """Wrapped text with ``**bold**`` and ``__italic__``, an optional bullet or number."""

    def __init__(self, text: str | Sequence[tuple[str, Style]], style: Style = BODY, *,
                 before: float = 0.0, after: float = 4.0, bullet: str | None = None,
                 indent: float = 0.0, keep_with_next: bool = False,
                 align: Align = "left") -> None:
        self.runs = parse_runs(text, style) if isinstance(text, str) else list(text)
        self.style = style
        self.before, self.after = before, after
        self.bullet = bullet
        self.indent = indent if bullet is None else max(
            indent, 12.0, fonts().width(bullet, style) + 6.0)  # the bullet stays in the column
        self.keep_with_next = keep_with_next
        self.align = align
        self._lines: dict[float, list[TextLine]] = {}
        self._given: list[TextLine] | None = None

    def lines(self, width: float) -> list[TextLine]:
        """The set lines at ``width``."""
        if self._given is not None:
            return self._given
        got = self._lines.get(width)
        if got is None:
            got = wrap(self.runs, max(width - self.indent, 10.0))
            self._lines[width] = got
        return got

    def height(self, width: float) -> float:
        return self.before + sum(ln.height for ln in self.lines(width)) + self.after

    def lead_height(self, width: float) -> float:
        return self.before + sum(ln.height for ln in self.lines(width)[:2])

    def split(self, width: float, available: float,
              at_top: bool) -> tuple[Block | None, Block | None]:
        lines = self.lines(width)
        used, k = self.before, 0
        for ln in lines:
            if used + ln.height > available:
                break
            used += ln.height
            k += 1
        if k >= len(lines):  # only the space after it did not fit
            return self._part(lines, self.before, 0.0, self.bullet), None
        if len(lines) - k < 2 and k > 2:
            k = len(lines) - 2  # no lone last line on the next page
        if k == 0 or (k < 2 and not at_top and len(lines) > 1):
            return None, self
        first = self._part(lines[:k], self.before, 0.0, self.bullet)
        rest = self._part(lines[k:], 0.0, self.after, None)
        return first, rest

    def _part(self, lines: list[TextLine], before: float, after: float,
              bullet: str | None) -> Paragraph:
        part = Paragraph("", self.style, before=before, after=after, indent=self.indent,
                         align=self.align)
        part.bullet = bullet
        part._given = lines
        return part

    def draw(self, canvas: Canvas, x: float, y: float, width: float) -> None:
        y += self.before
        lines = self.lines(width)
        if self.bullet and lines:
            canvas.text(x + self.indent - 4.0, y + lines[0].ascent, self.bullet, self.style,
                        "right")
        canvas.lines(lines, x + self.indent, y, width - self.indent, self.align)


def heading(text: str, style: Style = H1, before: float = 6.0, after: float = 5.0) -> Paragraph:
    """A section heading that stays with what follows it."""
    return Paragraph(text, style, before=before, after=after, keep_with_next=True)


@dataclass(frozen=True)
class Col:
    """A table column: header lines, alignment, whether its cells wrap, its font."""

    header: tuple[str, ...] = ()
    align: Align = "right"
    wrap: bool = False
    style: Style | None = None


@dataclass(frozen=True)
class _Fit:
    style: Style
    pad: float
    widths: tuple[float, ...]


FITS: Final = ((8.0, 4.5), (8.0, 3.0), (7.5, 2.5), (7.0, 2.0), (6.5, 1.5))
"""(size [pt], cell padding [pt]) tried in turn until a table fits its width."""


class Table(Block):
    """Rows of cells under header lines; splits between rows, repeating caption and header.

    ``footer`` rows (such as Table 1's Σ) are set in bold after a rule and
    stay with the last part. A table of at most :data:`SHORT_TABLE_ROWS` rows
    moves to a new page rather than split.
    """

    def __init__(self, cols: Sequence[Col], rows: Sequence[Sequence[str]], *,
                 caption: str | None = None, footer: Sequence[Sequence[str]] = (),
                 style: Style = TABLE, stretch: bool = True, zebra: bool = True,
                 after: float = 8.0, continued: bool = False, keep: bool = False) -> None:
        self.cols = tuple(cols)
        self.rows = [tuple(r) for r in rows]
        self.caption = caption
        self.footer = [tuple(r) for r in footer]
        self.style = style
        self.stretch = stretch
        self.zebra = zebra
        self.after = after
        self.continued = continued
        self.keep = keep
        for r in [*self.rows, *self.footer]:
            if len(r) != len(self.cols):
                raise ValueError(f"a row has {len(r)} cells for {len(self.cols)} columns")
        self._fits: dict[float, _Fit] = {}

    # Measuring
    def _has_header(self) -> bool:
        return any(c.header for c in self.cols)

    def _cell_style(self, col: Col, fit: _Fit, bold: bool = False) -> Style:
        base = col.style.but(size=min(col.style.size, fit.style.size)) if col.style else fit.style
        return base.but(bold=True) if bold else base

    def fit(self, width: float) -> _Fit:
        """The font, padding and column widths this table takes at ``width``."""
        got = self._fits.get(width)
        if got is not None:
            return got
        f = fonts()
        chosen: _Fit | None = None
        for size, pad in FITS:
            style = self.style.but(size=size)
            trial = _Fit(style, pad, ())
            natural, least = [], []
            for i, col in enumerate(self.cols):
                cs = self._cell_style(col, trial)
                texts = [r[i] for r in self.rows]
                foot = [r[i] for r in self.footer]
                head = max((f.width(h, style) for h in col.header), default=0.0)
                cells = max((f.width(part, cs) for t in texts for part in t.split("\n")),
                            default=0.0)
                feet = max((f.width(t, cs.but(bold=True)) for t in foot), default=0.0)
                full = max(head, cells, feet) + 2 * pad
                natural.append(full)
                if col.wrap:
                    words = [w for t in texts for w in t.split()] or [""]
                    least.append(max(max(f.width(w, cs) for w in words), head) + 2 * pad)
                else:
                    least.append(full)
            if sum(least) <= width or (size, pad) == FITS[-1]:
                widths = self._spread(natural, least, width)
                chosen = _Fit(style, pad, tuple(widths))
                break
        assert chosen is not None
        self._fits[width] = chosen
        return chosen

    def _spread(self, natural: list[float], least: list[float], width: float) -> list[float]:
        widths = list(natural)
        wrapping = [i for i, c in enumerate(self.cols) if c.wrap]
        if sum(widths) > width and wrapping:
            fixed = sum(w for i, w in enumerate(widths) if i not in wrapping)
            room = max(width - fixed, sum(least[i] for i in wrapping))
            want = sum(natural[i] for i in wrapping)
            for i in wrapping:
                widths[i] = max(least[i], natural[i] * room / want)
        if self.stretch and sum(widths) < width:
            extra = width - sum(widths)
            targets = wrapping or list(range(len(widths)))
            for i in targets:
                widths[i] += extra / len(targets)
        return widths

    def _cell_lines(self, text: str, col: Col, style: Style, w: float) -> list[TextLine]:
        if col.wrap:
            return wrap([(text, style)], max(w, 1.0))
        return [wrap([(part, style)], 1e6)[0] for part in text.split("\n")]

    def _row_height(self, row: Sequence[str], fit: _Fit, bold: bool = False) -> float:
        f = fonts()
        best = f.line(fit.style)
        for i, col in enumerate(self.cols):
            cs = self._cell_style(col, fit, bold)
            lines = self._cell_lines(row[i], col, cs, fit.widths[i] - 2 * fit.pad)
            best = max(best, sum(ln.height for ln in lines))
        return best + 3.0

    def _caption_lines(self, width: float) -> list[TextLine]:
        if not self.caption:
            return []
        text = self.caption + (" (continued)" if self.continued else "")
        return wrap(parse_runs(text, CAPTION), width)

    def _head_height(self, width: float) -> float:
        fit = self.fit(width)
        h = sum(ln.height for ln in self._caption_lines(width))
        h += 2.0 if self.caption else 0.0
        if self._has_header():
            n = max(len(c.header) for c in self.cols)
            h += n * fonts().line(fit.style) + 4.0
        return h

    def height(self, width: float) -> float:
        fit = self.fit(width)
        h = self._head_height(width) + 1.0
        h += sum(self._row_height(r, fit) for r in self.rows)
        h += sum(self._row_height(r, fit, True) for r in self.footer)
        return h + self.after

    def lead_height(self, width: float) -> float:
        if self.keep or len(self.rows) <= SHORT_TABLE_ROWS:
            return self.height(width)
        fit = self.fit(width)
        return self._head_height(width) + sum(self._row_height(r, fit) for r in self.rows[:3])

    def split(self, width: float, available: float,
              at_top: bool) -> tuple[Block | None, Block | None]:
        if (self.keep or len(self.rows) <= SHORT_TABLE_ROWS) and not at_top:
            return None, self
        fit = self.fit(width)
        used = self._head_height(width) + 1.0
        k = 0
        for r in self.rows:
            h = self._row_height(r, fit)
            if used + h > available:
                break
            used += h
            k += 1
        if k >= len(self.rows):
            k = len(self.rows) - 2  # the footer did not fit: take two rows along
        if len(self.rows) - k < 2 and k > 3:
            k = len(self.rows) - 2
        if k < 1 or (k < 3 and not at_top):
            return None, self
        first = self._part(self.rows[:k], (), self.continued, 0.0)
        rest = self._part(self.rows[k:], self.footer, True, self.after)
        return first, rest

    def _part(self, rows: Sequence[Sequence[str]], footer: Sequence[Sequence[str]],
              continued: bool, after: float) -> Table:
        part = Table(self.cols, rows, caption=self.caption, footer=footer, style=self.style,
                     stretch=self.stretch, zebra=self.zebra, after=after, continued=continued)
        part._fits = self._fits
        return part

    # Drawing
    def draw(self, canvas: Canvas, x: float, y: float, width: float) -> None:
        f = fonts()
        fit = self.fit(width)
        total = sum(fit.widths)
        y = canvas.lines(self._caption_lines(width), x, y)
        if self.caption:
            y += 2.0
        canvas.line(x, y, x + total, y, Ink(0.8))
        y += 1.0
        if self._has_header():
            n = max(len(c.header) for c in self.cols)
            line = f.line(fit.style)
            top = y + 1.5
            cx = x
            for i, col in enumerate(self.cols):
                w = fit.widths[i]
                first = n - len(col.header)  # headers sit on the bottom line
                for j, text in enumerate(col.header):
                    style = fit.style.but(grey=70) if text.startswith("(") else fit.style
                    base = top + (first + j) * line + f.ascent(fit.style)
                    self._aligned(canvas, cx, w, fit.pad, base, text, style, col.align)
                cx += w
            y = top + n * line + 2.5
            canvas.line(x, y, x + total, y, Ink(0.5))
        y += 0.5
        for k, row in enumerate(self.rows):
            h = self._row_height(row, fit)
            if self.zebra and k % 2 == 1:
                canvas.fill(x, y, total, h, 240)
            self._row(canvas, row, fit, x, y)
            y += h
        if self.footer:
            canvas.line(x, y, x + total, y, Ink(0.5))
            for row in self.footer:
                self._row(canvas, row, fit, x, y, bold=True)
                y += self._row_height(row, fit, True)
        canvas.line(x, y, x + total, y, Ink(0.8))

    def _row(self, canvas: Canvas, row: Sequence[str], fit: _Fit, x: float, y: float,
             bold: bool = False) -> None:
        cx = x
        for i, col in enumerate(self.cols):
            w = fit.widths[i]
            cs = self._cell_style(col, fit, bold)
            ty = y + 1.5
            for ln in self._cell_lines(row[i], col, cs, w - 2 * fit.pad):
                for px, text, style in ln.pieces:
                    if col.align == "left" or col.wrap:
                        canvas.text(cx + fit.pad + px, ty + ln.ascent, text, style)
                    else:
                        self._aligned(canvas, cx, w, fit.pad, ty + ln.ascent, text, style,
                                      col.align)
                ty += ln.height
            cx += w

    @staticmethod
    def _aligned(canvas: Canvas, x: float, w: float, pad: float, baseline: float, text: str,
                 style: Style, align: Align) -> None:
        if align == "right":
            canvas.text(x + w - pad, baseline, text, style, "right")
        elif align == "center":
            canvas.text(x + w / 2.0, baseline, text, style, "center")
        else:
            canvas.text(x + pad, baseline, text, style)


class Row(Block):
    """Blocks side by side, in columns of the given width fractions; never split."""

    def __init__(self, parts: Sequence[tuple[float, Sequence[Block]]], gap: float = 14.0,
                 after: float = 4.0) -> None:
        self.parts = [(frac, list(blocks)) for frac, blocks in parts]
        self.gap = gap
        self.after = after

    def _widths(self, width: float) -> list[float]:
        room = width - self.gap * (len(self.parts) - 1)
        return [room * frac for frac, _ in self.parts]

    def height(self, width: float) -> float:
        heights = [sum(b.height(w) for b in blocks)
                   for w, (_, blocks) in zip(self._widths(width), self.parts, strict=True)]
        return max(heights, default=0.0) + self.after

    def draw(self, canvas: Canvas, x: float, y: float, width: float) -> None:
        for w, (_, blocks) in zip(self._widths(width), self.parts, strict=True):
            by = y
            for b in blocks:
                b.draw(canvas, x, by, w)
                by += b.height(w)
            x += w + self.gap


class Contents(Block):
    """The list of sections with their page numbers (filled in when painted)."""

    def __init__(self, entries: Sequence[tuple[str, str]]) -> None:
        self.entries = list(entries)

    def height(self, width: float) -> float:
        return len(self.entries) * fonts().line(BODY) + 4.0

    def draw(self, canvas: Canvas, x: float, y: float, width: float) -> None:
        f = fonts()
        line = f.line(BODY)
        for anchor, text in self.entries:
            base = y + f.ascent(BODY)
            page = canvas.anchors.get(anchor)
            number = str(page) if page is not None else "—"
            label = f.elide(text, BODY, width - 40.0)
            canvas.text(x + 8.0, base, label, BODY)
            canvas.text(x + width, base, number, BODY, "right")
            left = x + 8.0 + f.width(label, BODY) + 4.0
            right = x + width - f.width(number, BODY) - 4.0
            if right > left:
                canvas.line(left, base, right, base, Ink(0.6, (0.01, 2.5), grey=120,
                                                          round=True))
            y += line


# Charts ----------------------------------------------------------------------
Marker = Literal["circle", "square", "triangle", "diamond", "star", "cross", "plus", "dot"]


@dataclass
class Series:
    """Data to plot: a line, markers or both, in data units.

    fill : marker fill grey (None: open, filled white); right : on the right
    axis; texts : labels beside the markers; legend : shown in the legend.
    """

    x: FloatArray
    y: FloatArray
    label: str | None = None
    ink: Ink | None = None
    marker: Marker | None = None
    size: float = 5.0
    fill: int | None = 0
    edge: Ink = field(default_factory=lambda: Ink(0.7))
    right: bool = False
    texts: Sequence[str] = ()
    legend: bool = True
    halo: bool = False


@dataclass(frozen=True)
class Span:
    """A shaded interval of x (e.g. a candidate band)."""

    x0: float
    x1: float
    grey: int = 222


@dataclass(frozen=True)
class Mark:
    """A labelled vertical line at x (e.g. a solution's roll number)."""

    x: float
    label: str


def nice_step(span: float, count: float) -> float:
    """A 1-2-2.5-5 step giving about ``count`` intervals over ``span``."""
    if not math.isfinite(span) or span <= 0:
        return 1.0
    raw = span / max(count, 1.0)
    mag = 10.0 ** math.floor(math.log10(raw))
    for m in (1.0, 2.0, 2.5, 5.0, 10.0):
        if m * mag >= raw * (1 - 1e-9):
            return m * mag
    return 10.0 * mag


def tick_values(lo: float, hi: float, step: float) -> list[float]:
    """Multiples of ``step`` in [lo, hi]."""
    first = math.ceil(lo / step - 1e-9)
    last = math.floor(hi / step + 1e-9)
    return [k * step for k in range(first, last + 1)][:200]


def tick_text(value: float, step: float) -> str:
    """A tick label with as many decimals as the step needs."""
    decimals = 0
    while decimals < 6 and abs(round(step, decimals) - step) > 1e-9 * max(1.0, abs(step)):
        decimals += 1
    return format_number(value, decimals)


def _finite_range(arrays: Iterable[FloatArray]) -> tuple[float, float] | None:
    lo, hi = math.inf, -math.inf
    for a in arrays:
        a = np.asarray(a, dtype=float)
        a = a[np.isfinite(a)]
        if a.size:
            lo, hi = min(lo, float(a.min())), max(hi, float(a.max()))
    return (lo, hi) if lo <= hi else None


def _axis_range(span: tuple[float, float] | None, length: float, pad: float = 0.03,
                spacing: float = 40.0) -> tuple[float, float, float]:
    """An axis range a little wider than ``span`` and its tick step.

    The range is not rounded out to whole ticks: that would leave up to a
    tick's worth of empty plot on each side.
    """
    lo, hi = span if span is not None else (0.0, 1.0)
    if hi - lo < 1e-9 * max(1.0, abs(hi)):
        lo, hi = lo - 1.0, hi + 1.0
    d = hi - lo
    lo, hi = lo - pad * d, hi + pad * d
    return lo, hi, nice_step(hi - lo, length / spacing)


def _fit_step(step: float, lo: float, hi: float, scale: float) -> float:
    """The tick ``step``, made coarser until the x tick labels do not touch
    (``scale`` [pt per data unit])."""
    f = fonts()
    for _ in range(20):
        widest = max((f.width(tick_text(v, step), TICK) for v in tick_values(lo, hi, step)),
                     default=0.0)
        if widest + 8.0 <= step * scale:
            break
        step = nice_step(step * 1.01, 1.0)
    return step


def _marker_path(kind: Marker, size: float) -> QPainterPath:
    """A marker of ``size`` [pt] centred on the origin."""
    r = size / 2.0
    path = QPainterPath()
    if kind in ("circle", "dot"):
        path.addEllipse(QPointF(0.0, 0.0), r, r)
    elif kind == "square":
        path.addRect(QRectF(-r * 0.85, -r * 0.85, 1.7 * r, 1.7 * r))
    elif kind == "triangle":
        path.moveTo(0.0, -r * 1.1)
        path.lineTo(r, r * 0.75)
        path.lineTo(-r, r * 0.75)
        path.closeSubpath()
    elif kind == "diamond":
        path.moveTo(0.0, -r)
        path.lineTo(r, 0.0)
        path.lineTo(0.0, r)
        path.lineTo(-r, 0.0)
        path.closeSubpath()
    elif kind == "star":
        for k in range(10):
            a = -math.pi / 2 + k * math.pi / 5
            rr = r * 1.25 if k % 2 == 0 else r * 0.5
            pt = QPointF(rr * math.cos(a), rr * math.sin(a))
            if k == 0:
                path.moveTo(pt)
            else:
                path.lineTo(pt)
        path.closeSubpath()
    elif kind == "cross":
        path.moveTo(-r, -r)
        path.lineTo(r, r)
        path.moveTo(-r, r)
        path.lineTo(r, -r)
    elif kind == "plus":
        path.moveTo(-r, 0.0)
        path.lineTo(r, 0.0)
        path.moveTo(0.0, -r)
        path.lineTo(0.0, r)
    return path


def polyline(px: FloatArray, py: FloatArray) -> QPainterPath:
    """A path through the points, broken where a coordinate is NaN."""
    path = QPainterPath()
    finite = np.flatnonzero(np.isfinite(px) & np.isfinite(py))
    if finite.size == 0:
        return path
    cuts = np.flatnonzero(np.diff(finite) > 1)
    starts = np.concatenate(([0], cuts + 1))
    ends = np.concatenate((cuts, [finite.size - 1]))
    for s, e in zip(starts.tolist(), ends.tolist(), strict=True):
        idx = finite[s:e + 1]
        xs, ys = px[idx].tolist(), py[idx].tolist()
        path.moveTo(xs[0], ys[0])
        for a, b in zip(xs[1:], ys[1:], strict=True):
            path.lineTo(a, b)
    return path


def thin(x: FloatArray, y: FloatArray, per_point: float) -> tuple[FloatArray, FloatArray]:
    """Every k-th sample of a long curve so that samples are ``per_point`` apart in x,
    keeping the first and last samples of every finite run (gaps stay exact)."""
    n = x.size
    if n < 3 or per_point <= 0:
        return x, y
    span = _finite_range([x])
    if span is None:
        return x, y
    k = int(per_point * n / max(span[1] - span[0], 1e-12))
    if k <= 1:
        return x, y
    finite = np.isfinite(x) & np.isfinite(y)
    keep = np.zeros(n, dtype=bool)
    keep[::k] = True
    edge = np.zeros(n, dtype=bool)
    edge[:-1] |= finite[:-1] & ~finite[1:]
    edge[1:] |= finite[1:] & ~finite[:-1]
    edge[0] = edge[-1] = True
    keep |= edge
    keep |= ~finite  # the gaps themselves
    return x[keep], y[keep]


class Chart(Block):
    """A plot drawn with painter paths: framed axes, ticks, grid, lines, markers, legend.

    ``height`` is the plot area's height [pt]; with ``equal`` it is the most
    the plot may take, and the ranges widen so that one unit is as long on
    both axes. Labels, ticks and the legend are set in points, never scaled.
    """

    def __init__(self, title: str, xlabel: str, ylabel: str, series: Sequence[Series], *,
                 height: float = 200.0, ylabel_right: str | None = None,
                 spans: Sequence[Span] = (), span_label: str | None = None,
                 marks: Sequence[Mark] = (), equal: bool = False,
                 min_height: float = 60.0, footnote: str | None = None,
                 xrange: tuple[float, float] | None = None,
                 window: tuple[float, float, float, float] | None = None,
                 aspect_note: bool = False, after: float = 10.0) -> None:
        self.title = title
        self.xlabel, self.ylabel, self.ylabel_right = xlabel, ylabel, ylabel_right
        self.series = list(series)
        self.spans, self.span_label = list(spans), span_label
        self.marks = list(marks)
        self.plot_height = height
        self.equal = equal
        self.min_height = min_height
        self.footnote = footnote
        self.xrange = xrange
        self.window = window
        self.aspect_note = aspect_note
        self.after = after
        self._layouts: dict[float, _ChartLayout] = {}

    # Layout
    def _legend_entries(self) -> list[tuple[str, Series | Span]]:
        seen: set[str] = set()
        out: list[tuple[str, Series | Span]] = []
        if self.spans and self.span_label:
            out.append((self.span_label, self.spans[0]))
        for s in self.series:
            if s.label and s.legend and s.label not in seen and np.size(s.x):
                seen.add(s.label)
                out.append((s.label, s))
        return out

    def _legend_rows(self, width: float) -> list[list[tuple[float, str, Series | Span]]]:
        f = fonts()
        rows: list[list[tuple[float, str, Series | Span]]] = [[]]
        x = 0.0
        for label, item in self._legend_entries():
            w = 24.0 + f.width(label, LEGEND) + 12.0
            if rows[-1] and x + w > width:
                rows.append([])
                x = 0.0
            rows[-1].append((x, label, item))
            x += w
        return [r for r in rows if r]

    def layout(self, width: float) -> _ChartLayout:
        """Where everything goes at ``width``."""
        got = self._layouts.get(width)
        if got is None:
            got = _ChartLayout.make(self, width)
            self._layouts[width] = got
        return got

    def height(self, width: float) -> float:
        return self.layout(width).total + self.after

    def draw(self, canvas: Canvas, x: float, y: float, width: float) -> None:
        self.layout(width).draw(self, canvas, x, y)


@dataclass
class _ChartLayout:
    """The measured geometry of a chart (points, relative to its top left)."""

    plot: QRectF
    x0: float
    x1: float
    xstep: float
    y0: float
    y1: float
    ystep: float
    r0: float
    r1: float
    rstep: float
    legend: list[list[tuple[float, str, Series | Span]]]
    title_lines: list[TextLine]
    foot_lines: list[TextLine]
    total: float
    width: float

    @staticmethod
    def make(chart: Chart, width: float) -> _ChartLayout:
        f = fonts()
        title_lines = wrap(parse_runs(chart.title, CAPTION), width)
        title_h = sum(ln.height for ln in title_lines) + 3.0
        left_series = [s for s in chart.series if not s.right]
        right_series = [s for s in chart.series if s.right]
        xspan = chart.xrange or _finite_range([s.x for s in chart.series])
        yspan = _finite_range([s.y for s in left_series])
        rspan = _finite_range([s.y for s in right_series])

        def labels_width(lo: float, hi: float, step: float) -> float:
            return max((f.width(tick_text(v, step), TICK) for v in tick_values(lo, hi, step)),
                       default=0.0)

        label_line = f.line(FRAME)
        right_w = 8.0
        ph = chart.plot_height
        y0, y1, ystep = _axis_range(yspan, ph)
        r0 = r1 = 0.0
        rstep = 1.0
        if right_series:
            r0, r1, rstep = _axis_range(rspan, ph)
            right_w = labels_width(r0, r1, rstep) + 5.0 + label_line + 4.0
        left_w = labels_width(y0, y1, ystep) + 5.0 + label_line + 4.0
        pw = width - left_w - right_w
        x0, x1, xstep = _axis_range(xspan, pw, pad=0.0 if chart.xrange else 0.03)
        if chart.xrange:
            x0, x1 = chart.xrange
        xstep = _fit_step(xstep, x0, x1, pw / (x1 - x0))
        if chart.equal:
            (x0, x1, xstep, y0, y1, ystep, ph, left_w, pw) = _ChartLayout._equal(
                chart, xspan, yspan, width, left_w, right_w, labels_width)
        legend = chart._legend_rows(width)
        footnote = chart.footnote
        if chart.aspect_note and x1 > x0 and y1 > y0:
            ratio = (ph / (y1 - y0)) / (pw / (x1 - x0))
            footnote = (f"Heights are drawn {format_number(ratio, 1)} times the scale of "
                        "horizontal distances." if abs(ratio - 1.0) > 0.05 else
                        "Heights and distances are drawn at one scale.")
        foot_lines = wrap(parse_runs(footnote, SMALL), width) if footnote else []
        below = (4.0 + f.line(TICK) + 2.0 + label_line + 2.0
                 + len(legend) * (f.line(LEGEND) + 1.0)
                 + sum(ln.height for ln in foot_lines) + (2.0 if foot_lines else 0.0))
        plot = QRectF(left_w, title_h, pw, ph)
        return _ChartLayout(plot, x0, x1, xstep, y0, y1, ystep, r0, r1, rstep, legend,
                            title_lines, foot_lines, title_h + ph + below, width)

    @staticmethod
    def _equal(chart: Chart, xspan: tuple[float, float] | None,
               yspan: tuple[float, float] | None, width: float, left_w: float,
               right_w: float, labels_width: Callable[[float, float, float], float],
               ) -> tuple[float, float, float, float, float, float, float, float, float]:
        if chart.window is not None:
            wx0, wx1, wy0, wy1 = chart.window
            xs, ys = (wx0, wx1), (wy0, wy1)
        else:
            xs = xspan or (0.0, 1.0)
            ys = yspan or (0.0, 1.0)
            dx = max(xs[1] - xs[0], 1e-9)
            dy = max(ys[1] - ys[0], 1e-9)
            d = max(dx, dy)
            xs = (xs[0] - 0.05 * max(dx, 0.02 * d), xs[1] + 0.05 * max(dx, 0.02 * d))
            ys = (ys[0] - 0.08 * max(dy, 0.02 * d), ys[1] + 0.08 * max(dy, 0.02 * d))
        for _ in range(3):
            pw = width - left_w - right_w
            scale = min(pw / (xs[1] - xs[0]), chart.plot_height / (ys[1] - ys[0]))
            ph = max(min((ys[1] - ys[0]) * scale, chart.plot_height), chart.min_height)
            cx, cy = (xs[0] + xs[1]) / 2.0, (ys[0] + ys[1]) / 2.0
            hx, hy = pw / scale / 2.0, ph / scale / 2.0
            x0, x1, y0, y1 = cx - hx, cx + hx, cy - hy, cy + hy
            step = _fit_step(nice_step(48.0 / scale, 1.0), x0, x1, scale)  # a tick per ~48 pt
            new_left = labels_width(y0, y1, step) + 5.0 + fonts().line(FRAME) + 4.0
            if abs(new_left - left_w) < 0.5:
                break
            left_w = new_left
        return x0, x1, step, y0, y1, step, ph, left_w, pw

    # Mapping
    def px(self, x: FloatArray | float) -> Any:
        """Data x to page x (relative)."""
        p = self.plot
        return p.left() + (np.asarray(x, dtype=float) - self.x0) / (self.x1 - self.x0) * p.width()

    def py(self, y: FloatArray | float, right: bool = False) -> Any:
        """Data y to page y (relative)."""
        p = self.plot
        lo, hi = (self.r0, self.r1) if right else (self.y0, self.y1)
        return p.top() + (hi - np.asarray(y, dtype=float)) / (hi - lo) * p.height()

    # Drawing
    def draw(self, chart: Chart, canvas: Canvas, ox: float, oy: float) -> None:
        f = fonts()
        painter = canvas.painter
        painter.save()
        painter.translate(ox, oy)
        canvas.lines(self.title_lines, 0.0, 0.0)
        plot = self.plot
        for span in chart.spans:
            a, b = float(self.px(span.x0)), float(self.px(span.x1))
            a, b = max(min(a, b), plot.left()), min(max(a, b), plot.right())
            if b > a:
                canvas.fill(a, plot.top(), b - a, plot.height(), span.grey)
        xt = tick_values(self.x0, self.x1, self.xstep)
        yt = tick_values(self.y0, self.y1, self.ystep)
        for v in xt:
            canvas.line(float(self.px(v)), plot.top(), float(self.px(v)), plot.bottom(), GRID)
        for v in yt:
            canvas.line(plot.left(), float(self.py(v)), plot.right(), float(self.py(v)), GRID)
        painter.save()
        painter.setClipRect(plot)
        painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
        for mark in chart.marks:
            mx = float(self.px(mark.x))
            canvas.line(mx, plot.top(), mx, plot.bottom(), Ink(0.6, (1.5, 1.5), grey=90))
            canvas.text(mx + 2.0, plot.top() + f.ascent(SMALL) + 1.0, mark.label,
                        SMALL.but(bold=True))
        for s in chart.series:
            if s.ink is not None:
                sx, sy = thin(np.asarray(s.x, float), np.asarray(s.y, float),
                              (self.x1 - self.x0) / plot.width() / 3.0)
                painter.setPen(s.ink.pen())
                painter.setBrush(Qt.BrushStyle.NoBrush)
                painter.drawPath(polyline(self.px(sx), self.py(sy, s.right)))
        painter.setClipRect(plot.adjusted(-6.0, -6.0, 6.0, 6.0))  # whole markers at the edge
        for s in chart.series:
            if s.marker is not None:
                self._markers(canvas, s)
        painter.setClipRect(plot)
        painter.restore()
        canvas.line(plot.left(), plot.top(), plot.right(), plot.top(), Ink(0.6))
        canvas.line(plot.left(), plot.bottom(), plot.right(), plot.bottom(), Ink(0.6))
        canvas.line(plot.left(), plot.top(), plot.left(), plot.bottom(), Ink(0.6))
        canvas.line(plot.right(), plot.top(), plot.right(), plot.bottom(), Ink(0.6))
        tick_base = plot.bottom() + 3.0 + f.ascent(TICK)
        for v in xt:
            tx = float(self.px(v))
            canvas.line(tx, plot.bottom(), tx, plot.bottom() + 2.5, Ink(0.6))
            canvas.text(tx, tick_base, tick_text(v, self.xstep), TICK, "center")
        for v in yt:
            ty = float(self.py(v))
            canvas.line(plot.left() - 2.5, ty, plot.left(), ty, Ink(0.6))
            canvas.text(plot.left() - 4.0, ty + f.ascent(TICK) * 0.35,
                        tick_text(v, self.ystep), TICK, "right")
        label_w = max((f.width(tick_text(v, self.ystep), TICK) for v in yt), default=0.0)
        canvas.text_up(plot.left() - 5.0 - label_w - 3.0, plot.center().y(), chart.ylabel,
                       FRAME)
        if chart.ylabel_right:
            rt = tick_values(self.r0, self.r1, self.rstep)
            for v in rt:
                ty = float(self.py(v, right=True))
                canvas.line(plot.right(), ty, plot.right() + 2.5, ty, Ink(0.6))
                canvas.text(plot.right() + 4.0, ty + f.ascent(TICK) * 0.35,
                            tick_text(v, self.rstep), TICK)
            rw = max((f.width(tick_text(v, self.rstep), TICK) for v in rt), default=0.0)
            canvas.text_up(plot.right() + 5.0 + rw + 3.0 + f.ascent(FRAME), plot.center().y(),
                           chart.ylabel_right, FRAME)
        y = plot.bottom() + 4.0 + f.line(TICK) + 2.0
        canvas.text(plot.center().x(), y + f.ascent(FRAME), chart.xlabel, FRAME, "center")
        y += f.line(FRAME) + 2.0
        for row in self.legend:
            self._legend_row(canvas, row, y)
            y += f.line(LEGEND) + 1.0
        if self.foot_lines:
            canvas.lines(self.foot_lines, 0.0, y + 2.0)
        painter.restore()

    def _markers(self, canvas: Canvas, s: Series) -> None:
        assert s.marker is not None
        painter = canvas.painter
        px, py = self.px(s.x), self.py(s.y, s.right)
        shape = _marker_path(s.marker, s.size)
        painter.setPen(s.edge.pen())
        if s.marker in ("cross", "plus") or (s.fill is None and s.marker == "dot"):
            painter.setBrush(Qt.BrushStyle.NoBrush)
        else:
            grey = 255 if s.fill is None else s.fill
            painter.setBrush(QColor(grey, grey, grey))
        texts = list(s.texts)
        halo = QPen(QColor(255, 255, 255))
        halo.setWidthF(2.2)
        halo.setJoinStyle(Qt.PenJoinStyle.RoundJoin)
        for i, (a, b) in enumerate(zip(np.atleast_1d(px).tolist(), np.atleast_1d(py).tolist(),
                                       strict=True)):
            if not (math.isfinite(a) and math.isfinite(b)):
                continue
            if s.halo:
                pen = painter.pen()
                painter.setPen(halo)
                painter.drawPath(shape.translated(a, b))
                painter.setPen(pen)
            painter.drawPath(shape.translated(a, b))
            if i < len(texts) and texts[i]:
                canvas.text(a + s.size * 0.6 + 1.0, b - s.size * 0.6, texts[i],
                            SMALL.but(bold=True, size=7.5))
                painter.setPen(s.edge.pen())
                grey = 255 if s.fill is None else s.fill
                painter.setBrush(QColor(grey, grey, grey))

    def _legend_row(self, canvas: Canvas, row: list[tuple[float, str, Series | Span]],
                    y: float) -> None:
        f = fonts()
        painter = canvas.painter
        mid = y + f.line(LEGEND) / 2.0
        for x, label, item in row:
            if isinstance(item, Span):
                canvas.fill(x + 2.0, mid - 4.0, 18.0, 8.0, item.grey)
            else:
                if item.ink is not None:
                    painter.setPen(item.ink.pen())
                    painter.drawLine(QPointF(x + 1.0, mid), QPointF(x + 21.0, mid))
                if item.marker is not None:
                    painter.setPen(item.edge.pen())
                    if item.marker in ("cross", "plus"):
                        painter.setBrush(Qt.BrushStyle.NoBrush)
                    else:
                        grey = 255 if item.fill is None else item.fill
                        painter.setBrush(QColor(grey, grey, grey))
                    painter.drawPath(_marker_path(item.marker, min(item.size, 7.0)).translated(
                        x + 11.0, mid))
            canvas.text(x + 24.0, y + f.ascent(LEGEND), label, LEGEND)


# Pagination ------------------------------------------------------------------
@dataclass
class Page:
    """One page's blocks with their (y, height) in the body frame [pt]."""

    placed: list[tuple[Block, float]] = field(default_factory=list)


def paginate(blocks: Sequence[Block], width: float, height: float) -> list[Page]:
    """Flow ``blocks`` onto pages of ``width`` × ``height`` [pt]."""
    pages = [Page()]
    y = 0.0
    queue = list(blocks)
    i = 0
    while i < len(queue):
        block = queue[i]
        i += 1
        page = pages[-1]
        if isinstance(block, PageBreak):
            if page.placed:
                pages.append(Page())
                y = 0.0
            continue
        h = block.height(width)
        need = h
        if block.keep_with_next and i < len(queue):
            nxt = next((b for b in queue[i:] if not isinstance(b, Anchor)), None)
            if nxt is not None and not isinstance(nxt, PageBreak):
                need = h + nxt.lead_height(width)
        slack = block.after + 1e-6
        at_top = not any(not isinstance(b, Anchor) for b, _ in page.placed)
        if y + need <= height + slack or (at_top and y + h <= height + slack):
            page.placed.append((block, y))
            y += h
            continue
        first, rest = (None, block) if block.keep_with_next else block.split(
            width, height - y, at_top)
        if first is not None:
            page.placed.append((first, y))
            pages.append(Page())
            y = 0.0
            if rest is not None:
                queue.insert(i, rest)
            continue
        if at_top:  # too tall for any page and unsplittable: place it (should not happen)
            page.placed.append((block, y))
            pages.append(Page())
            y = 0.0
            continue
        # Move to the next page, taking any anchors placed just before along.
        carried: list[Block] = []
        while page.placed and isinstance(page.placed[-1][0], Anchor):
            carried.insert(0, page.placed.pop()[0])
        pages.append(Page())
        y = 0.0
        for b in carried:
            pages[-1].placed.append((b, 0.0))
        i -= 1
    if not pages[-1].placed and len(pages) > 1:
        pages.pop()
    return pages


# The report ------------------------------------------------------------------
@dataclass
class PageSet:
    """Laid-out pages for one paint area [pt]."""

    width: float
    height: float
    header_lines: list[TextLine]
    body_top: float
    body_height: float
    pages: list[Page]
    anchors: dict[str, int]


def exact_text(value: float) -> str:
    """An input number as typed (shortest form of 12 significant digits)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if not math.isfinite(value):
        return "—"
    text = repr(tidy(float(value), 12))
    text = text[:-2] if text.endswith(".0") else text
    return "0" if text == "-0" else text


class Report:
    """The report of one case: solved once, laid out per page size, painted anywhere.

    ``when`` is the date and time the report shows (now if None); ``result``
    may be given when the case is already solved (it must be that case's).
    """

    def __init__(self, case: Case, result: Result | None = None,
                 when: datetime | None = None) -> None:
        ensure_app()
        if result is not None and result.case != case:
            raise ValueError("the result is not the result of this case")
        self.case = case
        self.result = result if result is not None else solve(case)
        self.when = when if when is not None else datetime.now().astimezone()
        self.version = program_version()
        self.digest = case_digest(case)
        self.system: UnitSystem = unit_system(case.units)
        self.title = case.title.strip() or "(untitled case)"
        self._blocks: list[Block] | None = None
        self._layouts: dict[tuple[float, float], PageSet] = {}

    # Formatting helpers
    def unit(self, quantity: Quantity) -> str:
        """The case's unit label of ``quantity``."""
        return self.system.label(quantity)

    def show(self, value: float, quantity: Quantity, decimals: int, unit: bool = False) -> str:
        """An SI value in the case's units, to ``decimals`` digits (with its unit)."""
        text = format_number(self.system.from_si(value, quantity), decimals)
        label = self.system.label(quantity)
        return f"{text} {label}" if unit and label else text

    def point(self, x: float, y: float, decimals: int = 1) -> str:
        """A position [m] as "(x, y) ft"."""
        return (f"({self.show(x, 'length', decimals)}, {self.show(y, 'length', decimals)}) "
                f"{self.unit('length')}")

    def rolls(self, t: float) -> float:
        """|roll number| at time ``t`` [s], read off the result's curves."""
        c = self.result.curves
        return float(np.interp(t, c.t, np.abs(c.roll_number)))

    @property
    def date_text(self) -> str:
        """The date the header shows."""
        return self.when.strftime("%Y-%m-%d")

    @property
    def time_text(self) -> str:
        """Date, time and UTC offset, for the audit block."""
        return self.when.isoformat(sep=" ", timespec="seconds")

    # Pages
    def blocks(self) -> list[Block]:
        """The whole report as one flow of blocks."""
        if self._blocks is None:
            self._blocks = build_blocks(self)
        return self._blocks

    def layout(self, width: float, height: float) -> PageSet:
        """The pages for a paint area of ``width`` × ``height`` [pt]."""
        key = (round(width, 3), round(height, 3))
        got = self._layouts.get(key)
        if got is not None:
            return got
        f = fonts()
        date_w = f.width(self.date_text, FRAME)
        title_lines = wrap(parse_runs(self.title, FRAME), max(width - date_w - 18.0, 40.0))
        if len(title_lines) > 2:
            rest = " ".join(text for ln in title_lines[1:] for _, text, _ in ln.pieces)
            cut = f.elide(rest, FRAME, width - date_w - 18.0)
            title_lines = [title_lines[0], wrap(parse_runs(cut, FRAME), 1e6)[0]]
        header_h = sum(ln.height for ln in title_lines) + 4.0
        body_top = header_h + 12.0
        footer_h = f.line(FRAME) + 6.0
        body_height = height - body_top - footer_h - 10.0
        pages = paginate(self.blocks(), width, body_height)
        anchors: dict[str, int] = {}
        for n, page in enumerate(pages, start=1):
            for block, _ in page.placed:
                if isinstance(block, Anchor):
                    anchors.setdefault(block.name, n)
        got = PageSet(width, height, title_lines, body_top, body_height, pages, anchors)
        self._layouts[key] = got
        return got

    def page_count(self, paper: str = "letter") -> int:
        """How many pages the report takes on ``paper``."""
        rect = page_layout(paper).paintRect(QPageLayout.Unit.Point)
        return len(self.layout(rect.width(), rect.height()).pages)

    def paint(self, device: QPagedPaintDevice) -> None:
        """Paint every page (or the device's page range) onto ``device``.

        The device's page layout decides the paint area; the report is laid
        out for it in points and scaled to the device's resolution.
        """
        rect = device.pageLayout().paintRect(QPageLayout.Unit.Point)
        pageset = self.layout(rect.width(), rect.height())
        count = len(pageset.pages)
        numbers = list(range(1, count + 1))
        ranges = device.pageRanges()
        if not ranges.isEmpty():
            numbers = [n for n in numbers if ranges.contains(n)] or numbers
        painter = QPainter()
        if not painter.begin(device):
            raise OSError("cannot paint on the output device")
        try:
            sx = device.width() / rect.width()
            sy = device.height() / rect.height()
            for k, n in enumerate(numbers):
                if k:
                    device.newPage()
                painter.save()
                painter.scale(sx, sy)
                self.paint_page(Canvas(painter, pageset.anchors), pageset, n)
                painter.restore()
        finally:
            painter.end()

    def paint_page(self, canvas: Canvas, pageset: PageSet, number: int) -> None:
        """Header, body and footer of page ``number`` (from 1), in points."""
        f = fonts()
        w = pageset.width
        count = len(pageset.pages)
        y = canvas.lines(pageset.header_lines, 0.0, 0.0)
        first = pageset.header_lines[0]
        canvas.text(w, first.ascent, self.date_text, FRAME, "right")
        canvas.line(0.0, y + 2.0, w, y + 2.0, Ink(0.5, grey=60))
        for block, by in pageset.pages[number - 1].placed:
            block.draw(canvas, 0.0, pageset.body_top + by, w)
        base = pageset.height - f.line(FRAME) + f.ascent(FRAME)
        canvas.line(0.0, base - f.ascent(FRAME) - 4.0, w, base - f.ascent(FRAME) - 4.0,
                    Ink(0.5, grey=60))
        canvas.text(0.0, base, f"{PROGRAM} {self.version}", FRAME)
        page_text = f"page {number} of {count}"
        canvas.text(w, base, page_text, FRAME, "right")
        middle = f"inputs SHA-256 {self.digest[:16]}…"
        left_end = f.width(f"{PROGRAM} {self.version}", FRAME)
        room = w - left_end - f.width(page_text, FRAME)
        if f.width(middle, FRAME) + 24.0 < room:
            canvas.text(left_end + room / 2.0, base, middle, FRAME, "center")


# Content ---------------------------------------------------------------------
SOLUTION_BY_KEY: Final = {c.key: c for c in SOLUTION_COLUMNS}
TEMPLATE_BY_KEY: Final = {c.key: c for c in TEMPLATE_COLUMNS}

SECTIONS: Final = (
    ("summary", "Summary: the question and the answer"),
    ("inputs", "Inputs"),
    ("table1", "Vehicle templates (Table 1)"),
    ("plots", "Plots over the roll (Figs 3–6)"),
    ("table2", "Ejection solutions (Table 2), near misses, candidates and bands"),
    ("views", "Top and side view of each solution"),
    ("uncertainty", "How sure: Monte Carlo over the uncertain inputs"),
    ("method", "Method and the interpretations this program makes"),
    ("audit", "Audit"),
)
"""The report's sections in order: (anchor, contents entry)."""

MC_DRAWS: Final = 2000
MC_SEED: Final = 1
"""The report's Monte Carlo: a fixed seed, so the same case gives the same report."""

KV_COLS: Final = (Col(align="left", wrap=True), Col(align="left"), Col(align="right"),
                  Col(align="left"))
"""Input tables: quantity, symbol, value, unit."""


def build_blocks(report: Report) -> list[Block]:
    """The report's content in order: summary, inputs, Table 1, plots, Table 2,
    the views of each solution, the method and the audit block."""
    blocks: list[Block] = []
    blocks += summary_section(report)
    blocks += [PageBreak(), *inputs_section(report)]
    blocks += table1_section(report)
    blocks += [PageBreak(), *plots_section(report)]
    blocks += [PageBreak(), *solutions_section(report)]
    blocks += views_section(report)
    blocks += uncertainty_section(report)
    blocks += [PageBreak(), *method_section(report)]
    blocks += audit_section(report)
    return blocks


def _header(col: Column, system: UnitSystem, word: str | None = None) -> tuple[str, ...]:
    """A column's header lines: an optional word, the symbol, the unit in brackets."""
    unit = col.unit(system)
    return ((word,) if word else ()) + (col.symbol,) + ((f"({unit})",) if unit else ())


def _plural(n: int, word: str, many: str | None = None) -> str:
    return f"{n} {word}" if n == 1 else f"{n} {many or word + 's'}"


def _near_misses(report: Report, limit: int | None = None) -> list[Minimum]:
    ranked = sorted(report.result.near_misses, key=lambda m: m.miss)
    return ranked[:limit] if limit is not None else ranked


def near_miss_table(report: Report, misses: Sequence[Minimum], caption: str) -> Table:
    """Local minima of the miss that are not solutions."""
    length = report.unit("length")
    cols = (Col(("#",)), Col(("roll", "number")), Col(("t", "(s)")),
            Col(("miss", f"({length})")), Col(("μ*",)),
            Col(("computed POR", f"x ({length})")), Col(("", f"y ({length})")))
    rows = [[str(i), format_number(abs(m.roll_number), 3), format_number(m.t, 4),
             report.show(m.miss, "length", 1), format_number(m.mu_slide, 3),
             report.show(m.rest_x, "length", 1), report.show(m.rest_y, "length", 1)]
            for i, m in enumerate(misses, 1)]
    return Table(cols, rows, caption=caption, stretch=False)


def summary_table(report: Report) -> Table:
    """The answers, one row per solution."""
    s, c = report.system, SOLUTION_BY_KEY
    keys = [("t", None), ("vehicle_speed", "vehicle"), ("ejection_speed", "ejection"),
            ("launch_angle", "launch"), ("vertical_landing_speed", "landing"),
            ("air_distance", None), ("slide_distance", None), ("mu_slide", None)]
    cols = [Col(("#",)), Col(("roll", "number")), Col(("θ", "(roll #)"))]
    cols += [Col(_header(c[k], s, word)) for k, word in keys]
    rows = []
    for i, e in enumerate(report.result.solutions, 1):
        rows.append([str(i), format_number(abs(e.roll_number), 2), c["roll"].text(e, s)]
                    + [c[k].text(e, s) for k, _ in keys])
    return Table(cols, rows, caption="The ejection solutions", zebra=True)


def solution_sentence(report: Report, index: int, e: Ejection) -> str:
    """One solution in words, with every number of the summary table."""
    s, c = report.system, SOLUTION_BY_KEY

    def v(key: str) -> str:
        return c[key].text(e, s)

    length, speed = report.unit("length"), report.unit("road_speed")
    beta = s.from_si(e.launch_angle, "angle")
    beta_text = format_number(abs(beta), c["launch_angle"].decimals)
    if float(beta_text) == 0.0:
        launch = "horizontally"
    else:
        launch = f"{beta_text}° {'above' if beta > 0 else 'below'} the horizontal"
    vz = format_number(abs(s.from_si(e.vertical_landing_speed, "road_speed")), 1)
    if math.isfinite(e.slide_distance):
        slide = (f"slid {v('slide_distance')} {length} (friction μ* = {v('mu_slide')}) to a "
                 f"point of rest {v('miss')} {length} from the actual one")
    else:
        slide = f"did not slide; the landing point is {v('miss')} {length} from the point of rest"
    return (f"**Solution {index}: ejection at {format_number(abs(e.roll_number), 2)} rolls** "
            f"({v('roll')} rolls, {v('roll_angle')}°), {v('t')} s after the trip, with the "
            f"vehicle {v('vehicle_distance')} {length} along its path at "
            f"{v('vehicle_speed')} {speed}. The occupant left at {v('ejection_speed')} {speed} "
            f"{launch}, flew at most {v('max_height')} {length} above the ground, landed with "
            f"a vertical speed of {vz} {speed} after {v('air_distance')} {length} in the air "
            f"and {slide}.")


def vehicle_sentence(report: Report) -> str:
    """Trip speed, roll time, distance, rolls and direction."""
    v, case = report.result.vehicle, report.case
    return (f"Trip speed **{report.show(v.trip_speed, 'road_speed', 1, True)}**, roll time "
            f"**{report.show(v.roll_time, 'time', 2, True)}**, roll distance "
            f"{report.show(v.roll_distance, 'length', 1, True)}, "
            f"{format_number(abs(v.total_roll) / (2 * math.pi), 2)} rolls, "
            f"{direction_name(v.roll_direction)}; drag factor "
            f"{exact_text(case.vehicle.drag_factor)}.")


def kappa_sentence(report: Report) -> str:
    """Whether κ is applied, and its value."""
    v = report.result.vehicle
    total = format_number(math.degrees(v.total_roll), 1)
    integral = format_number(math.degrees(v.integrated_roll), 1)
    if report.case.vehicle.scale_roll_rate:
        return (f"Roll-rate scale κ = {v.roll_rate_scale_eq10:.5f} (Eq 10, applied): the roll "
                f"from the first to the last template, {total}°, over the integral of the "
                f"unscaled roll rate, {integral}°.")
    return (f"Roll-rate scale κ is off (κ = 1); Eq 10 would give "
            f"{v.roll_rate_scale_eq10:.5f} ({total}° over {integral}°).")


def path_sentence(report: Report) -> str:
    """Where the model's path ends against the last template."""
    v = report.result.vehicle
    apart = math.hypot(v.path_end_x - v.rest_x, v.path_end_y - v.rest_y)
    model = report.case.vehicle.path_model
    return (f"Path model {model}: the model's path ends at "
            f"{report.point(v.path_end_x, v.path_end_y)}, the last template is at "
            f"{report.point(v.rest_x, v.rest_y)}, "
            f"{report.show(apart, 'length', 1, True)} apart.")


def summary_section(report: Report) -> list[Block]:
    """Page 1: the case, the question, the answer, the vehicle, the contents."""
    res, case = report.result, report.case
    tol = report.show(case.rest.tolerance, "length", 1, True)
    out: list[Block] = [
        Anchor("summary"),
        Paragraph(report.title, TITLE, after=3.0),
        Paragraph(f"Occupant trajectory report · {PROGRAM} {report.version} · "
                  f"{report.date_text}", Style(9.0, grey=70), after=8.0),
        heading("The question", H2, before=2.0),
        Paragraph(f"At what moment of the rollover could the occupant have been ejected and "
                  f"still come to rest where they were found, at "
                  f"{report.point(case.rest.x, case.rest.y)} within {tol}? For each such "
                  "moment: how fast was the vehicle going, how fast and at what angle did the "
                  "occupant leave it, how hard did they land, and how far did they fly and "
                  "slide?"),
    ]
    n = len(res.solutions)
    if n:
        out.append(heading(f"The answer: {_plural(n, 'ejection solution')}", H2))
        out.append(summary_table(report))
        for i, e in enumerate(res.solutions, 1):
            out.append(Paragraph(solution_sentence(report, i, e), after=5.0))
        near = _near_misses(report, 3)
        if near:
            length = report.unit("length")
            items = "; ".join(f"{format_number(abs(m.roll_number), 2)} rolls (misses by "
                              f"{report.show(m.miss, 'length', 1)} {length})" for m in near)
            out.append(Paragraph(f"Closest rejected minima, not solutions: {items}."))
    else:
        out.append(heading("The answer: no ejection solution", H2))
        out.append(Paragraph(f"**There is no solution: no ejection time brings the occupant "
                             f"to rest within {tol} of the point of rest.**"))
        near = _near_misses(report, 3)
        if near:
            out.append(Paragraph("The closest near misses (local minima of the miss distance "
                                 "larger than the tolerance) are:"))
            out.append(near_miss_table(report, near, "Closest near misses (not solutions)"))
        else:
            out.append(Paragraph("The miss distance has no local minimum at any admissible "
                                 "ejection time."))
    out.append(heading("The vehicle", H2))
    out.append(Paragraph(vehicle_sentence(report)))
    lc, lb = len(res.longitudinal_candidates), len(res.longitudinal_bands)
    ac, ab = len(res.lateral_candidates), len(res.lateral_bands)
    out.append(Paragraph(f"Along the road {_plural(lc, 'candidate ejection time')} in "
                         f"{_plural(lb, 'band')}, across it {_plural(ac, 'candidate')} in "
                         f"{_plural(ab, 'band')} (Figs 5 and 6); a solution must match both "
                         "at once."))
    out.append(heading("Contents", H2))
    out.append(Contents([(a, t) for a, t in SECTIONS
                         if a != "uncertainty" or report.case.uncertainty]))
    out.append(Paragraph(f"Inputs SHA-256: {report.digest}", MONO, before=6.0))
    return out


def _kv_rows(rows: Iterable[tuple[str, str, str, str]]) -> list[list[str]]:
    return [list(r) for r in rows]


def template_inputs_exact(report: Report) -> bool:
    """Whether Table 1 shows every template input exactly as the case holds it."""
    for row in case_to_dict(report.case)["templates"]:
        for key, value in row.items():
            decimals = TEMPLATE_BY_KEY[key].decimals
            if not math.isfinite(value) or abs(round(value, decimals) - value) > 1e-9 * max(
                    1.0, abs(value)):
                return False
    return True


def inputs_section(report: Report) -> list[Block]:
    """Every input of the case, as the case holds it, in its units."""
    case, s = report.case, report.system
    data = case_to_dict(case)
    veh, occ = data["vehicle"], data["occupant"]
    length, rate = s.label("length"), s.label("rate")
    res = report.result
    units = {"us": "US customary: lengths in ft, vehicle and occupant speeds in mph",
             "si": "SI: lengths in m, vehicle and occupant speeds in km/h"}[case.units]
    vehicle = Table(KV_COLS, _kv_rows([
        ("drag factor (Eqs 1–5)", "μ", exact_text(veh["drag_factor"]), ""),
        ("height of the centre of mass", "z₀", exact_text(veh["cg_height"]), length),
        ("roll rate at trip", "θ̇₀", exact_text(veh["initial_roll_rate"]), rate),
        ("yaw rate at trip", "ψ̇₀", exact_text(veh["initial_yaw_rate"]), rate),
        ("length (for the drawings only)", "", exact_text(veh["length"]), length),
        ("width (for the drawings only)", "", exact_text(veh["width"]), length),
    ]), caption="Vehicle", zebra=False, keep=True)
    kappa = (f"applied, {res.vehicle.roll_rate_scale_eq10:.5f}" if case.vehicle.scale_roll_rate
             else "off (1)")
    given = "Δs and y" if case.path_input != "xy" else "x and y"
    options = Table(KV_COLS, _kv_rows([
        ("path model (Eqs 6–9)", "", case.vehicle.path_model, ""),
        ("roll-rate scale (Eq 10)", "κ", kappa, ""),
        ("template positions given as", "", given, ""),
        ("number of templates", "", str(len(case.templates)), ""),
        ("units", "", case.units.upper(), ""),
    ]), caption="Model options", zebra=False, keep=True)
    o = case.occupant
    occupant = Table(KV_COLS, _kv_rows([
        ("seat forward of the CG", "χ", exact_text(occ["chi"]), length),
        ("seat to the left of the CG", "ρ cos φ", exact_text(s.from_si(o.lateral, "length")),
         length),
        ("seat above the CG", "ρ sin φ", exact_text(s.from_si(o.height, "length")), length),
        ("seat radius", "ρ", exact_text(occ["rho"]), length),
        ("seat angle", "φ", exact_text(occ["phi"]), "deg"),
        ("fore–aft speed in the vehicle", "χ̇", exact_text(occ["chi_dot"]), s.label("speed")),
        ("travel to the portal (Eq 30)", "γ", exact_text(occ["gamma"]), length),
        ("portal", "", f"{o.portal} side (Eq {27 if o.portal == 'leading' else 28})", ""),
    ]), caption="Occupant", zebra=False, keep=True)
    slide = Table(KV_COLS, _kv_rows([
        ("least occupant–ground friction", "μ_min", exact_text(data["slide"]["mu_min"]), ""),
        ("greatest occupant–ground friction", "μ_max", exact_text(data["slide"]["mu_max"]),
         ""),
    ]), caption="Slide (Eq 38)", zebra=False, keep=True)
    rest = Table(KV_COLS, _kv_rows([
        ("along the road", "x", exact_text(data["rest"]["x"]), length),
        ("to the left", "y", exact_text(data["rest"]["y"]), length),
        ("match tolerance", "", exact_text(data["rest"]["tolerance"]), length),
    ]), caption="Occupant's point of rest", zebra=False, keep=True)
    out: list[Block] = [
        Anchor("inputs"), heading("Inputs", before=0.0),
        Paragraph(f"{units}; angles in degrees; roll angles in roll numbers (1 roll = 360°, "
                  "negative when the left side leads). Values are shown as the case holds "
                  "them; the audit block's SHA-256 is computed from exactly these inputs."),
        Row([(0.5, [vehicle, options, slide]), (0.5, [occupant, rest])]),
    ]
    if template_inputs_exact(report):
        out.append(Paragraph("Table 1 below shows every template input (the columns "
                             f"{'Δs' if case.path_input != 'xy' else 'x'}, y, θ and ψ) "
                             "exactly as entered.", after=6.0))
    else:
        lead = "x" if case.path_input == "xy" else "ds"
        cols = (Col(("#",)), Col((TEMPLATE_BY_KEY[lead].symbol, f"({length})")),
                Col(("y", f"({length})")), Col(("θ", "(roll #)")), Col(("ψ", "(deg)")))
        rows = [[str(i), exact_text(row[lead]), exact_text(row["y"]), exact_text(row["roll"]),
                 exact_text(row["yaw"])] for i, row in enumerate(data["templates"])]
        out.append(Table(cols, rows, caption="Templates as entered (Table 1 rounds them)",
                         stretch=False))
    return out


def table1_section(report: Report) -> list[Block]:
    """Table 1 in the paper's layout with its Σ row, then the vehicle summary."""
    res, case, s = report.result, report.case, report.system
    v = res.vehicle
    cols = template_columns(case.path_input)
    sigma = table1_sum_texts(cols, v, s)
    rows = [[c.text(row, s) for c in cols] for row in res.templates]
    table = Table([Col(_header(c, s)) for c in cols], rows, footer=[sigma],
                  caption="Table 1: vehicle templates (θ̇ and ψ̇ are backward differences, "
                          "before κ; Σ: roll time and roll distance)")
    return [
        Anchor("table1"), heading("Vehicle templates (Table 1)"),
        table,
        Paragraph(f"{vehicle_sentence(report)} {kappa_sentence(report)} "
                  f"{path_sentence(report)}", SMALL),
    ]


def _solution_marks(report: Report) -> list[Mark]:
    return [Mark(abs(e.roll_number), str(i)) for i, e in enumerate(report.result.solutions, 1)]


def _roll_axis(report: Report) -> tuple[str, tuple[float, float]]:
    res = report.result
    end = float(np.nanmax(np.abs(res.curves.roll_number))) if res.curves.t.size else 1.0
    side = "left-side leading" if res.vehicle.roll_direction < 0 else "right-side leading"
    return f"roll number at ejection, |θ|/360° (rolls; {side})", (0.0, max(end, 1e-6))


PLOT_HEIGHT: Final = 222.0
"""Height of each plot area on the plot pages [pt]."""


def roll_rate_chart(report: Report) -> Chart:
    """Fig 3: the roll rate at the templates and interpolated, with and without κ."""
    res, s = report.result, report.system
    c = res.curves
    x = np.abs(c.roll_number)
    rate = s.factor("rate")
    kappa = res.vehicle.roll_rate_scale
    series = []
    if abs(kappa - 1.0) > 1e-12:
        series.append(Series(x, c.roll_rate_unscaled / rate, "θ̇ interpolated, before κ",
                             Ink(0.8, (3.0, 2.0), grey=110)))
    series.append(Series(x, c.roll_rate / rate, f"κθ̇ interpolated (κ = {kappa:.5f})", SOLID))
    series.append(Series(np.array([abs(r.roll_number) for r in res.templates]),
                         np.array([r.roll_rate for r in res.templates]) / rate,
                         "θ̇ at the templates (Table 1)", marker="square", fill=None, size=4.5))
    xlabel, xr = _roll_axis(report)
    return Chart("Fig 3 — Roll rate", xlabel, f"roll rate ({s.label('rate')})", series,
                 height=PLOT_HEIGHT, xrange=xr, marks=_solution_marks(report))


def yaw_chart(report: Report) -> Chart:
    """Fig 4: yaw (left axis) and yaw rate (right axis)."""
    res, s = report.result, report.system
    c = res.curves
    x = np.abs(c.roll_number)
    tx = np.array([abs(r.roll_number) for r in res.templates])
    angle, rate = s.factor("angle"), s.factor("rate")
    series = [
        Series(x, c.yaw / angle, "yaw ψ (left axis)", SOLID),
        Series(tx, np.array([r.yaw for r in res.templates]) / angle, "ψ at the templates",
               marker="square", fill=0, size=4.0),
        Series(x, c.yaw_rate / rate, "yaw rate ψ̇ (right axis)", DASH, right=True),
        Series(tx, np.array([r.yaw_rate for r in res.templates]) / rate,
               "ψ̇ at the templates", marker="triangle", fill=None, size=5.0, right=True),
    ]
    xlabel, xr = _roll_axis(report)
    return Chart("Fig 4 — Yaw and yaw rate", xlabel, f"yaw ψ ({s.label('angle')})", series,
                 height=PLOT_HEIGHT, ylabel_right=f"yaw rate ψ̇ ({s.label('rate')})",
                 xrange=xr, marks=_solution_marks(report))


def por_chart(report: Report, axis: str) -> Chart:
    """Fig 5 (``axis`` "x") or Fig 6 ("y"): landing and points of rest over the roll."""
    res, case, s = report.result, report.case, report.system
    c = res.curves
    x = np.abs(c.roll_number)
    k = s.factor("length")
    length = s.label("length")
    rest = (case.rest.x if axis == "x" else case.rest.y) / k
    xlabel, xr = _roll_axis(report)
    cands = res.longitudinal_candidates if axis == "x" else res.lateral_candidates
    bands = res.longitudinal_bands if axis == "x" else res.lateral_bands
    sols = res.solutions
    series = [
        Series(x, getattr(c, f"vehicle_{axis}") / k, "vehicle CG", THIN_GREY),
        Series(x, getattr(c, f"land_{axis}") / k, "landing point", DOT),
        Series(x, getattr(c, f"por_min_{axis}") / k, f"POR, μ_min = {case.slide.mu_min:g}",
               SOLID),
        Series(x, getattr(c, f"por_max_{axis}") / k, f"POR, μ_max = {case.slide.mu_max:g}",
               DASH),
        Series(np.array(xr), np.array([rest, rest]),
               f"actual POR, {axis} = {format_number(rest, 1)} {length}", DASH_DOT),
        Series(np.array([abs(cd.roll_number) for cd in cands]), np.full(len(cands), rest),
               "candidates", marker="circle", fill=None, size=5.0),
        Series(np.array([abs(e.roll_number) for e in sols]),
               np.array([(e.rest_x if axis == "x" else e.rest_y) / k for e in sols]),
               "solutions (computed POR at μ*)", marker="star", fill=0, size=8.5,
               edge=Ink(0.4), halo=True, texts=[str(i) for i in range(1, len(sols) + 1)]),
    ]
    if axis == "x":
        title, ylabel = "Fig 5 — Longitudinal: along the road", f"x, along the road ({length})"
    else:
        title, ylabel = "Fig 6 — Lateral: across the road", f"y, to the left ({length})"
    spans = [Span(abs(b.start_roll_number), abs(b.end_roll_number)) for b in bands]
    return Chart(title, xlabel, ylabel, series, height=PLOT_HEIGHT, xrange=xr, spans=spans,
                 span_label="band: actual POR between the two POR curves",
                 marks=_solution_marks(report))


def plots_section(report: Report) -> list[Block]:
    """Figs 3–6, two to a page."""
    res = report.result
    note = ("Gaps are roll angles at which no ejection is possible (the portal faces the "
            "ground or the seat is below it). Dotted vertical lines mark the solutions."
            if res.solutions else
            "Gaps are roll angles at which no ejection is possible (the portal faces the "
            "ground or the seat is below it). There is no solution to mark.")
    return [
        Anchor("plots"), heading("Plots over the roll (Figs 3–6)", before=0.0),
        Paragraph(note, SMALL, after=6.0),
        roll_rate_chart(report), yaw_chart(report), PageBreak(),
        por_chart(report, "x"), por_chart(report, "y"),
    ]


def solutions_section(report: Report) -> list[Block]:
    """Table 2 with every column, the near misses, the candidates and the bands."""
    res, case, s = report.result, report.case, report.system
    out: list[Block] = [
        Anchor("table2"), heading("Ejection solutions (Table 2)", before=0.0),
        Paragraph(f"Point of rest {report.point(case.rest.x, case.rest.y)}, tolerance "
                  f"{report.show(case.rest.tolerance, 'length', 1, True)}, occupant–ground "
                  f"friction μ_slide from {case.slide.mu_min:g} to {case.slide.mu_max:g}."),
    ]
    if res.solutions:
        cols = [Col(("#",))] + [Col(_header(c, s)) for c in SOLUTION_COLUMNS]
        rows = [[str(i)] + [c.text(e, s) for c in SOLUTION_COLUMNS]
                for i, e in enumerate(res.solutions, 1)]
        out.append(Table(cols, rows, caption="Table 2: ejection solutions"))
        names = "; ".join(f"{c.symbol}: {c.name}" for c in SOLUTION_COLUMNS)
        out.append(Paragraph(f"Columns — {names}.", SMALL))
        out.append(Paragraph(f"Roll numbers and angles are magnitudes; the roll is "
                             f"{direction_name(res.vehicle.roll_direction)}. The column "
                             "v_z,land is the vertical speed at landing (the paper's Table 2 "
                             "prints it under v_z,eject).", SMALL, after=8.0))
    else:
        out.append(Paragraph(f"**There is no solution:** no ejection time brings the occupant "
                             f"to rest within "
                             f"{report.show(case.rest.tolerance, 'length', 1, True)} of the "
                             "point of rest.", after=8.0))
    out.append(heading("Near misses", H2))
    if res.near_misses:
        out.append(Paragraph("Local minima of the miss distance D(t) larger than the "
                             "tolerance, by time. None of them is a solution.", SMALL))
        out.append(near_miss_table(report, res.near_misses, "Rejected minima (near misses)"))
    else:
        out.append(Paragraph("The miss distance has no other local minimum."))
    out.append(heading("Candidates and bands (Figs 5 and 6)", H2))
    along = [[str(i), format_number(abs(b.start_roll_number), 3),
              format_number(abs(b.end_roll_number), 3), f"{format_number(b.start, 4)}–"
              f"{format_number(b.end, 4)}"] for i, b in enumerate(res.longitudinal_bands, 1)]
    across = [[str(i), format_number(abs(b.start_roll_number), 3),
               format_number(abs(b.end_roll_number), 3), f"{format_number(b.start, 4)}–"
               f"{format_number(b.end, 4)}"] for i, b in enumerate(res.lateral_bands, 1)]
    if along or across:
        band_cols = (Col(("along the road (x)", "band")), Col(("", "from", "(roll #)")),
                     Col(("", "to", "(roll #)")), Col(("", "t", "(s)")))
        out.append(_side_by_side(
            band_cols, along, across, "across the road (y)",
            "Bands: ejection times at which the actual point of rest lies between the μ_min "
            "and μ_max curves"))
    for label, cands in (("Along the road (x)", res.longitudinal_candidates),
                         ("Across the road (y)", res.lateral_candidates)):
        items = "; ".join(f"{format_number(abs(cd.roll_number), 3)} ({format_number(cd.t, 4)} s, "
                          f"μ {format_number(cd.mu_slide, 2)})" for cd in cands)
        out.append(Paragraph(f"**{label}, {_plural(len(cands), 'candidate')}** (roll number, "
                             f"time, the μ of the curve that meets the actual point of rest)"
                             f"{': ' + items if items else ''}.", SMALL))
    if not (res.longitudinal_bands or res.lateral_bands or res.longitudinal_candidates
            or res.lateral_candidates):
        out.append(Paragraph("No point-of-rest curve meets the actual point of rest along "
                             "either axis."))
    return out


def _side_by_side(cols: Sequence[Col], left: Sequence[Sequence[str]],
                  right: Sequence[Sequence[str]], right_label: str, caption: str) -> Table:
    """One table holding two lists side by side (``cols`` twice), split as one."""
    second = [dataclasses.replace(cols[0], header=(right_label, *cols[0].header[1:])),
              *cols[1:]]
    blank = [""] * len(cols)
    rows = [[*(left[k] if k < len(left) else blank), *(right[k] if k < len(right) else blank)]
            for k in range(max(len(left), len(right)))]
    return Table([*cols, *second], rows, caption=caption, stretch=False)


def _outline(report: Report, x: float, y: float, yaw: float) -> tuple[FloatArray, FloatArray]:
    """The vehicle's outline and heading line at (x, y) [m], yaw [rad], in display units."""
    k = 1.0 / report.system.factor("length")
    v = report.case.vehicle
    local = np.array([[0.5, 0.5], [-0.5, 0.5], [-0.5, -0.5], [0.5, -0.5], [0.5, 0.5],
                      [np.nan, np.nan], [0.0, 0.0], [0.5, 0.0]]) * [v.length, v.width]
    c, s = math.cos(yaw), math.sin(yaw)
    return (k * (x + c * local[:, 0] - s * local[:, 1]),
            k * (y + s * local[:, 0] + c * local[:, 1]))


def _scene_series(report: Report, e: Ejection) -> list[Series]:
    """Everything the top view draws, in display units."""
    res, case = report.result, report.case
    k = 1.0 / report.system.factor("length")
    first, last = res.templates[0], res.templates[-1]
    path = e.flight_path(61)
    a = e.rest_for(case.slide.mu_min)
    b = e.rest_for(case.slide.mu_max)
    ring = np.linspace(0.0, 2.0 * np.pi, 97)
    tol = case.rest.tolerance
    series = [
        Series(np.array([a[0], b[0]]) * k, np.array([a[1], b[1]]) * k,
               f"POR for μ {case.slide.mu_min:g}–{case.slide.mu_max:g}",
               Ink(3.2, grey=195)),
        Series(res.curves.vehicle_x * k, res.curves.vehicle_y * k, "vehicle path (model)",
               THIN_GREY),
        Series(*_outline(report, first.x, first.y, first.yaw), "vehicle at trip",
               Ink(0.7, grey=90)),
        Series(*_outline(report, last.x, last.y, last.yaw), "vehicle at rest (last template)",
               Ink(0.8, (2.5, 1.5), grey=60)),
        Series(*_outline(report, e.vehicle_x, e.vehicle_y, e.yaw), "vehicle at ejection",
               Ink(1.3)),
        Series(np.array([r.x for r in res.templates]) * k,
               np.array([r.y for r in res.templates]) * k, "templates", marker="dot",
               size=2.6, fill=0, edge=Ink(0.3), texts=[str(r.point) for r in res.templates]),
        Series(path[:, 0] * k, path[:, 1] * k, "flight", SOLID),
    ]
    if math.isfinite(e.rest_x) and math.isfinite(e.rest_y):
        series.append(Series(np.array([path[-1, 0], e.rest_x]) * k,
                             np.array([path[-1, 1], e.rest_y]) * k, "slide at μ*", DASH))
        series.append(Series(np.array([e.rest_x * k]), np.array([e.rest_y * k]),
                             "computed POR (μ*)", marker="cross", size=6.0, edge=Ink(1.1)))
    series += [
        Series(np.array([path[-1, 0] * k]), np.array([path[-1, 1] * k]), "landing",
               marker="circle", fill=0, size=3.5),
        Series((case.rest.x + tol * np.cos(ring)) * k, (case.rest.y + tol * np.sin(ring)) * k,
               "tolerance circle", Ink(0.9, (0.01, 1.8), round=True)),
        Series(np.array([case.rest.x * k]), np.array([case.rest.y * k]), "actual POR",
               marker="plus", size=8.0, edge=Ink(1.1)),
    ]
    return series


def top_view(report: Report, e: Ejection, label: str) -> Chart:
    """The scene from above at one scale on both axes."""
    length = report.unit("length")
    return Chart(f"Top view — {label}", f"x, along the road ({length})",
                 f"y, to the left ({length})", _scene_series(report, e), equal=True,
                 height=165.0, min_height=120.0, after=6.0)


def detail_view(report: Report, e: Ejection) -> Chart:
    """The point of rest close up: the μ segment, μ*, the tolerance circle."""
    case = report.case
    k = 1.0 / report.system.factor("length")
    length = report.unit("length")
    cx, cy = case.rest.x, case.rest.y
    half = 3.0 * case.rest.tolerance
    if math.isfinite(e.rest_x) and math.isfinite(e.rest_y):
        half = max(half, 1.3 * math.hypot(e.rest_x - cx, e.rest_y - cy))
    series = [s for s in _scene_series(report, e) if s.label not in ("templates",)]
    for s in series:
        s.legend = False
    window = ((cx - half) * k, (cx + half) * k, (cy - half) * k, (cy + half) * k)
    return Chart("Detail at the point of rest", f"x ({length})", f"y ({length})", series,
                 equal=True, height=175.0, min_height=120.0, window=window, after=4.0)


def side_view(report: Report, e: Ejection) -> Chart:
    """Height over the horizontal distance along the flight, then the slide."""
    k = 1.0 / report.system.factor("length")
    length = report.unit("length")
    path = e.flight_path(81)
    along = np.hypot(path[:, 0] - path[0, 0], path[:, 1] - path[0, 1]) * k
    z = path[:, 2] * k
    land = float(along[-1])
    slides = math.isfinite(e.slide_distance)
    end = land + (e.slide_distance * k if slides else 0.0)
    h_max = e.max_height * k
    series = [
        Series(np.array([min(0.0, float(along.min())), end]), np.zeros(2), "ground",
               Ink(0.6, grey=120)),
        Series(along, z, "flight", SOLID),
        Series(np.array([0.0, land]), np.array([h_max, h_max]),
               f"h_max = {format_number(h_max, 2)} {length}", Ink(0.7, (2.0, 2.0))),
        Series(np.array([0.0]), np.array([float(z[0])]), "ejection", marker="circle",
               fill=None, size=5.0),
        Series(np.array([land]), np.array([0.0]), "landing", marker="circle", fill=0,
               size=4.0),
    ]
    if slides:
        series.insert(2, Series(np.array([land, end]), np.zeros(2), "slide at μ*",
                                Ink(1.8, (4.5, 2.2))))
        series.append(Series(np.array([end]), np.array([0.0]), "point of rest",
                             marker="cross", size=6.0, edge=Ink(1.1)))
    return Chart("Side view — height along the flight", f"horizontal distance from the "
                 f"ejection point ({length})", f"height ({length})", series, height=130.0,
                 aspect_note=True, after=4.0)


def numbers_table(report: Report, e: Ejection) -> Table:
    """All of Table 2's numbers for one ejection, and where things are."""
    s = report.system
    case = report.case
    items = []
    for c in SOLUTION_COLUMNS:
        unit = c.unit(s)
        value = c.text(e, s)
        items.append((f"{c.name} ({c.symbol})",
                      f"{value} {unit}" if unit and c.quantity != "roll" else value))
    k = 1.0 / s.factor("length")
    length = s.label("length")
    items += [
        ("vehicle CG at ejection", report.point(e.vehicle_x, e.vehicle_y)),
        ("ejection point (x, y, z)",
         f"({format_number(e.eject_x * k, 1)}, {format_number(e.eject_y * k, 1)}, "
         f"{format_number(e.eject_z * k, 2)}) {length}"),
        ("radial speed out of the portal (Eq 32)", report.show(e.radial_speed, "road_speed",
                                                                1, True)),
        ("time in the air", f"{format_number(e.air_time, 3)} s"),
        ("landing point", report.point(e.land_x, e.land_y)),
        ("computed point of rest at μ*", report.point(e.rest_x, e.rest_y)),
        ("actual point of rest", report.point(case.rest.x, case.rest.y)),
    ]
    half = (len(items) + 1) // 2
    left, right = items[:half], items[half:]
    right += [("", "")] * (len(left) - len(right))
    rows = [[a, b, c, d] for (a, b), (c, d) in zip(left, right, strict=True)]
    cols = (Col(align="left", wrap=True), Col(align="right"), Col(align="left", wrap=True),
            Col(align="right"))
    return Table(cols, rows, caption="The numbers of this ejection", keep=True)


def ejection_page(report: Report, e: Ejection, title: str, label: str) -> list[Block]:
    """One ejection: top view, side view with the detail, its numbers."""
    return [
        heading(title, H2, before=0.0),
        top_view(report, e, label),
        Row([(0.62, [side_view(report, e)]), (0.38, [detail_view(report, e)])], after=2.0),
        numbers_table(report, e),
    ]


def views_section(report: Report) -> list[Block]:
    """A page per solution; without any, the closest near miss marked as not one."""
    res = report.result
    out: list[Block] = []
    for i, e in enumerate(res.solutions, 1):
        out.append(PageBreak())
        if i == 1:
            out.append(Anchor("views"))
        rolls = format_number(abs(e.roll_number), 2)
        out += ejection_page(report, e, f"Solution {i}: ejection at {rolls} rolls "
                             f"(t = {format_number(e.t, 4)} s)", f"solution {i}")
    if not res.solutions:
        out += [PageBreak(), Anchor("views")]
        near = _near_misses(report, 1)
        closest = res.ejection_at(near[0].t) if near else None
        if closest is None:
            out += [heading("Top and side views", before=0.0),
                    Paragraph("There is no solution and no near miss to draw.")]
        else:
            rolls = format_number(abs(near[0].roll_number), 2)
            miss = report.show(near[0].miss, "length", 1, True)
            out += ejection_page(report, closest, f"There is no solution. Drawn for "
                                 f"reference: the closest near miss, at {rolls} rolls",
                                 f"closest near miss at {rolls} rolls, NOT a solution: its "
                                 f"point of rest misses the actual one by {miss}")
    return out


def _window_text(report: Report) -> str:
    windows = report.result.windows
    if not windows:
        return "This case has no admissible ejection time."
    parts = [f"{format_number(report.rolls(a), 2)}–{format_number(report.rolls(b), 2)}"
             for a, b in windows]
    return (f"This case has {_plural(len(windows), 'admissible window')}, in rolls: "
            f"{', '.join(parts)}.")


def method_section(report: Report) -> list[Block]:
    """How the numbers are found, in this project's words, and every choice it makes."""
    case, res = report.case, report.result
    v = res.vehicle
    length = report.unit("length")
    tol = report.show(case.rest.tolerance, "length", 1, True)
    mu_min, mu_max = f"{case.slide.mu_min:g}", f"{case.slide.mu_max:g}"
    polyline_model = case.vehicle.path_model == "polyline"
    steps = [
        ("Vehicle motion (Eqs 1–10).",
         "The templates place the vehicle on the scene diagram: the distance travelled since "
         "the previous template, the lateral position, the roll and the yaw. One drag factor "
         "acting over the whole roll distance gives the speed at trip (Eq 1) and the time to "
         "rest (Eq 3); the vehicle slows at a constant rate, so the time at each template "
         "follows from how far along the path it is (Eqs 4–5). Between templates the path "
         "angle, roll and yaw change linearly with time, and the centre of mass is found by "
         "integrating speed and path angle (Eqs 6–9). Roll and yaw rates are the change "
         "between neighbouring templates over the time between them; the roll rate is "
         "scaled by the factor κ of Eq 10."),
        ("The occupant inside the vehicle (Eqs 11–23).",
         "The seat is a fixed point in the vehicle, given by χ, ρ and φ. Turning it with "
         "the vehicle's yaw and roll (Eq 18, and the seat offset this project writes as "
         "Eq 20) places it relative to the centre of mass; its velocity in the scene "
         "(Eq 13) adds the vehicle's own velocity, any motion of the occupant along the "
         "vehicle, and the rotation of the seat about the centre of mass (Eq 23)."),
        ("Leaving through the portal (Eqs 27–32).",
         "The chosen opening — on the side that leads the roll or on the trailing side — "
         "is clear of the ground for part of each turn only (Eqs 27–28). The occupant must "
         "travel γ inside the vehicle to reach it; how long the opening has been clear, and "
         "the most the roll can push them outward (Eqs 29–31), give an outward speed "
         "(Eq 32) that is added to the seat's velocity."),
        ("Flight and slide (Eqs 24–26, 33–38).",
         "From the seat's position at that moment (Eq 33) the occupant flies without air "
         "drag to the first contact with the ground (Eqs 24–26, 34–37). The horizontal "
         "speed is kept through the landing; the slide that follows runs along the "
         "direction of travel until friction stops it (Eq 38)."),
        ("Matching the point of rest.",
         "Every ejection time is tried, no more than a millisecond apart over the whole "
         "roll. For each one the program measures how far the computed points of rest are "
         "from the actual one; the times at which that distance has a local minimum within "
         "the tolerance are the solutions, each refined to a microsecond."),
    ]
    out: list[Block] = [Anchor("method"), heading("Method", before=0.0)]
    out.append(Paragraph(f"OTM applies the occupant trajectory model of {AUTHORS}, "
                         f"__{PAPER_TITLE}__, to this case. The equation numbers below are "
                         "the paper's. The program only computes; every input is the "
                         "reconstructionist's and is listed on the inputs page."))
    for i, (head, text) in enumerate(steps, 1):
        out.append(Paragraph(f"**{head}** {text}", bullet=f"{i}."))
    out.append(heading("Interpretations this program makes", H2))
    out.append(Paragraph("Where the paper leaves a choice open, the program settles it as "
                         "follows; the values are this case's.", after=4.0))
    path_text = (
        "The path model is polyline: the path angle is constant along each straight line "
        "between templates, so the path passes through every template. "
        if polyline_model else
        "The path model is interpolated, as in the paper: the path angle changes linearly "
        "in time, so the integrated path does not pass exactly through the templates. ")
    apart = math.hypot(v.path_end_x - v.rest_x, v.path_end_y - v.rest_y)
    path_text += (f"Here the path ends at {report.point(v.path_end_x, v.path_end_y)} and the "
                  f"last template is at {report.point(v.rest_x, v.rest_y)}, "
                  f"{report.show(apart, 'length', 1, True)} apart.")
    if not polyline_model:
        path_text += " The polyline model would make the path pass through every template."
    if case.vehicle.scale_roll_rate:
        kappa_text = (f"κ = {v.roll_rate_scale_eq10:.5f} is applied: the roll from the first "
                      f"to the last template "
                      f"({format_number(math.degrees(v.total_roll), 1)}°) over the integral of "
                      f"the unscaled roll rate ({format_number(math.degrees(v.integrated_roll), 1)}"
                      "°). ")
    else:
        kappa_text = (f"κ is off: the roll rate is used as interpolated (κ = 1; Eq 10 would "
                      f"give {v.roll_rate_scale_eq10:.5f}). ")
    kappa_text += ("κ multiplies the roll rate wherever the model uses it (the rotation of "
                   "Eq 23 and Eqs 29 and 31); it changes neither the roll angle nor the yaw "
                   "rate.")
    choices = [
        ("Roll distance and path angle.",
         f"The roll distance is the sum of the templates' Δs "
         f"({report.show(v.roll_distance, 'length', 1, True)} here); a template's path angle "
         "is asin(Δy/Δs) when Δs and y are given, atan2(Δy, Δx) when x and y are."),
        ("Path model.", path_text),
        ("Roll-rate scale κ.", kappa_text),
        ("Admissible windows.",
         "An ejection is possible only while the portal's window of Eqs 27–28 is open and "
         "the seat is above the ground. Outside these windows there is no trajectory and "
         f"the curves of Figs 5 and 6 have gaps. {_window_text(report)}"),
        ("The μ segment and μ*.",
         f"For one ejection time, every friction from μ_min = {mu_min} to μ_max = {mu_max} "
         "gives a point of rest; together they form a segment along the landing direction. "
         "The miss D(t) is the distance from the actual point of rest to that segment, and "
         "μ* is the friction at the segment's point nearest to it. Slide and total distance "
         "are given at μ*; a μ* equal to μ_min or μ_max means the nearest point is an end of "
         "the segment."),
        ("Tolerance.",
         f"A solution is a local minimum of D(t) no larger than the tolerance, {tol} here. "
         "Larger minima are listed as near misses and never counted as solutions; a minimum "
         "at the edge of a window counts only if D there is within the tolerance."),
        ("Slide.",
         "If a landing is so steep that the base of the slide formula of Eq 38 is negative, "
         "the occupant does not slide (the base is not squared into a slide)."),
        ("Units.",
         f"The model computes in SI units with g = 9.80665 m/s²; the report shows the "
         f"case's units ({length} and {report.unit('road_speed')}). Roll numbers are "
         "|θ|/360°; the roll direction is named beside them."),
    ]
    for head, text in choices:
        out.append(Paragraph(f"**{head}** {text}", bullet="•"))
    out.append(heading("Reference", H2))
    out.append(Paragraph(f"{AUTHORS}: __{PAPER_TITLE}__. Piziali and Associates, Inc."))
    return out


def uncertainty_section(report: Report) -> list[Block]:
    """The Monte Carlo over the case's uncertainty block (none without one):
    the run kept with the case when it was made on these inputs, otherwise
    a seeded run of :data:`MC_DRAWS` draws made for the report."""
    case = report.case
    if not case.uncertainty:
        return []
    from core import CaseError
    from core.saved_run import is_current
    from core.uncertainty import baseline_candidates, run_uncertainty

    head: list[Block] = [PageBreak(), Anchor("uncertainty"),
                         heading("How sure: Monte Carlo over the uncertain inputs",
                                 before=0.0)]
    kept = case.uncertainty_results
    if kept is not None and is_current(case):
        mc = kept
        origin = (f"{mc.draws:,} variants of the case were drawn (seed {mc.seed}, the run "
                  "kept with the case; the same seed gives these numbers again)")
    else:
        try:
            mc = run_uncertainty(case, MC_DRAWS, MC_SEED)
        except CaseError as exc:
            return [*head, Paragraph("The case's uncertainty block cannot be used: "
                                     + "; ".join(str(p) for p in exc.problems))]
        origin = (f"{MC_DRAWS:,} variants of the case were drawn (seed {MC_SEED}, so the "
                  "same case always gives these numbers)")
        if kept is not None:
            origin += (f"; the run kept with the case ({kept.draws:,} draws, seed "
                       f"{kept.seed}) was made on other inputs and is not shown")
    keys = ", ".join(case.uncertainty)
    rows = []
    road, length = report.unit("road_speed"), report.unit("length")

    def spread(name: str, quantity: Quantity, decimals: int, cluster: Any) -> str:
        p = cluster.percentiles[name]
        values = [abs(v) if name == "roll_number" else v for v in (p.median, p.p05, p.p95)]
        if name == "roll_number":
            lo, hi = sorted(values[1:])
            return f"{values[0]:.3f} ({lo:.3f} to {hi:.3f})"
        shown = [report.show(v, quantity, decimals) for v in values]
        return f"{shown[0]} ({shown[1]} to {shown[2]})"

    for i, cluster in enumerate(mc.clusters, 1):
        rows.append([str(i), f"{100 * cluster.probability:.1f} %",
                     spread("roll_number", "none", 3, cluster),
                     spread("eject_time_s", "time", 3, cluster),
                     spread("ejection_speed_mps", "road_speed", 1, cluster),
                     spread("vertical_landing_speed_mps", "road_speed", 1, cluster),
                     spread("air_distance_m", "length", 1, cluster),
                     spread("slide_distance_m", "length", 1, cluster)])
    cols = (Col(("#",)), Col(("share of", "draws")), Col(("roll number",)),
            Col(("t", "(s)")), Col(("ejection speed", f"({road})")),
            Col(("v_z,land", f"({road})")), Col(("air", f"({length})")),
            Col(("slide", f"({length})")))
    table = Table(cols, rows, caption="Ejection events over all draws: median (5 % to 95 %)",
                  stretch=True)
    return [
        *head,
        Paragraph(f"{origin}, from the distributions of its "
                  f"uncertainty block ({keys}); each was solved as the case itself. "
                  f"{100 * mc.solution_share:.1f} % of the draws have a solution, "
                  f"{100 * mc.no_solution_share:.1f} % have none. Solutions of different "
                  "draws that are the same ejection event form one row; its share is the "
                  "share of draws with a solution in it."),
        table,
        Paragraph(f"Nominal case, {baseline_candidates(report.result).summary}: matching "
                  "the point of rest across the road as well as along it is what removes "
                  "the other candidates a longitudinal-only model would report."),
    ]


def audit_section(report: Report) -> list[Block]:
    """Program, version, date and time, and the SHA-256 of the inputs."""
    cols = (Col(align="left"), Col(align="left", wrap=True))
    rows = [
        ["program", PROGRAM],
        ["version", report.version],
        ["report made", report.time_text],
        ["case", report.title],
        ["SHA-256 of the inputs", report.digest],
        ["", "computed over the case's inputs written as an .otm file (UTF-8)"],
    ]
    rows += [[name, value] for name, value in environment()]
    table = Table(cols, rows, zebra=False, keep=True, stretch=True)
    return [
        Anchor("audit"), heading("Audit", before=10.0),
        Paragraph("Two reports with the same SHA-256 were made from the same inputs; made "
                  "with the same version of the program, they show the same numbers."),
        table,
    ]


# Output ----------------------------------------------------------------------
def pdf_bytes(report: Report, paper: str = "letter") -> bytes:
    """The report as the bytes of a PDF on ``paper`` (portrait)."""
    buffer = QBuffer()
    buffer.open(QIODevice.OpenModeFlag.WriteOnly)
    writer = QPdfWriter(buffer)
    writer.setResolution(1200)
    writer.setPageLayout(page_layout(paper))
    writer.setTitle(f"OTM report: {report.title}")
    writer.setCreator(f"{PROGRAM} {report.version}")
    report.paint(writer)
    del writer
    data = buffer.data()
    buffer.close()
    return bytes(data.data()) if isinstance(data, QByteArray) else bytes(data)


def _write_chunks(handle: IO[bytes], data: bytes) -> None:
    """Write ``data`` to ``handle`` (the step write_pdf hands to the atomic writer)."""
    view = memoryview(data)
    for start in range(0, len(view), 1 << 20):
        handle.write(view[start:start + (1 << 20)])


def write_pdf(case: Case, path: str | os.PathLike[str], paper: str = "letter",
              result: Result | None = None, when: datetime | None = None) -> None:
    """Write the report of ``case`` as a PDF at ``path`` on Letter or A4, portrait.

    The whole PDF is made in memory, then written to a temporary file in the
    same folder and moved over ``path`` (``core.casefile.write_atomic``): a
    failure at any step leaves any old file as it was and no temporary file.
    """
    if paper not in PAGE_SIZES:
        raise ValueError(f"unknown paper {paper!r}; use one of {', '.join(PAPERS)}")
    report = Report(case, result, when)
    data = pdf_bytes(report, paper)
    write_atomic(path, lambda handle: _write_chunks(handle, data), binary=True)


def make_printer(paper: str | None = None) -> QPrinter:
    """A high-resolution printer set up for the report: ``paper`` (default from the
    locale), portrait, the report's margins."""
    ensure_app()
    printer = QPrinter(QPrinter.PrinterMode.HighResolution)
    printer.setPageLayout(page_layout(paper or default_paper()))
    return printer


def print_report(report: Report, printer: QPrinter) -> None:
    """Print ``report`` on ``printer`` (as the print dialog left it).

    Keeps the paper size the user chose; sets portrait and the report's
    margins (or the printer's own least margins where they are larger).
    """
    layout = printer.pageLayout()
    layout.setUnits(QPageLayout.Unit.Point)
    layout.setOrientation(QPageLayout.Orientation.Portrait)
    least = layout.minimumMargins()
    layout.setMargins(QMarginsF(max(MARGIN, least.left()), max(MARGIN, least.top()),
                                max(MARGIN, least.right()), max(MARGIN, least.bottom())))
    printer.setPageLayout(layout)
    report.paint(printer)


class ReportPreviewDialog(QPrintPreviewDialog):
    """A print preview of a report; keeps the report and its printer alive."""

    def __init__(self, report: Report, printer: QPrinter, parent: QWidget | None = None) -> None:
        super().__init__(printer, parent)
        self.report = report
        self.report_printer = printer
        self.setWindowTitle(f"Print preview — {report.title}")
        self.paintRequested.connect(self._on_paint_requested)

    def _on_paint_requested(self, printer: QPrinter) -> None:
        self.report.paint(printer)


def preview_dialog(case: Case, parent: QWidget | None = None, paper: str | None = None,
                   result: Result | None = None) -> ReportPreviewDialog:
    """A print preview of the report of ``case``; its Print button prints the same pages.

    ``paper`` is "letter" or "a4" (default from the locale); ``result`` saves
    solving again when the window already has it.
    """
    report = Report(case, result)
    return ReportPreviewDialog(report, make_printer(paper), parent)


def environment() -> list[tuple[str, str]]:
    """The software that made the report, for the audit block."""
    return [("Python", platform.python_version()), ("Qt for Python", pyside_version),
            ("numpy", np.__version__)]


__all__ = [
    "PAPERS", "Report", "ReportPreviewDialog", "default_paper", "make_printer", "page_layout",
    "pdf_bytes", "preview_dialog", "print_report", "program_version", "write_pdf",
]

