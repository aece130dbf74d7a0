"""Text runs and line wrapping: the light markup of ``**bold**`` and
``__italic__``, and runs set in lines no wider than a column [pt]."""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass

from .styles import BODY, Style, fonts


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
