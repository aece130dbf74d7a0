"""The command line's edges: --version, --example for the window, a mistyped
option shown with its command's usage, output paths checked before the work,
--draws and --seed ranges, progress on a terminal, no display, strict JSON."""

from __future__ import annotations

import io
import json
import os
from pathlib import Path
from typing import Any

import pytest

import otm.gui.app
from otm.core.files.casefile import case_to_dict, read_example
from otm.gui import cli
from otm.gui.cli import EXIT_USER_ERROR, ProgressLine, main


def run(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    status = main(list(args))
    out, err = capsys.readouterr()
    return status, out, err


def strict(text: str) -> Any:
    """JSON as a strict parser reads it: NaN and Infinity are errors."""
    def refuse(name: str) -> None:
        raise ValueError(f"{name} is not JSON")
    return json.loads(text, parse_constant=refuse)


def test_version(capsys: pytest.CaptureFixture[str]) -> None:
    status, out, _ = run(capsys, "--version")
    assert status == 0
    assert out.startswith("otm ")
    assert out.split()[1][0].isdigit() or out.split()[1] == "development"


@pytest.mark.parametrize("args", [["--example"], []])
def test_example_opens_the_window_with_the_example(monkeypatch, args: list[str]) -> None:
    opened: list[str | None] = []
    monkeypatch.setenv("QT_QPA_PLATFORM", "offscreen")
    monkeypatch.setattr(otm.gui.app, "run_app", lambda path=None: opened.append(path) or 0)
    assert main(args) == 0
    assert opened == [None]  # the application opens the bundled example


@pytest.mark.parametrize(("args", "usage"), [
    (["solve", "--example", "--jsn"], "usage: otm solve"),
    (["convert", "--example", "-o", "x.otm", "--papr", "a4"], "usage: otm convert"),
    (["report", "--example", "-o", "x.pdf", "--paper", "a5"], "usage: otm report"),
    (["uncertainty", "--example", "--drows", "5"], "usage: otm uncertainty"),
])
def test_a_mistyped_option_shows_its_commands_usage(capsys: pytest.CaptureFixture[str],
                                                    args: list[str], usage: str) -> None:
    status, out, err = run(capsys, *args)
    assert status == EXIT_USER_ERROR
    assert out == ""
    assert err.startswith(usage)


@pytest.mark.parametrize(("value", "message"), [
    ("99999999999999999999", "is not between 1 and 1,000,000"),
    ("1000001", "is not between 1 and 1,000,000"),
    ("0", "is not between 1 and 1,000,000"),
    ("2.5", "'2.5' is not a whole number"),
    ("lots", "'lots' is not a whole number"),
])
def test_draws_outside_the_range_is_a_clean_error(capsys: pytest.CaptureFixture[str],
                                                  value: str, message: str) -> None:
    status, out, err = run(capsys, "uncertainty", "--example", "--draws", value)
    assert status == EXIT_USER_ERROR
    assert out == ""
    assert "usage: otm uncertainty" in err
    assert message in err


def test_a_huge_seed_is_a_clean_error(capsys: pytest.CaptureFixture[str]) -> None:
    status, _, err = run(capsys, "uncertainty", "--example", "--draws", "5", "--seed", "9" * 30)
    assert status == EXIT_USER_ERROR
    assert "is not between 0 and" in err


@pytest.mark.parametrize("command", [
    ["convert", "--example", "-o"], ["report", "--example", "-o"],
    ["uncertainty", "--example", "--draws", "5", "--keep"]])
def test_the_output_path_is_checked_before_the_work(capsys: pytest.CaptureFixture[str],
                                                    tmp_path: Path, monkeypatch,
                                                    command: list[str]) -> None:
    suffix = ".pdf" if command[0] == "report" else ".otm"
    monkeypatch.setattr(cli, "load", lambda *a: pytest.fail("the case was read first"))
    missing = tmp_path / "no such folder" / f"out{suffix}"
    status, _, err = run(capsys, *command, str(missing))
    assert status == EXIT_USER_ERROR
    assert err == f"otm: {command[-1]} {missing}: the folder {missing.parent} does not exist\n"
    folder = tmp_path / f"folder{suffix}"
    folder.mkdir()
    status, _, err = run(capsys, *command, str(folder))
    assert status == EXIT_USER_ERROR
    assert err.startswith(f"otm: {command[-1]} {folder}: is a folder; give the file to write")
    status, _, err = run(capsys, *command, str(tmp_path / "out.txt"))
    assert status == EXIT_USER_ERROR
    assert "the file must end in" in err


def test_a_failed_write_names_the_users_file(capsys: pytest.CaptureFixture[str],
                                             tmp_path: Path, monkeypatch) -> None:
    out = tmp_path / "out.otm"

    def full(case: object, path: object) -> None:
        raise OSError(28, "No space left on device", str(tmp_path / ".out.otm.abcd1234.tmp"))

    monkeypatch.setattr(cli, "save_document", full)
    status, _, err = run(capsys, "convert", "--example", "-o", str(out))
    assert status == EXIT_USER_ERROR
    assert err == f"otm: {out}: cannot be written: No space left on device\n"
    assert ".tmp" not in err


def test_no_display_is_one_line_not_an_abort(capsys: pytest.CaptureFixture[str],
                                             monkeypatch) -> None:
    for name in ("DISPLAY", "WAYLAND_DISPLAY", "QT_QPA_PLATFORM"):
        monkeypatch.delenv(name, raising=False)
    monkeypatch.setattr(cli.sys, "platform", "linux")
    monkeypatch.setattr(otm.gui.app, "run_app", lambda path=None: pytest.fail("Qt was started"))
    for args in ([], ["--example"], [str(Path("case.otm"))]):
        status, out, err = run(capsys, *args)
        assert status == EXIT_USER_ERROR
        assert out == ""
        assert err.count("\n") == 1
        assert "set DISPLAY" in err
        assert "solve, report, convert" in err
    assert os.environ.get("QT_QPA_PLATFORM") is None


class Terminal(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_progress_is_shown_on_a_terminal_only() -> None:
    tty = Terminal()
    line = ProgressLine(tty)
    line(0, 1000)
    line(1000, 1000)
    line.close()
    text = tty.getvalue()
    assert "\rotm: 0 of 1,000 draws solved" in text
    assert "\rotm: 1,000 of 1,000 draws solved" in text
    assert text.endswith("\r\033[K")
    pipe = io.StringIO()
    quiet = ProgressLine(pipe)
    quiet(5, 10)
    quiet.close()
    assert pipe.getvalue() == ""


def test_uncertainty_output_is_strict_json(capsys: pytest.CaptureFixture[str]) -> None:
    status, out, err = run(capsys, "uncertainty", "--example", "--draws", "40", "--seed", "1",
                           "--json")
    assert status == 0
    assert err == ""  # capsys's stderr is no terminal: no progress
    assert strict(out)["draws"] == 40


def test_solve_json_is_strict_with_null_for_what_does_not_exist(
        capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    data = case_to_dict(read_example()[0])
    data["rest"]["tolerance"] = 300.0  # every minimum a solution, some with no slide
    path = tmp_path / "wide.otm"
    path.write_text(json.dumps(data), encoding="utf-8")
    status, out, _ = run(capsys, "solve", str(path), "--json")
    assert status == 0
    parsed = strict(out)
    assert parsed["solutions"]


def test_finite_json_makes_every_non_number_null() -> None:
    from otm.core.files.jsonout import dumps, finite_json

    value = {"a": float("nan"), "b": [1.0, float("inf"), {"c": -float("inf")}], "d": 2}
    assert finite_json(value) == {"a": None, "b": [1.0, None, {"c": None}], "d": 2}
    assert strict(dumps(value)) == {"a": None, "b": [1.0, None, {"c": None}], "d": 2}
