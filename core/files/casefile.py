"""Reading and writing a case file of either kind, by its suffix: a ``.otm``
file (:mod:`otm.core.files.case_json`) or an ``.xlsx`` workbook
(:mod:`otm.core.files.workbook`). Both are read collecting every problem
(:class:`~otm.core.model.case.CaseError`) and written atomically.

A file holds a :class:`~otm.core.files.document.CaseDocument`: the case and the
Monte Carlo run kept with it. :func:`read_case`, :func:`load_case` and
:func:`save_case` deal in the case alone; :func:`read_document`,
:func:`read_document_for_editing` and :func:`save_document` keep the run too.

The names of :mod:`otm.core.files.case_json` are available here too. The
workbook modules are imported when a workbook is read or written: openpyxl
takes longer to import than the rest of the core, and a ``.otm`` file or the
application's start needs none of it.
"""

from __future__ import annotations

import os
import stat
import warnings
from pathlib import Path

from ..model.case import Case, CaseError, Problem, validate
from ..model.case_dict import FORMAT, VERSION, case_to_dict, file_value
from .case_json import (
    DIGEST_DIGITS,
    MAX_FILE_BYTES,
    CaseWarning,
    UnsolvableCaseError,
    _as_given,
    _read_bounded,
    canonical_inputs,
    canonical_number,
    case_digest,
    case_from_dict,
    format_case,
    format_document,
    parse_case,
    parse_document,
    read_example,
    remove_stale_temporaries,
    temporary_pattern,
    write_atomic,
)
from .document import CaseDocument
from .scene_block import relative_to

__all__ = [
    "DIGEST_DIGITS", "FORMAT", "MAX_FILE_BYTES", "VERSION", "CaseDocument", "CaseWarning",
    "UnsolvableCaseError", "canonical_inputs", "canonical_number", "case_digest",
    "case_from_dict", "case_to_dict", "file_value", "format_case", "load_case", "parse_case",
    "parse_document", "read_case", "read_case_for_editing", "read_document",
    "read_document_for_editing", "read_example", "remove_stale_temporaries", "save_case",
    "save_document", "temporary_pattern", "write_atomic",
]


def read_case(path: str | os.PathLike[str]) -> tuple[Case, list[str]]:
    """Read a ``.otm`` file (or an ``.xlsx`` workbook): the case and the warnings about it.

    Raises CaseError naming the file for a missing, unreadable, oversized or
    malformed file and for every problem in its content.
    """
    document, notes = read_document(path)
    return document.case, notes


def read_document(path: str | os.PathLike[str]) -> tuple[CaseDocument, list[str]]:
    """Read a ``.otm`` file (or an ``.xlsx`` workbook): the document (the case and
    the Monte Carlo run kept with it) and the warnings about it; raises as
    :func:`read_case` does."""
    source = str(path)
    p = Path(path)
    if p.suffix.lower() == ".xlsx":
        try:
            info = p.stat()
        except OSError:
            info = None  # the workbook reader says what is wrong
        if info is not None and not stat.S_ISREG(info.st_mode) and not stat.S_ISDIR(info.st_mode):
            raise CaseError([Problem("file", "is not a regular file (a device, a pipe or a "
                                     "socket); a workbook is a file on disk")], source)
        from .workbook import read_workbook_document  # openpyxl: only a workbook needs it

        return read_workbook_document(path)
    raw = _read_bounded(p, source)
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise CaseError([Problem("file", f"is not UTF-8 text (byte {exc.start})")],
                        source) from None
    return parse_document(text, source, p.parent)



def read_document_for_editing(path: str | os.PathLike[str]) -> tuple[CaseDocument, list[str],
                                                                      list[Problem]]:
    """Read a case file that may hold problems, to be fixed in the application.

    Returns the document (the case and its kept run), the warnings about it
    and its problems (none for a case
    that can be solved). A problem whose place the case does not hold any
    more (a choice that is none of its options, read as the default) becomes
    a warning. Raises CaseError, as :func:`read_case` does, only for a file
    that cannot be read as a case at all: missing, unreadable, oversized, not
    JSON, not an OTM case of a known version and units.
    """
    try:
        document, notes = read_document(path)
    except UnsolvableCaseError as exc:
        found = {q.where for p in validate(exc.case) for q in (p, _as_given(p, True))}
        problems: list[Problem] = []
        notes = list(exc.notes)
        for p in exc.problems:
            if any(w == p.where or w.startswith((p.where + ".", p.where + ","))
                   for w in found):
                problems.append(p)
            else:
                notes.append(f"{p}; it is left at its default")
        return exc.document, notes, problems
    return document, notes, []


def read_case_for_editing(path: str | os.PathLike[str]) -> tuple[Case, list[str],
                                                                  list[Problem]]:
    """As :func:`read_document_for_editing`, the case without its kept run."""
    document, notes, problems = read_document_for_editing(path)
    return document.case, notes, problems


def load_case(path: str | os.PathLike[str]) -> Case:
    """Read a case file (``.otm``, or ``.xlsx`` by its suffix); each warning is
    issued as a :class:`CaseWarning`."""
    case, notes = read_case(path)
    for note in notes:
        warnings.warn(f"{path}: {note}", CaseWarning, stacklevel=2)
    return case



def save_case(case: Case, path: str | os.PathLike[str]) -> None:
    """Write ``case`` to ``path`` atomically: ``.otm`` JSON, or a workbook for ``.xlsx``.

    A workbook holds the solved tables too (:func:`otm.core.files.workbook.save_workbook`);
    a case that cannot be solved is still saved, its derived sheets empty.
    """
    save_document(CaseDocument(case), path)


def save_document(document: CaseDocument, path: str | os.PathLike[str]) -> None:
    """Write the case and the run kept with it to ``path`` atomically, as
    :func:`save_case` does."""
    if Path(path).suffix.lower() == ".xlsx":
        from .workbook import save_workbook  # openpyxl: only a workbook needs it

        save_workbook(document.case, path, document.kept_run)
        return
    if not document.scene.empty:  # its files named from the folder the case is written in
        document = document.with_scene(relative_to(document.scene, Path(path).parent))
    text = format_document(document)
    write_atomic(path, lambda handle: handle.write(text))
