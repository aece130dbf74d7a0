"""The frozen one-folder build (installer/build.py) behaves like the development install.

Slow (builds with PyInstaller, about a minute), so it runs only with
OTM_BUILD_BUNDLE=1:

    OTM_BUILD_BUNDLE=1 .venv/bin/python -m pytest -m bundle tests/installer

An existing dist/otm/ is reused when it is newer than every source file.
The bundle runs in a clean environment (no PYTHONPATH, no virtualenv, the
working directory elsewhere), so it cannot lean on the build machine's Python.
"""

from __future__ import annotations

import json
import math
import os
import shutil
import subprocess
import sys
import tarfile
from importlib.metadata import version
from pathlib import Path
from typing import Any

import pytest

ROOT = Path(__file__).resolve().parents[2]
DIST = ROOT / "dist"
BUNDLE = DIST / "otm"
EXE = BUNDLE / ("otm.exe" if sys.platform == "win32" else "otm")
SOURCES = ("core", "gui", "resources", "installer")
HARMLESS = ("This plugin does not support propagateSizeHints()",)

pytestmark = [
    pytest.mark.bundle,
    pytest.mark.skipif(os.environ.get("OTM_BUILD_BUNDLE") != "1",
                       reason="builds the PyInstaller bundle; set OTM_BUILD_BUNDLE=1"),
]


def _newest_source() -> float:
    return max(p.stat().st_mtime for folder in SOURCES for p in (ROOT / folder).rglob("*")
               if p.is_file() and "__pycache__" not in p.parts)


@pytest.fixture(scope="module")
def bundle() -> Path:
    """dist/otm/, built now unless it is newer than the sources."""
    if not (EXE.is_file() and EXE.stat().st_mtime > _newest_source()):
        proc = subprocess.run([sys.executable, str(ROOT / "installer" / "build.py")], cwd=ROOT,
                              capture_output=True, text=True, timeout=1800)
        assert proc.returncode == 0, f"build.py failed:\n{proc.stdout}\n{proc.stderr}"
    assert EXE.is_file()
    return BUNDLE


@pytest.fixture
def clean_env(tmp_path: Path) -> dict[str, str]:
    """What a user's desktop session gives the program: no Python variables at all."""
    home = tmp_path / "home"
    runtime = tmp_path / "runtime"
    home.mkdir()
    runtime.mkdir(mode=0o700)
    env = {"PATH": os.pathsep.join(["/usr/bin", "/bin"]), "HOME": str(home),
           "LANG": "C.UTF-8", "QT_QPA_PLATFORM": "offscreen", "XDG_RUNTIME_DIR": str(runtime)}
    for name in ("SYSTEMROOT", "WINDIR", "TEMP", "TMP", "USERPROFILE", "APPDATA",
                 "LOCALAPPDATA"):
        if name in os.environ:  # Windows cannot start a process without these
            env[name] = os.environ[name]
    return env


def _run(args: list[str], env: dict[str, str], cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([str(EXE), *args], env=env, cwd=cwd, capture_output=True,
                          text=True, timeout=120)


def _close(a: Any, b: Any, where: str = "") -> None:
    if isinstance(a, dict):
        assert isinstance(b, dict), where
        assert a.keys() == b.keys(), where
        for key in a:
            _close(a[key], b[key], f"{where}.{key}")
    elif isinstance(a, list):
        assert isinstance(b, list), where
        assert len(a) == len(b), where
        for i, (x, y) in enumerate(zip(a, b, strict=True)):
            _close(x, y, f"{where}[{i}]")
    elif isinstance(a, float) and not isinstance(a, bool):
        assert isinstance(b, float | int), where
        both_nan = math.isnan(a) and math.isnan(b)
        assert both_nan or math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-9), f"{where}: {a} != {b}"
    else:
        assert a == b, f"{where}: {a!r} != {b!r}"


def test_solve_json_matches_the_development_install(bundle, clean_env, tmp_path):
    frozen = _run(["solve", "--example", "--json"], clean_env, tmp_path)
    assert frozen.returncode == 0, frozen.stderr
    dev = subprocess.run([sys.executable, "-m", "otm.gui.cli", "solve", "--example", "--json"],
                         cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert dev.returncode == 0, dev.stderr
    _close(json.loads(dev.stdout), json.loads(frozen.stdout))


def test_report_writes_a_pdf(bundle, clean_env, tmp_path):
    out = tmp_path / "report.pdf"
    proc = _run(["report", "--example", "-o", str(out)], clean_env, tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert out.is_file()
    assert out.stat().st_size > 0
    pdfinfo = shutil.which("pdfinfo")
    if pdfinfo is None:
        pytest.skip("pdfinfo (poppler-utils) is not installed")
    info = subprocess.run([pdfinfo, str(out)], capture_output=True, text=True, timeout=60)
    assert info.returncode == 0, info.stderr
    assert "Pages:" in info.stdout
    assert version("otm") in info.stdout  # the bundle knows its version (package metadata)


def test_convert_writes_a_workbook_and_a_case(bundle, clean_env, tmp_path):
    xlsx = tmp_path / "case.xlsx"
    proc = _run(["convert", "--example", "-o", str(xlsx)], clean_env, tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert xlsx.is_file()
    assert xlsx.read_bytes()[:2] == b"PK"
    back = tmp_path / "back.otm"
    proc = _run(["convert", str(xlsx), "-o", str(back)], clean_env, tmp_path)
    assert proc.returncode == 0, proc.stderr
    proc = _run(["solve", str(back)], clean_env, tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip()


def test_scene_reads_a_dxf_drawing(bundle, clean_env, tmp_path):
    """ezdxf is in the bundle: a drawing's INSERTs become the case's templates."""
    from tests.io.test_scene_points import write_dxf

    drawing = tmp_path / "scene.dxf"
    write_dxf(drawing, 6, 1.0)
    out = tmp_path / "case.otm"
    proc = _run(["scene", str(drawing), "-o", str(out), "--quarter-rolls", "left"],
                clean_env, tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert "took template 2" in proc.stdout
    assert len(json.loads(out.read_text(encoding="utf-8"))["templates"]) == 3


def test_a_user_error_is_a_message_not_a_traceback(bundle, clean_env, tmp_path):
    proc = _run(["solve", str(tmp_path / "missing.otm")], clean_env, tmp_path)
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    assert proc.stderr.startswith("otm: ")


def test_gui_starts_without_errors(bundle, clean_env, tmp_path):
    """The window opens and shows the solved example, then quits (it is told to);
    however slow the machine, the test waits for it to say so."""
    env = {**clean_env, "OTM_QUIT_WHEN_SHOWN": "1"}
    proc = subprocess.run([str(EXE)], env=env, cwd=tmp_path, capture_output=True, text=True,
                          timeout=900)  # a hang, not a slow start, fails here
    stderr = proc.stderr
    assert proc.returncode == 0, f"the GUI exited with {proc.returncode}:\n{stderr}"
    assert "the window shows the solved case" in proc.stdout
    lines = [line for line in stderr.splitlines()
             if line.strip() and not any(h in line for h in HARMLESS)]
    assert not lines, "\n".join(lines)
    assert "Traceback" not in stderr
    assert "Error" not in stderr


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="the tarball is Linux's package")
def test_linux_tarball_holds_the_folder_the_desktop_file_and_the_icon(bundle):
    tarballs = sorted(DIST.glob(f"otm-{version('otm')}-linux-*.tar.gz"))
    if not tarballs:
        pytest.skip("dist/otm was reused and not packed")
    with tarfile.open(tarballs[-1]) as tar:
        names = set(tar.getnames())
    top = tarballs[-1].name.removesuffix(".tar.gz")
    for member in ("otm/otm", "otm.desktop", "otm.png", "install.sh"):
        assert f"{top}/{member}" in names


def test_bundle_size(bundle):
    size = sum(p.stat().st_size for p in bundle.rglob("*") if p.is_file() and not p.is_symlink())
    print(f"dist/otm: {size / 2**20:.0f} MiB")
    assert size < 210 * 2**20, f"dist/otm is {size / 2**20:.0f} MiB; check the spec's excludes"
