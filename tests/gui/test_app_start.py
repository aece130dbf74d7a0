"""The program started as a user starts it, told to quit once its window shows
the solved example (the check a built program is given, installer/README.md)."""

from __future__ import annotations

import os
import subprocess
import sys


def test_the_window_starts_shows_the_solved_example_and_quits(tmp_path):
    env = {**os.environ, "QT_QPA_PLATFORM": "offscreen", "OTM_QUIT_WHEN_SHOWN": "1",
           "HOME": str(tmp_path), "XDG_CONFIG_HOME": str(tmp_path / "config")}
    proc = subprocess.run([sys.executable, "-m", "otm.gui.cli"], env=env, cwd=tmp_path,
                          capture_output=True, text=True, timeout=900)  # a hang fails here
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.splitlines() == ["otm: the window shows the solved case"]
    assert "Traceback" not in proc.stderr
