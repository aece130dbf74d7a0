"""Long work (writing a workbook) without a frozen window.

:func:`while_painting` runs a function on a worker thread and waits for it in
an event loop that paints and runs timers but takes no input: the window keeps
drawing itself (it is never "not responding"), nothing can be edited halfway,
and a note says what is going on if it takes more than a moment. The function
must not touch Qt objects: it gets values (a case, a result), not widgets.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import TypeVar, cast

from PySide6.QtCore import QEventLoop, QObject, Qt, QTimer, Signal
from PySide6.QtWidgets import QApplication, QProgressDialog, QWidget

T = TypeVar("T")

NOTE_AFTER_MS = 1000
"""Work shorter than this [ms] shows no note, only the busy cursor."""


class _Finished(QObject):
    """Carries "done" from the worker thread to the waiting loop (a queued signal)."""

    done = Signal()


def while_painting(parent: QWidget, text: str, work: Callable[[], T]) -> T:
    """``work()`` on a worker thread; returns its value or raises its exception.

    Until it ends the window paints but takes no input, shows the busy cursor,
    and after :data:`NOTE_AFTER_MS` a note with ``text``.
    """
    outcome: dict[str, object] = {}
    finished = _Finished()
    loop = QEventLoop()
    finished.done.connect(loop.quit, Qt.ConnectionType.QueuedConnection)

    def run() -> None:
        try:
            outcome["value"] = work()
        except BaseException as exc:  # raised again on the GUI thread
            outcome["error"] = exc
        finally:
            finished.done.emit()

    note = QProgressDialog(text, "", 0, 0, parent)
    note.setCancelButton(None)  # openpyxl cannot be stopped halfway; the file is atomic
    note.setWindowModality(Qt.WindowModality.WindowModal)
    note.setMinimumDuration(0)
    note.setWindowTitle("OTM")
    note.hide()
    timer = QTimer()
    timer.setSingleShot(True)
    timer.timeout.connect(note.show)
    QApplication.setOverrideCursor(Qt.CursorShape.WaitCursor)
    try:
        threading.Thread(target=run, name="otm-busy", daemon=True).start()
        timer.start(NOTE_AFTER_MS)
        loop.exec(QEventLoop.ProcessEventsFlag.ExcludeUserInputEvents)
    finally:
        timer.stop()
        note.close()
        note.deleteLater()
        QApplication.restoreOverrideCursor()
    error = outcome.get("error")
    if isinstance(error, BaseException):
        raise error
    return cast(T, outcome["value"])
