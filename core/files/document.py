"""What a case file holds: the case a user edits and what is kept beside it.

A :class:`~otm.core.model.case.Case` is the model's input and nothing else.
A case file (``.otm`` or an OTM workbook) may also keep the last Monte Carlo
run of the case's uncertainty block, and a ``.otm`` file the scene diagram
(underlay image, survey points: :mod:`otm.core.model.scene`); a
:class:`CaseDocument` holds them apart from the case, so that solving,
comparing and hashing a case never see them.
:mod:`otm.core.files.casefile` reads and writes documents
(:func:`~otm.core.files.casefile.read_document`,
:func:`~otm.core.files.casefile.save_document`).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

from ..analysis.run_result import UncertaintyResult
from ..model.case import Case
from ..model.scene import Scene
from .saved_run import is_current


@dataclass(frozen=True)
class CaseDocument:
    """A case, the Monte Carlo run kept with it (None: no run kept) and its scene.

    The run belongs to the inputs it was made on: after an edit of the case
    it is still kept, and :attr:`run_is_current` says it is out of date.
    Two documents are equal when their cases are and they keep the same run
    (the very same object: runs compare by identity).
    """

    case: Case
    kept_run: UncertaintyResult | None = None
    scene: Scene = field(default_factory=Scene)

    @property
    def run_is_current(self) -> bool:
        """True when the kept run was made on the case's inputs as they are now."""
        return is_current(self.kept_run, self.case)

    def with_case(self, case: Case) -> CaseDocument:
        """The same document holding ``case`` (the kept run stays, maybe out of date)."""
        return dataclasses.replace(self, case=case)

    def with_run(self, run: UncertaintyResult | None) -> CaseDocument:
        """The same case keeping ``run`` instead."""
        return dataclasses.replace(self, kept_run=run)

    def with_scene(self, scene: Scene) -> CaseDocument:
        """The same case and run with ``scene`` as its scene diagram."""
        return dataclasses.replace(self, scene=scene)
