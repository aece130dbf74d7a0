"""The report's part for each further occupant of a case of several: its
inputs (seat and portal, slide, point of rest), its Table 2 (with its near
misses, candidates and bands) under its name, its point-of-rest plots
(Figs 5–6: Figs 3–4 are the vehicle's, the same for every occupant) and the
top and side views of each of its solutions.

The first occupant is the report's own case; each further one is reported
from its single-occupant case (:func:`otm.core.model.occupants.for_occupant`),
solved on its own.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

from otm.core.files.tables import format_number

from .blocks import Anchor, Block, PageBreak, Paragraph, Row, heading
from .scene_views import ejection_page
from .table import Table

if TYPE_CHECKING:
    from .document import Report


def occupant_section(report: Report, name: str, solutions: Sequence[Block],
                     figures: Sequence[Block] = (),
                     inputs: tuple[Table, Table, Table] | None = None) -> list[Block]:
    """One further occupant's part: its ``inputs`` (the tables of its seat, slide
    and point of rest, as the case holds them), ``solutions`` (its Table 2
    section, as the report's own) under its name, ``figures`` (its Figs 5–6)
    on a page of their own, then a page per solution with its views."""
    body = [b for b in solutions if not isinstance(b, Anchor)]
    if body and isinstance(body[0], Paragraph):
        body = body[1:]  # the section's heading, named for this occupant below
    out: list[Block] = [heading(f"Occupant {name}: inputs", before=0.0)]
    if inputs is not None:
        occupant, slide, rest = inputs
        out.append(Row([(0.5, [occupant]), (0.5, [rest, slide])]))
    out += [heading(f"Occupant {name}: ejection solutions (Table 2)"), *body]
    if figures:
        out += [PageBreak(), *figures]
    for i, e in enumerate(report.result.solutions, 1):
        rolls = format_number(abs(e.roll_number), 3)
        out += [PageBreak(), *ejection_page(
            report, e, f"Occupant {name}, solution {i}: ejection at {rolls} rolls "
            f"(t = {format_number(e.t, 4)} s)", f"occupant {name}, solution {i}")]
    return out
