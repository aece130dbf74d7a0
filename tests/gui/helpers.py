"""Small helpers shared by the GUI tests."""

from __future__ import annotations


def solved(qtbot, document, change) -> None:
    """Make ``change`` (a callable) and wait for the new result.

    The solver may run on its worker thread when the machine is slow, so the
    result can arrive after the edit returns.
    """
    with qtbot.waitSignal(document.result_changed, timeout=10_000):
        change()
