"""The longitudinal-only baseline beside the full model: what a model with no yaw
and no lateral match (Funk and Luepke's kind) would report for a solved case.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..model.case import Case
from ..model.result import Band, Candidate, Result, Solution
from ..model.solutions import solve


@dataclass(frozen=True)
class Baseline:
    """What a longitudinal-only model (no yaw, no lateral match; Funk and
    Luepke's kind) reports beside the full model: its candidate bands and
    crossings along e_F1, and the solutions that also match across the road."""

    longitudinal_bands: tuple[Band, ...]
    longitudinal_candidates: tuple[Candidate, ...]
    solutions: tuple[Solution, ...]

    @property
    def summary(self) -> str:
        """One line: "longitudinal-only: 14 candidates in 7 bands; with lateral
        matching: 2 solutions" (the paper's "seven possible ejection points" are
        the seven bands)."""
        def count(n: int, word: str) -> str:
            return f"{n} {word}{'s' if n != 1 else ''}"

        return (f"longitudinal-only: {count(len(self.longitudinal_candidates), 'candidate')} "
                f"in {count(len(self.longitudinal_bands), 'band')}; with lateral matching: "
                f"{count(len(self.solutions), 'solution')}")


def baseline_candidates(result_or_case: Result | Case) -> Baseline:
    """The longitudinal-only comparison of a solved case (or of a case, solved here).

    The paper's "seven possible ejection points" are the seven longitudinal
    bands of its case (model.md, Solutions 3), against its two solutions.
    """
    result = solve(result_or_case) if isinstance(result_or_case, Case) else result_or_case
    return Baseline(longitudinal_bands=result.longitudinal_bands,
                    longitudinal_candidates=result.longitudinal_candidates,
                    solutions=result.solutions)
