"""Typed template cells written to the document: one cell or a pasted block, one undo step.

Everything is stored in SI through :meth:`otm.gui.document.Document.edit` with
:func:`otm.core.model.edit.set_template_values`. A text that is not a number
becomes a *draft* of the document (shown red, listed as a problem, never
lost), in the same undoable edit as the numbers typed or pasted with it. An
empty cell is NaN in the case, the way
:func:`otm.core.model.edit.set_template_values` leaves cells that nothing
filled: it is shown empty and red ("is empty") and counts as one undoable edit.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable

from otm.core import Case
from otm.core.model.edit import set_template_values

from .document import Document

Typed = tuple[int, str, float | None, str]
"""A typed cell: (row, template field, its SI value — NaN empty, None no number — and text)."""


def write_typed(document: Document, case: Case, cells: Iterable[Typed],
                same: Callable[[int, str, float], bool], text: str) -> bool:
    """Write typed ``cells`` into ``case`` as ONE undoable edit of ``document`` called ``text``.

    Rows past the end are added. A text that is not a number is kept as a
    draft of its cell; a number for which ``same(row, field, value)`` holds
    leaves the stored value alone. Returns True if anything changed.
    """
    values: list[tuple[int, str, float]] = []
    good: list[tuple[int, str]] = []
    bad: list[tuple[int, str, str]] = []
    for row, key, value, typed in cells:
        if value is None:
            bad.append((row, key, typed))
            if row >= len(case.templates):
                values.append((row, key, math.nan))  # the row must exist for the draft
            continue
        good.append((row, key))
        if not same(row, key, value):
            values.append((row, key, value))
    drafts = document.drafts
    changes = bool(values) or any(k in drafts for k in good) or \
        any(drafts.get((r, k)) != t for r, k, t in bad)
    if changes:  # the numbers and the texts that are none, one step
        after = set_template_values(case, values) if values else case
        for row, key in good:
            drafts.pop((row, key), None)
        drafts.update(((row, key), typed) for row, key, typed in bad)
        document.edit(after, text, drafts=drafts)
    return changes
