"""The blocks of the report's flow and how each is measured, split and drawn:
paragraphs and headings, page breaks, anchors, rows of blocks side by side and
the contents (tables are in :mod:`.table`)."""

from __future__ import annotations

from collections.abc import Sequence

from .canvas import Canvas, Ink
from .styles import BODY, H1, Align, Style, fonts
from .text import TextLine, parse_runs, wrap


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
