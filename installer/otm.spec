# -*- mode: python ; coding: utf-8 -*-
"""PyInstaller spec of OTM's one-folder build (dist/otm/).

Run through ``python installer/build.py`` (which first renders the icons into
build/icons/); running ``pyinstaller installer/otm.spec`` directly works too,
without the PNG/ICO icons if they have not been made.

* ``otm`` (``otm.exe``): console executable — the GUI and every subcommand
  (``otm solve``, ``convert``, ``report``, ``uncertainty``).
* Windows only, ``otmw.exe``: the same program without a console window, for the
  Start menu and double-clicked .otm files (a console-less executable has no
  stdout, so the subcommands need ``otm.exe``). Both share one folder of libraries.
"""

import os
import re
import sys
from pathlib import Path

from PyInstaller.utils.hooks import copy_metadata

ROOT = Path(SPECPATH).resolve().parent  # noqa: F821  (SPECPATH is set by PyInstaller)
sys.path.insert(0, str(ROOT / "installer"))
from otm_tree import make_tree  # noqa: E402

# The folders core/, gui/ and resources/ are the packages otm.core, otm.gui and
# otm.resources (pyproject.toml's package-dir); the analysis reads them from a
# folder laid out that way (build/otm-tree/otm/...), as an installed wheel has them.
TREE = make_tree()
ICONS = ROOT / "build" / "icons"
WINDOWS = sys.platform == "win32"


def resource_datas():
    """Every data file of the ``otm.resources`` package, at its place in the bundle
    (otm/resources/...)."""
    out = []
    for path in sorted((ROOT / "resources").rglob("*")):
        if path.is_file() and path.suffix not in (".py", ".pyc") and "__pycache__" not in path.parts:
            out.append((str(path), str(Path("otm") / path.parent.relative_to(ROOT))))
    # The rendered PNGs (made by build.py from resources/icons/otm.svg).
    for png in sorted(ICONS.glob("otm-*.png")):
        out.append((str(png), "otm/resources/icons"))
    return out


# Python packages and Qt modules OTM does not use (checked against the imports of
# core/ and gui/ and what the running program loads: QtCore, QtGui, QtWidgets,
# QtPrintSupport, pyqtgraph, numpy, openpyxl, defusedxml; pyqtgraph itself needs
# QtOpenGL and QtOpenGLWidgets at import and QtSvg/QtTest optionally).
EXCLUDES = [
    "tkinter", "_tkinter", "PyQt5", "PyQt6", "PySide2", "IPython", "matplotlib",
    "pytest", "_pytest", "hypothesis", "pytestqt", "mypy", "ruff", "importlinter", "grimp",
    "setuptools", "pkg_resources", "pip",
    # no network: without _ssl/_hashlib OpenSSL stays out (hashlib then uses
    # Python's built-in sha256/md5/blake2, which is all OTM needs)
    "ssl", "_ssl", "_hashlib",
    "pyqtgraph.opengl", "pyqtgraph.jupyter", "pyqtgraph.examples", "OpenGL", "cupy", "numba",
    "PySide6.QtQml", "PySide6.QtQuick", "PySide6.QtQuickWidgets", "PySide6.QtQuickControls2",
    "PySide6.QtQuick3D", "PySide6.QtWebEngineCore", "PySide6.QtWebEngineWidgets",
    "PySide6.QtWebEngineQuick", "PySide6.QtWebChannel", "PySide6.QtWebSockets",
    "PySide6.Qt3DCore", "PySide6.Qt3DRender", "PySide6.Qt3DInput", "PySide6.Qt3DLogic",
    "PySide6.Qt3DAnimation", "PySide6.Qt3DExtras", "PySide6.QtMultimedia",
    "PySide6.QtMultimediaWidgets", "PySide6.QtSpatialAudio", "PySide6.QtNetwork",
    "PySide6.QtNetworkAuth", "PySide6.QtHttpServer", "PySide6.QtSql", "PySide6.QtTest", "PySide6.QtDesigner",
    "PySide6.QtHelp", "PySide6.QtUiTools", "PySide6.QtXml", "PySide6.QtBluetooth",
    "PySide6.QtNfc", "PySide6.QtPositioning", "PySide6.QtLocation", "PySide6.QtSensors",
    "PySide6.QtSerialPort", "PySide6.QtSerialBus", "PySide6.QtCharts",
    "PySide6.QtDataVisualization", "PySide6.QtGraphs", "PySide6.QtGraphsWidgets",
    "PySide6.QtPdf", "PySide6.QtPdfWidgets", "PySide6.QtTextToSpeech",
    "PySide6.QtRemoteObjects", "PySide6.QtScxml", "PySide6.QtStateMachine",
    "PySide6.QtConcurrent", "PySide6.QtAxContainer", "PySide6.QtDBus",
    "PySide6.QtSvgWidgets",
    # ezdxf's compiled accelerators (12 MB): reading a drawing's points needs none
    # of them, and ezdxf falls back to its pure-Python code when they are absent
    "ezdxf.acc.vector", "ezdxf.acc.matrix44", "ezdxf.acc.bezier3p", "ezdxf.acc.bezier4p",
    "ezdxf.acc.bspline", "ezdxf.acc.construct", "ezdxf.acc.mapbox_earcut",
    "ezdxf.acc.np_support",
]

# scipy is a dependency of the project but the program imports none of it (only
# pyqtgraph's optional code refers to it): leaving it out saves about 75 MB. If
# core/ or gui/ ever import scipy, it is bundled again automatically.
_IMPORTS_SCIPY = re.compile(r"^\s*(import|from)\s+scipy\b", re.M)
if not any(_IMPORTS_SCIPY.search(py.read_text(encoding="utf-8"))
           for folder in ("core", "gui") for py in (ROOT / folder).rglob("*.py")):
    EXCLUDES.append("scipy")

# Qt files dropped after the analysis: translations (OTM's interface is English)
# and plugins OTM never loads. Kept plugins: platforms (xcb, wayland, offscreen,
# windows), platformthemes, imageformats (svg for the icon, ico, jpeg and tiff for
# the scene's underlay images, png built in),
# iconengines (svg), printsupport (the report's print dialog), xcbglintegrations.
DROP_PARTS = (
    "/translations/",
    "/plugins/qmltooling/", "/plugins/sqldrivers/", "/plugins/tls/",
    "/plugins/networkinformation/", "/plugins/designer/", "/plugins/egldeviceintegrations/",
    "/plugins/vectorimageformats/", "/plugins/generic/",
    # embedded-device platforms and Wayland compositor-side plugins
    "/plugins/platforms/libqeglfs", "/plugins/platforms/libqlinuxfb",
    "/plugins/platforms/libqminimalegl", "/plugins/platforms/libqvkkhrdisplay",
    "/plugins/platforms/libqvnc", "libQt6EglFs", "libQt6EglFSDeviceIntegration",
    "-server.so",
    "/plugins/imageformats/libqpdf", "/plugins/imageformats/qpdf",
    "/plugins/imageformats/libqwebp", "/plugins/imageformats/qwebp",
    "/plugins/imageformats/libqicns", "/plugins/imageformats/qicns",
    "/plugins/imageformats/libqtga", "/plugins/imageformats/qtga",
    "/plugins/imageformats/libqwbmp", "/plugins/imageformats/qwbmp",
    # Qt libraries only the dropped plugins need
    "libQt6Pdf", "Qt6Pdf.dll", "libQt6Qml", "Qt6Qml", "libQt6Quick", "Qt6Quick",
    "libQt6Network", "Qt6Network.dll", "libQt6VirtualKeyboard", "Qt6VirtualKeyboard",
)


def keep(entry):
    dest = "/" + entry[0].replace(os.sep, "/")
    return not any(part in dest for part in DROP_PARTS)


a = Analysis(  # noqa: F821
    [str(ROOT / "installer" / "otm_entry.py")],
    pathex=[str(TREE)],
    binaries=[],
    datas=resource_datas() + copy_metadata("otm"),
    hiddenimports=[],
    hookspath=[],
    hooksconfig={},
    runtime_hooks=[],
    excludes=EXCLUDES,
    noarchive=False,
    optimize=0,
)
a.binaries = [b for b in a.binaries if keep(b)]
a.datas = [d for d in a.datas if keep(d)]

pyz = PYZ(a.pure)  # noqa: F821

ico = ICONS / "otm.ico"
icon = [str(ico)] if WINDOWS and ico.exists() else None
common = dict(
    exclude_binaries=True,
    debug=False,
    bootloader_ignore_signals=False,
    strip=False,
    upx=False,
    icon=icon,
)

executables = [EXE(pyz, a.scripts, [], name="otm", console=True, **common)]  # noqa: F821
if WINDOWS:
    executables.append(EXE(pyz, a.scripts, [], name="otmw", console=False, **common))  # noqa: F821

coll = COLLECT(  # noqa: F821
    *executables,
    a.binaries,
    a.datas,
    strip=False,
    upx=False,
    name="otm",
)
