"""Autosave and crash recovery.

While the case has unsaved changes it is written every minute to the user's
data folder (atomically, like every save). A clean exit removes that copy; if
the program ends any other way, the copy is still there at the next start and
the window offers to recover it.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

from PySide6.QtCore import QObject, QStandardPaths, QTimer

from otm.core import CaseDocument, CaseError, save_document
from otm.core.files.casefile import read_document_for_editing, write_atomic

from .document import Document

INTERVAL_MS = 60_000
CASE_NAME = "autosave.otm"
META_NAME = "autosave.json"


def default_folder() -> Path:
    """The user's data folder for OTM (created if missing)."""
    folder = Path(QStandardPaths.writableLocation(
        QStandardPaths.StandardLocation.AppDataLocation))
    folder.mkdir(parents=True, exist_ok=True)
    return folder


class Recovery:
    """An autosaved case left behind by a session that did not end cleanly."""

    def __init__(self, case_path: Path, source: Path | None, saved_at: float) -> None:
        self.case_path = case_path
        self.source = source
        self.saved_at = saved_at

    def describe(self) -> str:
        """When it was saved and what file it belongs to, for the question."""
        when = time.strftime("%Y-%m-%d %H:%M", time.localtime(self.saved_at))
        name = self.source.name if self.source else "an unsaved case"
        return f"changes to {name}, autosaved {when}"


class Autosaver(QObject):
    """Writes the document's case to ``folder`` every ``interval_ms`` while modified."""

    def __init__(self, document: Document, folder: Path, interval_ms: int = INTERVAL_MS,
                 parent: QObject | None = None) -> None:
        super().__init__(parent)
        self.document = document
        self.folder = folder
        self.timer = QTimer(self)
        self.timer.setInterval(interval_ms)
        self.timer.timeout.connect(self.save_now)
        self.timer.start()

    @property
    def case_path(self) -> Path:
        return self.folder / CASE_NAME

    @property
    def meta_path(self) -> Path:
        return self.folder / META_NAME

    def save_now(self) -> bool:
        """Write the case if it has unsaved changes; True if written."""
        if not self.document.modified:
            return False
        try:
            self.folder.mkdir(parents=True, exist_ok=True)
            save_document(self.document.record, self.case_path)
            meta = {"source": str(self.document.path) if self.document.path else None,
                    "saved_at": time.time()}
            write_atomic(self.meta_path, lambda f: f.write(json.dumps(meta)))
        except OSError:
            return False  # a full disk must not interrupt the user's work
        return True

    def discard(self) -> None:
        """Remove the autosaved copy (after a save or a clean exit)."""
        self.case_path.unlink(missing_ok=True)
        self.meta_path.unlink(missing_ok=True)

    @staticmethod
    def pending(folder: Path) -> Recovery | None:
        """The autosave a previous session left, if any."""
        case_path = folder / CASE_NAME
        if not case_path.is_file():
            return None
        source: Path | None = None
        saved_at = case_path.stat().st_mtime
        try:
            meta = json.loads((folder / META_NAME).read_text(encoding="utf-8"))
            source = Path(meta["source"]) if meta.get("source") else None
            saved_at = float(meta.get("saved_at", saved_at))
        except (OSError, ValueError, KeyError, TypeError):
            pass
        return Recovery(case_path, source, saved_at)

    @staticmethod
    def load(recovery: Recovery) -> tuple[CaseDocument, list[str]] | None:
        """The recovered case (with its kept run) and its notes, or None if the
        copy is unreadable.

        Work saved with problems (a case half typed) is recovered with them.
        """
        try:
            record, notes, _problems = read_document_for_editing(recovery.case_path)
        except CaseError:
            return None
        return record, notes
