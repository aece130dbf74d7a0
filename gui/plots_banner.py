"""The banner over the plots: it says when they show an older result than
the case's, because the case has problems or because its solve takes a while.
"""

from __future__ import annotations

from PySide6.QtCore import Qt, QTimer
from PySide6.QtWidgets import QLabel, QWidget

from .document import Document

BUSY_DELAY_MS = 400
"""How long [ms] a solve runs before the plots say they wait for it."""


class PlotsBanner(QLabel):
    """Hidden while the plots show the case's own result; otherwise it names
    why not: the case's problems at once, a solve only once it has run for
    ``busy_delay`` [ms] (most are done sooner, and a banner that flashed on
    every edit would only distract)."""

    def __init__(self, document: Document, parent: QWidget | None = None) -> None:
        super().__init__("stale — the case has problems; the plots show the last result", parent)
        self.document = document
        self.setStyleSheet(
            "QLabel { background: #FFF3CD; color: #7A4B00; border: 1px solid #E0B252;"
            " padding: 3px 6px; font-weight: bold; }")
        self.setAlignment(Qt.AlignmentFlag.AlignCenter)
        self.hide()
        self.busy_delay = BUSY_DELAY_MS
        self._busy_timer = QTimer(self)
        self._busy_timer.setSingleShot(True)
        self._busy_timer.timeout.connect(self.refresh)
        document.busy_changed.connect(self._on_busy_changed)

    def _on_busy_changed(self, busy: bool) -> None:
        if busy:
            self._busy_timer.start(self.busy_delay)
        else:
            self._busy_timer.stop()
            self.refresh()

    def refresh(self) -> None:
        """Say the case's problems, or a solve that takes a while (or hide)."""
        document = self.document
        stale = document.stale
        busy = document.busy and not stale and not self._busy_timer.isActive()
        text = ""
        if stale and document.result is None:
            text = "the case has problems; nothing to plot yet"
        elif stale:
            text = "stale — the case has problems; the plots show the last result"
        elif busy:
            text = ("solving… the plots show the last result until it is done"
                    if document.result is not None else "solving…")
        if text and self.text() != text:
            self.setText(text)
        if self.isHidden() == bool(text):
            self.setVisible(bool(text))
