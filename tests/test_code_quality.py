"""The code checks that run with the tests: ruff, mypy and the import contracts
that keep ``otm.core`` free of Qt, pyqtgraph and ``otm.gui``, its layers (files
on analysis on model) importing downwards only, and the program free of scipy
(the tests use it to check the model; the bundle leaves its 75 MB out)."""

from __future__ import annotations

import importlib.util
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent


def _tool(name: str) -> str:
    path = BIN / name
    if path.exists():
        return str(path)
    found = shutil.which(name)
    if found is None:
        pytest.fail(f"{name} is not installed; install the test extra: pip install -e '.[test]'")
    return found


def _run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(args, cwd=ROOT, capture_output=True, text=True, timeout=600)


def test_ruff_is_clean():
    proc = _run(_tool("ruff"), "check", ".")
    assert proc.returncode == 0, proc.stdout + proc.stderr


def _otm_tree() -> None:
    """build/otm-tree/otm/...: the installed layout mypy reads (installer/otm_tree.py)."""
    spec = importlib.util.spec_from_file_location("otm_tree", ROOT / "installer" / "otm_tree.py")
    assert spec is not None
    assert spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    module.make_tree()


def test_mypy_is_clean():
    _otm_tree()
    proc = _run(_tool("mypy"))
    assert proc.returncode == 0, proc.stdout + proc.stderr


def test_core_never_imports_qt_or_gui():
    proc = _run(_tool("lint-imports"))
    assert proc.returncode == 0, proc.stdout + proc.stderr
