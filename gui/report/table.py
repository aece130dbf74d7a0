"""The table block: columns fitted to the width (font size and padding tried
in turn), cells wrapped, the table split between rows with caption and header
repeated."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Final

from .blocks import Block
from .canvas import Canvas, Ink
from .styles import CAPTION, TABLE, Align, Style, fonts
from .text import TextLine, parse_runs, wrap

SHORT_TABLE_ROWS: Final = 20
"""A table of at most this many rows moves to the next page rather than split."""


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
