"""Labels for texts that change on every edit.

:class:`SteadyLabel`: numbers that change without laying the window out.

A QLabel's size hint follows its text, so each new text invalidates the
layouts from the label up to the window, and the next turn of the event loop
lays the whole main window out again (docks, splitters, the status bar). A
widget whose minimum and maximum sizes are equal does not invalidate its
layout when its text changes: :class:`SteadyLabel` keeps a fixed size that
fits the texts it has shown, and grows, once, for a longer one. Painting its
own background, it is repainted alone (a transparent label's parents are
repainted under it).

:class:`ElidedLabel`: a line of text that may be longer than the room it has
(a summary under a table, a header over the plots): it then ends in "…" and
its tooltip shows all of it.
"""

from __future__ import annotations

from collections.abc import Iterable

from PySide6.QtCore import Qt
from PySide6.QtGui import QResizeEvent
from PySide6.QtWidgets import QLabel, QSizePolicy, QWidget


class SteadyLabel(QLabel):
    """A one-line label of a fixed size that fits ``samples`` and every text
    it has shown (it grows for a longer text, never shrinks). It fills its
    background, so that a new text repaints it and not its parents."""

    def __init__(self, text: str = "", samples: Iterable[str] = (),
                 parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.setTextFormat(Qt.TextFormat.PlainText)
        # Opaque: a new text repaints the label alone, not the panel behind it.
        self.setAutoFillBackground(True)
        self._room = 0  # the label's width beyond its text's (margins, indent)
        self._fit((*samples, text))
        super().setText(text)

    def _fit(self, texts: Iterable[str]) -> None:
        """Grow to fit each of ``texts`` (QLabel's size hint: exact, but slow)."""
        width, height = self.minimumWidth(), self.minimumHeight()
        metrics = self.fontMetrics()
        for text in texts:
            super().setText(text)
            hint = self.sizeHint()
            width, height = max(width, hint.width()), max(height, hint.height())
            self._room = max(self._room, hint.width() - metrics.horizontalAdvance(text))
        self.setFixedSize(width, height)

    def setText(self, text: str) -> None:  # noqa: N802 (Qt's name)
        """Show ``text``; the label grows if it does not fit."""
        if text == self.text():
            return
        if self.fontMetrics().horizontalAdvance(text) + self._room > self.width() \
                or "\n" in text:
            self._fit((text,))
        super().setText(text)


class ElidedLabel(QLabel):
    """A one-line label that may be narrower than its text: it then ends in
    "…" and shows the whole text as its tooltip (so a header row never
    widens the window)."""

    def __init__(self, text: str = "", parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self._full = ""
        self.setTextFormat(Qt.TextFormat.PlainText)
        self.setSizePolicy(QSizePolicy.Policy.Ignored, QSizePolicy.Policy.Preferred)
        self.setMinimumWidth(40)
        self.set_full_text(text)

    def full_text(self) -> str:
        """The text before eliding."""
        return self._full

    def set_full_text(self, text: str) -> None:
        """Show ``text``, elided to the label's width."""
        self._full = text
        self.setToolTip(text)
        self._elide()

    def _elide(self) -> None:
        room = self.contentsRect().width() - 2 * self.margin()  # inside the margins
        self.setText(self.fontMetrics().elidedText(self._full, Qt.TextElideMode.ElideRight,
                                                   max(room, 40)))

    def resizeEvent(self, event: QResizeEvent) -> None:  # noqa: N802 (Qt's name)
        super().resizeEvent(event)
        self._elide()
