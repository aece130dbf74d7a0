"""Speed of the application (prints figures; asserts nothing).

    python tests/benchmarks/bench_gui.py [--baselines DIR] [--runs N]

Targets: cold start to the window showing the solved example ≤ 1.5 s; median
time from a cell edit to all plots redrawn ≤ 30 ms; peak memory ≤ 250 MB.
The start is the ``otm`` command's (its imports in its order, the example
solved on the worker thread while the window is built) up to the moment the
window shows the solved example. The edits are solved as for a user: on the
worker thread, each edit waiting for its result up to a frame while solves
are quicker than that (a slower one's time includes the wait for its
result); it prints how many results were there when the edit returned.

With ``--baselines DIR``, a folder holding ``start_baseline.py`` (a bare
PySide6 window with one pyqtgraph plot, timed as a whole process) and
``redraw_baseline.py`` (six bare pyqtgraph views redrawn, ``--tuned W H``),
each of the application's starts is paired with a start of the baseline, and
each run's edits with a run of the baseline's redraw at the window's size
right after them: the ratios printed (the median of the pairs' ratios) hold
on a busy machine, and on one whose speed drifts from minute to minute, where
the milliseconds do not.

Runs offscreen unless QT_QPA_PLATFORM says otherwise, with settings of its
own (a fresh XDG_CONFIG_HOME), so the window has its first-start layout and
not whatever layout the last session saved. A first, uncounted run compiles
the project's bytecode (into a cache of the benchmark's own), as installing
does for a user: the counted starts are cold starts of an installed program,
not of one compiled from source each time.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

CHILD = r"""
import os, resource, statistics, sys, time
sys.path.insert(0, {root!r})
import otm.gui.cli  # the otm command's imports, in its order (the model before Qt)
from otm.gui.app import make_app
app = make_app()
from otm.gui.main_window import MainWindow
from PySide6.QtCore import QEventLoop
from otm.gui.app import FIRST_PAINT_WAIT
window = MainWindow()
window.show()
window.document.solver.settle(FIRST_PAINT_WAIT)  # as the otm command does
doc = window.document  # its solver decides, as for a user, where each edit is solved
while doc.result is None or doc.result.case is not doc.case:
    app.processEvents(QEventLoop.ProcessEventsFlag.WaitForMoreEvents)
app.processEvents()  # the views take the result and paint it
print("shown", flush=True)
from otm.core.model.edit import set_template_values
from otm.core.model.units import FOOT
import pyqtgraph as pg
model = window.templates.model
views = window.plots.findChildren(pg.GraphicsView) + window.trajectory.findChildren(pg.GraphicsView)
for _ in range(3):
    app.processEvents()
frames, handled, at_once = [], [], 0
for i in range(60):
    ds = doc.case.templates[5].ds + (0.1 if i % 2 == 0 else -0.1) * FOOT
    start = time.perf_counter()
    model.setData(model.index(5, 2), f"{{ds / FOOT:.4f}}")  # solves and updates every view
    handled.append(time.perf_counter() - start)
    if i >= 5:
        at_once += doc.result.case is doc.case
    while doc.result.case is not doc.case:  # solved on the worker thread: wait for it
        app.processEvents(QEventLoop.ProcessEventsFlag.WaitForMoreEvents)
    # The views repaint when control returns to the event loop: a graphics scene
    # queues its changes, and the paint that shows them follows in the same turn.
    app.processEvents()
    app.processEvents()
    frames.append(time.perf_counter() - start)
    assert doc.result is not None and not doc.stale
print("edit", statistics.median(frames[5:]), statistics.median(handled[5:]), len(views),
      at_once, len(frames) - 5, flush=True)
print("rss", resource.getrusage(resource.RUSAGE_SELF).ru_maxrss, flush=True)
print("size", window.width(), window.height(), flush=True)
"""


def _baseline_start(script: Path, env: dict[str, str]) -> float:
    """Seconds for the whole process of the start baseline."""
    start = time.perf_counter()
    subprocess.run([sys.executable, str(script)], env=env, check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - start


def _baseline_redraw(script: Path, env: dict[str, str], size: str) -> float:
    """The redraw baseline's median [s] at the window's size (``W×H``)."""
    done = subprocess.run([sys.executable, str(script), "--tuned", *size.split("×")],
                          env=env, check=True, capture_output=True, text=True)
    line = next(x for x in done.stdout.splitlines() if "median" in x)
    return float(line.split("median")[1].split()[0]) / 1e3


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baselines", type=Path, default=None,
                        help="the folder of start_baseline.py and redraw_baseline.py")
    parser.add_argument("--runs", type=int, default=3, help="counted starts (default 3)")
    args = parser.parse_args()
    env = dict(os.environ)
    env.setdefault("QT_QPA_PLATFORM", "offscreen")
    scratch = tempfile.mkdtemp(prefix="otm-bench-")
    env["XDG_CONFIG_HOME"] = scratch
    env["PYTHONPYCACHEPREFIX"] = os.path.join(scratch, "pycache")
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    starts: list[float] = []
    edits: list[float] = []
    wholes: list[float] = []  # the edit handled, before the paint
    rss = 0.0
    views = at_once = counted = 0
    size = "?"
    base_starts: list[float] = []
    base_redraws: list[float] = []
    for run in range(args.runs + 1):
        if args.baselines is not None and run > 0:
            base_starts.append(_baseline_start(args.baselines / "start_baseline.py", env))
        start = time.perf_counter()
        proc = subprocess.Popen([sys.executable, "-c", CHILD.format(root=str(ROOT))],
                                stdout=subprocess.PIPE, text=True, env=env)
        assert proc.stdout is not None
        for line in proc.stdout:
            word, *rest = line.split()
            if word == "shown" and run > 0:  # run 0 compiles the bytecode
                starts.append(time.perf_counter() - start)
            elif word == "edit":
                edits.append(float(rest[0]))
                wholes.append(float(rest[1]))
                views = int(rest[2])
                at_once += int(rest[3])
                counted += int(rest[4])
            elif word == "rss":
                rss = max(rss, float(rest[0]))
            elif word == "size":
                size = "×".join(rest)
        if proc.wait() != 0:
            raise SystemExit("the application failed")
        if args.baselines is not None and run > 0:  # the redraw beside each run's edits
            base_redraws.append(_baseline_redraw(args.baselines / "redraw_baseline.py", env,
                                                 size))
    print(f"cold start to the window showing the solved example: median "
          f"{statistics.median(starts):.2f} s (runs: {', '.join(f'{s:.2f}' for s in starts)})")
    if base_starts:
        ratio = statistics.median(o / b for o, b in zip(starts, base_starts, strict=True))
        print(f"  start baseline (whole process): median {statistics.median(base_starts):.2f} s; "
              f"ratio {ratio:.2f} (median of {len(starts)} paired runs; target ≤ 1.3)")
    # The frame: the edit handled (solve, every view updated), then the event
    # loop's turn that paints whatever it changed (the plots, tables, labels).
    print(f"cell edit to all plots redrawn ({views} plot views, window {size}): median "
          f"{statistics.median(edits) * 1e3:.1f} ms (runs: "
          f"{', '.join(f'{e * 1e3:.1f}' for e in edits)}); of which the edit handled "
          f"before the paint: {statistics.median(wholes) * 1e3:.1f} ms; solved within the "
          f"edit (its result there when it returned) for {at_once} of {counted} edits")
    if base_redraws:
        ratio = statistics.median(e / b for e, b in zip(edits[1:], base_redraws, strict=True))
        print(f"  tuned redraw baseline at {size}: median "
              f"{statistics.median(base_redraws) * 1e3:.1f} ms; ratio {ratio:.2f} (median of "
              f"{len(base_redraws)} runs, each beside its own edits; target ≤ 0.2)")
    print(f"peak memory: {rss / 1024:.0f} MB")


if __name__ == "__main__":
    main()
