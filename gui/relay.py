"""Bringing what a worker thread made back to the window's thread."""

from __future__ import annotations

from PySide6.QtCore import QObject, Signal


class Relay(QObject):
    """Carries one object from a worker thread to the GUI thread (``done``, a
    queued signal). Made once per purpose, on the GUI thread, and never
    deleted: a worker may still report after whatever started it is gone (its
    window closed)."""

    done = Signal(object)


_relays: dict[str, Relay] = {}


def relay(purpose: str) -> Relay:
    """The application's relay for ``purpose`` (made on its first use, which
    must be on the GUI thread)."""
    if purpose not in _relays:
        _relays[purpose] = Relay()
    return _relays[purpose]
