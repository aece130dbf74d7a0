"""Data that ships with OTM: the bundled example case, icons and help pages.

Read with :func:`importlib.resources.files` so that it works from a source
tree, an installed wheel and a frozen build alike.
"""

from importlib.resources import as_file, files
from importlib.resources.abc import Traversable

EXAMPLE = "examples/paper_case.otm"


def resource(name: str) -> Traversable:
    """The packaged file ``name`` (a path relative to this package)."""
    return files(__name__).joinpath(name)


__all__ = ["EXAMPLE", "as_file", "resource"]
