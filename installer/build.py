"""Build OTM's one-folder bundle and pack it for this platform.

    python installer/build.py            # icons, dist/otm/, and the package
    python installer/build.py --no-pack  # icons and dist/otm/ only

Steps:

1. Render resources/icons/otm.svg to build/icons/otm-{16,32,48,256}.png and a
   multi-size build/icons/otm.ico (Qt's QSvgRenderer; the .ico is written here,
   BMP entries for 16-48 px and PNG for 256 px, as Windows expects).
2. Run PyInstaller on installer/otm.spec -> dist/otm/ (``otm``, and ``otmw.exe``
   on Windows).
3. Pack: on Linux dist/otm-<version>-linux-<machine>.tar.gz (the folder, an
   otm.desktop file, the icon and install.sh); on Windows write
   build/version.iss for installer/otm.iss and, if Inno Setup's ``iscc`` is on
   PATH, build dist/otm-<version>-setup.exe.

Run it with the project's virtualenv Python (PyInstaller freezes the Python and
packages it runs in): ``.venv/bin/python installer/build.py``.
"""

from __future__ import annotations

import argparse
import importlib.metadata
import importlib.util
import os
import platform
import shutil
import struct
import subprocess
import sys
import tarfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
INSTALLER = ROOT / "installer"
SVG = ROOT / "resources" / "icons" / "otm.svg"
ICONS = ROOT / "build" / "icons"
DIST = ROOT / "dist"
BUNDLE = DIST / "otm"
PNG_SIZES = (16, 32, 48, 256)


class BuildError(Exception):
    """A build that cannot go on, with the reason in the user's words."""


def version() -> str:
    """The package version, as the bundle reports it."""
    try:
        return importlib.metadata.version("otm")
    except importlib.metadata.PackageNotFoundError as exc:
        raise BuildError("the otm package is not installed in this Python; run "
                         "'pip install -e .[build]' in the virtualenv first") from exc


def check_pyinstaller() -> None:
    if importlib.util.find_spec("PyInstaller") is None:
        raise BuildError(f"PyInstaller is not installed in {sys.executable}; install it with "
                         "'pip install -e \".[build]\"' (or 'pip install \"pyinstaller>=6\"')")


# --- icons -----------------------------------------------------------------

def render_icons() -> dict[int, bytes]:
    """PNG bytes of the SVG icon at each size (and the files in build/icons/)."""
    os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
    from PySide6.QtCore import QBuffer, QByteArray, QIODevice, Qt
    from PySide6.QtGui import QGuiApplication, QImage, QPainter
    from PySide6.QtSvg import QSvgRenderer

    _app = QGuiApplication.instance() or QGuiApplication([sys.argv[0]])
    renderer = QSvgRenderer(str(SVG))
    if not renderer.isValid():
        raise BuildError(f"{SVG}: not a valid SVG")
    ICONS.mkdir(parents=True, exist_ok=True)
    images: dict[int, bytes] = {}
    for size in PNG_SIZES:
        image = QImage(size, size, QImage.Format.Format_ARGB32)
        image.fill(Qt.GlobalColor.transparent)
        painter = QPainter(image)
        painter.setRenderHint(QPainter.RenderHint.Antialiasing)
        renderer.render(painter)
        painter.end()
        data = QByteArray()
        buffer = QBuffer(data)
        buffer.open(QIODevice.OpenModeFlag.WriteOnly)
        image.save(buffer, "PNG")
        buffer.close()
        images[size] = bytes(data.data())
        (ICONS / f"otm-{size}.png").write_bytes(images[size])
        if size < 256:
            _bmp_cache[size] = _dib(image)
    (ICONS / "otm.png").write_bytes(images[256])
    (ICONS / "otm.ico").write_bytes(_ico(images))
    return images


_bmp_cache: dict[int, bytes] = {}


def _dib(image) -> bytes:  # type: ignore[no-untyped-def]
    """An ICO's BMP entry: BITMAPINFOHEADER, 32-bit BGRA rows bottom-up, AND mask."""
    from PySide6.QtGui import QImage

    image = image.convertToFormat(QImage.Format.Format_ARGB32)
    w, h = image.width(), image.height()
    rows = []
    for y in range(h - 1, -1, -1):
        line = image.constScanLine(y)
        rows.append(bytes(line)[: 4 * w])  # ARGB32 is B, G, R, A in memory (little-endian)
    header = struct.pack("<IiiHHIIiiII", 40, w, 2 * h, 1, 32, 0, 4 * w * h, 0, 0, 0, 0)
    mask_row = ((w + 31) // 32) * 4
    return header + b"".join(rows) + bytes(mask_row * h)


def _ico(images: dict[int, bytes]) -> bytes:
    """A multi-size .ico: BMP entries below 256 px, PNG for 256 px."""
    entries = [(s, _bmp_cache[s] if s < 256 else images[s]) for s in sorted(images)]
    out = struct.pack("<HHH", 0, 1, len(entries))
    offset = 6 + 16 * len(entries)
    blobs = []
    for size, blob in entries:
        dim = 0 if size >= 256 else size
        out += struct.pack("<BBBBHHII", dim, dim, 0, 0, 1, 32, len(blob), offset)
        offset += len(blob)
        blobs.append(blob)
    return out + b"".join(blobs)


# --- PyInstaller ------------------------------------------------------------

def run_pyinstaller() -> None:
    cmd = [sys.executable, "-m", "PyInstaller", str(INSTALLER / "otm.spec"), "--noconfirm",
           "--clean", "--log-level", "WARN",
           "--distpath", str(DIST), "--workpath", str(ROOT / "build" / "pyinstaller")]
    print("+", " ".join(cmd), flush=True)
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH",)}
    if subprocess.run(cmd, cwd=ROOT, env=env).returncode != 0:
        raise BuildError("PyInstaller failed (see its output above)")
    if sys.platform.startswith("linux") and shutil.which("strip"):
        # Some Pythons (pyenv, self-built) ship libpython with debug info: ~20 MB.
        # Only libpython is stripped; the wheels' own libraries are left as they are.
        for lib in (BUNDLE / "_internal").glob("libpython3*.so*"):
            if lib.is_file() and not lib.is_symlink():
                subprocess.run(["strip", "--strip-debug", str(lib)], check=False)
    exe = BUNDLE / ("otm.exe" if sys.platform == "win32" else "otm")
    if not exe.is_file():
        raise BuildError(f"PyInstaller finished but {exe} is missing")


# --- packing ------------------------------------------------------------------

def pack_linux(ver: str) -> Path:
    machine = platform.machine() or "unknown"
    name = f"otm-{ver}-linux-{machine}"
    out = DIST / f"{name}.tar.gz"

    def info(ti: tarfile.TarInfo) -> tarfile.TarInfo:
        ti.uid = ti.gid = 0
        ti.uname = ti.gname = ""
        return ti

    with tarfile.open(out, "w:gz") as tar:
        tar.add(BUNDLE, arcname=f"{name}/otm", filter=info)
        tar.add(INSTALLER / "otm.desktop", arcname=f"{name}/otm.desktop", filter=info)
        tar.add(ICONS / "otm.png", arcname=f"{name}/otm.png", filter=info)
        tar.add(INSTALLER / "install.sh", arcname=f"{name}/install.sh", filter=info)
    return out


def pack_windows(ver: str) -> Path | None:
    include = ROOT / "build" / "version.iss"
    include.write_text(f'#define AppVersion "{ver}"\n', encoding="utf-8")
    iscc = shutil.which("iscc") or shutil.which("ISCC")
    default = Path(os.environ.get("PROGRAMFILES(X86)", r"C:\Program Files (x86)"))
    if iscc is None and (default / "Inno Setup 6" / "ISCC.exe").is_file():
        iscc = str(default / "Inno Setup 6" / "ISCC.exe")
    if iscc is None:
        print("Inno Setup's iscc not found: run  iscc installer\\otm.iss  yourself "
              f"(AppVersion {ver} is in {include})")
        return None
    cmd = [iscc, f"/DAppVersion={ver}", str(INSTALLER / "otm.iss")]
    print("+", " ".join(cmd), flush=True)
    if subprocess.run(cmd, cwd=ROOT).returncode != 0:
        raise BuildError("iscc failed (see its output above)")
    return DIST / f"otm-{ver}-setup.exe"


def folder_size(path: Path) -> int:
    return sum(p.stat().st_size for p in path.rglob("*") if p.is_file() and not p.is_symlink())


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--no-pack", action="store_true",
                        help="build dist/otm/ but do not make the tarball or installer")
    args = parser.parse_args(argv)
    start = time.monotonic()
    try:
        check_pyinstaller()
        ver = version()
        print(f"OTM {ver}: rendering icons from {SVG.relative_to(ROOT)}", flush=True)
        render_icons()
        run_pyinstaller()
        package: Path | None = None
        if not args.no_pack:
            if sys.platform.startswith("linux"):
                package = pack_linux(ver)
            elif sys.platform == "win32":
                package = pack_windows(ver)
            else:
                print(f"no package format for {sys.platform}; dist/otm/ is the build")
    except BuildError as exc:
        print(f"build.py: error: {exc}", file=sys.stderr)
        return 1
    elapsed = time.monotonic() - start
    print(f"built {BUNDLE} ({folder_size(BUNDLE) / 1e6:.0f} MB) in {elapsed:.0f} s")
    if package is not None:
        print(f"package: {package} ({package.stat().st_size / 1e6:.0f} MB)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
