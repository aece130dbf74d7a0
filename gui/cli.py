"""The ``otm`` command (docs/command-line.md).

``otm``, ``otm --example`` and ``otm CASE`` open the application (or say
in one line that there is no display); ``otm --version`` prints the
version; ``otm solve`` prints tables or JSON and never imports Qt. Output
paths are checked before any work. A user's mistake (a missing file, a bad field,
a template that breaks the model) exits with status 2 and a message on
stderr that names the file, the row or the field; never a traceback. A
value outside its usual range (:mod:`otm.core.analysis.plausibility`) is a
``otm: warning:`` line on stderr and changes no exit status.
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TextIO

from otm.core import (
    Case,
    CaseDocument,
    CaseError,
    Result,
    read_document,
    save_document,
    solve,
    validate,
)
from otm.core.analysis.plausibility import check
from otm.core.files.casefile import read_example
from otm.core.files.version import program_version
from otm.core.model.occupants import for_occupant, occupant_label, solve_occupants
from otm.resources import EXAMPLES

from .cli_occupants import check_blocks, chosen_occupant, print_solve, warn_occupants

EXIT_USER_ERROR = 2
COMMANDS = ("solve", "convert", "report", "uncertainty", "fit-drag", "scene")


class UsageError(Exception):
    """A command line that cannot be carried out, in the user's words."""


def load(path: str | None, example: bool | str) -> Case:
    """The case named on the command line (or the example), warnings on stderr."""
    return load_document(path, example).case


def load_document(path: str | None, example: bool | str) -> CaseDocument:
    """The case named on the command line (or the example: True or "paper" for the
    paper's, or another bundled example's name) and the Monte Carlo run its file
    keeps, warnings on stderr."""
    if isinstance(example, str) and example not in EXAMPLES and _looks_like_case(example):
        raise UsageError("give a case file or --example (one of the two)")
    if bool(example) == (path is not None):
        raise UsageError("give a case file or --example (one of the two)")
    if example:
        name = example if isinstance(example, str) else "paper"
        if name not in EXAMPLES:
            raise UsageError(f"--example {name}: there is no such example; the bundled "
                             f"examples are {', '.join(EXAMPLES)}")
        case, notes = read_example(name)
        document = CaseDocument(case)
        source = "example" if name == "paper" else f"example {name}"
    else:
        assert path is not None
        document, notes = read_any(path)
        case = document.case
        source = path
    for note in notes:
        print(f"otm: warning: {source}: {note}", file=sys.stderr)
    if case.uncertainty is not None or any(e.uncertainty for e in case.others):
        # Every command checks the block, the application only marks it (to be fixed there).
        check_blocks(case, source)
    return document


def source_name(args: argparse.Namespace) -> str:
    """How warnings name the case: its file, or "example" (and its name)."""
    if args.example:
        return "example" if args.example in (True, "paper") else f"example {args.example}"
    return str(args.case)


def warn_implausible(result: Result, source: str) -> None:
    """The plausibility warnings of a solved case on stderr, one line each."""
    for warning in check(result):
        print(f"otm: warning: {source}: {warning}", file=sys.stderr)


def warn_if_solvable(case: Case, source: str) -> None:
    """:func:`warn_implausible` for a case that validates (one that does not
    is the command's own error to report, or not), for each of its occupants."""
    if not validate(case):
        warn_occupants(case, solve_occupants(case), source)


def describe_error(exc: CaseError) -> str:
    """A CaseError as the command line prints it: file first, one problem a line."""
    head = f"otm: {exc.source}: " if exc.source else "otm: "
    if len(exc.problems) == 1:
        return head + str(exc.problems[0])
    lines = [f"{head}{len(exc.problems)} problems:"]
    lines += [f"  {p}" for p in exc.problems]
    return "\n".join(lines)


def read_any(path: str) -> tuple[CaseDocument, list[str]]:
    """A case and its kept run from a ``.otm`` file or an Excel workbook (by its
    suffix; an .ods or .xls one is refused with the message to save it as .xlsx)."""
    from otm.core.files.workbook import WORKBOOK_SUFFIXES, read_workbook_document

    suffix = Path(path).suffix.lower()
    if suffix in WORKBOOK_SUFFIXES and suffix != ".xlsx":
        return read_workbook_document(path)
    return read_document(path)


def check_output(arg: str, option: str, suffixes: Sequence[str]) -> Path:
    """The output file the user named, checked before any work: its suffix,
    and that it can be a file in a folder that exists. Raises UsageError
    naming the user's path."""
    out = Path(arg)
    if out.suffix.lower() not in suffixes:
        names = " or ".join(suffixes)
        raise UsageError(f"{option} {arg}: the file must end in {names}")
    if out.is_dir():
        suffix = out.suffix.lower() if out.suffix.lower() in suffixes else suffixes[0]
        raise UsageError(f"{option} {arg}: is a folder; give the file to write, such as "
                         f"{out / ('case' + suffix)}")
    folder = out.parent
    if not folder.exists():
        raise UsageError(f"{option} {arg}: the folder {folder} does not exist")
    if not folder.is_dir():
        raise UsageError(f"{option} {arg}: {folder} is not a folder")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise UsageError(f"{option} {arg}: cannot write in the folder {folder}")
    return out


def write_output(out: Path, write: Callable[[], None]) -> None:
    """Run ``write``; an OSError (disk full, permission) becomes a UsageError
    naming the user's file, never the temporary file the save went through."""
    try:
        write()
    except OSError as exc:
        raise UsageError(f"{out}: cannot be written: {exc.strerror or exc}") from None


def draws_argument(text: str) -> int:
    """``--draws N``: a whole number from 1 to the documented maximum."""
    from otm.core.analysis.uncertainty import MAX_DRAWS

    try:
        value = int(text.replace("_", "").replace(",", ""))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
    if not 1 <= value <= MAX_DRAWS:
        raise argparse.ArgumentTypeError(
            f"{text} is not between 1 and {MAX_DRAWS:,} (the most draws of one run)")
    return value


def seed_argument(text: str) -> int:
    """``--seed S``: a whole number from 0 to 2**63 - 1."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
    if not 0 <= value < 2**63:
        raise argparse.ArgumentTypeError(f"{text} is not between 0 and {2**63 - 1}")
    return value


def speed_argument(text: str) -> float:
    """``--trip-speed V``: a number greater than 0 (in the case's road-speed unit)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not (value > 0 and value < float("inf")):
        raise argparse.ArgumentTypeError(f"{text} is not a speed greater than 0")
    return value


class ProgressLine:
    """``done of total draws`` on one line of stderr, rewritten in place at most
    every 0.2 s, when stderr is a terminal (and not at all otherwise)."""

    def __init__(self, stream: TextIO | None = None) -> None:
        self.stream: TextIO = sys.stderr if stream is None else stream
        self.shown = False
        self.last = 0.0
        self.started = time.monotonic()

    @property
    def wanted(self) -> bool:
        try:
            return self.stream.isatty()
        except (AttributeError, ValueError):  # a replaced or closed stream
            return False

    def __call__(self, done: int, total: int) -> None:
        now = time.monotonic()
        if not self.wanted or (now - self.last < 0.2 and done < total):
            return
        self.last = now
        text = f"\rotm: {done:,} of {total:,} draws solved ({now - self.started:.0f} s)"
        self.stream.write(text)
        self.stream.flush()
        self.shown = True

    def close(self) -> None:
        """Clear the line, so that what follows starts on a clean one."""
        if self.shown:
            self.stream.write("\r\033[K")
            self.stream.flush()
            self.shown = False


def _case_arguments(command: argparse.ArgumentParser) -> None:
    """CASE or --example [NAME], which every command that reads a case takes."""
    command.add_argument("case", nargs="?", metavar="CASE", help="a .otm or .xlsx case")
    command.add_argument("--example", nargs="?", const=True, default=False, metavar="NAME",
                         help="use a bundled example: the paper case (default) or "
                         f"{', '.join(name for name in EXAMPLES if name != 'paper')}")


def _parser() -> tuple[argparse.ArgumentParser, dict[str, argparse.ArgumentParser]]:
    """The ``otm`` parser and each command's own (whose usage a mistake there shows)."""
    parser = argparse.ArgumentParser(
        prog="otm", formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Occupant Trajectory Model. With no command, opens the application\n"
        "(with CASE, or the bundled example).",
        epilog="Every command, option and JSON key: docs/command-line.md\n"
        "The case file: docs/case-file.md\n"
        "The warnings about unusual values: docs/plausibility.md")
    parser.add_argument("--version", action="version", version=f"otm {program_version()}")
    parser.add_argument("--example", action="store_true",
                        help="open the application with the bundled paper case")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    solve_p = sub.add_parser("solve", help="print Table 1 and the ejection solutions",
                             description="Solve a case and print the template table (Table 1) "
                             "and the ejection solutions (Table 2) in the case's units.")
    _case_arguments(solve_p)
    solve_p.add_argument("--json", action="store_true",
                         help="print one JSON object, SI units in the key names")
    convert_p = sub.add_parser("convert", help="convert between .otm and .xlsx",
                               description="Convert a case between a .otm file and an Excel "
                               "workbook; the output's suffix says which.")
    _case_arguments(convert_p)
    convert_p.add_argument("-o", "--output", required=True, metavar="OUT",
                           help="the file to write (.otm or .xlsx)")
    convert_p.add_argument("--case", dest="base", metavar="BASE",
                           help="take only the templates from CASE (a sheet laid out like "
                           "Table 1) and everything else from BASE (.otm or .xlsx); a sheet "
                           "without OTM's Case sheet takes the rest from the bundled example")
    report_p = sub.add_parser("report", help="write the printed report as PDF",
                              description="Write the report of a case as a PDF, without a "
                              "window.")
    _case_arguments(report_p)
    report_p.add_argument("-o", "--output", required=True, metavar="OUT.pdf",
                          help="the PDF to write")
    report_p.add_argument("--paper", choices=("letter", "a4"), default=None,
                          help="page size (default: by the case's units, letter for us, "
                          "a4 for si)")
    unc_p = sub.add_parser("uncertainty", help="Monte Carlo over the case's uncertainty block",
                           description="Draw N variants of the case from its uncertainty "
                           "block, solve each, and print the clusters of ejection solutions "
                           "with their probability and 5/50/95 percent values.")
    _case_arguments(unc_p)
    unc_p.add_argument("--draws", type=draws_argument, default=2000, metavar="N",
                       help="number of draws, 1 to 1,000,000 (default 2000)")
    unc_p.add_argument("--seed", type=seed_argument, default=None, metavar="S",
                       help="seed for reproducible draws (default: a new one, printed)")
    unc_p.add_argument("--json", action="store_true",
                       help="print one JSON object, SI units in the key names")
    unc_p.add_argument("--occupant", metavar="NAME", default=None,
                       help="the occupant whose ejection is drawn, in a case of several "
                       "(default: the first)")
    unc_p.add_argument("--keep", metavar="OUT",
                       help="also write the case with this run kept in it to OUT (.otm or "
                       ".xlsx; CASE itself to add the run to it); the application shows it")
    fit_p = sub.add_parser("fit-drag", help="the drag factor that gives a known trip speed",
                           description="Solve the case's single drag factor so that the "
                           "model's trip speed (Eq 1) equals the known one: the case's "
                           "vehicle.known_trip_speed, or --trip-speed. Intervals with a drag "
                           "factor of their own keep it.")
    _case_arguments(fit_p)
    fit_p.add_argument("--trip-speed", type=speed_argument, default=None, metavar="V",
                       help="the known trip speed in the case's units (mph for us, km/h for "
                       "si); default: the case's vehicle.known_trip_speed")
    fit_p.add_argument("--json", action="store_true",
                       help="print one JSON object, SI units in the key names")
    fit_p.add_argument("-o", "--output", metavar="OUT",
                       help="also write the case with the fitted drag factor (.otm or .xlsx)")
    scene_p = sub.add_parser(
        "scene", help="templates and point of rest from survey points",
        description="Write a case whose templates are survey points T0, T1, … (T1F ahead "
        "of the CG gives its yaw) and whose point of rest is the POR point, in x/y input: "
        "origin at T0, x axis towards T1. Everything else comes from BASE (or the bundled "
        "example).")
    scene_p.add_argument("points", metavar="POINTS",
                         help="a point file (.csv, .txt, …) or a DXF drawing (.dxf)")
    scene_p.add_argument("-o", "--output", required=True, metavar="CASE.otm",
                         help="the case to write (.otm or .xlsx)")
    scene_p.add_argument("--case", dest="base", metavar="BASE",
                         help="the case that gives the parameters and, template by template, "
                         "the roll numbers (and a yaw where no point gives one)")
    scene_p.add_argument("--order", default="PNEZD", type=str.upper,
                         help="the point file's columns: PNEZD (default), PENZD, NEZD, ENZD "
                         "or XYZD; a DXF drawing has none")
    scene_p.add_argument("--units", choices=("ft", "m"), default=None,
                         help="the point file's length unit (required for a point file, and "
                         "for a DXF drawing that does not set $INSUNITS)")
    scene_p.add_argument("--quarter-rolls", choices=("left", "right"), default=None,
                         help="template n at n/4 rolls (negative for left-side leading), "
                         "instead of BASE's roll numbers")
    commands = {"solve": solve_p, "convert": convert_p, "report": report_p,
                "uncertainty": unc_p, "fit-drag": fit_p, "scene": scene_p}
    return parser, commands


def run_uncertainty(args: argparse.Namespace) -> int:
    """``otm uncertainty``: the Monte Carlo clusters as text or JSON."""
    from otm.core.analysis.uncertainty import cli_run
    from otm.core.files.uncertainty_text import cli_text

    out = check_output(args.keep, "--keep", (".otm", ".xlsx")) if args.keep else None
    document = load_document(args.case, args.example)
    try:
        index = chosen_occupant(document.case, args.occupant)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    case = for_occupant(document.case, index)
    name = occupant_label(document.case, index) if document.case.others else None
    warn_if_solvable(case, source_name(args))
    progress = ProgressLine()
    try:
        result = cli_run(case, args.draws, args.seed, progress=progress)
    finally:
        progress.close()
    sys.stdout.write(cli_text(case, result, args.json, name))
    if out is not None:
        kept = document.with_run(result)
        write_output(out, lambda: save_document(kept, out))
    return 0


def run_convert(args: argparse.Namespace) -> int:
    """``otm convert``: .otm <-> .xlsx by the output's suffix; with ``--case BASE``
    (or a sheet without OTM's Case sheet) the sheet's templates go into BASE (or the
    example), as File › Import Excel does."""
    out = check_output(args.output, "-o", (".otm", ".xlsx"))
    document = _convert_input(args)
    case = document.case
    if out.suffix.lower() == ".xlsx":
        from otm.core.files.workbook import write_workbook

        result = solve(case)
        warn_occupants(case, solve_occupants(case), source_name(args))
        write_output(out, lambda: write_workbook(case, result, out, document.kept_run))
    else:
        warn_if_solvable(case, source_name(args))
        write_output(out, lambda: save_document(document, out))
    return 0


def _convert_input(args: argparse.Namespace) -> CaseDocument:
    """The case ``otm convert`` writes (with the run its file keeps), its notes and
    warnings on stderr."""
    from otm.core.files.workbook import WORKBOOK_SUFFIXES, import_templates

    sheet = args.case
    if args.base is None and (args.example or sheet is None or
                              Path(sheet).suffix.lower() not in WORKBOOK_SUFFIXES):
        return load_document(sheet, args.example)
    if sheet is None or args.example:
        raise UsageError("--case BASE takes the templates of a workbook: give the workbook "
                         "as CASE, not --example")
    if args.base is None:
        try:
            return load_document(sheet, False)
        except CaseError as exc:
            if not any("case parameters are missing" in p.message for p in exc.problems):
                raise
        base, source = read_example()[0], "the bundled example"
    else:
        base, source = load(args.base, False), args.base
    case, notes = import_templates(sheet, base)
    for note in notes:
        print(f"otm: warning: {sheet}: {note}", file=sys.stderr)
    print(f"otm: {sheet}: the templates are the sheet's; the vehicle, occupant, slide and "
          f"point of rest are those of {source}", file=sys.stderr)
    return CaseDocument(case)


def run_scene(args: argparse.Namespace) -> int:
    """``otm scene``: a case from survey points, what was taken and skipped printed.
    The points are kept as the written case's scene layer, in the frame of BASE's
    first point layer if it has one (else from T0 towards T1)."""
    import dataclasses

    from otm.core.files.scene_files import file_sha256, read_points
    from otm.core.model.scene import PointLayer
    from otm.core.model.scene_points import case_from_points

    out = check_output(args.output, "-o", (".otm", ".xlsx"))
    if args.base is None:
        base, base_name = CaseDocument(read_example()[0]), "the bundled example"
    else:
        base, base_name = load_document(args.base, False), args.base
    is_dxf = Path(args.points).suffix.lower() == ".dxf"
    read = read_points(args.points, None if is_dxf else args.order, args.units)
    for note in read.notes:
        print(f"otm: warning: {args.points}: {note}", file=sys.stderr)
    frame = base.scene.layers[0].frame if base.scene.layers else None
    made = case_from_points(list(read.points), base.case, base_templates=args.base is not None,
                            quarter_rolls=args.quarter_rolls, frame=frame, source=args.points)
    how = "a DXF drawing" if is_dxf else f"columns {args.order}"
    units = f", {args.units}" if args.units else ""
    print(f"{args.points}: {len(read.points)} points ({how}{units})")
    if frame is not None:
        print(f"the frame is that of {base_name}'s scene")
    for line in made.took:
        print(f"took {line}")
    for line in made.skipped:
        print(f"skipped {line}")
    print(f"the vehicle, occupant and slide are those of {base_name}")
    problems = validate(made.case)
    if problems:
        raise CaseError(problems, args.points)
    warn_implausible(solve(made.case), str(out))
    layer = PointLayer(str(Path(args.points).resolve()), None if is_dxf else args.order,
                       args.units, made.frame, read.points, file_sha256(args.points))
    scene = dataclasses.replace(base.scene, layers=(layer,))
    document = CaseDocument(made.case, scene=scene)
    write_output(out, lambda: save_document(document, out))
    print(f"wrote {out}")
    return 0


def run_report(args: argparse.Namespace) -> int:
    """``otm report``: the printed report as PDF (Qt, but no window)."""
    out = check_output(args.output, "-o", (".pdf",))
    document = load_document(args.case, args.example)
    case = document.case
    results = solve_occupants(case)  # a case that cannot be solved: a user error before Qt
    result = results[0] if not case.others else solve(case)  # the report's own: the whole case
    warn_occupants(case, results, source_name(args))
    from otm.gui.paper import paper_for_units
    from otm.gui.report import write_pdf

    paper = args.paper or paper_for_units(case.units)
    write_output(out, lambda: write_pdf(case, out, paper=paper, result=result,
                                        kept_run=document.kept_run, scene=document.scene))
    return 0


def run_fit_drag(args: argparse.Namespace) -> int:
    """``otm fit-drag``: the single drag factor that gives the known trip speed."""
    from otm.core.analysis.drag_fit import fit_drag_factor, fit_report, fit_to_json
    from otm.core.files.jsonout import dumps
    from otm.core.model.units import unit_system

    out = check_output(args.output, "-o", (".otm", ".xlsx")) if args.output else None
    case = load(args.case, args.example)
    target = None if args.trip_speed is None else \
        unit_system(case.units).to_si(args.trip_speed, "road_speed")
    try:
        fit = fit_drag_factor(case, target)
    except CaseError as exc:
        raise CaseError(exc.problems, source_name(args)) from None
    warn_if_solvable(fit.case, source_name(args))
    if args.json:
        sys.stdout.write(dumps(fit_to_json(fit)) + "\n")
    else:
        sys.stdout.write(fit_report(fit, case.units))
    if out is not None:
        fitted = fit.case
        if out.suffix.lower() == ".xlsx":
            from otm.core.files.workbook import write_workbook

            write_output(out, lambda: write_workbook(fitted, solve(fitted), out))
        else:
            write_output(out, lambda: save_document(CaseDocument(fitted), out))
    return 0


def run_solve(args: argparse.Namespace) -> int:
    """``otm solve``: the tables as text, or JSON."""
    from otm.core.files.jsonout import dumps, result_to_json
    from otm.core.files.text import solve_report

    case = load(args.case, args.example)
    if case.others:
        print_solve(case, args.json, source_name(args))
        return 0
    result = solve(case)
    warn_implausible(result, source_name(args))
    if args.json:
        sys.stdout.write(dumps(result_to_json(result)) + "\n")
    else:
        sys.stdout.write(solve_report(result))
    return 0


def _looks_like_case(arg: str) -> bool:
    return Path(arg).suffix.lower() in (".otm", ".xlsx") or Path(arg).is_file()


def no_display() -> bool:
    """Whether a window cannot be shown: on Linux and the like, neither an X
    nor a Wayland display and no Qt platform chosen (Qt would abort)."""
    if sys.platform in ("win32", "darwin"):
        return False
    return not any(os.environ.get(name)
                   for name in ("DISPLAY", "WAYLAND_DISPLAY", "QT_QPA_PLATFORM"))


def open_window(path: str | None) -> int:
    """``otm``, ``otm CASE``, ``otm --example``: the application, if it can be shown."""
    if no_display():
        print("otm: no display to open the window on (set DISPLAY); the solve, report, "
              "convert, uncertainty and scene commands need none", file=sys.stderr)
        return EXIT_USER_ERROR
    from otm.gui.app import run_app

    return run_app(path)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``otm`` command; returns the exit status."""
    args_list = list(sys.argv[1:] if argv is None else argv)
    if not args_list or (args_list[0] not in COMMANDS and not args_list[0].startswith("-")):
        if args_list and not _looks_like_case(args_list[0]):
            print(f"otm: {args_list[0]!r} is neither a command ({', '.join(COMMANDS)}) "
                  "nor a case file (.otm)", file=sys.stderr)
            return EXIT_USER_ERROR
        if len(args_list) > 1:
            print(f"otm: opens one case; {' '.join(args_list[1:])!r} is left over (the "
                  f"commands are {', '.join(COMMANDS)})", file=sys.stderr)
            return EXIT_USER_ERROR
        return open_window(args_list[0] if args_list else None)
    parser, commands = _parser()
    try:
        args, extra = parser.parse_known_args(args_list)
        if extra:
            # A mistake inside a command is shown with that command's usage.
            (commands.get(args.command) or parser).error(
                f"unrecognized arguments: {' '.join(extra)}")
    except SystemExit as exc:
        return int(exc.code or 0)
    try:
        if args.command is None:
            if args.example:
                return open_window(None)
            parser.print_help()
            return EXIT_USER_ERROR
        if args.command == "solve":
            return run_solve(args)
        if args.command == "convert":
            return run_convert(args)
        if args.command == "report":
            return run_report(args)
        if args.command == "fit-drag":
            return run_fit_drag(args)
        if args.command == "scene":
            return run_scene(args)
        return run_uncertainty(args)
    except CaseError as exc:
        print(describe_error(exc), file=sys.stderr)
        return EXIT_USER_ERROR
    except UsageError as exc:
        print(f"otm: {exc}", file=sys.stderr)
        return EXIT_USER_ERROR
    except BrokenPipeError:
        return 0
    except OSError as exc:
        print(f"otm: {exc.filename or ''}: {exc.strerror or exc}", file=sys.stderr)
        return EXIT_USER_ERROR


if __name__ == "__main__":
    sys.exit(main())
