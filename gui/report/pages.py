"""The report's pages: paper sizes and margins, the program's name the pages
carry, and the pagination that cuts the flow of blocks into pages."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Final

from PySide6.QtCore import QMarginsF
from PySide6.QtGui import QPageLayout, QPageSize

from ..paper import PAPERS
from .blocks import Anchor, Block, PageBreak
from .text import TextLine

PAGE_SIZES: Final = {"letter": QPageSize.PageSizeId.Letter, "a4": QPageSize.PageSizeId.A4}

MARGIN: Final = 43.2
"""Page margin on every side [pt] (0.6 in): inside what every printer can print."""

PROGRAM: Final = "OTM — Occupant Trajectory Model"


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
