"""Data that ships with OTM: the bundled example case, icons and help pages.

Read with :func:`importlib.resources.files` so that it works from a source
tree, an installed wheel and a frozen build alike.
"""

from importlib.resources import as_file, files
from importlib.resources.abc import Traversable

EXAMPLE = "examples/paper_case.otm"

EXAMPLES = {
    "paper": EXAMPLE,
    "two-occupants": "examples/two_occupants.otm",
}
"""The bundled examples by name: the paper's four-roll case with its one
occupant, and the same rollover with two ejected occupants (3L and 2L)."""


def resource(name: str) -> Traversable:
    """The packaged file ``name`` (a path relative to this package)."""
    return files(__name__).joinpath(name)


__all__ = ["EXAMPLE", "EXAMPLES", "as_file", "resource"]
