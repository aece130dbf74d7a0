"""The report's typesetting: fonts and styles, wrapped text, a canvas in
points over QPainter, the blocks of the flow (paragraphs, tables, rows, the
contents) and the pagination that cuts the flow into pages."""

from __future__ import annotations

import dataclasses
import os
import re
import sys
from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any, Final, Literal

from PySide6.QtCore import QMarginsF, QPointF, QRectF, Qt
from PySide6.QtGui import (
    QColor,
    QFont,
    QFontDatabase,
    QFontMetricsF,
    QGuiApplication,
    QPageLayout,
    QPageSize,
    QPainter,
    QPen,
)
from PySide6.QtWidgets import QApplication

from ..paper import PAPERS

Align = Literal["left", "right", "center"]

PAGE_SIZES: Final = {"letter": QPageSize.PageSizeId.Letter, "a4": QPageSize.PageSizeId.A4}

MARGIN: Final = 43.2
"""Page margin on every side [pt] (0.6 in): inside what every printer can print."""

PROGRAM: Final = "OTM — Occupant Trajectory Model"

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


