"""Opening a workbook that is not trusted: its size, its zip archive and every
XML part are checked (and scanned once, in bounded memory, for what would make
parsing slow) before openpyxl reads it in read-only mode through defusedxml;
every failure is a :class:`~otm.core.model.case.CaseError` naming the file.
"""

from __future__ import annotations

import io
import os
import re
import warnings
import zipfile
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from defusedxml import DefusedXmlException
from openpyxl import load_workbook

from ..model.case import CaseError, Problem
from .case_json import MAX_FILE_BYTES
from .workbook_layout import SHEET_ROWS

MAX_COLUMNS = 60
"""Columns of a sheet that are looked at; cells further right are ignored."""

MAX_UNPACKED_BYTES = 256 * 2**20
"""Most bytes the members of a workbook's zip archive may unpack to."""

MAX_MEMBERS = 5_000
"""Most members a workbook's zip archive may have."""

WORKBOOK_SUFFIXES = (".xlsx", ".xlsm", ".xls", ".ods")
"""Suffixes of the files read as workbooks: an .xls or .ods one is refused with a
message that says to save it as .xlsx."""


_OLE_MAGIC = b"\xd0\xcf\x11\xe0\xa1\xb1\x1a\xe1"
_DTD_MARKERS = tuple((m, m.encode(enc)) for m in ("<!DOCTYPE", "<!ENTITY")
                     for enc in ("ascii", "utf-16-le", "utf-16-be"))
_XML_SUFFIXES = (".xml", ".rels", ".vml")


# -- opening a workbook safely ---------------------------------------------------------


@dataclass(frozen=True)
class _Cell:
    """One cell as read: its value (a formula's saved result), its formula, if an error."""

    value: object = None
    formula: str | None = None
    error: bool = False

    @property
    def blank(self) -> bool:
        if self.formula is not None and self.value is None:
            return False
        return self.value is None or (isinstance(self.value, str) and not self.value.strip())


_EMPTY = _Cell()


class _Book:
    """A workbook opened twice, read-only: for formulas and for their saved values."""

    def __init__(self, raw: bytes, source: str,
                 hidden: dict[str, set[int]] | None = None) -> None:
        self.source = source
        self.formulas = self._load(raw, data_only=False)
        try:
            self.values = self._load(raw, data_only=True)
        except BaseException:
            self.formulas.close()
            raise
        self.names = [ws.title for ws in self.formulas.worksheets]
        self._hidden = hidden or {}

    def hidden_rows(self, name: str) -> set[int]:
        """The numbers of the rows hidden in the worksheet ``name`` (from the archive's scan)."""
        part = str(getattr(self.formulas[name], "_worksheet_path", "")).lstrip("/")
        return self._hidden.get(part, set())

    def _load(self, raw: bytes, data_only: bool) -> Any:
        with self.guard(), warnings.catch_warnings():
            # openpyxl warns about extensions it drops (data validation, slicers).
            warnings.simplefilter("ignore")
            return load_workbook(io.BytesIO(raw), read_only=True, data_only=data_only,
                                 keep_links=False)

    @contextmanager
    def guard(self) -> Iterator[None]:
        """Turn whatever openpyxl raises on a broken file into a CaseError.

        openpyxl parses untrusted XML and can fail with almost any exception
        (KeyError for a missing part, ParseError, ValueError, zlib.error...);
        to the user each means the same: the file is damaged.
        """
        try:
            yield
        except CaseError:
            raise
        except Exception as exc:
            name = type(exc).__name__
            if _defused(exc):
                message = ("holds XML with a DTD or entities, which a workbook never needs; "
                           "refused as unsafe (an XML bomb or external-entity attack)")
            else:
                detail = str(exc).strip() or name
                message = (f"cannot be read as an Excel workbook: it is damaged ({name}: "
                           f"{detail[:160]})")
            raise CaseError([Problem("file", message)], self.source) from None

    def find(self, name: str) -> str | None:
        """The worksheet called ``name`` (any letter case), or None."""
        for title in self.names:
            if title.strip().lower() == name.lower():
                return title
        return None

    def rows(self, name: str, limit: int = SHEET_ROWS, strict: bool = True,
             columns: int = MAX_COLUMNS, formulas: bool = True) -> list[list[_Cell]]:
        """The first ``limit`` rows of a worksheet, each as ``columns`` cells.

        With ``strict``, a sheet with anything in row ``limit + 1`` is refused.
        Without ``formulas`` only the saved values are read (one pass over the
        sheet's XML instead of two: for a long sheet of numbers).
        """
        ws_f, ws_v = self.formulas[name], self.values[name]
        with self.guard():
            # Values first: a huge sheet is refused before it is parsed a second time.
            values = list(ws_v.iter_rows(max_row=limit + 1, max_col=columns))
        if len(values) > limit:
            if strict and any(c.value is not None for c in values[limit]):
                raise CaseError([Problem(name, f"the sheet has more than {limit:,} rows; a "
                                         "case or a template table is far smaller. Is this "
                                         "the right workbook?")], self.source)
            del values[limit:]
        if not formulas:
            return [[_EMPTY if v.value is None else _Cell(v.value, None, v.data_type == "e")
                     for v in row] for row in values]
        out: list[list[_Cell]] = []
        with self.guard():
            formula_rows = ws_f.iter_rows(max_row=max(len(values), 1), max_col=columns)
            for f_row, v_row in zip(formula_rows, values, strict=False):
                cells = []
                for f, v in zip(f_row, v_row, strict=False):
                    if f.value is None and v.value is None:
                        cells.append(_EMPTY)
                        continue
                    formula = None
                    value = v.value
                    if f.data_type == "f":
                        formula = str(getattr(f.value, "text", f.value) or "").lstrip("=")
                        if value is None and v.data_type == "str":
                            # A saved result of "" (a formula filled down past the data,
                            # =IF(A9="","",...)): LibreOffice and Excel store an empty
                            # text; a formula never calculated has no type.
                            value = ""
                    cells.append(_Cell(value, formula, v.data_type == "e"))
                out.append(cells)
        return out

    def close(self) -> None:
        self.formulas.close()
        self.values.close()


def _defused(exc: BaseException | None) -> bool:
    """Whether defusedxml refused the XML behind ``exc`` (openpyxl wraps it)."""
    seen = 0
    while exc is not None and seen < 10:
        if isinstance(exc, DefusedXmlException):
            return True
        exc, seen = exc.__cause__ or exc.__context__, seen + 1
    return False


def _open(path: str | os.PathLike[str]) -> _Book:
    """Check the file's size, zip structure and XML, then open it with openpyxl."""
    source = str(path)
    p = Path(path)

    def refuse(message: str) -> CaseError:
        return CaseError([Problem("file", message)], source)

    try:
        if p.is_dir():
            raise refuse("is a folder, not a workbook")
        if not p.is_file() and p.exists():
            raise refuse("is not a regular file (a pipe or a device?); give a workbook")
        size = p.stat().st_size
        if size > MAX_FILE_BYTES:
            raise refuse(f"is {size / 2**20:.0f} MB; a workbook OTM reads is at most "
                         f"{MAX_FILE_BYTES // 2**20} MB")
        with p.open("rb") as handle:
            raw = handle.read(MAX_FILE_BYTES + 1)
    except FileNotFoundError:
        raise refuse("does not exist") from None
    except OSError as exc:
        raise refuse(f"cannot be read: {exc.strerror or exc}") from None
    if len(raw) > MAX_FILE_BYTES:
        raise refuse(f"is over {MAX_FILE_BYTES // 2**20} MB; a workbook OTM reads is smaller")
    if raw.startswith(_OLE_MAGIC):
        raise refuse("is an Excel 97–2003 workbook (.xls) or a password-protected one; "
                     "save it as an Excel workbook (.xlsx) without a password")
    if not raw.startswith(b"PK"):
        raise refuse("is not an Excel workbook (.xlsx): it is not a zip archive")
    try:
        archive = zipfile.ZipFile(io.BytesIO(raw))
    except (zipfile.BadZipFile, zipfile.LargeZipFile, ValueError, OSError, EOFError):
        raise refuse("is damaged or incomplete (truncated?): its zip archive cannot be "
                     "opened") from None
    with archive:
        scans = _check_archive(archive, refuse)
        if any(scan.sheet and not scan.dimension for scan in scans.values()):
            raw = _with_dimensions(archive, scans)
    hidden = {name: scan.hidden for name, scan in scans.items() if scan.hidden}
    return _Book(raw, source, hidden)


MAX_MEMBER_BYTES = 128 * 2**20
"""Most bytes one part of a workbook's archive may unpack to (a sheet of 500,000
kept Monte Carlo solutions is about 60 MB)."""

MAX_SHEET_ROWS = 1_048_576
"""Most rows a sheet may have (Excel's own limit); counted before parsing."""

MAX_RUN_BYTES = 2**20
"""Most bytes of one XML tag, attribute or text between tags (an Excel cell holds at
most 32,767 characters), and of one row of a sheet."""

MAX_SHARED_STRINGS = 200_000
"""Most entries of a workbook's shared-string table (all loaded when it is opened)."""

MAX_CELL_STYLES = 65_536
"""Most cell formats of a workbook (Excel allows about 64,000)."""


@dataclass
class _PartScan:
    """What one streamed pass over an XML part of the archive found."""

    dtd: str | None = None
    sheet: bool = False
    prefix: str = ""
    dimension: bool = False
    rows: int = 0
    longest_run: int = 0
    longest_row: int = 0
    entries: int = 0
    hidden: set[int] = field(default_factory=set)


_ROOT = re.compile(rb"<([A-Za-z_][\w.-]*:)?(worksheet|sst|styleSheet|workbook)[\s>/]")
_HIDDEN_ROW = re.compile(rb'<(?:[\w.-]+:)?row\b[^>]*?\bhidden="(?:1|true)"[^>]*>')
_ROW_NUMBER = re.compile(rb'\br="([0-9]{1,9})"')


def _scan_part(archive: zipfile.ZipFile, info: zipfile.ZipInfo) -> _PartScan:
    """Stream one XML part once: DTD markers, and the counts and sizes that would
    make parsing it slow (rows, the longest tag or text, the longest row, entries of
    the shared-string table and cell formats, hidden rows), in bounded memory."""
    scan = _PartScan()
    tail = head = b""
    run = row_run = 0  # bytes since the last ">", since the last row start
    row_tag = entry_tag = b""
    with archive.open(info) as handle:
        while chunk := handle.read(1 << 20):
            block = tail + chunk
            for name, marker in _DTD_MARKERS:
                if marker in block:
                    scan.dtd = name
                    return scan
            if len(head) < 65536:
                head += chunk[:65536]
                root = _ROOT.search(head)
                if root is not None:
                    prefix = root.group(1) or b""
                    scan.prefix = prefix.decode("ascii", "replace")
                    kind = root.group(2)
                    scan.sheet = kind == b"worksheet"
                    row_tag = b"<" + prefix + b"row" if scan.sheet else b""
                    entry_tag = {b"sst": b"<" + prefix + b"si",
                                 b"styleSheet": b"<" + prefix + b"xf"}.get(kind, b"")
                    scan.dimension = b"<" + prefix + b"dimension" in head
            pieces = chunk.split(b">")
            run += len(pieces[0])
            if len(pieces) > 1:
                scan.longest_run = max(scan.longest_run, run, *map(len, pieces[1:-1]))
                run = len(pieces[-1])
            scan.longest_run = max(scan.longest_run, run)
            if row_tag:
                # A row start cut by the chunk's edge is found in the next block.
                rows = (tail[-(len(row_tag) - 1):] + chunk).split(row_tag)
                scan.rows += len(rows) - 1
                row_run += len(rows[0])
                if len(rows) > 1:
                    scan.longest_row = max(scan.longest_row, row_run, *map(len, rows[1:-1]))
                    row_run = len(rows[-1])
                scan.longest_row = max(scan.longest_row, row_run)
                if b"hidden" in block:
                    for match in _HIDDEN_ROW.finditer(block):
                        number = _ROW_NUMBER.search(match.group(0))
                        if number is not None:
                            scan.hidden.add(int(number.group(1)))
            if entry_tag:
                scan.entries += (tail[-(len(entry_tag) - 1):] + chunk).count(entry_tag)
            tail = block[-512:]
            if max(scan.longest_run, scan.longest_row) > MAX_RUN_BYTES or \
                    scan.rows > MAX_SHEET_ROWS or \
                    scan.entries > max(MAX_SHARED_STRINGS, MAX_CELL_STYLES):
                break  # refused: no need to read on
    return scan


def _check_archive(archive: zipfile.ZipFile, refuse: Any) -> dict[str, _PartScan]:
    """Refuse zip bombs, non-workbooks, XML with a DTD and parts that would take
    openpyxl minutes, before openpyxl sees them; the scan of each XML part."""
    infos = archive.infolist()
    if len(infos) > MAX_MEMBERS:
        raise refuse(f"is a zip archive of {len(infos):,} parts; a workbook has far fewer")
    names = {info.filename for info in infos}
    if "mimetype" in names and b"opendocument" in archive.read("mimetype")[:200]:
        raise refuse("is an OpenDocument spreadsheet (.ods); save it as an Excel workbook "
                     "(.xlsx)")
    if "[Content_Types].xml" not in names or not any(
            n.startswith("xl/") and "workbook" in n for n in names):
        raise refuse("is a zip archive but not an Excel workbook (it has no "
                     "xl/workbook.xml)")
    unpacked = sum(info.file_size for info in infos)
    if unpacked > MAX_UNPACKED_BYTES:
        raise refuse(f"unpacks to {unpacked / 2**20:,.0f} MB, more than "
                     f"{MAX_UNPACKED_BYTES // 2**20} MB; refused (a zip bomb?)")
    for info in infos:
        if info.file_size > MAX_MEMBER_BYTES:
            raise refuse(f"its part {info.filename} unpacks to {info.file_size / 2**20:,.0f} "
                         f"MB, more than {MAX_MEMBER_BYTES // 2**20} MB; refused (a zip bomb?)")
    scans: dict[str, _PartScan] = {}
    for info in infos:
        if info.flag_bits & 0x1:
            raise refuse(f"is encrypted ({info.filename}); save it without a password")
        if not info.filename.lower().endswith(_XML_SUFFIXES) and \
                info.filename != "[Content_Types].xml":
            continue
        try:
            scan = _scan_part(archive, info)
        except (zipfile.BadZipFile, EOFError, OSError, ValueError, NotImplementedError,
                RuntimeError) as exc:
            raise refuse(f"is damaged: its part {info.filename} cannot be unpacked "
                         f"({exc})") from None
        except Exception as exc:  # zlib.error and the like: a damaged archive
            raise refuse(f"is damaged: its part {info.filename} cannot be unpacked "
                         f"({type(exc).__name__}: {exc})") from None
        if scan.dtd:
            raise refuse(f"its part {info.filename} declares a DTD or an entity ({scan.dtd}), "
                         "which a workbook never needs; refused as unsafe (an XML bomb or "
                         "external-entity attack)")
        _check_scan(info.filename, scan, refuse)
        scans[info.filename] = scan
    return scans


def _check_scan(name: str, scan: _PartScan, refuse: Any) -> None:
    """Refuse a part whose scan shows more than any workbook of templates needs."""
    what = f"its part {name}"
    if scan.longest_run > MAX_RUN_BYTES:
        raise refuse(f"{what} holds a tag, attribute or text of more than "
                     f"{MAX_RUN_BYTES // 2**20} MB (a cell holds at most 32,767 characters); "
                     "refused as damaged or hostile")
    if scan.rows > MAX_SHEET_ROWS:
        raise refuse(f"{what} has more than {MAX_SHEET_ROWS:,} rows, more than Excel allows; "
                     "refused as damaged or hostile")
    if scan.longest_row > MAX_RUN_BYTES:
        raise refuse(f"{what} has a row of more than {MAX_RUN_BYTES // 2**20} MB (more cells "
                     "than Excel allows in a row); refused as damaged or hostile")
    if name.endswith("sharedStrings.xml") and scan.entries > MAX_SHARED_STRINGS:
        raise refuse(f"{what} holds more than {MAX_SHARED_STRINGS:,} texts; a case or a "
                     "template table has far fewer")
    if name.endswith("styles.xml") and scan.entries > MAX_CELL_STYLES:
        raise refuse(f"{what} holds more than {MAX_CELL_STYLES:,} cell formats, more than "
                     "Excel allows; refused as damaged or hostile")


def _with_dimensions(archive: zipfile.ZipFile, scans: dict[str, _PartScan]) -> bytes:
    """The archive again, each sheet without a ``<dimension>`` given one.

    openpyxl looks for a sheet's dimension when it opens it in read-only mode and,
    if there is none, parses the whole sheet to find out (minutes for a long one);
    a nominal ``A1`` is enough, as every read here gives its rows and columns.
    """
    out = io.BytesIO()
    with zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED, compresslevel=1) as target:
        for info in archive.infolist():
            body = archive.read(info)
            scan = scans.get(info.filename)
            if scan is not None and scan.sheet and not scan.dimension:
                root = _ROOT.search(body[:4096])
                if root is not None:
                    end = body.index(b">", root.start()) + 1
                    if body[end - 2:end] != b"/>":
                        tag = f'<{scan.prefix}dimension ref="A1"/>'.encode()
                        body = body[:end] + tag + body[end:]
            target.writestr(info, body)
    return out.getvalue()


