"""A dock's or tab's panel built the first time it is shown.

The Case and Uncertainty docks lie under the template table and the Scene
tab behind the plots: at start-up nobody sees them, and building them cost
the window's start about 60 ms. :class:`LazyPanel` stands in their place and
builds the panel when it is first shown or first asked for (a menu command,
a script, a test), so that what the user sees is the same.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Generic, TypeVar

from PySide6.QtGui import QShowEvent
from PySide6.QtWidgets import QDockWidget, QVBoxLayout, QWidget

P = TypeVar("P", bound=QWidget)


class LazyPanel(QWidget, Generic[P]):
    """Holds the panel ``build`` makes, made on first show or :meth:`panel`;
    ``on_built`` is called with it once it exists.

    In a tab the panel is built when the tab is first shown. A dock's widget
    stays "visible" behind another dock's tab, so a dock builds it when the
    dock first comes into view instead (:meth:`build_when_seen`).
    """

    def __init__(self, build: Callable[[], P], on_built: Callable[[P], None] | None = None,
                 parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self._on_show = True
        self._build = build
        self._built: P | None = None
        self._on_built = on_built
        self._layout = QVBoxLayout(self)
        self._layout.setContentsMargins(0, 0, 0, 0)

    @property
    def is_built(self) -> bool:
        """True once the panel exists."""
        return self._built is not None

    def built(self) -> P | None:
        """The panel, or None if it has not been needed yet."""
        return self._built

    def panel(self) -> P:
        """The panel, built now if it was not."""
        if self._built is None:
            self._built = self._build()
            self._layout.addWidget(self._built)
            self._built.show()  # at once, not when the layout's queued show comes
            if self._on_built is not None:
                self._on_built(self._built)
        return self._built

    def build_when_seen(self, dock: QDockWidget) -> None:
        """Build the panel when ``dock``, which holds it, first comes into view."""
        self._on_show = False
        dock.visibilityChanged.connect(lambda seen: self.panel() if seen else None)

    def showEvent(self, event: QShowEvent) -> None:  # noqa: N802 (Qt's name)
        if self._on_show:
            self.panel()
        super().showEvent(event)
