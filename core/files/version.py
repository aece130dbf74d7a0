"""The installed program's version, as files, reports and ``otm --version`` state it."""

from __future__ import annotations


def program_version() -> str:
    """The installed ``otm`` package's version, or ``"development"`` from a bare
    source tree. Package metadata is read only here, when asked: importing it
    costs the window's start about 25 ms."""
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("otm")
    except PackageNotFoundError:
        return "development"
