"""Reading and writing ``.otm`` case files (JSON, UTF-8; interfaces.md §1).

A file holds values in its own ``units`` ("us": ft, ft/s; "si": m, m/s),
angles in degrees and roll angles in roll numbers; a :class:`~otm.core.model.case.Case`
holds SI and radians. Reading collects every problem before it gives up
(:class:`~otm.core.model.case.CaseError`); an unknown field is a warning, never
silently dropped. Writing is atomic: a temporary file beside the target,
flushed to disk, then renamed over it, so a failed save leaves the old file.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import re
import stat
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import IO, Any

from otm.resources import EXAMPLE, EXAMPLES, resource

from ..model.case import (
    PATH_INPUTS,
    PATH_MODELS,
    Case,
    CaseError,
    Ejectee,
    Problem,
    Template,
    Vehicle,
    validate,
)
from ..model.case_dict import FORMAT, VERSION, case_to_dict
from ..model.uncertainty_block import merged_block
from ..model.units import UNIT_NAMES, unit_system
from . import saved_run, scene_block
from .document import CaseDocument
from .json_reader import Reader, kind, show
from .occupant_json import as_given, read_blocks, read_entries

MAX_FILE_BYTES = 20 * 1024 * 1024


_TOP_FIELDS = {"format", "version", "title", "units", "vehicle", "path_input", "templates",
               "occupant", "slide", "rest", "occupants", "uncertainty",
               "uncertainty_results", "scene"}
_VEHICLE_FIELDS = {"drag_factor", "cg_height", "initial_roll_rate", "initial_yaw_rate",
                   "scale_roll_rate", "path_model", "length", "width", "known_trip_speed"}
_TEMPLATE_FIELDS = {"ds", "x", "y", "roll", "yaw", "drag_factor"}


class CaseWarning(UserWarning):
    """Something in a case file that was read but not understood."""


class UnsolvableCaseError(CaseError):
    """A case file that was read but holds problems: ``document`` holds the case
    as far as the file gives it (NaN where a number is missing or unusable, the
    default where a choice is) and the run it keeps, ``notes`` the warnings about it."""

    def __init__(self, problems: list[Problem], source: str | None,
                 document: CaseDocument, notes: list[str]) -> None:
        super().__init__(problems, source)
        self.document = document
        self.notes = notes

    @property
    def case(self) -> Case:
        """The case as far as the file gives it."""
        return self.document.case


def case_from_dict(data: object, source: str | None = None) -> tuple[Case, list[str]]:
    """A case and its warnings from parsed JSON; raises CaseError with every problem.
    A kept Monte Carlo run is read and left out (:func:`document_from_dict` keeps it)."""
    document, warnings = document_from_dict(data, source)
    return document.case, warnings


def document_from_dict(data: object, source: str | None = None,
                       folder: Path | None = None) -> tuple[CaseDocument, list[str]]:
    """A case file's document (the case, its kept run and its scene, whose files are
    named relative to ``folder``) and the warnings about it, from parsed JSON;
    raises CaseError with every problem of the case."""
    if not isinstance(data, dict):
        raise CaseError([Problem("file", f"must hold one JSON object, not {kind(data)}")], source)
    early = Reader(unit_system("us"))
    if data.get("format") != FORMAT:
        early.problem("format", f"{show(data.get('format'))} is not \"{FORMAT}\"; "
                      "this is not an OTM case file")
    if data.get("version") != VERSION:
        early.problem("version", f"{show(data.get('version'))} is not supported; "
                      f"this program reads version {VERSION}")
    units = data.get("units")
    if units not in UNIT_NAMES:
        early.problem("units", "is missing" if units is None
                      else f"{show(units)} is not \"us\" or \"si\"")
        units = "us"
    readable = not early.problems  # an OTM case of a known version and known units
    r = Reader(unit_system(str(units)))
    r.problems, r.warnings = early.problems, early.warnings
    r.unknown(data, _TOP_FIELDS, "")

    title = data.get("title", "")
    if not isinstance(title, str):
        r.problem("title", f"{show(title)} must be text")
        title = ""

    veh = r.section(data, "vehicle")
    r.unknown(veh, _VEHICLE_FIELDS, "vehicle.")
    vehicle = Vehicle(
        drag_factor=r.number(veh, "drag_factor", "vehicle.drag_factor", "none"),
        cg_height=r.number(veh, "cg_height", "vehicle.cg_height", "length"),
        initial_roll_rate=r.number(veh, "initial_roll_rate", "vehicle.initial_roll_rate",
                                   "rate", 0.0),
        initial_yaw_rate=r.number(veh, "initial_yaw_rate", "vehicle.initial_yaw_rate",
                                  "rate", 0.0),
        scale_roll_rate=r.flag(veh, "scale_roll_rate", "vehicle.scale_roll_rate", True),
        path_model=r.choice(veh, "path_model", "vehicle.path_model", PATH_MODELS,
                            "interpolated"),
        length=r.number(veh, "length", "vehicle.length", "length", Vehicle.length),
        width=r.number(veh, "width", "vehicle.width", "length", Vehicle.width),
        known_trip_speed=r.optional(veh, "known_trip_speed", "vehicle.known_trip_speed",
                                    "speed"),
    )
    path_input = r.choice(data, "path_input", "path_input", PATH_INPUTS, "ds_y")
    templates = _templates(r, data.get("templates"), path_input)

    uncertainty = data.get("uncertainty")
    if uncertainty is not None and not isinstance(uncertainty, dict):
        r.problem("uncertainty", f"must be an object {{...}}, not {kind(uncertainty)}")
        uncertainty = None
    elif uncertainty is not None and _holds_nonfinite(uncertainty):
        r.problem("uncertainty", "holds NaN or Infinity, which is not a number a case file "
                  "may hold")
        uncertainty = None
    if "occupants" in data:
        entries, offsets = read_entries(r, data, str(units), uncertainty)
    else:
        occupant, slide, rest, by_offsets = read_blocks(r, data, "", str(units))
        entries = [Ejectee("", occupant, slide, rest, None)]
        offsets = {""} if by_offsets else set()

    run = None
    if data.get(saved_run.FIELD) is not None:
        try:
            run = saved_run.run_from_dict(data[saved_run.FIELD], str(units))
        except saved_run.RecordError as exc:
            # A damaged run is no reason to refuse the case: it is derived, and Run makes it again.
            r.warnings.append(f"{saved_run.FIELD}.{exc}; the saved Monte Carlo run is left out")
    first = entries[0]
    case = Case(vehicle=vehicle, templates=tuple(templates), occupant=first.occupant,
                slide=first.slide, rest=first.rest, title=title, units=str(units),
                path_input=path_input, uncertainty=merged_block(uncertainty, first.uncertainty),
                occupant_name=first.name, others=tuple(entries[1:]))
    scene = scene_block.read_field(data, folder, r.system, r.warnings)
    document = CaseDocument(case, run, scene)
    # Every problem at once: the model's checks too, except where a value
    # only stands in for one already reported (a missing field is not also NaN).
    r.problems.extend(_as_given(p, offsets) for p in validate(case) if not r.covers(p.where))
    if r.problems and readable:
        raise UnsolvableCaseError(r.problems, source, document, r.warnings)
    if r.problems:
        raise CaseError(r.problems, source)
    return document, r.warnings


_as_given = as_given


def _templates(r: Reader, rows: object, path_input: str) -> list[Template]:
    if rows is None:
        r.problem("templates", "is missing")
        return []
    if not isinstance(rows, list):
        r.problem("templates", f"must be a list [...], not {kind(rows)}")
        return []
    out = []
    lead = "x" if path_input == "xy" else "ds"
    for i, row in enumerate(rows):
        here = f"template {i}"
        if not isinstance(row, dict):
            r.problem(here, f"must be an object {{...}}, not {kind(row)}", i)
            # A stand-in keeps the later rows' numbers.
            out.append(Template(y=math.nan, roll=math.nan, yaw=math.nan,
                                ds=math.nan if lead == "ds" else None,
                                x=math.nan if lead == "x" else None))
            continue
        r.unknown(row, _TEMPLATE_FIELDS, f"template {i}: ")
        first = r.number(row, lead, f"{here}, {lead}", "length", row=i)
        out.append(Template(
            y=r.number(row, "y", f"{here}, y", "length", row=i),
            roll=r.number(row, "roll", f"{here}, roll", "roll", row=i),
            yaw=r.number(row, "yaw", f"{here}, yaw", "angle", row=i),
            ds=first if lead == "ds" else None,
            x=first if lead == "x" else None,
            drag_factor=r.optional(row, "drag_factor", f"{here}, drag_factor", "none", row=i),
        ))
    return out


def parse_case(text: str, source: str | None = None) -> tuple[Case, list[str]]:
    """A case and its warnings from the text of a ``.otm`` file."""
    document, warnings = parse_document(text, source)
    return document.case, warnings


def parse_document(text: str, source: str | None = None,
                   folder: Path | None = None) -> tuple[CaseDocument, list[str]]:
    """The document (case, kept run, scene) and its warnings from the text of a
    ``.otm`` file in ``folder``."""
    try:
        # NaN and Infinity are read as floats so that the field holding them is named.
        data = json.loads(text, parse_constant=float)
    except json.JSONDecodeError as exc:
        raise CaseError([Problem(f"line {exc.lineno}, column {exc.colno}",
                                 f"not valid JSON: {exc.msg}")], source) from None
    except ValueError as exc:
        raise CaseError([Problem("file", str(exc))], source) from None
    except RecursionError:
        raise CaseError([Problem("file", "is nested too deeply to be a case file")],
                        source) from None
    return document_from_dict(data, source, folder)


def _holds_nonfinite(value: object) -> bool:
    """Whether parsed JSON holds a NaN or an infinity anywhere."""
    stack = [value]
    while stack:
        item = stack.pop()
        if isinstance(item, float) and not math.isfinite(item):
            return True
        if isinstance(item, dict):
            stack.extend(item.values())
        elif isinstance(item, list):
            stack.extend(item)
    return False


def _read_bounded(p: Path, source: str) -> bytes:
    """The bytes of a case file, refused at once if it is not a regular file
    (a folder, a FIFO, a device such as /dev/zero) or holds more than
    :data:`MAX_FILE_BYTES` (checked on what is read, not only on its size)."""
    limit = f"a case file is at most {MAX_FILE_BYTES // 2**20} MB"
    try:
        # O_NONBLOCK: opening a FIFO with no writer must not wait for one.
        fd = os.open(p, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_BINARY", 0))
    except FileNotFoundError:
        raise CaseError([Problem("file", "does not exist")], source) from None
    except IsADirectoryError:
        raise CaseError([Problem("file", "is a folder, not a case file")], source) from None
    except OSError as exc:
        raise CaseError([Problem("file", f"cannot be read: {exc.strerror}")], source) from None
    try:
        info = os.fstat(fd)
        if stat.S_ISDIR(info.st_mode):
            raise CaseError([Problem("file", "is a folder, not a case file")], source)
        if not stat.S_ISREG(info.st_mode):
            raise CaseError([Problem("file", "is not a regular file (a device, a pipe or a "
                                     "socket); a case file is a file on disk")], source)
        if info.st_size > MAX_FILE_BYTES:
            raise CaseError([Problem("file", f"is {info.st_size / 1e6:.0f} MB; {limit}")],
                            source)
        if hasattr(os, "O_NONBLOCK"):  # POSIX: read the regular file as usual
            os.set_blocking(fd, True)
        with os.fdopen(os.dup(fd), "rb") as handle:
            raw = handle.read(MAX_FILE_BYTES + 1)
    except OSError as exc:
        raise CaseError([Problem("file", f"cannot be read: {exc.strerror}")], source) from None
    finally:
        os.close(fd)
    if len(raw) > MAX_FILE_BYTES:
        raise CaseError([Problem("file", f"is more than {MAX_FILE_BYTES // 2**20} MB; {limit}")],
                        source)
    return raw


def format_case(case: Case) -> str:
    """The text of a ``.otm`` file holding ``case`` alone (no kept run)."""
    return format_document(CaseDocument(case))


def format_document(document: CaseDocument, folder: Path | None = None) -> str:
    """The text of a ``.otm`` file (in ``folder``): indented JSON, one template per
    line, the kept Monte Carlo run (if any) in :func:`saved_run.format_run`'s form
    and the scene (if any) last."""
    case = document.case
    data = case_to_dict(case)
    rows = data.pop("templates")
    body = json.dumps(data, indent=2, ensure_ascii=False)
    lines = ",\n".join("    " + json.dumps(row, ensure_ascii=False) for row in rows)
    block = f'"templates": [\n{lines}\n  ]' if rows else '"templates": []'
    # Put the templates back after path_input, where a reader expects them.
    marker = f'"path_input": {json.dumps(data["path_input"])},'
    text = body.replace(marker, f"{marker}\n  {block},", 1)
    if document.kept_run is not None:
        run = saved_run.format_run(saved_run.run_to_dict(document.kept_run))
        text = f'{text.removesuffix("}").rstrip()},\n  "{saved_run.FIELD}": {run}\n}}'
    scene = scene_block.format_field(document.scene, folder, unit_system(case.units)) \
        if case.units in UNIT_NAMES else ""
    if scene:
        text = f'{text.removesuffix("}").rstrip()},\n  {scene}\n}}'
    return text + "\n"


def write_atomic(path: str | os.PathLike[str], write: Callable[[Any], None],
                 binary: bool = False) -> None:
    """Write a file through ``write(handle)`` so that it is never left half written.

    The data goes to a temporary file in the same folder, is flushed to disk,
    and only then replaces ``path``. If ``write`` raises, the old file is
    untouched and the temporary file is removed; the temporary files of saves
    of ``path`` that were killed mid-write are removed first.
    """
    target = Path(path)
    remove_stale_temporaries(target)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".tmp", dir=target.parent)
    # A lock on the temporary file while it is written says "in use" to the
    # clean-up of another save of the same file; a killed save's lock is gone.
    lock: int | None = None
    try:
        lock = _hold_lock(tmp)
        handle: IO[Any] = os.fdopen(fd, "wb") if binary else os.fdopen(fd, "w", encoding="utf-8")
        with handle:
            write(handle)
            handle.flush()
            os.fsync(handle.fileno())
        if target.exists():
            os.chmod(tmp, target.stat().st_mode & 0o777)
        else:
            os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, target)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    finally:
        if lock is not None:
            os.close(lock)


def temporary_pattern(target: Path) -> re.Pattern[str]:
    """The names :func:`write_atomic` gives its temporary files for ``target``:
    ``.NAME.XXXXXXXX.tmp`` beside it (eight characters from :mod:`tempfile`)."""
    return re.compile(rf"\.{re.escape(target.name)}\.[a-z0-9_]{{8}}\.tmp")


def remove_stale_temporaries(target: Path) -> None:
    """Delete the temporary files that interrupted saves of ``target`` left
    beside it (a save killed mid-write cannot remove its own). A temporary
    file that a running save holds (locked) is left alone; so is anything
    that cannot be removed."""
    pattern = temporary_pattern(target)
    try:
        entries = list(os.scandir(target.parent))
    except OSError:
        return
    for entry in entries:
        if not pattern.fullmatch(entry.name):
            continue
        try:
            if not entry.is_file(follow_symlinks=False):
                continue
            fd = os.open(entry.path, os.O_RDONLY)
            try:
                if _try_lock(fd):
                    os.unlink(entry.path)
            finally:
                os.close(fd)
        except OSError:
            continue


def _hold_lock(path: str) -> int | None:
    """A descriptor holding an exclusive lock on ``path`` (close it to release),
    or None where files are not locked so (Windows: an open file could not be
    renamed over the target, and cannot be deleted by another save anyway)."""
    try:
        import fcntl  # noqa: F401 (only whether it exists)
    except ImportError:
        return None
    fd = os.open(path, os.O_RDONLY)
    _try_lock(fd)
    return fd


def _try_lock(fd: int) -> bool:
    """Take an exclusive lock on an open file without waiting; whether it was free.

    Where there is no ``fcntl`` (Windows) an open file cannot be deleted
    anyway, so the answer is yes and the deletion itself fails."""
    try:
        import fcntl
    except ImportError:
        return True
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        return False
    return True


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def read_example(name: str = "paper") -> tuple[Case, list[str]]:
    """A bundled example (:data:`otm.resources.EXAMPLES`): by default the paper's
    case with this project's occupant estimate; KeyError for a name there is not."""
    path = EXAMPLE if name == "paper" else EXAMPLES[name]
    source = "example" if name == "paper" else f"example {name}"
    return parse_case(resource(path).read_text(encoding="utf-8"), source)


DIGEST_DIGITS = 12
"""Significant digits of every number :func:`case_digest` hashes."""


def canonical_number(value: float) -> float:
    """``value`` as the digest sees it: rounded to 15 significant digits (what a
    spreadsheet program such as LibreOffice keeps), then to :data:`DIGEST_DIGITS`.

    The first rounding makes the result a function of the 15-digit decimal
    alone, so a number re-saved with 15 digits gives exactly the same result
    (a 15-digit decimal reads back as itself); ``-0`` is 0.
    """
    if not math.isfinite(value):
        return value
    return float(f"{float(f'{value:.15g}'):.{DIGEST_DIGITS}g}") + 0.0


def canonical_inputs(case: Case) -> str:
    """The case's inputs as canonical JSON: the ``.otm`` file's object without
    the kept run, keys sorted, no spaces, every number :func:`canonical_number`."""

    def canonical(value: Any) -> Any:
        if isinstance(value, float):
            return canonical_number(value)
        if isinstance(value, dict):
            return {k: canonical(v) for k, v in value.items()}
        if isinstance(value, list):
            return [canonical(v) for v in value]
        return value

    data = canonical(case_to_dict(case))
    return json.dumps(data, sort_keys=True, ensure_ascii=False, separators=(",", ":"))


def case_digest(case: Case) -> str:
    """SHA-256 (hex) of the case's inputs: of :func:`canonical_inputs` in UTF-8.

    Two reports with the same digest come from the same inputs, whatever
    file or program state they were made from; a workbook re-saved by a
    spreadsheet program that keeps 15 significant digits gives the same digest.
    """
    return hashlib.sha256(canonical_inputs(case).encode("utf-8", "surrogatepass")).hexdigest()
