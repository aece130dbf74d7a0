"""The report's type: the installed fonts at print sizes, text measured in
points, and the named text styles (body, captions, headings, ticks, …)."""

from __future__ import annotations

import dataclasses
import os
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from functools import lru_cache
from typing import Any, Final, Literal

from PySide6.QtCore import Qt
from PySide6.QtGui import QFont, QFontDatabase, QFontMetricsF, QGuiApplication
from PySide6.QtWidgets import QApplication

Align = Literal["left", "right", "center"]

TEXT_SCALE: Final = 10.0
"""Font pixels per point: text is set at ten times its size under a 1/10 scale,
so that sizes such as 9.5 pt are exact (QFont pixel sizes are integers)."""

SANS_FAMILIES: Final = ("DejaVu Sans", "Liberation Sans", "Arial", "Helvetica", "Noto Sans")
MONO_FAMILIES: Final = ("DejaVu Sans Mono", "Liberation Mono", "Consolas", "Courier New",
                        "Noto Sans Mono")


_APP: list[QApplication] = []


def ensure_app() -> QGuiApplication:
    """The running Qt application, or a new one without a window (fonts need one).

    On a Linux machine without a display the new application uses Qt's
    ``offscreen`` platform unless ``QT_QPA_PLATFORM`` says otherwise.
    """
    app = QGuiApplication.instance()
    if isinstance(app, QGuiApplication):
        return app
    if sys.platform.startswith("linux") and not (
            os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
    created = QApplication([sys.argv[0] if sys.argv else "otm"])
    _APP.append(created)
    return created


@dataclass(frozen=True)
class Style:
    """How a piece of text is set: size [pt], weight, slant, family, grey (0 black)."""

    size: float = 9.5
    bold: bool = False
    italic: bool = False
    mono: bool = False
    grey: int = 0

    def but(self, **changes: Any) -> Style:
        """This style with some fields changed."""
        return dataclasses.replace(self, **changes)


BODY: Final = Style(9.5)
SMALL: Final = Style(8.0)
TABLE: Final = Style(8.0)
CAPTION: Final = Style(8.5, bold=True)
H1: Final = Style(13.0, bold=True)
H2: Final = Style(10.5, bold=True)
TITLE: Final = Style(16.0, bold=True)
FRAME: Final = Style(8.0, grey=40)
TICK: Final = Style(7.5)
LEGEND: Final = Style(8.0)
MONO: Final = Style(8.0, mono=True)


def _pick_family(preferred: Sequence[str], fixed: bool) -> str:
    available = set(QFontDatabase.families())
    for name in preferred:
        if name in available:
            return name
    kind = QFontDatabase.SystemFont.FixedFont if fixed else QFontDatabase.SystemFont.GeneralFont
    return QFontDatabase.systemFont(kind).family()


class Fonts:
    """Installed fonts at print sizes, and text measurement in points."""

    def __init__(self) -> None:
        ensure_app()
        self.sans = _pick_family(SANS_FAMILIES, fixed=False)
        self.mono = _pick_family(MONO_FAMILIES, fixed=True)
        self._cache: dict[Style, tuple[QFont, QFontMetricsF]] = {}
        self._widths: dict[tuple[str, Style], float] = {}

    def _entry(self, style: Style) -> tuple[QFont, QFontMetricsF]:
        entry = self._cache.get(style)
        if entry is None:
            font = QFont(self.mono if style.mono else self.sans)
            font.setPixelSize(round(style.size * TEXT_SCALE))
            font.setBold(style.bold)
            font.setItalic(style.italic)
            font.setHintingPreference(QFont.HintingPreference.PreferNoHinting)
            font.setKerning(True)
            entry = (font, QFontMetricsF(font))
            self._cache[style] = entry
        return entry

    def font(self, style: Style) -> QFont:
        """The QFont of ``style`` (pixel size = ``TEXT_SCALE`` × points)."""
        return self._entry(style)[0]

    def width(self, text: str, style: Style) -> float:
        """Advance width of ``text`` [pt]."""
        key = (text, style)
        w = self._widths.get(key)
        if w is None:
            w = self._entry(style)[1].horizontalAdvance(text) / TEXT_SCALE
            self._widths[key] = w
        return w

    def line(self, style: Style) -> float:
        """Distance between baselines [pt]."""
        return self._entry(style)[1].lineSpacing() / TEXT_SCALE

    def ascent(self, style: Style) -> float:
        """Height above the baseline [pt]."""
        return self._entry(style)[1].ascent() / TEXT_SCALE

    def glyph_top(self, char: str, style: Style) -> tuple[float, float]:
        """Top of ``char``'s ink above the baseline (negative) and its centre [pt]."""
        rect = self._entry(style)[1].tightBoundingRect(char)
        return rect.top() / TEXT_SCALE, rect.center().x() / TEXT_SCALE

    def elide(self, text: str, style: Style, width: float) -> str:
        """``text`` cut with "…" to fit ``width`` [pt]."""
        return self._entry(style)[1].elidedText(text, Qt.TextElideMode.ElideRight,
                                                width * TEXT_SCALE)


@lru_cache(maxsize=1)
def fonts() -> Fonts:
    """The report's fonts (one set per process)."""
    return Fonts()
