"""The ``otm`` command (interfaces.md §2).

``otm`` and ``otm CASE`` open the application; ``otm solve`` prints tables
or JSON and never imports Qt. A user's mistake (a missing file, a bad field,
a template that breaks the model) exits with status 2 and a message on
stderr that names the file, the row or the field; never a traceback.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from pathlib import Path

from core import Case, CaseError, read_case, solve
from core.casefile import read_example

EXIT_USER_ERROR = 2
COMMANDS = ("solve",)


class UsageError(Exception):
    """A command line that cannot be carried out, in the user's words."""


def load(path: str | None, example: bool) -> Case:
    """The case named on the command line (or the example), warnings on stderr."""
    if example == (path is not None):
        raise UsageError("give a case file or --example (one of the two)")
    if example:
        case, notes = read_example()
        source = "example"
    else:
        assert path is not None
        if Path(path).suffix.lower() == ".xlsx":
            raise UsageError(f"{path}: Excel workbooks cannot be read yet; use a .otm case file")
        case, notes = read_case(path)
        source = path
    for note in notes:
        print(f"otm: warning: {source}: {note}", file=sys.stderr)
    return case


def describe_error(exc: CaseError) -> str:
    """A CaseError as the command line prints it: file first, one problem a line."""
    head = f"otm: {exc.source}: " if exc.source else "otm: "
    if len(exc.problems) == 1:
        return head + str(exc.problems[0])
    lines = [f"{head}{len(exc.problems)} problems:"]
    lines += [f"  {p}" for p in exc.problems]
    return "\n".join(lines)


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="otm", description="Occupant Trajectory Model. With no command, opens the "
        "application (with CASE, or the bundled example).")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    solve_p = sub.add_parser("solve", help="print Table 1 and the ejection solutions",
                             description="Solve a case and print the template table (Table 1) "
                             "and the ejection solutions (Table 2) in the case's units.")
    solve_p.add_argument("case", nargs="?", metavar="CASE", help="a .otm case file")
    solve_p.add_argument("--example", action="store_true", help="use the bundled paper case")
    solve_p.add_argument("--json", action="store_true",
                         help="print one JSON object, SI units in the key names")
    return parser


def run_solve(args: argparse.Namespace) -> int:
    """``otm solve``: the tables as text, or JSON."""
    from core.jsonout import result_to_json
    from core.text import solve_report

    result = solve(load(args.case, args.example))
    if args.json:
        json.dump(result_to_json(result), sys.stdout, indent=2)
        sys.stdout.write("\n")
    else:
        sys.stdout.write(solve_report(result))
    return 0


def _looks_like_case(arg: str) -> bool:
    return Path(arg).suffix.lower() in (".otm", ".xlsx") or Path(arg).is_file()


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``otm`` command; returns the exit status."""
    args_list = list(sys.argv[1:] if argv is None else argv)
    if not args_list or (args_list[0] not in COMMANDS and not args_list[0].startswith("-")):
        if args_list and not _looks_like_case(args_list[0]):
            print(f"otm: {args_list[0]!r} is neither a command ({', '.join(COMMANDS)}) "
                  "nor a case file (.otm)", file=sys.stderr)
            return EXIT_USER_ERROR
        from gui.app import run_app

        return run_app(args_list[0] if args_list else None)
    parser = _parser()
    try:
        args = parser.parse_args(args_list)
    except SystemExit as exc:
        return int(exc.code or 0)
    try:
        if args.command == "solve":
            return run_solve(args)
        parser.print_help()
        return EXIT_USER_ERROR
    except CaseError as exc:
        print(describe_error(exc), file=sys.stderr)
        return EXIT_USER_ERROR
    except UsageError as exc:
        print(f"otm: {exc}", file=sys.stderr)
        return EXIT_USER_ERROR
    except BrokenPipeError:
        return 0


if __name__ == "__main__":
    sys.exit(main())
