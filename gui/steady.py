"""A label for numbers that change on every edit without laying the window out.

A QLabel's size hint follows its text, so each new text invalidates the
layouts from the label up to the window, and the next turn of the event loop
lays the whole main window out again (docks, splitters, the status bar). A
widget whose minimum and maximum sizes are equal does not invalidate its
layout when its text changes: :class:`SteadyLabel` keeps a fixed size that
fits the texts it has shown, and grows, once, for a longer one.
"""

from __future__ import annotations

from collections.abc import Iterable

from PySide6.QtWidgets import QLabel, QWidget


class SteadyLabel(QLabel):
    """A one-line label of a fixed size that fits ``samples`` and every text
    it has shown (it grows for a longer text, never shrinks)."""

    def __init__(self, text: str = "", samples: Iterable[str] = (),
                 parent: QWidget | None = None) -> None:
        super().__init__(parent)
        width = height = 0
        for sample in (*samples, text):
            super().setText(sample)
            hint = self.sizeHint()
            width, height = max(width, hint.width()), max(height, hint.height())
        super().setText(text)
        self.setFixedSize(width, height)

    def setText(self, text: str) -> None:  # noqa: N802 (Qt's name)
        """Show ``text``; the label grows if it does not fit."""
        if text == self.text():
            return
        super().setText(text)
        hint = self.sizeHint()
        if hint.width() > self.width() or hint.height() > self.height():
            self.setFixedSize(max(hint.width(), self.width()), max(hint.height(), self.height()))
